/*
 * tyre.c - Magic Formula longitudinal friction. See tyre.h.
 */
#include "tyre.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* Magic Formula coefficients per surface (typical car tyres; see tyre.h for the source). */
static const struct {
    const char *name;
    double B, C, D, E;
} surfaces[SURFACE_COUNT] = {
    [SURFACE_DRY] = { "dry", 10.0, 1.9, 1.0, 0.97 },
    [SURFACE_WET] = { "wet", 12.0, 2.3, 0.82, 1.0 },
    [SURFACE_SNOW] = { "snow", 5.0, 2.0, 0.3, 1.0 },
    [SURFACE_ICE] = { "ice", 4.0, 2.0, 0.1, 1.0 },
};

/* Steps of the inverse's bisection: the interval shrinks to kappa_peak / 2^50, a few ulps. */
#define TYRE_BISECT_STEPS 50

static double clamp01(double x)
{
    if (x < 0.0)
        return 0.0;
    if (x > 1.0)
        return 1.0;
    return x;
}

double tyre_mu(const tyre_mf_t *t, double kappa)
{
    double bk = t->B * clamp01(kappa);

    return t->D * sin(t->C * atan(bk - t->E * (bk - atan(bk))));
}

void tyre_init(tyre_mf_t *t)
{
    /*
     * A coarse scan then a golden-section refinement: the curve has one
     * maximum in (0, 1] for every surface we ship, and this runs once per
     * scenario, so simplicity wins over speed.
     */
    double best_k = 0.0, best_mu = 0.0;

    for (int i = 1; i <= 1000; i++) {
        double k = i / 1000.0, mu = tyre_mu(t, k);

        if (mu > best_mu) {
            best_mu = mu;
            best_k = k;
        }
    }
    double lo = best_k - 0.001 > 0.0 ? best_k - 0.001 : 0.0, hi = best_k + 0.001 < 1.0 ? best_k + 0.001 : 1.0;
    const double phi = 0.6180339887498949;

    for (int i = 0; i < 60; i++) {
        double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);

        if (tyre_mu(t, a) < tyre_mu(t, b))
            lo = a;
        else
            hi = b;
    }
    t->kappa_peak = 0.5 * (lo + hi);
    t->mu_peak = tyre_mu(t, t->kappa_peak);
    for (int i = 0; i <= TYRE_GUESS_SEGMENTS; i++)
        t->guess_mu[i] = tyre_mu(t, t->kappa_peak * i / TYRE_GUESS_SEGMENTS);
}

tyre_mf_t tyre_for_surface(surface_t surface)
{
    tyre_mf_t t = { 0 };

    if ((unsigned)surface >= SURFACE_COUNT)
        surface = SURFACE_DRY;
    t.B = surfaces[surface].B;
    t.C = surfaces[surface].C;
    t.D = surfaces[surface].D;
    t.E = surfaces[surface].E;
    tyre_init(&t);
    return t;
}

int tyre_surface_from_name(const char *name, surface_t *out)
{
    for (int i = 0; i < SURFACE_COUNT; i++) {
        if (strcmp(name, surfaces[i].name) == 0) {
            *out = (surface_t)i;
            return 0;
        }
    }
    return -EINVAL;
}

const char *tyre_surface_name(surface_t surface)
{
    if ((unsigned)surface >= SURFACE_COUNT)
        return "?";
    return surfaces[surface].name;
}

