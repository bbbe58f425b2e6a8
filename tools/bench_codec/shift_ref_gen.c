/*
 * shift-ref-gen - the codec benchmark's shift-and-mask reference, generated
 * from the DBC.
 *
 *   shift-ref-gen -o FILE.c DBC
 *
 * For every message with Intel signals only (the DBC has no other), writes a
 * pair of functions with each signal's shift and mask as compile-time
 * constants: unpack takes the frame as one little-endian 64-bit word and
 * takes each signal's raw value out with one shift and one mask (a signed
 * one sign-extended by two constant shifts); pack puts them back. A
 * multiplexed message switches on its multiplexor's raw value, each case
 * with its own constants. Then a table bench_shift_ref[] (frame id,
 * extended flag, the two functions) that bench_codec looks messages up in.
 * This is the plainest codec a person would write by hand for these frames;
 * it is generated so the layout stays written once, in the DBC. No range,
 * scaling or struct: what the reference leaves out the generated codec does
 * on top (its struct fields, the size check).
 *
 * A boot program like dbc2c: built from the DBC library's sources only.
 * Exit status 0, 2 on an error (named).
 */
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "dbc.h"
#include "tools/dbc_cli/dbc_cli.h"

static const char *prog = "shift-ref-gen";
static const char about[] = /* --help, after the usage line */
    "Writes the codec benchmark's shift-and-mask reference: per message, unpack and pack\n"
    "with each signal's shift and mask as constants, and the table bench_shift_ref[].\n";

#define MAX_SIGNALS 64u /* BENCH_SHIFT_REF_MAX_SIGNALS: the benchmark's raw array */

/* A message the reference can do: Intel signals within the first 8 bytes, at most MAX_SIGNALS. */
static int intel_only(const dbc_message_t *m)
{
    if (m->signal_count > MAX_SIGNALS)
        return 0;
    for (size_t s = 0; s < m->signal_count; s++)
        if (m->signals[s].byte_order != DBC_INTEL || m->signals[s].start_bit + m->signals[s].length > 64)
            return 0;
    return 1;
}

static unsigned long long mask_of(const dbc_signal_t *sg)
{
    return sg->length >= 64 ? ~0ull : (1ull << sg->length) - 1ull;
}

/* raw[index] = the signal's raw value out of the word v (constants only). */
static void put_get(FILE *o, const dbc_signal_t *sg, size_t index, const char *indent)
{
    if (sg->is_signed && sg->length < 64)
        fprintf(o, "%sraw[%zu] = (uint64_t)((int64_t)(v << %u) >> %u); /* %s */\n", indent, index,
                64u - sg->start_bit - sg->length, 64u - sg->length, sg->name);
    else
        fprintf(o, "%sraw[%zu] = v >> %u & 0x%llxu; /* %s */\n", indent, index, (unsigned)sg->start_bit,
                mask_of(sg), sg->name);
}

static void put_set(FILE *o, const dbc_signal_t *sg, size_t index, const char *indent)
{
    fprintf(o, "%sv |= (raw[%zu] & 0x%llxu) << %u; /* %s */\n", indent, index, mask_of(sg),
            (unsigned)sg->start_bit, sg->name);
}

/* The distinct multiplexor values of @m's multiplexed signals, in file order: how many there are. */
static size_t mux_values(const dbc_message_t *m, uint32_t *out, size_t max)
{
    size_t n = 0;

    for (size_t s = 0; s < m->signal_count; s++) {
        const dbc_signal_t *sg = &m->signals[s];
        size_t k = 0;

        if (sg->mux != DBC_MUX_MULTIPLEXED)
            continue;
        while (k < n && out[k] != sg->mux_value)
            k++;
        if (k == n && n < max)
            out[n++] = sg->mux_value;
    }
    return n;
}

