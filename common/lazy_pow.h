/*
 * lazy_pow.h - libm's pow, loaded with dlopen() when a program first needs it.
 *
 * Why: a program linked with libm maps it at start-up, about 480 kB of
 * resident memory, even if the only libm function it could call is one its
 * configuration never reaches (the EBC's lever characteristic with an
 * exponent other than 1). Loaded here instead, a program that never needs it
 * never maps it; one that does gets the same pow (the same library), so its
 * results are the same.
 */
#ifndef ECBS_LAZY_POW_H
#define ECBS_LAZY_POW_H

#include <stddef.h>

/* Loads libm's pow unless it is loaded already: 0, or a negative errno with
 * the reason in err (the library or the symbol that could not be found). Call it where a
 * failure can still be reported, e.g. when the configuration is checked. */
int lazy_pow_load(char *err, size_t err_len);

/* pow(x, y); loads it first if lazy_pow_load() was not called, and is a NaN
 * if that load fails. */
double lazy_pow(double x, double y);

#endif
