/*
 * lazy_pow_linked.c - lazy_pow.h for a statically linked program
 * (common/mk/static.mk): libm's pow is linked in, nothing is loaded. The
 * static libm is the same code as the shared one, so the results are the
 * same. A program links this object or lazy_pow.c, never both.
 */
#include "lazy_pow.h"

#include <math.h>

int lazy_pow_load(char *err, size_t err_len)
{
    (void)err;
    (void)err_len;
    return 0;
}

double lazy_pow(double x, double y)
{
    return pow(x, y);
}
