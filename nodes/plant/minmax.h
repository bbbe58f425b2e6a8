/*
 * minmax.h - fmax() and fmin() inline, with libm's results bit for bit.
 *
 * glibc's x86-64 fmax and fmin are maxsd and minsd behind a call: the first
 * operand if it is larger (smaller), else the second, so of -0 and +0 the
 * second; a NaN operand gives the other, two NaNs the first. These return
 * the same bits without the call, which the plant's substep made a dozen
 * times (tests/unit/test_plant.c compares them with libm's on the special
 * values).
 */
#ifndef ECBS_PLANT_MINMAX_H
#define ECBS_PLANT_MINMAX_H

#include <math.h>

static inline double minmax_fmax(double a, double b)
{
    if (isnan(b))
        return a;
    if (isnan(a))
        return b;
    return a > b ? a : b;
}

static inline double minmax_fmin(double a, double b)
{
    if (isnan(b))
        return a;
    if (isnan(a))
        return b;
    return a < b ? a : b;
}

#endif /* ECBS_PLANT_MINMAX_H */
