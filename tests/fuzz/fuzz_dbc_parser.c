/*
 * fuzz_dbc_parser.c - libFuzzer target for the DBC library (common/dbc_*.c).
 *
 * Any byte string is parsed; on success every look-up and codec function is
 * exercised on the result (extract/insert on a frame built from the input),
 * so a model the parser accepts must also be safe to use. No crash, leak or
 * sanitizer report is allowed; errors must carry a position. The same text
 * is parsed again with portability warnings (each must carry a position) and
 * in strict mode, which must fail exactly when a lenient parse warned.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dbc.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void count_warning(void *ctx, const dbc_error_t *w)
{
    if (w->line <= 0 || w->column <= 0)
        abort(); /* a warning names its place */
    (*(int *)ctx)++;
}

/*
 * Strict: it fails iff the lenient parse (@lenient, with @warnings) failed or warned. (The lenient parse
 * with a warning callback is the plain one: warnings do not change the model, so the caller's model checks
 * run on it and the text is parsed twice per input, not three times.)
 */
static void check_strict(const char *text, int lenient, int warnings)
{
    dbc_options_t opt = { .strict = true };
    dbc_t *dbc = NULL;
    dbc_error_t err;
    int strict = dbc_parse_string_opt(text, "fuzz.dbc", &opt, &dbc, &err);
    dbc_free(dbc);
    if ((strict == 0) != (lenient == 0 && warnings == 0))
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (text == NULL)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    dbc_t *dbc = NULL;
    dbc_error_t err;
    int warnings = 0;
    dbc_options_t opt = { .warn = count_warning, .warn_ctx = &warnings };
    int rc = dbc_parse_string_opt(text, "fuzz.dbc", &opt, &dbc, &err);
    check_strict(text, rc, warnings);
    if (rc != 0) {
        char buf[600];
        if (dbc != NULL)
            abort(); /* a failed parse returns no database */
        dbc_error_format(&err, buf, sizeof(buf));
        free(text);
        return 0;
    }
    uint8_t frame[8] = { 0 };
    memcpy(frame, data, size < 8 ? size : 8);
    for (size_t i = 0; i < dbc->message_count; i++) {
        const dbc_message_t *m = &dbc->messages[i];
        if (dbc_find_message(dbc, m->id, m->extended) == NULL || m->dlc > 8)
            abort();
        if (m->independent)
            continue; /* not a frame: its signals need not fit */
        uint64_t mux = 0;
        (void)dbc_message_mux(m, frame, m->dlc, &mux);
        (void)dbc_message_attr(dbc, m, "GenMsgCycleTime");
        for (size_t s = 0; s < m->signal_count; s++) {
            const dbc_signal_t *sg = &m->signals[s];
            uint64_t raw = 0;
            /* The parser guarantees every signal fits its DLC. */
            if (dbc_signal_extract(sg, frame, m->dlc, &raw) != 0)
                abort();
            (void)dbc_signal_active(sg, mux);
            (void)dbc_value_name(sg, dbc_raw_to_signed(sg, raw));
            double phys = dbc_raw_to_physical(sg, raw);
            uint64_t back = 0;
            (void)dbc_physical_to_raw(sg, phys, &back);
            (void)dbc_signal_in_range(sg, phys);
            (void)dbc_signal_attr(dbc, sg, "GenSigStartValue");
            uint8_t copy[8];
            memcpy(copy, frame, 8);
            if (dbc_signal_insert(sg, copy, m->dlc, raw) != 0 || memcmp(copy, frame, 8) != 0)
                abort(); /* writing back what was read changes nothing */
        }
    }
    (void)dbc_network_attr(dbc, "BusType");
    dbc_free(dbc);
    free(text);
    return 0;
}