/* One direction (@pack 0: unpack, 1: pack) of message @i. */
static void put_body(FILE *o, const dbc_message_t *m, int pack)
{
    uint32_t vals[64];
    size_t nv = mux_values(m, vals, 64), mux_index = 0;

    for (size_t s = 0; s < m->signal_count; s++) {
        const dbc_signal_t *sg = &m->signals[s];

        if (sg->mux == DBC_MUX_MULTIPLEXED)
            continue;
        if (sg == m->multiplexor)
            mux_index = s;
        if (pack)
            put_set(o, sg, s, "    ");
        else
            put_get(o, sg, s, "    ");
    }
    if (m->multiplexor == NULL)
        return;
    fprintf(o, "    switch (raw[%zu]) {\n", mux_index);
    for (size_t k = 0; k < nv; k++) {
        fprintf(o, "    case %" PRIu32 "u:\n", vals[k]);
        for (size_t s = 0; s < m->signal_count; s++) {
            const dbc_signal_t *sg = &m->signals[s];

            if (sg->mux != DBC_MUX_MULTIPLEXED || sg->mux_value != vals[k])
                continue;
            if (pack)
                put_set(o, sg, s, "        ");
            else
                put_get(o, sg, s, "        ");
        }
        fprintf(o, "        break;\n");
    }
    fprintf(o, "    default:\n        break;\n    }\n");
}

static void put_message(FILE *o, const dbc_message_t *m, size_t i)
{
    fprintf(o, "\n/* %s (0x%" PRIx32 ", %zu signals) */\n", m->name, m->id, m->signal_count);
    fprintf(o, "static void unpack_%zu(const uint8_t f[8], uint64_t *raw)\n{\n", i);
    fprintf(o, "    uint64_t v = load_le64(f);\n\n    (void)raw;\n");
    put_body(o, m, 0);
    fprintf(o,
            "}\n\nstatic void pack_%zu(uint8_t f[8], const uint64_t *raw)\n{\n    uint64_t v = 0;\n\n    "
            "(void)raw;\n",
            i);
    put_body(o, m, 1);
    fprintf(o, "    store_le64(f, v);\n}\n");
}

int main(int argc, char **argv)
{
    dbc_t *dbc = NULL;
    const char *out = NULL;
    FILE *o;
    size_t n = 0;
    int rc = dbc_cli_start(argc, argv, prog, "FILE.c", about, &out, &dbc);

    if (rc >= 0)
        return rc;
    o = fopen(out, "w");
    if (o == NULL) {
        perror(out);
        dbc_free(dbc);
        return 2;
    }
    fprintf(o,
            "/* Generated by %s from %s: do not edit. The codec benchmark's shift-and-mask reference. */\n"
            "#include \"tools/bench_codec/shift_ref.h\"\n\n#include <string.h>\n\n"
            "/* The frame as one 64-bit word: one load and one store on a little-endian host. */\n"
            "static uint64_t load_le64(const uint8_t f[8])\n{\n    uint64_t v;\n\n"
            "#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__\n    memcpy(&v, f, 8);\n#else\n"
            "    v = 0;\n    for (int b = 7; b >= 0; b--)\n        v = v << 8 | f[b];\n#endif\n"
            "    return v;\n}\n\n"
            "static void store_le64(uint8_t f[8], uint64_t v)\n{\n"
            "#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__\n    memcpy(f, &v, 8);\n#else\n"
            "    for (int b = 0; b < 8; b++, v >>= 8)\n        f[b] = (uint8_t)v;\n#endif\n}\n",
            prog, dbc->name);
    for (size_t i = 0; i < dbc->message_count; i++)
        if (!dbc->messages[i].independent && intel_only(&dbc->messages[i]))
            put_message(o, &dbc->messages[i], i);
    fprintf(o, "\nconst bench_shift_ref_t bench_shift_ref[] = {\n");
    for (size_t i = 0; i < dbc->message_count; i++) {
        const dbc_message_t *m = &dbc->messages[i];

        if (m->independent || !intel_only(m))
            continue;
        fprintf(o, "    {0x%" PRIx32 "u, %s, unpack_%zu, pack_%zu},\n", m->id, m->extended ? "true" : "false",
                i, i);
        n++;
    }
    fprintf(o, "};\nconst size_t bench_shift_ref_count = %zu;\n", n);
    dbc_free(dbc);
    if (fclose(o) != 0) {
        perror(out);
        return 2;
    }
    return 0;
}
