/*
 * fmt_fixed.c - printf's "%.Nf", "%d" and "%u" without printf. See fmt_fixed.h.
 *
 * A finite double is m * 2^e exactly (m < 2^53). Its value times 10^d is
 * m * 10^d * 2^e: for e < 0 an integer division by 2^-e, whose quotient is
 * the number's digits and whose remainder decides the rounding exactly (more
 * than half up, exactly half to the even quotient). m * 10^d < 2^83 fits an
 * unsigned 128-bit integer (a GCC and Clang extension on 64-bit targets).
 */
#include "fmt_fixed.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef unsigned __int128 u128;

static const uint64_t pow10_u64[FMT_FIXED_MAX_DECIMALS + 1] = {
    1u, 10u, 100u, 1000u, 10000u, 100000u, 1000000u, 10000000u, 100000000u, 1000000000u,
};

/* "00" to "99": two digits per division by 100 instead of one per division by 10. */
static const char pairs[200] = {
#define PAIR(t, u) '0' + (t), '0' + (u)
#define TENS(t)                                                                                     \
    PAIR(t, 0), PAIR(t, 1), PAIR(t, 2), PAIR(t, 3), PAIR(t, 4), PAIR(t, 5), PAIR(t, 6), PAIR(t, 7), \
        PAIR(t, 8), PAIR(t, 9)
    TENS(0), TENS(1), TENS(2), TENS(3), TENS(4), TENS(5), TENS(6), TENS(7), TENS(8), TENS(9),
#undef TENS
#undef PAIR
};

/* The decimal digits of @v at @p, at least @width (<= 20) of them (zeros in front). */
static char *put_u64(char *p, uint64_t v, unsigned width)
{
    char tmp[20];
    char *const end = tmp + sizeof(tmp);
    char *t = end; /* the digits are made from the last one back */

    while (v >= 100u) {
        unsigned r = (unsigned)(v % 100u);

        v /= 100u;
        t -= 2;
        memcpy(t, &pairs[2u * r], 2);
    }
    if (v >= 10u) {
        t -= 2;
        memcpy(t, &pairs[2u * (unsigned)v], 2);
    } else
        *--t = (char)('0' + v);
    while ((unsigned)(end - t) < width)
        *--t = '0';
    memcpy(p, t, (size_t)(end - t));
    return p + (end - t);
}

char *fmt_fixed(char *p, double x, unsigned decimals)
{
    uint64_t bits, m;
    int biased, e;
    u128 q;

    memcpy(&bits, &x, sizeof(bits));
    biased = (int)((bits >> 52) & 0x7FFu);
    m = bits & ((UINT64_C(1) << 52) - 1u);
    if (biased == 0)
        e = -1074; /* subnormal (or zero) */
    else {
        m |= UINT64_C(1) << 52;
        e = biased - 1075;
    }
    if (biased == 0x7FF || e > 0 || decimals > FMT_FIXED_MAX_DECIMALS) {
        /* NaN, infinities, 2^53 and above: rare, printf's own text */
        int n = snprintf(p, FMT_FIXED_MAX, "%.*f", (int)decimals, x);

        return p + (n > 0 ? (n < (int)FMT_FIXED_MAX ? n : (int)FMT_FIXED_MAX - 1) : 0);
    }
    q = (u128)m * pow10_u64[decimals];
    if (e < 0) {
        unsigned s = (unsigned)-e;

        if (s >= 100u)
            q = 0; /* below 2^83 / 2^100: less than half a unit of the last digit */
        else {
            u128 whole = q >> s;
            u128 rest = q - (whole << s);
            u128 half = (u128)1 << (s - 1u);

            q = whole + (rest > half || (rest == half && (whole & 1u) != 0) ? 1u : 0u);
        }
    }
    if (bits >> 63)
        *p++ = '-';
    if ((q >> 64) == 0) { /* every trace value: 64-bit division only */
        uint64_t q64 = (uint64_t)q;

        p = put_u64(p, q64 / pow10_u64[decimals], 1u);
        if (decimals > 0) {
            *p++ = '.';
            p = put_u64(p, q64 % pow10_u64[decimals], decimals);
        }
        return p;
    }
    p = put_u64(p, (uint64_t)(q / pow10_u64[decimals]), 1u);
    if (decimals > 0) {
        *p++ = '.';
        p = put_u64(p, (uint64_t)(q % pow10_u64[decimals]), decimals);
    }
    return p;
}

char *fmt_uint(char *p, unsigned v)
{
    return put_u64(p, v, 1u);
}

char *fmt_int(char *p, int v)
{
    if (v < 0) {
        *p++ = '-';
        return put_u64(p, (uint64_t)(-(int64_t)v), 1u);
    }
    return put_u64(p, (uint64_t)v, 1u);
}
