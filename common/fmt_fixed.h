/*
 * fmt_fixed.h - numbers into text, byte for byte what printf writes, without
 * printf.
 *
 * Why: a trace row is 26 numbers every 10 ms tick, and glibc's printf of a
 * double ("%.3f") goes through its multi-precision code: it was about a third
 * of a traced ecbs-sim run. The trace must stay byte-identical (ecbs-plant and
 * ecbs-sim write it with the same code, and the lockstep check compares them),
 * so these functions produce exactly printf's text:
 *   - fmt_fixed(p, x, d) as "%.<d>f": the exact binary value of @x rounded to
 *     @d decimals, a tie to the even last digit (glibc's rounding in the
 *     default rounding mode), "-" for every negative value including -0.0 and
 *     values that round to zero. Doubles of magnitude 2^53 and above, NaN and
 *     infinities go to snprintf (they do not occur in a trace; still exact);
 *   - fmt_int(p, v) as "%d", fmt_uint(p, v) as "%u".
 * Each writes at @p with no terminating NUL and returns the end of what it
 * wrote. The caller's buffer must hold FMT_FIXED_MAX bytes per number.
 */
#ifndef ECBS_FMT_FIXED_H
#define ECBS_FMT_FIXED_H

#define FMT_FIXED_MAX_DECIMALS 9u
/* The longest text of one number: "%.9f" of a value just under 2^53 has 16 + 1 + 9 digits and a sign; a
 * value outside that range is at most 317 + 1 + 9 digits and a sign ("%.9f" of DBL_MAX). */
#define FMT_FIXED_MAX 330u

/* fmt_fixed() - "%.<decimals>f" of @x at @p; @decimals <= FMT_FIXED_MAX_DECIMALS. Return: the end. */
char *fmt_fixed(char *p, double x, unsigned decimals);

/* fmt_int() - "%d" of @v at @p. Return: the end. */
char *fmt_int(char *p, int v);

/* fmt_uint() - "%u" of @v at @p. Return: the end. */
char *fmt_uint(char *p, unsigned v);

#endif /* ECBS_FMT_FIXED_H */
