/* exact_math.h: round, llround, sqrt, fmin and fmax without libm.
 *
 * Why: a program that calls any libm function maps libm.so, and loading it
 * costs a daemon about 300 kB of resident memory (its IFUNC resolvers are
 * run at start-up, all over its text). Each function here returns bit for
 * bit what glibc's libm returns for every input
 * (tests/unit/test_exact_math.c checks it against libm on millions of values
 * and every edge case), so a program that uses nothing else from libm links
 * without -lm and its results do not change.
 *
 * sqrt is one IEEE-exact instruction (sqrtsd, fsqrt); __builtin_sqrt emits it
 * alone only when errno need not be set for a negative input, which is why
 * every object is compiled with -fno-math-errno (the top-level Makefile). The
 * rounding is in exact_math.c, out of line: the generated codec rounds in
 * each of its encoders, and one copy is smaller than one inlined into each.
 */
#ifndef ECBS_EXACT_MATH_H
#define ECBS_EXACT_MATH_H

/* The correctly rounded square root (a NaN for x < 0, as libm's). */
static inline double ecbs_sqrt(double x)
{
    return __builtin_sqrt(x);
}

/* Half away from zero: ecbs_round(2.5) == 3.0, ecbs_round(-0.25) == -0.0. */
double ecbs_round(double x);

/* ecbs_round as a long long; LLONG_MIN when that does not fit (NaN,
 * infinities, |x| >= 2^63) on x86-64, saturated on arm64: what libm returns. */
long long ecbs_llround(double x);

/* The unordered case of fmin and fmax on x86-64: the other operand when
 * exactly one is a quiet NaN; x + y (a quiet NaN) when both are NaNs or one
 * signals. */
double ecbs_min_max_nan(double x, double y);

/* The smaller / larger; the other operand when one is a quiet NaN; for equal
 * operands (+0 and -0 among them) what libm returns on the target. On arm64
 * one instruction each (fminnm, fmaxnm) as in libm, out of line in
 * exact_math.c: gcc takes the builtins as commutative and, inlined, may swap
 * the operands, which changes which of two NaNs comes back. On x86-64 inline
 * (the plant's substep takes a dozen), the second operand of equal ones as
 * glibc's minsd / maxsd, only the NaN case out of line. */
#if defined(__aarch64__)
double ecbs_fmin(double x, double y);
double ecbs_fmax(double x, double y);
#else
static inline double ecbs_fmin(double x, double y)
{
    if (x < y)
        return x;
    /* Not always true: both comparisons are false when one is a NaN. */
    // cppcheck-suppress knownConditionTrueFalse
    if (x >= y)
        return y;
    return ecbs_min_max_nan(x, y);
}

static inline double ecbs_fmax(double x, double y)
{
    if (x > y)
        return x;
    // cppcheck-suppress knownConditionTrueFalse
    if (x <= y)
        return y;
    return ecbs_min_max_nan(x, y);
}
#endif

#endif
