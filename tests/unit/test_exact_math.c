/*
 * test_exact_math.c - common/exact_math.h against libm, bit for bit.
 *
 * The reference is this machine's libm, called through volatile function
 * pointers so that the compiler can neither fold the call nor replace it with
 * its own builtin. Every case compares the 64 result bits (a NaN's payload and
 * the sign of a zero included): the edge cases by name, then 10^6 or more
 * values per function from a fixed pseudo-random sequence, over all bit
 * patterns (every exponent, subnormals, infinities, quiet and signalling NaNs)
 * and over the values around each halfway point, where rounding goes wrong.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>
#include <math.h>

#include "exact_math.h"

static double (*volatile libm_round)(double) = round;
static long long (*volatile libm_llround)(double) = llround;
static double (*volatile libm_sqrt)(double) = sqrt;
static double (*volatile libm_fmin)(double, double) = fmin;
static double (*volatile libm_fmax)(double, double) = fmax;

#define N_RANDOM 1000000

static uint64_t bits_of(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

/* xorshift64*: a fixed sequence, the same on every run and machine. */
static uint64_t rng_state = 0x9E3779B97F4A7C15u;
static uint64_t rng(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 0x2545F4914F6CDD1Du;
}

/* A double from one of the shapes the cases need, chosen by the low bits. */
static double random_double(void)
{
    const uint64_t r = rng();
    switch (r & 3) {
    case 0: /* any bit pattern */
        return from_bits(rng());
    case 1: { /* an integer or halfway point up to 2^53, or one ulp beside it */
        const double k = (double)(rng() >> (11 + (rng() % 53)));
        const double h = (r & 4) ? k + 0.5 : k;
        const double v = (r & 8) ? nextafter(h, INFINITY) : (r & 16) ? nextafter(h, 0.0) : h;
        return (r & 32) ? -v : v;
    }
    case 2: /* small magnitudes, where the fraction matters */
        return ((double)(int64_t)rng() / 0x1p63) * 8.0;
    default: /* around the 2^52 and 2^63 limits */
        return from_bits((bits_of((r & 4) ? 0x1p52 : 0x1p63) + (rng() % 64) - 32) |
                         ((r & 8) ? 1ull << 63 : 0));
    }
}

static const double edge[] = {
    0.0,
    -0.0,
    0.5,
    -0.5,
    0.49999999999999994,
    -0.49999999999999994,
    1.5,
    -1.5,
    2.5,
    -2.5,
    0x1p52 - 0.5,
    0x1p52,
    0x1p52 + 1.0,
    0x1p53 - 1.0,
    0x1p53,
    0x1p63,
    -0x1p63,
    0x1p63 - 1024.0,
    -0x1p63 + 1024.0,
    4.9406564584124654e-324,
    -4.9406564584124654e-324,
    2.2250738585072014e-308,
    1.7976931348623157e308,
    -1.7976931348623157e308,
    INFINITY,
    -INFINITY,
    NAN,
    -NAN,
};
#define N_EDGE (sizeof edge / sizeof edge[0])

/* Signalling NaNs and NaNs with payloads, built from their bits. */
static const uint64_t nan_bits[] = {
    0x7ff0000000000001u, 0xfff0000000000001u, 0x7ff4000000000000u,
    0x7ff8000000000001u, 0xfff8000000000123u, 0x7fffffffffffffffu,
};
#define N_NAN (sizeof nan_bits / sizeof nan_bits[0])

static double edge_value(size_t i)
{
    return i < N_EDGE ? edge[i] : from_bits(nan_bits[i - N_EDGE]);
}

static void check_unary(const char *name, double (*mine)(double), double (*volatile ref)(double), double x)
{
    const uint64_t got = bits_of(mine(x)), want = bits_of(ref(x));
    if (got != want)
        fail_msg("%s(%a) [bits %016llx]: %016llx, libm %016llx", name, x, (unsigned long long)bits_of(x),
                 (unsigned long long)got, (unsigned long long)want);
}

