/*
 * tyre.h - longitudinal tyre friction after Pacejka's Magic Formula.
 *
 *   mu(k) = D sin(C atan(B k - E (B k - atan(B k))))
 *
 * with k the longitudinal braking slip, 0 (rolling) .. 1 (locked). The
 * coefficients per surface are the typical car-tyre values tabulated in
 * tools/data/magic_formula_typical.csv (a motorcycle tyre is of the same
 * order for longitudinal force). Pure functions, no state.
 */
#ifndef ECBS_PLANT_TYRE_H
#define ECBS_PLANT_TYRE_H

typedef enum { SURFACE_DRY = 0, SURFACE_WET, SURFACE_SNOW, SURFACE_ICE, SURFACE_COUNT } surface_t;

/* Segments of the stable branch in tyre_mf_t's table of starting points for the inverse. */
#define TYRE_GUESS_SEGMENTS 32

typedef struct {
    double B, C, D, E;
    double kappa_peak; /* slip at the friction peak, found numerically by tyre_init() */
    double mu_peak;    /* friction at the peak */
    /* tyre_mu() at kappa_peak * i / TYRE_GUESS_SEGMENTS, i = 0..TYRE_GUESS_SEGMENTS (tyre_init()) */
    double guess_mu[TYRE_GUESS_SEGMENTS + 1];
} tyre_mf_t;

/* tyre_for_surface() - the coefficients of @surface, with the peak computed. */
tyre_mf_t tyre_for_surface(surface_t surface);

/* tyre_surface_from_name() - "dry", "wet", "snow", "ice". Return: 0 or -EINVAL. */
int tyre_surface_from_name(const char *name, surface_t *out);
const char *tyre_surface_name(surface_t surface);

/* tyre_init() - compute kappa_peak and mu_peak of @t from B, C, D, E. */
void tyre_init(tyre_mf_t *t);

/* tyre_mu() - friction coefficient at slip @kappa (clamped to 0..1). */
double tyre_mu(const tyre_mf_t *t, double kappa);

/*
 * tyre_kappa_for_mu() - the slip on the stable branch (0..kappa_peak) that
 * gives friction @mu; @mu at or above the peak returns kappa_peak.
 *
 * The result is defined as that of 50 bisection steps on [0, kappa_peak]
 * deciding each midpoint by tyre_mu(mid) < mu (tyre_kappa_for_mu_bisect()),
 * bit for bit. It gets there with far fewer evaluations of the curve: a few
 * Newton steps find the root, two evaluations a little either side of it
 * prove how every midpoint outside that narrow band is decided, and only the
 * midpoints inside the band are evaluated (tyre.c says why that is exact).
 */
double tyre_kappa_for_mu(const tyre_mf_t *t, double mu);

/* tyre_kappa_for_mu_bisect() - the plain 50-step bisection: the definition, for the tests. */
double tyre_kappa_for_mu_bisect(const tyre_mf_t *t, double mu);

/*
 * tyre_kappa_for_mu_counted() - tyre_kappa_for_mu(), adding to *@mu_evals how
 * many times it evaluated the curve (tyre_mu() or its slope), for the tests.
 */
double tyre_kappa_for_mu_counted(const tyre_mf_t *t, double mu, long *mu_evals);

#endif /* ECBS_PLANT_TYRE_H */
