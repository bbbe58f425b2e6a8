/*
 * shift_ref.h - the codec benchmark's shift-and-mask reference: one unpack and
 * one pack per message with constant shifts and masks, generated from the DBC
 * by shift-ref-gen (tools/bench_codec/shift_ref_gen.c) into the build tree.
 */
#ifndef ECBS_BENCH_SHIFT_REF_H
#define ECBS_BENCH_SHIFT_REF_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define BENCH_SHIFT_REF_MAX_SIGNALS 64u /* messages with more are left out of the reference */

typedef struct {
    uint32_t frame_id;
    bool is_extended;
    /* raw[k]: signal k of the message (DBC order), its raw value; a signed one sign-extended */
    void (*unpack)(const uint8_t f[8], uint64_t *raw);
    void (*pack)(uint8_t f[8], const uint64_t *raw);
} bench_shift_ref_t;

extern const bench_shift_ref_t bench_shift_ref[];
extern const size_t bench_shift_ref_count;

#endif /* ECBS_BENCH_SHIFT_REF_H */