static void check_binary(const char *name, double (*mine)(double, double),
                         double (*volatile ref)(double, double), double x, double y)
{
    const uint64_t got = bits_of(mine(x, y)), want = bits_of(ref(x, y));
    if (got != want)
        fail_msg("%s(%a, %a) [bits %016llx, %016llx]: %016llx, libm %016llx", name, x, y,
                 (unsigned long long)bits_of(x), (unsigned long long)bits_of(y), (unsigned long long)got,
                 (unsigned long long)want);
}

/* ecbs_sqrt is inline: this gives it an address. */
static double my_sqrt(double x)
{
    return ecbs_sqrt(x);
}

/* llround's result is unspecified when it does not fit; these are the cases
 * where it does, plus the limits (what the header documents for the rest). */
static void check_llround(double x)
{
    if (!(fabs(x) < 0x1p63))
        return;
    const long long got = ecbs_llround(x), want = libm_llround(x);
    if (got != want)
        fail_msg("llround(%a): %lld, libm %lld", x, got, want);
}

static void test_edges(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_EDGE + N_NAN; i++) {
        const double x = edge_value(i);
        check_unary("round", ecbs_round, libm_round, x);
        check_unary("sqrt", my_sqrt, libm_sqrt, x);
        check_llround(x);
        for (size_t j = 0; j < N_EDGE + N_NAN; j++) {
            check_binary("fmin", ecbs_fmin, libm_fmin, x, edge_value(j));
            check_binary("fmax", ecbs_fmax, libm_fmax, x, edge_value(j));
        }
    }
}

/* Named cases, so that a wrong reference would show too. */
static void test_known_values(void **state)
{
    (void)state;
    assert_true(ecbs_round(2.5) == 3.0);
    assert_true(ecbs_round(-2.5) == -3.0);
    assert_true(ecbs_round(0.49999999999999994) == 0.0);
    assert_true(signbit(ecbs_round(-0.25)));
    assert_true(ecbs_llround(-1.5) == -2);
    assert_true(ecbs_llround(0x1p62 + 0.0) == 1ll << 62);
    assert_true(ecbs_sqrt(2.25) == 1.5);
    assert_true(isnan(ecbs_sqrt(-1.0)));
    assert_true(ecbs_fmin(NAN, 1.0) == 1.0);
    assert_true(ecbs_fmax(2.0, NAN) == 2.0);
    assert_true(ecbs_fmin(-3.0, 1.0) == -3.0);
    assert_true(ecbs_fmax(-3.0, 1.0) == 1.0);
}

static void test_random_unary(void **state)
{
    (void)state;
    for (long i = 0; i < N_RANDOM; i++) {
        const double x = random_double();
        check_unary("round", ecbs_round, libm_round, x);
        check_unary("sqrt", my_sqrt, libm_sqrt, x);
        check_llround(x);
    }
}

static void test_random_binary(void **state)
{
    (void)state;
    for (long i = 0; i < N_RANDOM; i++) {
        const double x = random_double();
        /* a quarter of the pairs equal in value, or the two zeros */
        const uint64_t r = rng();
        const double y = (r & 3) ? random_double() : (r & 4) ? x : -x;
        check_binary("fmin", ecbs_fmin, libm_fmin, x, y);
        check_binary("fmax", ecbs_fmax, libm_fmax, x, y);
    }
}

/* The EBC's linear lever uses x for pow(x, 1) (nodes/ebc/ebc.c): the same bits
 * for every finite x, those of its lever range [0, 1] first. */
static void test_pow_one_is_identity(void **state)
{
    (void)state;
    static double (*volatile libm_pow)(double, double) = pow;
    for (long i = 0; i < 2 * N_RANDOM; i++) {
        double x = (i & 1) ? random_double() : (double)(rng() >> 11) / 0x1p53;
        if (!isfinite(x))
            continue;
        if (bits_of(libm_pow(x, 1.0)) != bits_of(x))
            fail_msg("pow(%a, 1) is %a, not x", x, libm_pow(x, 1.0));
    }
    for (size_t i = 0; i < N_EDGE; i++)
        if (isfinite(edge[i]))
            assert_true(bits_of(libm_pow(edge[i], 1.0)) == bits_of(edge[i]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edges),
        cmocka_unit_test(test_known_values),
        cmocka_unit_test(test_random_unary),
        cmocka_unit_test(test_random_binary),
        cmocka_unit_test(test_pow_one_is_identity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
