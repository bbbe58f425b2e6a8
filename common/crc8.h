/*
 * crc8.h - CRC-8/SAE-J1850, the checksum of the E2E layer (docs/E2E.md).
 *
 * Parameters (the "CRC-8/SAE-J1850" entry of the usual CRC catalogue):
 *   width 8, poly 0x1D (x^8 + x^4 + x^3 + x^2 + 1), init 0xFF,
 *   refin false, refout false, xorout 0xFF, check 0x4B over "123456789".
 *
 * One call:      crc = crc8(buf, len);
 * Incremental:   r = crc8_init();
 *                r = crc8_update(r, part1, n1);
 *                r = crc8_update(r, part2, n2);
 *                crc = crc8_final(r);
 * Both give the same byte. Table-driven (one const 256-byte table built by
 * the compiler), no state, safe from any thread or interrupt.
 */
#ifndef ECBS_CRC8_H
#define ECBS_CRC8_H

#include <stddef.h>
#include <stdint.h>

#define CRC8_POLY   0x1Du /* generator without the x^8 term */
#define CRC8_INIT   0xFFu /* register value before the first byte */
#define CRC8_XOROUT 0xFFu /* xored into the register to give the CRC */
#define CRC8_CHECK  0x4Bu /* crc8("123456789", 9) */

/* crc8_init() - the register before any data (CRC8_INIT). */
uint8_t crc8_init(void);

/*
 * crc8_update() - feed @len bytes at @data into the running register @reg.
 * @data may be NULL only when @len is 0.
 * Return: the new register (not yet the CRC: pass it to crc8_final()).
 */
uint8_t crc8_update(uint8_t reg, const void *data, size_t len);

/*
 * crc8_update_pair() - what crc8_update() gives for the bytes @b0, @b1 and
 * then the @len bytes at @data, without copying them into one buffer: the
 * two bytes and up to 6 of @data take one sliced step (E2E's data id before
 * the payload: a classical frame's 9 bytes in two steps).
 */
uint8_t crc8_update_pair(uint8_t reg, uint8_t b0, uint8_t b1, const void *data, size_t len);

/* crc8_final() - the CRC of everything fed so far: @reg ^ CRC8_XOROUT. */
uint8_t crc8_final(uint8_t reg);

/* crc8() - CRC-8/SAE-J1850 of @len bytes at @data, in one call. */
uint8_t crc8(const void *data, size_t len);

/* crc8_table - the 256-entry lookup table: crc8_table[b] = b * x^8 mod poly. For tests. */
extern const uint8_t crc8_table[256];

#endif /* ECBS_CRC8_H */
