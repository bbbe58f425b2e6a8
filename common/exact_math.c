/*
 * exact_math.c - libm's round, llround, fmin and fmax, bit for bit. See exact_math.h.
 *
 * On arm64 each is one instruction (frinta, fcvtas, fminnm, fmaxnm) and the
 * builtins are exactly that, as in libm there. On x86-64 without SSE4.1 the
 * compiler would call libm for them, so they are written out here, NaN,
 * signed-zero and halfway cases as glibc's.
 */
#include "exact_math.h"

#include <limits.h>
#include <stdint.h>
#include <string.h>

#if defined(__aarch64__)

double ecbs_round(double x)
{
    return __builtin_round(x);
}

long long ecbs_llround(double x)
{
    return __builtin_llround(x);
}

double ecbs_fmin(double x, double y)
{
    return __builtin_fmin(x, y);
}

double ecbs_fmax(double x, double y)
{
    return __builtin_fmax(x, y);
}

#else

double ecbs_round(double x)
{
    const double a = __builtin_fabs(x);
    /* |x| >= 2^52 is an integer already, as are the infinities; a NaN is
     * returned quietened (x + x), as libm does. */
    if (!(a < 0x1p52))
        return a != a ? x + x : x;
    /* a < 2^52: the truncation is exact in int64_t, and so is a - t (the
     * fraction); comparing the fraction, not a + 0.5, keeps
     * 0.49999999999999994 from rounding up. */
    double t = (double)(int64_t)a;
    /* t + 0.0 is t (t >= +0): adding the comparison's 0 or 1 spares the
     * branch, which a value's random fraction mispredicts half the time. */
    t += (double)(a - t >= 0.5);
    return __builtin_copysign(t, x);
}

long long ecbs_llround(double x)
{
    if (!(__builtin_fabs(x) < 0x1p63))
        return LLONG_MIN;
    return (long long)ecbs_round(x);
}

/* A NaN whose quiet bit (the top bit of the fraction) is clear. */
static int is_signaling_nan(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return (b & 0x7ff0000000000000u) == 0x7ff0000000000000u && (b & 0x000fffffffffffffu) != 0 &&
           !(b & 0x0008000000000000u);
}

double ecbs_min_max_nan(double x, double y)
{
    const int x_nan = x != x, y_nan = y != y;
    if ((x_nan && y_nan) || is_signaling_nan(x) || is_signaling_nan(y))
        return x + y;
    return x_nan ? y : x;
}

#endif
