/*
 * test_fmt_fixed.c - printf's number formats without printf (common/fmt_fixed.c).
 *
 * The reference is the C library's own snprintf: every case formats one value
 * both ways and compares the bytes. Cases: values a trace carries (random
 * magnitudes 1e-6 to 1e6, both signs, 0 to 4 decimals), exact ties at every
 * decimal count (k + 1/2 units of the last digit that binary holds exactly,
 * odd and even k), negative zero and negatives that round to zero, subnormals,
 * values around 2^53 (the exact path's limit) and above, NaN and infinities,
 * the whole int range's edges for %d and %u.
 */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "fmt_fixed.h"

static void same_as_printf(double x, unsigned d)
{
    char want[FMT_FIXED_MAX + 1], got[FMT_FIXED_MAX + 1];
    char *end;

    snprintf(want, sizeof(want), "%.*f", (int)d, x);
    end = fmt_fixed(got, x, d);
    *end = '\0';
    if (strcmp(want, got) != 0)
        fail_msg("%%.%uf of %a: printf \"%s\", fmt_fixed \"%s\"", d, x, want, got);
}

/* A small xorshift: the same values on every run. */
static uint64_t next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static void test_random_trace_values(void **state)
{
    uint64_t s = 0x9E3779B97F4A7C15u;

    (void)state;
    for (int i = 0; i < 200000; i++) {
        double mant = (double)(next(&s) >> 11) / 9007199254740992.0; /* [0, 1) */
        double x = mant * pow(10.0, (double)(next(&s) % 13u) - 6.0);

        if (next(&s) & 1u)
            x = -x;
        same_as_printf(x, (unsigned)(next(&s) % 5u));
    }
}

static void test_random_bit_patterns(void **state)
{
    uint64_t s = 12345u;

    (void)state;
    for (int i = 0; i < 200000; i++) {
        uint64_t bits = next(&s);
        double x;

        memcpy(&x, &bits, sizeof(x));
        same_as_printf(x, (unsigned)(next(&s) % (FMT_FIXED_MAX_DECIMALS + 1u)));
    }
}

static void test_ties(void **state)
{
    (void)state;
    /* (k + 0.5) / 2^j is exact in binary; at d decimals it is a tie when 10^d * it has a fraction of 1/2. */
    for (int k = 0; k < 2000; k++)
        for (unsigned d = 0; d <= 4; d++) {
            double x = (k + 0.5) / pow(10.0, d); /* not always exact: both sides see the same double */

            same_as_printf(x, d);
            same_as_printf(-x, d);
        }
    for (int k = -64; k <= 64; k++)
        for (unsigned d = 0; d <= 6; d++) {
            same_as_printf(k / 8.0, d); /* 0.125, 0.375, ...: exact ties at 2 decimals */
            same_as_printf(k / 1024.0, d);
        }
}

static void test_edges(void **state)
{
    static const double xs[] = {
        0.0,
        -0.0,
        1e-300,
        -1e-300,
        DBL_MIN,
        -DBL_MIN,
        4.9406564584124654e-324,
        -0.0004,
        -0.00049999,
        0.5,
        -0.5,
        1.5,
        2.5,
        9.9995,
        9.99949999,
        99999.99995,
        9007199254740991.0,
        9007199254740992.0,
        9007199254740993.0,
        -9007199254740991.0,
        1e20,
        -1e22,
        DBL_MAX,
        -DBL_MAX,
        INFINITY,
        -INFINITY,
        NAN,
        -NAN,
    };

    (void)state;
    for (size_t i = 0; i < sizeof(xs) / sizeof(xs[0]); i++)
        for (unsigned d = 0; d <= FMT_FIXED_MAX_DECIMALS; d++)
            same_as_printf(xs[i], d);
}

static void test_integers(void **state)
{
    static const int is[] = { 0, 1, -1, 9, 10, -10, 123456, -2147483647 - 1, 2147483647 };
    static const unsigned us[] = { 0u, 1u, 10u, 4294967295u, 65535u };
    char want[16], got[16];

    (void)state;
    for (size_t i = 0; i < sizeof(is) / sizeof(is[0]); i++) {
        snprintf(want, sizeof(want), "%d", is[i]);
        *fmt_int(got, is[i]) = '\0';
        assert_string_equal(got, want);
    }
    for (size_t i = 0; i < sizeof(us) / sizeof(us[0]); i++) {
        snprintf(want, sizeof(want), "%u", us[i]);
        *fmt_uint(got, us[i]) = '\0';
        assert_string_equal(got, want);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_trace_values),
        cmocka_unit_test(test_random_bit_patterns),
        cmocka_unit_test(test_ties),
        cmocka_unit_test(test_edges),
        cmocka_unit_test(test_integers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
