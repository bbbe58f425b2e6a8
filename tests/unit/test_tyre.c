/*
 * test_tyre.c - the inverse of the tyre curve: the fast solver returns what
 * the plain 50-step bisection returns, bit for bit, on every surface, and the
 * error bound its proof rests on holds.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "nodes/plant/tyre.h"

/* Random values per surface for the bitwise comparison. */
#define TYRE_TEST_RANDOM 1000000L

static uint64_t rng_next(uint64_t *s)
{
    /* xorshift64*: deterministic, so a failure reproduces */
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * 0x2545F4914F6CDD1DULL;
}

/* Uniform in [0, 1). */
static double rng_unit(uint64_t *s)
{
    return (double)(rng_next(s) >> 11) * 0x1.0p-53;
}

static long mismatches;

static void expect_same(const tyre_mf_t *t, double mu, long *evals)
{
    double want = tyre_kappa_for_mu_bisect(t, mu), got = tyre_kappa_for_mu_counted(t, mu, evals);

    if (memcmp(&want, &got, sizeof(want)) != 0) {
        if (mismatches < 5)
            fprintf(stderr, "mu %.17g: bisection %a, solver %a\n", mu, want, got);
        mismatches++;
    }
}

/* The exact curve in long double (64-bit mantissa), to measure tyre_mu()'s rounding. */
static long double mu_long(const tyre_mf_t *t, long double k)
{
    long double bk = (long double)t->B * k;

    return (long double)t->D * sinl((long double)t->C * atanl(bk - (long double)t->E * (bk - atanl(bk))));
}

/*
 * Cases: on 10^5 random slips of the stable branch per surface, tyre_mu()
 * is within 4e-16 of the curve computed in long double, 250 times under the
 * 1e-13 margin the solver's guards use (its proof needs twice the error
 * under the margin).
 */
static void test_mu_error_bound(void **state)
{
    (void)state;
    uint64_t rng = 0x9E3779B97F4A7C15ULL;
    double worst = 0.0;

    for (int s = 0; s < SURFACE_COUNT; s++) {
        tyre_mf_t t = tyre_for_surface((surface_t)s);

        for (long i = 0; i < 100000; i++) {
            double k = rng_unit(&rng) * t.kappa_peak;
            double err = fabs((double)((long double)tyre_mu(&t, k) - mu_long(&t, k)));

            if (err > worst)
                worst = err;
        }
    }
    printf("tyre_mu() largest error against long double: %.3g\n", worst);
    assert_true(worst < 4e-16);
}

/*
 * Cases: per surface 10^6 random frictions (half uniform on (0, mu_peak),
 * half log-uniform down to mu_peak * 2^-40), the table's own values, and
 * the edges (0, negative, the smallest subnormal, just under the peak by
 * 1e-12, 1e-13 and one ulp, the peak, above it, 1e300): the solver's result
 * equals the bisection's bit for bit. And it does so with fewer than a third
 * of the bisection's 50 evaluations on average.
 */
static void test_solver_equals_bisection(void **state)
{
    (void)state;
    uint64_t rng = 0x0DDB1A5E5BAD5EEDULL;

    mismatches = 0;
    for (int s = 0; s < SURFACE_COUNT; s++) {
        tyre_mf_t t = tyre_for_surface((surface_t)s);
        long evals = 0;

        for (long i = 0; i < TYRE_TEST_RANDOM; i++) {
            double u = rng_unit(&rng);
            double mu = (i & 1) ? t.mu_peak * u : t.mu_peak * exp2(-40.0 * u);

            expect_same(&t, mu, &evals);
        }
        double mean = (double)evals / TYRE_TEST_RANDOM;

        printf("%s: %ld random frictions, %.2f curve evaluations each (bisection: 50)\n",
               tyre_surface_name((surface_t)s), TYRE_TEST_RANDOM, mean);
        assert_true(mean < 50.0 / 3.0);
        const double edges[] = { 0.0,
                                 -0.0,
                                 -1.0,
                                 4.9e-324,
                                 1e-300,
                                 1e-17,
                                 t.mu_peak - 1e-12,
                                 t.mu_peak - 1e-13,
                                 t.mu_peak - 2e-13,
                                 nextafter(t.mu_peak, 0.0),
                                 t.mu_peak,
                                 nextafter(t.mu_peak, 2.0),
                                 2.0,
                                 1e300 };

        for (size_t i = 0; i < sizeof(edges) / sizeof(edges[0]); i++)
            expect_same(&t, edges[i], &evals);
        for (int i = 0; i <= TYRE_GUESS_SEGMENTS; i++) {
            expect_same(&t, t.guess_mu[i], &evals);
            expect_same(&t, nextafter(t.guess_mu[i], 0.0), &evals);
            expect_same(&t, nextafter(t.guess_mu[i], 2.0), &evals);
        }
    }
    assert_int_equal(mismatches, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mu_error_bound),
        cmocka_unit_test(test_solver_equals_bisection),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
