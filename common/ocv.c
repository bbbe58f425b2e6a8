/*
 * ocv.c - OCV(SOC) tables and their interpolation. See ocv.h.
 */
#include "ocv.h"

/* LibreSolar bms-firmware app/src/bms_common.c, ocv_nmc[] / soc_default[] (Apache-2.0): data, not code. */
static const double nmc_soc_pct[] = { 0,  5,  10, 15, 20, 25, 30, 35, 40, 45, 50,
                                      55, 60, 65, 70, 75, 80, 85, 90, 95, 100 };
static const double nmc_ocv_V[] = { 2.800, 3.588, 3.684, 3.702, 3.726, 3.745, 3.764,
                                    3.787, 3.803, 3.819, 3.838, 3.858, 3.883, 3.924,
                                    3.962, 3.993, 4.026, 4.056, 4.089, 4.135, 4.198 };

const ocv_table_t ocv_nmc_generic = {
    .soc_pct = nmc_soc_pct,
    .ocv_V = nmc_ocv_V,
    .n = sizeof(nmc_soc_pct) / sizeof(nmc_soc_pct[0]),
};

/* Linear interpolation of y over x (both increasing), clamped at the ends. */
static double interp(const double *x, const double *y, size_t n, double at)
{
    if (n == 0)
        return 0.0;
    if (at <= x[0])
        return y[0];
    if (at >= x[n - 1])
        return y[n - 1];
    /*
     * The first i in 1..n-1 with at <= x[i] (n-1 if none), by halving: the
     * segment a linear scan from the left picks, in log2(n) steps.
     */
    size_t lo = 0, hi = n - 1; /* x[lo] < at, and at <= x[hi] or hi == n-1 */

    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;

        if (at > x[mid])
            lo = mid;
        else
            hi = mid;
    }
    size_t i = hi;

    return y[i - 1] + (y[i] - y[i - 1]) * (at - x[i - 1]) / (x[i] - x[i - 1]);
}

double ocv_cell_V(const ocv_table_t *t, double soc_pct)
{
    return interp(t->soc_pct, t->ocv_V, t->n, soc_pct);
}

double ocv_soc_pct(const ocv_table_t *t, double cell_V)
{
    return interp(t->ocv_V, t->soc_pct, t->n, cell_V);
}
