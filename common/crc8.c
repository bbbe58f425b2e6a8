/*
 * crc8.c - CRC-8/SAE-J1850, table-driven (see crc8.h for the parameters).
 *
 * The table is built by the compiler. Without reflection and with the
 * register as wide as the CRC, one table step is
 *     reg = table[reg ^ byte]
 * where table[b] is the remainder of b(x) * x^8 divided by the generator.
 * That remainder is linear over GF(2) in b, so table[b] is the xor of
 * table[1 << i] over the bits i set in b; and table[2^(i+1)] is table[2^i]
 * shifted once more through the divider. So eight constants, each one
 * shift of the previous, give all 256 entries as constant expressions; the
 * slicing tables below take 56 more constants the same way.
 */
#include "crc8.h"

/* One bit of the long division: shift left, subtract the generator if x^8 fell out. */
#define STEP(r) ((((r) << 1) ^ (((r) >> 7) & 1u ? CRC8_POLY : 0u)) & 0xFFu)

/*
 * Pkj = x^(8 + 8k + j) mod g: octave k's eight constants, each one shift of
 * the one before (P00 = x^8 mod g: one shift of x^7 = 0x80).
 */
#define OCTAVE(k, prev)                                                                              \
    P##k##0 = STEP(prev), P##k##1 = STEP(P##k##0), P##k##2 = STEP(P##k##1), P##k##3 = STEP(P##k##2), \
    P##k##4 = STEP(P##k##3), P##k##5 = STEP(P##k##4), P##k##6 = STEP(P##k##5), P##k##7 = STEP(P##k##6)
enum {
    OCTAVE(0, 0x80u),
    OCTAVE(1, P07),
    OCTAVE(2, P17),
    OCTAVE(3, P27),
    OCTAVE(4, P37),
    OCTAVE(5, P47),
    OCTAVE(6, P57),
    OCTAVE(7, P67),
};

/* Entry b of table k: b(x) * x^(8 + 8k) mod g, the xor of octave k's constants over b's bits. */
#define BIT(b, i, p) (((b) >> (i)) & 1u ? (unsigned)(p) : 0u)
#define ENTRY(b, k)                                                                               \
    (uint8_t)(BIT(b, 0, P##k##0) ^ BIT(b, 1, P##k##1) ^ BIT(b, 2, P##k##2) ^ BIT(b, 3, P##k##3) ^ \
              BIT(b, 4, P##k##4) ^ BIT(b, 5, P##k##5) ^ BIT(b, 6, P##k##6) ^ BIT(b, 7, P##k##7))
#define ROW4(b, k)  ENTRY(b, k), ENTRY((b) + 1u, k), ENTRY((b) + 2u, k), ENTRY((b) + 3u, k)
#define ROW16(b, k) ROW4(b, k), ROW4((b) + 4u, k), ROW4((b) + 8u, k), ROW4((b) + 12u, k)
#define ROW64(b, k) ROW16(b, k), ROW16((b) + 16u, k), ROW16((b) + 32u, k), ROW16((b) + 48u, k)
#define TABLE(k)    ROW64(0u, k), ROW64(64u, k), ROW64(128u, k), ROW64(192u, k)

const uint8_t crc8_table[256] = { TABLE(0) };

/*
 * Slicing: the register after n bytes p0..p(n-1) (n <= 8) from register r is
 *     slice[n-1][r ^ p0] ^ slice[n-2][p1] ^ ... ^ slice[0][p(n-1)]
 * where slice[k][b] = b(x) * x^(8 + 8k) mod g (slice[0] is crc8_table): each
 * byte's share is its remainder shifted past the bytes after it, and the
 * shares add up by linearity. The n look-ups are independent of each other,
 * where the byte-wise loop waits for each one before the next.
 */
static const uint8_t slice[8][256] = {
    { TABLE(0) }, { TABLE(1) }, { TABLE(2) }, { TABLE(3) },
    { TABLE(4) }, { TABLE(5) }, { TABLE(6) }, { TABLE(7) },
};

/*
 * @n (1..8) bytes at @p into @reg at once. By the same linearity the
 * register's share is slice[n-1][reg], and byte p[n-1-k] goes through
 * slice[k]: each case adds one byte and falls through to the next.
 */
static uint8_t update_sliced(uint8_t reg, const uint8_t *p, size_t n)
{
    const uint8_t *e = p + n;
    unsigned r = slice[n - 1][reg];

    switch (n) {
    case 8:
        r ^= slice[7][e[-8]];
        /* fall through */
    case 7:
        r ^= slice[6][e[-7]];
        /* fall through */
    case 6:
        r ^= slice[5][e[-6]];
        /* fall through */
    case 5:
        r ^= slice[4][e[-5]];
        /* fall through */
    case 4:
        r ^= slice[3][e[-4]];
        /* fall through */
    case 3:
        r ^= slice[2][e[-3]];
        /* fall through */
    case 2:
        r ^= slice[1][e[-2]];
        /* fall through */
    default:
        r ^= slice[0][e[-1]];
        break;
    }
    return (uint8_t)r;
}

uint8_t crc8_init(void)
{
    return (uint8_t)CRC8_INIT;
}

uint8_t crc8_update(uint8_t reg, const void *data, size_t len)
{
    const uint8_t *p = data;

    while (len > 0) { /* small: the compiler inlines it */
        size_t n = len < 8 ? len : 8;

        reg = update_sliced(reg, p, n);
        p += n;
        len -= n;
    }
    return reg;
}

uint8_t crc8_update_pair(uint8_t reg, uint8_t b0, uint8_t b1, const void *data, size_t len)
{
    const uint8_t *p = data;
    size_t n = len < 6 ? len : 6;
    /* By linearity the two bytes' shares, slice[n + 1] and slice[n], beside
     * those of the n bytes after them: update_sliced() from a zero register
     * (every table maps 0 to 0) is exactly the n bytes' share. */
    unsigned r = slice[n + 1][reg ^ b0] ^ slice[n][b1];

    if (len == 0)
        return (uint8_t)r; /* @data may be NULL: no pointer arithmetic on it */
    r ^= update_sliced(0u, p, n);
    return crc8_update((uint8_t)r, p + n, len - n);
}

uint8_t crc8_final(uint8_t reg)
{
    return (uint8_t)(reg ^ CRC8_XOROUT);
}

uint8_t crc8(const void *data, size_t len)
{
    return crc8_final(crc8_update(crc8_init(), data, len));
}