double tyre_kappa_for_mu_bisect(const tyre_mf_t *t, double mu)
{
    if (mu <= 0.0)
        return 0.0;
    if (mu >= t->mu_peak)
        return t->kappa_peak;
    /* mu(k) rises monotonically on [0, kappa_peak]: bisection converges. */
    double lo = 0.0, hi = t->kappa_peak;

    for (int i = 0; i < TYRE_BISECT_STEPS; i++) {
        double mid = 0.5 * (lo + hi);

        if (tyre_mu(t, mid) < mu)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/*
 * The curve and its slope dmu/dk at @k in [0, 1], for Newton steps: only a
 * starting point for the exact solver, so its rounding does not matter.
 */
static double mu_and_slope(const tyre_mf_t *t, double k, double *slope)
{
    double bk = t->B * k;
    double phi = bk - t->E * (bk - atan(bk));
    double arg = t->C * atan(phi);
    double dphi = t->B * (1.0 - t->E + t->E / (1.0 + bk * bk));

    *slope = t->D * cos(arg) * t->C * dphi / (1.0 + phi * phi);
    return t->D * sin(arg);
}

/* A start for Newton: the table of tyre_init() interpolated linearly. 0 < @mu < mu_peak. */
static double root_guess(const tyre_mf_t *t, double mu)
{
    int lo = 0, hi = TYRE_GUESS_SEGMENTS; /* guess_mu[lo] <= mu < guess_mu[hi] */

    while (hi - lo > 1) {
        int m = (lo + hi) / 2;

        if (t->guess_mu[m] <= mu)
            lo = m;
        else
            hi = m;
    }
    double m0 = t->guess_mu[lo], m1 = t->guess_mu[hi];
    double frac = m1 > m0 ? (mu - m0) / (m1 - m0) : 0.5;

    return t->kappa_peak * (lo + frac) / TYRE_GUESS_SEGMENTS;
}

/*
 * Newton's method for mu(k) = @mu from root_guess(). The curve is concave on
 * the stable branch, so after the first step the iterates approach the root
 * from below; steps are kept inside [0, kappa_peak]. Sets *@slope to the
 * slope at the last evaluation (0 if it was not positive).
 */
static double root_newton(const tyre_mf_t *t, double mu, double *slope, long *evals)
{
    double k = root_guess(t, mu);

    *slope = 0.0;
    for (int i = 0; i < 6; i++) {
        double s, f = mu_and_slope(t, k, &s);

        (*evals)++;
        if (!(s > 0.0))
            break;
        *slope = s;
        double step = (mu - f) / s;

        k += step;
        if (k < 0.0)
            k = 0.0;
        if (k > t->kappa_peak)
            k = t->kappa_peak;
        /* quadratic convergence: after a step this small the error is ~1e-16 (curvature/slope < 50) */
        if (fabs(step) < 1e-8)
            break;
    }
    return k;
}

/*
 * Why skipping evaluations is exact. Let mu*(k) be the exact curve and f(k)
 * the computed tyre_mu(); |f - mu*| <= e everywhere on [0, kappa_peak]. With
 * u = 2^-53: B k rounds once (a relative u of k, at most ~u on mu since
 * k mu' <= mu <= 1); atan and sin are within 1 ulp (glibc); B k - atan(B k)
 * is exact (Sterbenz: B k <= 1.8 on every surface's stable branch); the
 * rounding and the propagated error of each further step add up to about
 * 19 u = 2.1e-15 at most. tests/unit/test_tyre.c measures e against long
 * double: 2.5e-16. TYRE_MU_MARGIN (M) is 24 times the worst case of 2 e.
 * mu* rises strictly on [0, k*] (k* its peak; kappa_peak is within ~1e-8 of
 * it, and f(kappa_peak) = mu_peak).
 *  - If f(a) < mu - M, then a lies before the peak (around kappa_peak f is
 *    within 2 e of mu_peak, and mu <= mu_peak - M) and for every mid <= a:
 *    f(mid) <= mu*(mid) + e <= mu*(a) + e <= f(a) + 2 e < mu - M + 2 e < mu.
 *    The bisection would take lo = mid: no need to evaluate.
 *  - If f(b) >= mu + M with b < kappa_peak, then for every mid in
 *    [b, kappa_peak] mu*(mid) >= min(mu*(b), mu*(kappa_peak)) (one peak) and
 *    both are >= mu + M - e, so f(mid) >= mu + M - 2 e > mu: hi = mid.
 * Only midpoints strictly between a and b are evaluated, and each decision,
 * hence every lo, hi and the result, is that of tyre_kappa_for_mu_bisect().
 * A guard that does not verify is simply not used (more evaluations, same
 * result).
 */
#define TYRE_MU_MARGIN 1e-13

double tyre_kappa_for_mu_counted(const tyre_mf_t *t, double mu, long *mu_evals)
{
    if (mu <= 0.0)
        return 0.0;
    if (mu >= t->mu_peak)
        return t->kappa_peak;
    double below_at = -1.0, above_at = 2.0; /* no midpoint is <= -1 or >= 2: no guard yet */

    if (mu <= t->mu_peak - TYRE_MU_MARGIN) {
        double slope, r = root_newton(t, mu, &slope, mu_evals);

        if (slope > 0.0) {
            double d = 2.0 * TYRE_MU_MARGIN / slope, a = r - d, b = r + d;

            if (a > 0.0) {
                (*mu_evals)++;
                if (tyre_mu(t, a) < mu - TYRE_MU_MARGIN)
                    below_at = a;
            }
            if (b < t->kappa_peak) {
                (*mu_evals)++;
                if (tyre_mu(t, b) >= mu + TYRE_MU_MARGIN)
                    above_at = b;
            }
        }
    }
    /* The bisection of tyre_kappa_for_mu_bisect(), step for step. */
    double lo = 0.0, hi = t->kappa_peak;

    for (int i = 0; i < TYRE_BISECT_STEPS; i++) {
        double mid = 0.5 * (lo + hi);
        int below;

        if (mid <= below_at) {
            below = 1;
        } else if (mid >= above_at) {
            below = 0;
        } else {
            (*mu_evals)++;
            below = tyre_mu(t, mid) < mu;
        }
        if (below)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

double tyre_kappa_for_mu(const tyre_mf_t *t, double mu)
{
    long evals = 0;

    return tyre_kappa_for_mu_counted(t, mu, &evals);
}
