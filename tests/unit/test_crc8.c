/*
 * test_crc8.c - CRC-8/SAE-J1850 (common/crc8.c).
 *
 * Expected values come from outside the code under test: the catalogue check
 * value, the AUTOSAR CRC library's published CRC-8 (SAE J1850) examples, a
 * one-byte case worked by hand, and a bit-at-a-time reference written here
 * from the definition (for the whole table).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "crc8.h"

/* Bit-serial long division, straight from the definition (MSB first, no reflection). */
static uint8_t ref_crc8(const uint8_t *p, size_t n)
{
    unsigned reg = 0xFF;

    for (size_t i = 0; i < n; i++) {
        reg ^= p[i];
        for (int b = 0; b < 8; b++)
            reg = (reg & 0x80) ? ((reg << 1) ^ 0x1D) & 0xFF : (reg << 1) & 0xFF;
    }
    return (uint8_t)(reg ^ 0xFF);
}

/* Cases: check value 0x4B over "123456789" (the catalogue's), and the CRC8_CHECK macro agrees. */
static void test_check_value(void **state)
{
    (void)state;
    assert_int_equal(crc8("123456789", 9), 0x4B);
    assert_int_equal(CRC8_CHECK, 0x4B);
}

/*
 * Cases: empty input (init 0xFF ^ xorout 0xFF = 0x00); one zero byte worked by
 * hand: reg = table[0xFF ^ 0x00] = xor of table[1<<i] for i = 0..7 =
 * 1D^3A^74^E8^CD^87^13^26 = C4, CRC = C4 ^ FF = 0x3B; table[1] = 0x1D (x^8 mod g
 * is the poly itself) and table[0x80] = 0x26.
 */
static void test_hand_vectors(void **state)
{
    const uint8_t zero = 0x00;

    (void)state;
    assert_int_equal(crc8(NULL, 0), 0x00);
    assert_int_equal(crc8(&zero, 1), 0x3B);
    assert_int_equal(crc8_table[0x01], 0x1D);
    assert_int_equal(crc8_table[0x80], 0x26);
    assert_int_equal(crc8_table[0xFF], 0xC4);
}

/* Cases: the seven examples of the AUTOSAR "Specification of CRC Routines" for the SAE J1850 CRC-8. */
static void test_autosar_vectors(void **state)
{
    static const struct {
        uint8_t data[9];
        size_t len;
        uint8_t crc;
    } v[] = {
        { { 0x00, 0x00, 0x00, 0x00 }, 4, 0x59 },
        { { 0xF2, 0x01, 0x83 }, 3, 0x37 },
        { { 0x0F, 0xAA, 0x00, 0x55 }, 4, 0x79 },
        { { 0x00, 0xFF, 0x55, 0x11 }, 4, 0xB8 },
        { { 0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF }, 9, 0xCB },
        { { 0x92, 0x6B, 0x55 }, 3, 0x8C },
        { { 0xFF, 0xFF, 0xFF, 0xFF }, 4, 0x74 },
    };

    (void)state;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        assert_int_equal(crc8(v[i].data, v[i].len), v[i].crc);
        assert_int_equal(ref_crc8(v[i].data, v[i].len), v[i].crc);
    }
}

/* Cases: all 256 table entries equal the bit-serial remainder of b * x^8 (init 0, no xorout). */
static void test_table_matches_definition(void **state)
{
    (void)state;
    for (unsigned b = 0; b < 256; b++) {
        unsigned reg = b;
        for (int k = 0; k < 8; k++)
            reg = (reg & 0x80) ? ((reg << 1) ^ 0x1D) & 0xFF : (reg << 1) & 0xFF;
        assert_int_equal(crc8_table[b], reg);
    }
}

/* Cases: incremental API over every split point of a 9-byte buffer equals the one-shot CRC; a zero-length
 * update is a no-op. */
static void test_incremental(void **state)
{
    const uint8_t buf[9] = { '1', '2', '3', '4', '5', '6', '7', '8', '9' };

    (void)state;
    for (size_t cut = 0; cut <= sizeof buf; cut++) {
        uint8_t r = crc8_init();
        r = crc8_update(r, buf, cut);
        r = crc8_update(r, NULL, 0);
        r = crc8_update(r, buf + cut, sizeof buf - cut);
        assert_int_equal(crc8_final(r), 0x4B);
    }
}

/* Cases: a pseudo-random set of lengths 0..64 against the bit-serial reference; a single flipped bit always
 * changes the CRC. */
static void test_random_against_reference(void **state)
{
    uint8_t buf[64];
    uint32_t x = 0x12345678u;

    (void)state;
    for (int round = 0; round < 200; round++) {
        size_t n = (size_t)(round % 65);
        for (size_t i = 0; i < n; i++) {
            x = x * 1103515245u + 12345u;
            buf[i] = (uint8_t)(x >> 16);
        }
        uint8_t c = crc8(buf, n);
        assert_int_equal(c, ref_crc8(buf, n));
        if (n > 0) {
            buf[round % n] ^= (uint8_t)(1u << (round % 8));
            assert_int_not_equal(crc8(buf, n), c);
        }
    }
}

/* Cases: crc8_update() takes up to 8 bytes in one step (slicing): every start register with 1..20 bytes,
 * at every offset of the buffer, equals the byte-at-a-time table step. */
static void test_sliced_equals_bytewise(void **state)
{
    uint8_t buf[24];
    uint32_t x = 0x9E3779B9u;

    (void)state;
    for (size_t i = 0; i < sizeof buf; i++) {
        x = x * 1103515245u + 12345u;
        buf[i] = (uint8_t)(x >> 16);
    }
    for (unsigned reg = 0; reg < 256; reg++)
        for (size_t off = 0; off < 4; off++)
            for (size_t n = 1; n <= 20; n++) {
                uint8_t want = (uint8_t)reg;

                for (size_t i = 0; i < n; i++)
                    want = crc8_table[want ^ buf[off + i]];
                assert_int_equal(crc8_update((uint8_t)reg, buf + off, n), want);
            }
}

/* Cases: crc8_update_pair() equals crc8_update() over the two bytes and the data in one buffer, for every
 * start register, 0..20 data bytes and a spread of byte pairs. */
static void test_pair_equals_one_buffer(void **state)
{
    uint8_t buf[2 + 20];
    uint32_t x = 0x2545F491u;

    (void)state;
    for (unsigned reg = 0; reg < 256; reg++)
        for (size_t n = 0; n <= 20; n++)
            for (int k = 0; k < 8; k++) {
                for (size_t i = 0; i < sizeof buf; i++) {
                    x = x * 1103515245u + 12345u;
                    buf[i] = (uint8_t)(x >> 16);
                }
                assert_int_equal(crc8_update_pair((uint8_t)reg, buf[0], buf[1], buf + 2, n),
                                 crc8_update((uint8_t)reg, buf, n + 2));
            }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_check_value),
        cmocka_unit_test(test_hand_vectors),
        cmocka_unit_test(test_autosar_vectors),
        cmocka_unit_test(test_table_matches_definition),
        cmocka_unit_test(test_incremental),
        cmocka_unit_test(test_random_against_reference),
        cmocka_unit_test(test_sliced_equals_bytewise),
        cmocka_unit_test(test_pair_equals_one_buffer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
