/*
 * fuzz_codec.c - libFuzzer target for the generated codecs (ecbs_msgs.c from
 * dbc/ecbs.dbc and tl_msgs.c from tests/dbc/test_layouts.dbc).
 *
 * Input byte 0 picks a message (over both tables), the rest is the frame,
 * any length. For each: unpack -> pack -> unpack must give the same frame
 * bytes on the second pack (the fixed point), a frame shorter than the DLC
 * must be refused, and pack must never write past the DLC. The 8-byte form
 * (pack8/unpack8) on the frame padded to 8 bytes must give what the checked
 * form gives, and 0 past the DLC.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ecbs_msgs.h"
#include "tl_msgs.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

typedef struct {
    uint8_t length;
    int (*pack)(uint8_t *dst_p, const void *src_p, size_t size);
    int (*unpack)(void *dst_p, const uint8_t *src_p, size_t size);
    int (*pack8)(uint8_t dst_p[static 8], const void *src_p);
    int (*unpack8)(void *dst_p, const uint8_t src_p[static 8]);
    size_t struct_size;
} entry_t;

static entry_t pick(uint8_t sel)
{
    entry_t e;
    size_t n = ecbs_msg_count + tl_msg_count;
    size_t i = sel % n;
    if (i < ecbs_msg_count) {
        e.length = ecbs_msg_table[i].length;
        e.pack = ecbs_msg_table[i].pack;
        e.unpack = ecbs_msg_table[i].unpack;
        e.pack8 = ecbs_msg_table[i].pack8;
        e.unpack8 = ecbs_msg_table[i].unpack8;
        e.struct_size = ecbs_msg_table[i].struct_size;
    } else {
        i -= ecbs_msg_count;
        e.length = tl_msg_table[i].length;
        e.pack = tl_msg_table[i].pack;
        e.unpack = tl_msg_table[i].unpack;
        e.pack8 = tl_msg_table[i].pack8;
        e.unpack8 = tl_msg_table[i].unpack8;
        e.struct_size = tl_msg_table[i].struct_size;
    }
    return e;
}

/* The 8-byte form on @f (at least LENGTH bytes, whose unpack returned @rc into @a): unpack8 of the frame
 * padded to 8 bytes (the padding from @f when it has more) returns @rc and, when 0, pack8 of its struct
 * writes pack's bytes of @a and 0 past LENGTH. */
static int whole_form_differs(const entry_t *e, const uint8_t *f, size_t len, int rc, const void *a)
{
    uint8_t buf[8] = { 0 };
    void *c = calloc(1, e->struct_size);
    int bad;

    if (c == NULL)
        abort();
    memcpy(buf, f, len < 8 ? len : 8);
    bad = e->unpack8(c, buf) != rc;
    if (!bad && rc == 0) {
        uint8_t p8[8], p[8];

        bad = e->pack8(p8, c) != (int)e->length || e->pack(p, a, e->length) != (int)e->length ||
              memcmp(p, p8, e->length) != 0;
        for (size_t i = e->length; i < 8 && !bad; i++)
            bad = p8[i] != 0;
    }
    free(c);
    return bad;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    entry_t e = pick(data[0]);
    const uint8_t *frame = data + 1;
    size_t len = size - 1;
    /* Heap copies of exactly the right sizes, so ASan sees any overrun. */
    void *a = calloc(1, e.struct_size), *b = calloc(1, e.struct_size);
    uint8_t *f = malloc(len > 0 ? len : 1);
    uint8_t *p1 = malloc(e.length + 1u), *p2 = malloc(e.length + 1u);
    if (a == NULL || b == NULL || f == NULL || p1 == NULL || p2 == NULL)
        abort();
    if (len > 0)
        memcpy(f, frame, len);
    int rc = e.unpack(a, f, len);
    if (len < e.length && rc == 0)
        abort(); /* a short frame must be refused */
    if (rc == 0) {
        p1[e.length] = 0x5A;
        p2[e.length] = 0x5A;
        if (e.pack(p1, a, e.length) != (int)e.length || p1[e.length] != 0x5A)
            abort();
        if (e.unpack(b, p1, e.length) != 0)
            abort();
        if (e.pack(p2, b, e.length) != (int)e.length || memcmp(p1, p2, e.length) != 0)
            abort();
        /* The frame's active bits survive: packing again equals masking the input. */
        for (size_t i = 0; i < e.length; i++)
            if ((p1[i] & ~f[i]) != 0)
                abort(); /* pack may only clear unused bits, never set new ones */
    } else if (rc != -22) {
        abort(); /* only -EINVAL is documented */
    }
    if (len >= e.length && whole_form_differs(&e, f, len, rc, a))
        abort();
    free(a);
    free(b);
    free(f);
    free(p1);
    free(p2);
    return 0;
}
