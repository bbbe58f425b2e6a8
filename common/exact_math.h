/* exact_math.h: round, llround, sqrt, fmin and fmax without libm.
 *
 * Why: a program that calls any libm function maps libm.so, and the kernel
 * faults its pages in 64 kB windows: 316 kB of resident memory in a daemon
 * that calls only these five. Each function here returns bit for bit what
 * glibc's libm returns for every input (tests/unit/test_exact_math.c checks
 * it against libm on millions of values and every edge case), so a program
 * that uses nothing else from libm links without -lm and its results do not
 * change.
 *
 * sqrt is one IEEE-exact instruction (sqrtsd, fsqrt); __builtin_sqrt emits it
 * alone only when errno need not be set for a negative input, which is why
 * every object is compiled with -fno-math-errno (the top-level Makefile). The
 * others are written out: without SSE4.1 the compiler calls libm for round,
 * fmin and fmax on x86-64; on arm64 they are single instructions (frinta,
 * fcvtas, fminnm, fmaxnm) and the builtins are used, which is also what libm
 * does there. */
#ifndef ECBS_EXACT_MATH_H
#define ECBS_EXACT_MATH_H

#include <limits.h>
#include <stdint.h>
#include <string.h>

/* The correctly rounded square root (a NaN for x < 0, as libm's). */
static inline double ecbs_sqrt(double x)
{
    return __builtin_sqrt(x);
}

#if defined(__aarch64__)

static inline double ecbs_round(double x)
{
    return __builtin_round(x);
}

static inline long long ecbs_llround(double x)
{
    return __builtin_llround(x);
}

static inline double ecbs_fmin(double x, double y)
{
    return __builtin_fmin(x, y);
}

static inline double ecbs_fmax(double x, double y)
{
    return __builtin_fmax(x, y);
}

#else

/* Round half away from zero: round(2.5) == 3, round(-0.4) == -0.0; every
 * |x| >= 2^52 (already an integer) and the infinities come back as they are,
 * a NaN quietened (x + x), as libm does. */
static inline double ecbs_round(double x)
{
    const double a = __builtin_fabs(x);
    if (!(a < 0x1p52))
        return a != a ? x + x : x;
    /* a < 2^52: the truncation is exact in int64_t, and so is a - t (the
     * fraction); comparing the fraction, not a + 0.5, keeps
     * 0.49999999999999994 from rounding up. */
    double t = (double)(int64_t)a;
    if (a - t >= 0.5)
        t += 1.0;
    return __builtin_copysign(t, x);
}

/* llround: LLONG_MIN when the result does not fit (NaN, infinities,
 * |x| >= 2^63), which is what glibc returns on x86-64. */
static inline long long ecbs_llround(double x)
{
    if (!(__builtin_fabs(x) < 0x1p63))
        return LLONG_MIN;
    return (long long)ecbs_round(x);
}

/* A NaN whose quiet bit (the top bit of the fraction) is clear. */
static inline int ecbs_is_signaling_nan(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return (b & 0x7ff0000000000000u) == 0x7ff0000000000000u && (b & 0x000fffffffffffffu) != 0 &&
           !(b & 0x0008000000000000u);
}

/* The NaN cases of fmin and fmax: the other operand when exactly one is a
 * quiet NaN; x + y (a quiet NaN) when both are NaNs or one is signalling. */
static inline double ecbs_fminmax_nan(double x, double y)
{
    const int x_nan = x != x, y_nan = y != y;
    if ((x_nan && y_nan) || ecbs_is_signaling_nan(x) || ecbs_is_signaling_nan(y))
        return x + y;
    return x_nan ? y : x;
}

/* fmin: for equal operands (+0 and -0 among them) the second one, as libm. */
static inline double ecbs_fmin(double x, double y)
{
    if (x < y)
        return x;
    if (x >= y)
        return y;
    return ecbs_fminmax_nan(x, y);
}

static inline double ecbs_fmax(double x, double y)
{
    if (x > y)
        return x;
    if (x <= y)
        return y;
    return ecbs_fminmax_nan(x, y);
}

#endif

#endif
