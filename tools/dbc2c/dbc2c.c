/*
 * dbc2c - generate C pack/unpack code from a DBC file.
 *
 *   dbc2c [--strict] [--prefix NAME] -o OUTDIR FILE.dbc
 *
 * writes OUTDIR/NAME_msgs.h and OUTDIR/NAME_msgs.c (NAME defaults to "ecbs").
 * See docs/DBC2C.md for the generated API. A parse error is printed as
 * "file:line:col: message" and exits with status 2; so do usage errors. A
 * failure to write the output exits with status 1. A construct other DBC
 * readers refuse (see dbc.h, "Portability") is printed as
 * "file:line:col: warning: message"; with --strict it is a parse error.
 *
 * The generated code computes every shift and mask here, at generation time,
 * so the emitted C is a flat list of constant shifts and masks that a reader
 * can check against the DBC by hand: on the payload as one little-endian
 * word where every signal is Intel, byte by byte otherwise.
 */
#include "dbc.h"
#include "tools/dbc_cli/dbc_cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NAME_MAX_LEN 256

typedef struct {
    char snake[NAME_MAX_LEN]; /* ebc_brake_cmd */
    char upper[NAME_MAX_LEN]; /* EBC_BRAKE_CMD */
} cname_t;

/* One byte's share of a signal: value bit i lands on byte bit i + shift. */
typedef struct {
    unsigned byte;
    int shift;
    unsigned mask;
} chunk_t;

static const char *prog = "dbc2c";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: %s [--strict] [--prefix NAME] -o OUTDIR FILE.dbc\n"
            "  writes OUTDIR/NAME_msgs.h and OUTDIR/NAME_msgs.c (NAME: ecbs)\n"
            "  --strict  a construct other DBC readers refuse is an error, not a warning\n",
            prog);
}

/*
 * CamelCase / snake mix to snake_case: a '_' goes before an upper-case letter
 * that follows a lower-case letter or digit, or that starts a new word after an
 * acronym ("BMSLimits" -> "bms_limits"). Anything not alphanumeric becomes '_'.
 */
static int to_cname(const char *in, cname_t *out)
{
    size_t n = 0, len = strlen(in);
    for (size_t i = 0; i < len; i++) {
        char c = in[i];
        bool up = c >= 'A' && c <= 'Z';
        bool alnum = up || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
        if (!alnum)
            c = '_';
        if (up && i > 0 && n > 0 && out->snake[n - 1] != '_') {
            char pc = in[i - 1];
            bool prev_lower_or_digit = (pc >= 'a' && pc <= 'z') || (pc >= '0' && pc <= '9');
            bool prev_upper = pc >= 'A' && pc <= 'Z';
            bool next_lower = i + 1 < len && in[i + 1] >= 'a' && in[i + 1] <= 'z';
            if (prev_lower_or_digit || (prev_upper && next_lower)) {
                if (n + 1 >= NAME_MAX_LEN)
                    return -ENAMETOOLONG;
                out->snake[n++] = '_';
            }
        }
        if (c == '_' && n > 0 && out->snake[n - 1] == '_')
            continue;
        if (n + 1 >= NAME_MAX_LEN)
            return -ENAMETOOLONG;
        out->snake[n++] = up ? (char)(c - 'A' + 'a') : c;
    }
    while (n > 0 && out->snake[n - 1] == '_')
        n--;
    if (n == 0)
        return -EINVAL;
    out->snake[n] = '\0';
    for (size_t i = 0; i <= n; i++)
        out->upper[i] = (out->snake[i] >= 'a' && out->snake[i] <= 'z') ? (char)(out->snake[i] - 'a' + 'A')
                                                                       : out->snake[i];
    return 0;
}

static bool is_c_keyword(const char *s)
{
    static const char *const kw[] = {
        "auto",     "break",  "case",   "char",     "const",    "continue", "default",  "do",
        "double",   "else",   "enum",   "extern",   "float",    "for",      "goto",     "if",
        "inline",   "int",    "long",   "register", "restrict", "return",   "short",    "signed",
        "sizeof",   "static", "struct", "switch",   "typedef",  "union",    "unsigned", "void",
        "volatile", "while",  "_Bool",  "bool",     "true",     "false",    "size",     "value",
    };
    for (size_t i = 0; i < sizeof(kw) / sizeof(kw[0]); i++)
        if (strcmp(s, kw[i]) == 0)
            return true;
    return false;
}

/* A field name: the snake name, with '_' appended if it would clash with C. */
static void field_name(const cname_t *c, char *buf, size_t size)
{
    const char *s = c->snake;
    bool digit = s[0] >= '0' && s[0] <= '9';
    snprintf(buf, size, "%s%s%s", digit ? "s_" : "", s, is_c_keyword(s) ? "_" : "");
}

static unsigned type_bits(const dbc_signal_t *s)
{
    return s->length <= 8 ? 8u : s->length <= 16 ? 16u : s->length <= 32 ? 32u : 64u;
}

static void type_name(const dbc_signal_t *s, char *buf, size_t size)
{
    snprintf(buf, size, "%sint%u_t", s->is_signed ? "" : "u", type_bits(s));
}

/* The bit mapping of dbc_codec.c, repeated here so the generator has no private access. */
static void bit_of(const dbc_signal_t *s, unsigned i, unsigned *byte, unsigned *bit)
{
    unsigned b;
    if (s->byte_order == DBC_INTEL) {
        b = (unsigned)s->start_bit + i;
    } else {
        unsigned msb_be = ((unsigned)s->start_bit / 8u) * 8u + (7u - (unsigned)s->start_bit % 8u);
        unsigned be = msb_be + ((unsigned)s->length - 1u - i);
        b = (be / 8u) * 8u + (7u - be % 8u);
    }
    *byte = b / 8u;
    *bit = b % 8u;
}

/* Splits a signal into per-byte chunks, in increasing byte order. Returns the count. */
static size_t chunks_of(const dbc_signal_t *s, chunk_t *out)
{
    size_t n = 0;
    for (unsigned byte = 0; byte < DBC_MAX_DLC; byte++) {
        chunk_t c = { .byte = byte, .shift = 0, .mask = 0 };
        bool any = false;
        for (unsigned i = 0; i < s->length; i++) {
            unsigned by, bi;
            bit_of(s, i, &by, &bi);
            if (by != byte)
                continue;
            /* Within one byte the shift is constant for both byte orders. */
            c.shift = (int)bi - (int)i;
            c.mask |= 1u << bi;
            any = true;
        }
        if (any)
            out[n++] = c;
    }
    return n;
}

static void fmt_double(double v, char *buf, size_t size)
{
    snprintf(buf, size, "%.17g", v);
    /* Make it a double literal (1 -> 1.0) so the emitted arithmetic stays in double. */
    if (strpbrk(buf, ".eEn") == NULL && strlen(buf) + 2 < size)
        strcat(buf, ".0");
}

static void fmt_short(double v, char *buf, size_t size)
{
    snprintf(buf, size, "%.10g", v);
}

/* ------------------------------------------------------------------------- */
/* Output helpers */

typedef struct {
    FILE *f;
    int failed;
} out_t;

static void emit(out_t *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void emit(out_t *o, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (vfprintf(o->f, fmt, ap) < 0)
        o->failed = 1;
    va_end(ap);
}

/* Per-signal names computed once. */
typedef struct {
    const dbc_signal_t *sig;
    cname_t cname;
    char field[NAME_MAX_LEN + 4];
    char type[16];
    char func[3 * NAME_MAX_LEN + 8]; /* prefix_msg_sig */
    int phys_kind;                   /* PHYS_SKIP, PHYS_REAL or PHYS_INT */
    char phys_field[2 * NAME_MAX_LEN];
    char phys_type[3 * NAME_MAX_LEN + 8];
} sig_info_t;

/* How a signal appears in its message's physical struct. */
enum {
    PHYS_SKIP = 0, /* the E2E CRC and Counter: the E2E layer's, not the application's */
    PHYS_REAL,     /* double, the DBC's unit in the field name; NaN = outside the DBC range */
    PHYS_INT,      /* an integer (VAL_ enum, multiplexor, unscaled unitless count); -1 = outside the range */
};

typedef struct {
    const dbc_message_t *msg;
    cname_t cname;
    char func[2 * NAME_MAX_LEN + 4]; /* prefix_msg */
    char macro[2 * NAME_MAX_LEN + 4];
    sig_info_t *sigs;
} msg_info_t;

typedef struct {
    const dbc_t *dbc;

    cname_t pfx;
    const char *source_name;
    msg_info_t *msgs;
    size_t count;
} gen_t;

static const char *byte_order_name(const dbc_signal_t *s)
{
    return s->byte_order == DBC_INTEL ? "Intel" : "Motorola";
}

/* Raw bounds of the physical range, within the C type; sets have_lo/have_hi when a check is needed. */
static void raw_bounds(const dbc_signal_t *s, long double *lo, long double *hi, bool *have_lo, bool *have_hi)
{
    unsigned n = s->length, tb = type_bits(s);
    long double rmin = s->is_signed ? -ldexpl(1.0L, (int)n - 1) : 0.0L;
    long double rmax = s->is_signed ? ldexpl(1.0L, (int)n - 1) - 1.0L : ldexpl(1.0L, (int)n) - 1.0L;
    long double tmin = s->is_signed ? -ldexpl(1.0L, (int)tb - 1) : 0.0L;
    long double tmax = s->is_signed ? ldexpl(1.0L, (int)tb - 1) - 1.0L : ldexpl(1.0L, (int)tb) - 1.0L;
    long double a = rmin, b = rmax;
    if (!(s->minimum == 0.0 && s->maximum == 0.0)) {
        long double x = ((long double)s->minimum - s->offset) / s->factor;
        long double y = ((long double)s->maximum - s->offset) / s->factor;
        if (x > y) {
            long double t = x;
            x = y;
            y = t;
        }
        x = ceill(x - 1e-6L);
        y = floorl(y + 1e-6L);
        if (x > a)
            a = x;
        if (y < b)
            b = y;
    }
    *lo = a;
    *hi = b;
    *have_lo = a > tmin;
    *have_hi = b < tmax;
}

static void emit_int_literal(out_t *o, const dbc_signal_t *s, long double v)
{
    if (s->is_signed) {
        if (v < -9223372036854775807.0L)
            emit(o, "INT64_MIN");
        else
            emit(o, "%lldLL", (long long)v);
    } else {
        emit(o, "%lluu", (unsigned long long)v);
        if (type_bits(s) == 64)
            emit(o, "LL");
    }
}

/*
 * The DBC unit as a C name suffix: letters and digits kept, '%' -> "pct", '/' -> "p", "degC" -> "C", the rest
 * dropped ("Nm" -> Nm, "km/h" -> kmph, "m/s^2" -> mps2). Empty when the signal has no unit.
 */
static void unit_suffix(const char *unit, char *buf, size_t size)
{
    size_t n = 0;

    if (strcmp(unit, "degC") == 0)
        unit = "C";
    for (; *unit != '\0' && n + 4 < size; unit++) {
        char c = *unit;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))
            buf[n++] = c;
        else if (c == '/')
            buf[n++] = 'p';
        else if (c == '%')
            n += (size_t)snprintf(buf + n, size - n, "pct");
    }
    buf[n] = '\0';
}

/* Fills the physical-struct view of signal @si of message @m. */
static void phys_classify(const dbc_message_t *m, sig_info_t *si, const char *msg_func, const char *upper)
{
    const dbc_signal_t *s = si->sig;
    char suffix[64];

    (void)upper;
    if (m->e2e && (strcmp(s->name, "CRC") == 0 || strcmp(s->name, "Counter") == 0)) {
        si->phys_kind = PHYS_SKIP;
        return;
    }
    unit_suffix(s->unit, suffix, sizeof(suffix));
    bool plain = s->factor == 1.0 && s->offset == 0.0 && suffix[0] == '\0';
    si->phys_kind = (s->value_count > 0 || s->mux == DBC_MUX_MULTIPLEXOR || plain) ? PHYS_INT : PHYS_REAL;
    snprintf(si->phys_field, sizeof(si->phys_field), "%s%s%s", si->field, suffix[0] ? "_" : "", suffix);
    if (si->phys_kind == PHYS_INT && s->value_count > 0)
        snprintf(si->phys_type, sizeof(si->phys_type), "%s_%s_t", msg_func, si->cname.snake);
    else if (si->phys_kind == PHYS_INT)
        snprintf(si->phys_type, sizeof(si->phys_type), "int64_t");
    else
        snprintf(si->phys_type, sizeof(si->phys_type), "double");
}

/* Whether node @node is a receiver of at least one signal of @m. */
static bool node_receives(const dbc_message_t *m, const char *node)
{
    for (size_t i = 0; i < m->signal_count; i++)
        for (size_t r = 0; r < m->signals[i].receiver_count; r++)
            if (strcmp(m->signals[i].receivers[r], node) == 0)
                return true;
    return false;
}

/* Whether @m is sent only while its sender is active (GenMsgSendType "CyclicIfActive", by name or index). */
static bool sent_if_active(const dbc_t *dbc, const dbc_message_t *m)
{
    const dbc_attr_value_t *v = dbc_message_attr(dbc, m, "GenMsgSendType");

    return v != NULL && v->string != NULL && strcmp(v->string, "CyclicIfActive") == 0;
}

/* How many messages node @node receives. */
static size_t rx_count(const gen_t *g, const char *node)
{
    size_t n = 0;

    for (size_t k = 0; k < g->count; k++)
        n += node_receives(g->msgs[k].msg, node) ? 1u : 0u;
    return n;
}

/* How many messages node @node sends. */
static size_t tx_count(const gen_t *g, const char *node)
{
    size_t n = 0;

    for (size_t k = 0; k < g->count; k++)
        n += strcmp(g->msgs[k].msg->sender, node) == 0 ? 1u : 0u;
    return n;
}

/* GenMsgDelayTime of @m in ms (0 when not given). */
static unsigned delay_time_ms(const dbc_t *dbc, const dbc_message_t *m)
{
    const dbc_attr_value_t *v = dbc_message_attr(dbc, m, "GenMsgDelayTime");

    return v != NULL && v->string == NULL && v->number > 0.0 ? (unsigned)v->number : 0u;
}

static void emit_rx_lists_decl(gen_t *g, out_t *o)
{
    const char *p = g->pfx.snake;

    if (g->count > 0) {
        emit(o, "/* One buffer for the physical values of any message. */\ntypedef union {\n");
        for (size_t k = 0; k < g->count; k++)
            emit(o, "    %s_phys_t %s;\n", g->msgs[k].func, g->msgs[k].cname.snake);
        emit(o, "} %s_any_phys_t;\n\n", p);
    }
    emit(o, "/* ---------------------------------------------------------------------------\n");
    emit(o, " * Receive lists, one per BU_ node: the messages of which the node receives at\n"
            " * least one signal (the SG_ receiver lists), in DBC order. if_active: sent only\n"
            " * while its sender is active (GenMsgSendType CyclicIfActive). Nodes build their\n"
            " * kernel receive filters from these.\n */\n");
    emit(o,
         "typedef struct {\n"
         "    uint32_t frame_id;\n"
         "    bool is_extended;\n"
         "    bool if_active;\n"
         "    size_t msg_index; /* into %s_msg_table */\n"
         "} %s_rx_id_t;\n\n",
         p, p);
    emit(o,
         "/* Transmit lists, one per BU_ node: the messages it sends, in DBC order, with their\n"
         " * GenMsgCycleTime and GenMsgDelayTime (the least spacing of event sends). */\n"
         "typedef struct {\n"
         "    uint32_t frame_id;\n"
         "    bool is_extended;\n"
         "    uint32_t cycle_time_ms;\n"
         "    uint32_t delay_time_ms;\n"
         "    bool if_active;\n"
         "    size_t msg_index; /* into %s_msg_table */\n"
         "} %s_tx_id_t;\n\n",
         p, p);
    for (size_t n = 0; n < g->dbc->node_count; n++) {
        cname_t nc;
        const char *node = g->dbc->nodes[n].name;
        size_t count = tx_count(g, node);
        if (to_cname(node, &nc) != 0)
            continue;
        emit(o,
             "/* %s sends %zu message(s): their index in %s_%s_tx_ids[], and one buffer for the\n"
             " * physical values of any of them. */\n",
             node, count, p, nc.snake);
        emit(o, "#define %s_%s_TX_COUNT (%zuu)\n", g->pfx.upper, nc.upper, count);
        emit(o, "extern const %s_tx_id_t %s_%s_tx_ids[];\n", p, p, nc.snake);
        if (count > 0) {
            size_t idx = 0;
            emit(o, "enum {\n");
            for (size_t k = 0; k < g->count; k++)
                if (strcmp(g->msgs[k].msg->sender, node) == 0)
                    emit(o, "    %s_%s_TX_%s = %zu,\n", g->pfx.upper, nc.upper, g->msgs[k].cname.upper,
                         idx++);
            /* The node's transmit builder fills one member of this (common/node_sched.h). */
            emit(o, "};\ntypedef union {\n");
            for (size_t k = 0; k < g->count; k++)
                if (strcmp(g->msgs[k].msg->sender, node) == 0)
                    emit(o, "    %s_phys_t %s;\n", g->msgs[k].func, g->msgs[k].cname.snake);
            emit(o, "} %s_%s_tx_phys_t;\n", p, nc.snake);
        }
        emit(o, "\n");
    }
    for (size_t n = 0; n < g->dbc->node_count; n++) {
        cname_t nc;
        const char *node = g->dbc->nodes[n].name;
        if (to_cname(node, &nc) != 0)
            continue;
        size_t count = rx_count(g, node), idx = 0;
        emit(o,
             "/* %s receives %zu message(s): their index in %s_%s_rx_ids[], and one buffer for the\n"
             " * physical values of any of them. */\n",
             node, count, p, nc.snake);
        emit(o, "#define %s_%s_RX_COUNT (%zuu)\n", g->pfx.upper, nc.upper, count);
        emit(o, "extern const %s_rx_id_t %s_%s_rx_ids[];\n", p, p, nc.snake);
        if (count == 0) {
            emit(o, "\n");
            continue;
        }
        emit(o, "enum {\n");
        for (size_t k = 0; k < g->count; k++)
            if (node_receives(g->msgs[k].msg, node))
                emit(o, "    %s_%s_RX_%s = %zu,\n", g->pfx.upper, nc.upper, g->msgs[k].cname.upper, idx++);
        emit(o, "};\ntypedef union {\n");
        for (size_t k = 0; k < g->count; k++)
            if (node_receives(g->msgs[k].msg, node))
                emit(o, "    %s_phys_t %s;\n", g->msgs[k].func, g->msgs[k].cname.snake);
        emit(o, "} %s_%s_rx_phys_t;\n\n", p, nc.snake);
    }
}

static void emit_rx_lists_def(gen_t *g, out_t *o)
{
    const char *p = g->pfx.snake;

    for (size_t n = 0; n < g->dbc->node_count; n++) {
        cname_t nc;
        const char *node = g->dbc->nodes[n].name;
        if (to_cname(node, &nc) != 0)
            continue;
        emit(o, "const %s_tx_id_t %s_%s_tx_ids[] = {\n", p, p, nc.snake);
        for (size_t k = 0; k < g->count; k++) {
            const dbc_message_t *m = g->msgs[k].msg;
            if (strcmp(m->sender, node) == 0)
                emit(o, "    { %s_FRAME_ID, %s, %s_CYCLE_TIME_MS, %s_DELAY_TIME_MS, %s, %zuu }, /* %s */\n",
                     g->msgs[k].macro, m->extended ? "true" : "false", g->msgs[k].macro, g->msgs[k].macro,
                     sent_if_active(g->dbc, m) ? "true" : "false", k, m->name);
        }
        if (tx_count(g, node) == 0)
            emit(o, "    { 0u, false, 0u, 0u, false, 0u }, /* none: a placeholder, the count is 0 */\n");
        emit(o, "};\n\n");
    }

    for (size_t n = 0; n < g->dbc->node_count; n++) {
        cname_t nc;
        const char *node = g->dbc->nodes[n].name;
        if (to_cname(node, &nc) != 0)
            continue;
        emit(o, "const %s_rx_id_t %s_%s_rx_ids[] = {\n", p, p, nc.snake);
        for (size_t k = 0; k < g->count; k++) {
            const dbc_message_t *m = g->msgs[k].msg;
            if (node_receives(m, node))
                emit(o, "    { %s_FRAME_ID, %s, %s, %zuu }, /* %s */\n", g->msgs[k].macro,
                     m->extended ? "true" : "false", sent_if_active(g->dbc, m) ? "true" : "false", k,
                     m->name);
        }
        if (rx_count(g, node) == 0)
            emit(o, "    { 0u, false, false, 0u }, /* none: a placeholder, the count is 0 */\n");
        emit(o, "};\n\n");
    }
}

static void emit_header(gen_t *g, out_t *o)
{
    const char *P = g->pfx.upper;
    const char *p = g->pfx.snake;
    emit(o, "/*\n * %s_msgs.h - generated by dbc2c from %s. Do not edit: change the DBC.\n", p,
         g->source_name);
    emit(o, " *\n * Per message: frame id, length and timing macros, a struct of raw signal values,\n"
            " * pack/unpack, and per signal encode (physical -> raw, rounded and clamped),\n"
            " * decode (raw -> physical) and is_in_range (raw within the DBC's [min|max]).\n */\n");
    emit(o, "#ifndef %s_MSGS_H\n#define %s_MSGS_H\n\n", P, P);
    emit(o, "#include <stdbool.h>\n#include <stddef.h>\n#include <stdint.h>\n\n");
    for (size_t k = 0; k < g->count; k++) {
        const msg_info_t *mi = &g->msgs[k];
        const dbc_message_t *m = mi->msg;
        emit(o, "/* ---------------------------------------------------------------------------\n");
        emit(o, " * %s: id 0x%03X%s, DLC %u, sender %s", m->name, (unsigned)m->id,
             m->extended ? " (extended)" : "", (unsigned)m->dlc, m->sender);
        if (m->cycle_time_ms != 0)
            emit(o, ", every %u ms", (unsigned)m->cycle_time_ms);
        emit(o, "%s\n */\n", m->e2e ? ", E2E protected" : "");
        emit(o, "#define %s_FRAME_ID      (0x%03Xu)\n", mi->macro, (unsigned)m->id);
        emit(o, "#define %s_IS_EXTENDED   (%d)\n", mi->macro, m->extended ? 1 : 0);
        emit(o, "#define %s_LENGTH        (%uu)\n", mi->macro, (unsigned)m->dlc);
        emit(o, "#define %s_CYCLE_TIME_MS (%uu)\n", mi->macro, (unsigned)m->cycle_time_ms);
        emit(o,
             "#define %s_DELAY_TIME_MS (%uu) /* GenMsgDelayTime: an event send keeps this gap to the last "
             "send; 0 none */\n",
             mi->macro, delay_time_ms(g->dbc, m));
        if (m->e2e) {
            emit(o, "#define %s_E2E_DATA_ID   (0x%04Xu)\n", mi->macro, (unsigned)m->e2e_data_id);
            emit(o, "#define %s_E2E_MAX_DELTA_COUNTER (%uu)\n", mi->macro, (unsigned)m->e2e_max_delta);
            emit(o, "#define %s_E2E_TIMEOUT_CYCLES    (%uu)\n", mi->macro, (unsigned)m->e2e_timeout_cycles);
            emit(o, "#define %s_E2E_MAX_ERRORS        (%uu)\n", mi->macro, (unsigned)m->e2e_max_errors);
            emit(o, "#define %s_E2E_WINDOW_CYCLES     (%uu)\n", mi->macro, (unsigned)m->e2e_window_cycles);
        }
        emit(o, "\n");
        for (size_t i = 0; i < m->signal_count; i++) {
            const sig_info_t *si = &mi->sigs[i];
            const dbc_signal_t *s = si->sig;
            if (s->value_count == 0)
                continue;
            emit(o, "/* %s.%s (VAL_) */\ntypedef enum {\n", m->name, s->name);
            for (size_t v = 0; v < s->value_count; v++) {
                cname_t vn;
                if (to_cname(s->values[v].name, &vn) != 0)
                    snprintf(vn.upper, sizeof(vn.upper), "VALUE_%lld", (long long)s->values[v].value);
                emit(o, "    %s_%s_%s = %lld,\n", mi->macro, si->cname.upper, vn.upper,
                     (long long)s->values[v].value);
            }
            emit(o, "} %s_t;\n\n", si->func);
        }
        for (size_t i = 0; i < m->signal_count; i++) {
            const sig_info_t *si = &mi->sigs[i];
            char mn[64], mx[64];
            if (si->phys_kind != PHYS_REAL || (si->sig->minimum == 0.0 && si->sig->maximum == 0.0))
                continue;
            fmt_double(si->sig->minimum, mn, sizeof(mn));
            fmt_double(si->sig->maximum, mx, sizeof(mx));
            emit(o, "#define %s_%s_MIN (%s) /* the DBC's physical range%s%s */\n", mi->macro, si->cname.upper,
                 mn, si->sig->unit[0] ? ", " : "", si->sig->unit);
            emit(o, "#define %s_%s_MAX (%s)\n", mi->macro, si->cname.upper, mx);
        }
        emit(o, "typedef struct {\n");
        for (size_t i = 0; i < m->signal_count; i++) {
            const sig_info_t *si = &mi->sigs[i];
            const dbc_signal_t *s = si->sig;
            char f[40], off[40], mn[40], mx[40];
            fmt_short(s->factor, f, sizeof(f));
            fmt_short(s->offset, off, sizeof(off));
            fmt_short(s->minimum, mn, sizeof(mn));
            fmt_short(s->maximum, mx, sizeof(mx));
            emit(o, "    /* %s", s->name);
            if (s->mux == DBC_MUX_MULTIPLEXOR)
                emit(o, " (multiplexor)");
            else if (s->mux == DBC_MUX_MULTIPLEXED)
                emit(o, " (when %s = %u)", m->multiplexor->name, (unsigned)s->mux_value);
            emit(o, ": bits %u|%u %s %s; physical = raw * %s + %s", (unsigned)s->start_bit,
                 (unsigned)s->length, byte_order_name(s), s->is_signed ? "signed" : "unsigned", f, off);
            if (s->unit[0] != '\0')
                emit(o, " [%s]", s->unit);
            emit(o, ", range %s..%s */\n", mn, mx);
            emit(o, "    %s %s;\n", si->type, si->field);
        }
        if (m->signal_count == 0)
            emit(o, "    uint8_t dummy; /* no signals */\n");
        emit(o, "} %s_t;\n\n", mi->func);
        emit(o, "/* Packs into dst_p[0..size-1]; returns %s_LENGTH, or -EINVAL (size too small%s). */\n",
             mi->macro, m->multiplexor != NULL ? ", unknown multiplexor value" : "");
        emit(o, "int %s_pack(uint8_t *dst_p, const %s_t *src_p, size_t size);\n", mi->func, mi->func);
        emit(o, "/* Unpacks a frame of size bytes; returns 0, or -EINVAL (shorter than %s_LENGTH%s). */\n",
             mi->macro, m->multiplexor != NULL ? ", unknown multiplexor value" : "");
        emit(o, "int %s_unpack(%s_t *dst_p, const uint8_t *src_p, size_t size);\n", mi->func, mi->func);
        emit(
            o,
            "/* The 8-byte form, on a classical CAN frame's whole data[8]: no NULL or size checks (non-NULL\n"
            " * pointers, 8 bytes). Pack writes all 8 bytes (0 past %s_LENGTH) and returns %s_LENGTH%s;\n"
            " * unpack reads all 8 and returns 0%s. Unpack does not check the frame's length: its\n"
            " * caller refuses a frame whose length is not %s_LENGTH first. */\n",
            mi->macro, mi->macro, m->multiplexor != NULL ? " or -EINVAL (unknown multiplexor value)" : "",
            m->multiplexor != NULL ? " or -EINVAL (unknown multiplexor value)" : "", mi->macro);
        emit(o, "int %s_pack8(uint8_t dst_p[static 8], const %s_t *src_p);\n", mi->func, mi->func);
        emit(o, "int %s_unpack8(%s_t *dst_p, const uint8_t src_p[static 8]);\n", mi->func, mi->func);
        emit(o, "/* Sets every raw field to 0. */\n");
        emit(o, "void %s_init(%s_t *msg_p);\n", mi->func, mi->func);
        for (size_t i = 0; i < m->signal_count; i++) {
            const sig_info_t *si = &mi->sigs[i];
            emit(o, "%s %s_encode(double value);\n", si->type, si->func);
            emit(o, "double %s_decode(%s value);\n", si->func, si->type);
            emit(o, "bool %s_is_in_range(%s value);\n", si->func, si->type);
        }
        emit(o, "\n/* Physical values (the DBC's unit in each name); E2E CRC and Counter are left to the E2E "
                "layer. */\n");
        emit(o, "typedef struct {\n");
        size_t nphys = 0;
        for (size_t i = 0; i < m->signal_count; i++) {
            const sig_info_t *si = &mi->sigs[i];
            if (si->phys_kind == PHYS_SKIP)
                continue;
            emit(o, "    %s %s;\n", si->phys_type, si->phys_field);
            nphys++;
        }
        if (nphys == 0)
            emit(o, "    uint8_t dummy; /* no signals */\n");
        emit(o, "} %s_phys_t;\n", mi->func);
        emit(o,
             "/* Raw -> physical. A value outside the DBC's [min|max] becomes NaN (or -1 for an integer);\n"
             " * signals of another multiplex group NaN / -1 too. Return: how many were outside. */\n");
        emit(o, "int %s_to_phys(const %s_t *raw, %s_phys_t *phys);\n", mi->func, mi->func, mi->func);
        emit(o,
             "/* Physical -> raw, each value clamped into the DBC's [min|max] first (NaN -> min); the E2E\n"
             " * fields are left 0. */\n");
        emit(o, "void %s_from_phys(const %s_phys_t *phys, %s_t *raw);\n\n", mi->func, mi->func, mi->func);
    }
    emit(o, "/* ---------------------------------------------------------------------------\n");
    emit(o, " * Tables: one entry per message, in DBC order, and one per signal. The generic\n"
            " * pack/unpack take a pointer to the message's struct (struct_size bytes).\n */\n");
    emit(
        o,
        "typedef struct {\n"
        "    uint32_t frame_id;\n"
        "    bool is_extended;\n"
        "    uint8_t length;\n"
        "    uint32_t cycle_time_ms;\n"
        "    bool e2e;\n"
        "    uint16_t e2e_data_id;\n"
        "    uint8_t e2e_max_delta_counter;\n"
        "    uint8_t e2e_timeout_cycles;\n"
        "    const char *name;\n"
        "    const char *sender;\n"
        "    size_t struct_size;\n"
        "    int (*pack)(uint8_t *dst_p, const void *src_p, size_t size);\n"
        "    int (*unpack)(void *dst_p, const uint8_t *src_p, size_t size);\n"
        "    /* the 8-byte form, as the typed _pack8() and _unpack8(): the nodes' receive and send paths */\n"
        "    int (*pack8)(uint8_t dst_p[static 8], const void *src_p);\n"
        "    int (*unpack8)(void *dst_p, const uint8_t src_p[static 8]);\n"
        "    size_t first_signal; /* index into %s_sig_table */\n"
        "    size_t signal_count;\n"
        "    size_t phys_size; /* sizeof the message's _phys_t */\n"
        "    int (*to_phys)(const void *raw, void *phys);\n"
        "    void (*from_phys)(const void *phys, void *raw);\n"
        "    uint8_t e2e_max_errors;    /* E2EMaxErrors: failed frames tolerated per window */\n"
        "    uint8_t e2e_window_cycles; /* E2EWindowCycles: that window, in frames */\n"
        "} %s_msg_info_t;\n\n",
        p, p);
    emit(o,
         "typedef struct {\n"
         "    size_t msg_index; /* into %s_msg_table */\n"
         "    const char *name;\n"
         "    size_t field_offset; /* offsetof() in the message struct */\n"
         "    uint8_t field_size;  /* 1, 2, 4, 8 bytes */\n"
         "    bool is_signed;\n"
         "    uint16_t start_bit;\n"
         "    uint16_t length;\n"
         "    bool is_intel;\n"
         "    double factor;\n"
         "    double offset;\n"
         "    double minimum;\n"
         "    double maximum;\n"
         "    const char *unit;\n"
         "    int mux;            /* 0 plain, 1 multiplexor, 2 multiplexed */\n"
         "    uint32_t mux_value; /* when mux == 2 */\n"
         "    /* The signal's functions on a raw value held in 64 bits (signed ones sign-extended). */\n"
         "    uint64_t (*encode)(double value);\n"
         "    double (*decode)(uint64_t raw);\n"
         "    bool (*is_in_range)(uint64_t raw);\n"
         "} %s_sig_info_t;\n\n",
         p, p);
    emit(o, "extern const %s_msg_info_t %s_msg_table[];\nextern const size_t %s_msg_count;\n", p, p, p);
    emit(o, "extern const %s_sig_info_t %s_sig_table[];\nextern const size_t %s_sig_count;\n\n", p, p, p);
    emit(o, "/* The table entry of a frame id, or NULL. */\n");
    emit(o, "const %s_msg_info_t *%s_msg_find(uint32_t frame_id, bool is_extended);\n\n", p, p);
    emit_rx_lists_decl(g, o);
    emit(o, "#endif /* %s_MSGS_H */\n", P);
}

static void emit_pack_signal(out_t *o, const sig_info_t *si, const char *indent)
{
    const dbc_signal_t *s = si->sig;
    chunk_t ch[DBC_MAX_DLC];
    size_t n = chunks_of(s, ch);
    emit(o, "%su = (uint64_t)src_p->%s;\n", indent, si->field);
    for (size_t c = 0; c < n; c++) {
        if (ch[c].shift > 0)
            emit(o, "%sdst_p[%u] |= (uint8_t)((u << %d) & 0x%02xu);\n", indent, ch[c].byte, ch[c].shift,
                 ch[c].mask);
        else if (ch[c].shift < 0)
            emit(o, "%sdst_p[%u] |= (uint8_t)((u >> %d) & 0x%02xu);\n", indent, ch[c].byte, -ch[c].shift,
                 ch[c].mask);
        else
            emit(o, "%sdst_p[%u] |= (uint8_t)(u & 0x%02xu);\n", indent, ch[c].byte, ch[c].mask);
    }
}

static void emit_unpack_signal(out_t *o, const sig_info_t *si, const char *indent)
{
    const dbc_signal_t *s = si->sig;
    chunk_t ch[DBC_MAX_DLC];
    size_t n = chunks_of(s, ch);
    emit(o, "%su = 0;\n", indent);
    for (size_t c = 0; c < n; c++) {
        if (ch[c].shift > 0)
            emit(o, "%su |= ((uint64_t)src_p[%u] & 0x%02xu) >> %d;\n", indent, ch[c].byte, ch[c].mask,
                 ch[c].shift);
        else if (ch[c].shift < 0)
            emit(o, "%su |= ((uint64_t)src_p[%u] & 0x%02xu) << %d;\n", indent, ch[c].byte, ch[c].mask,
                 -ch[c].shift);
        else
            emit(o, "%su |= (uint64_t)src_p[%u] & 0x%02xu;\n", indent, ch[c].byte, ch[c].mask);
    }
    if (s->is_signed) {
        unsigned long long mask = s->length == 64 ? ~0ULL : (1ULL << s->length) - 1ULL;
        /* Two's complement: for u >= 2^(n-1) the value is u - 2^n = -(mask - u) - 1. */
        emit(o, "%sdst_p->%s = (u >> %u) ? (%s)(-(int64_t)(0x%llxull - u) - 1) : (%s)u;\n", indent, si->field,
             (unsigned)s->length - 1u, si->type, mask, si->type);
    } else {
        emit(o, "%sdst_p->%s = (%s)u;\n", indent, si->field, si->type);
    }
}

/*
 * The word form, for a message whose signals are all Intel (little-endian) within its DLC: the payload is
 * read once into a 64-bit word w (byte k at bits 8k..8k+7), each signal is one constant shift and mask of
 * it, and the packed word is stored once. The same bits as the byte form, without a read-modify-write per
 * byte: the plain shift-and-mask code a person would write (tools/bench_codec measures both).
 */
static bool word_form(const dbc_message_t *m)
{
    for (size_t i = 0; i < m->signal_count; i++) {
        const dbc_signal_t *s = &m->signals[i];

        if (s->byte_order != DBC_INTEL || (unsigned)s->start_bit + s->length > 8u * m->dlc)
            return false;
    }
    return m->dlc > 0;
}

static unsigned long long mask_of(const dbc_signal_t *s)
{
    return s->length == 64 ? ~0ULL : (1ULL << s->length) - 1ULL;
}

static void emit_pack_signal_word(out_t *o, const sig_info_t *si, const char *indent)
{
    const dbc_signal_t *s = si->sig;

    emit(o, "%sw |= ((uint64_t)src_p->%s & 0x%llxull) << %u;\n", indent, si->field, mask_of(s),
         (unsigned)s->start_bit);
}

/*
 * Unpack reads an unsigned signal that starts on a byte boundary past byte 0 straight from the frame: one
 * load of its 1, 2 or 4 bytes (within the DLC), masked, instead of a copy of the word, a shift and a mask.
 * Returns that load's width in bytes, or 0 when the signal is taken from the word. @dlc: the bytes unpack
 * may read (LENGTH, or 8 in the 8-byte form).
 */
static unsigned narrow_load_bytes(const dbc_signal_t *s, unsigned dlc)
{
    unsigned k = (unsigned)s->start_bit / 8u, n = s->length <= 8 ? 1u : s->length <= 16 ? 2u : 4u;

    if (s->is_signed || s->start_bit % 8u != 0 || k == 0 || s->length > 32 || k + n > dlc)
        return 0;
    return n;
}

/* Whether unpack (reading @width bytes) takes any signal of @m from the word (else it loads none). */
static bool unpack_uses_word(const dbc_message_t *m, unsigned width)
{
    for (size_t i = 0; i < m->signal_count; i++)
        if (narrow_load_bytes(&m->signals[i], width) == 0)
            return true;
    return false;
}

static void emit_unpack_signal_word(out_t *o, const sig_info_t *si, unsigned dlc, const char *indent)
{
    const dbc_signal_t *s = si->sig;
    unsigned n = narrow_load_bytes(s, dlc);

    if (n > 0)
        emit(o, "%sdst_p->%s = (%s)(load_le(src_p + %u, %uu) & 0x%llxull);\n", indent, si->field, si->type,
             (unsigned)s->start_bit / 8u, n, mask_of(s));
    else if (s->is_signed && s->length < 64)
        /* The signal's top bit to bit 63, then an arithmetic shift down: sign-extended in two operations
         * (the generated file's static assertions pin the two implementation-defined steps). */
        emit(o, "%sdst_p->%s = (%s)((int64_t)(w << %u) >> %u);\n", indent, si->field, si->type,
             64u - (unsigned)s->start_bit - s->length, 64u - s->length);
    else
        emit(o, "%sdst_p->%s = (%s)((w >> %u) & 0x%llxull);\n", indent, si->field, si->type,
             (unsigned)s->start_bit, mask_of(s));
}

/* w = bytes 0..dlc-1 of src_p, little-endian. */
static void emit_word_load(out_t *o, unsigned dlc)
{
    emit(o, "    w = load_le(src_p, %uu);\n", dlc);
}

/* bytes 0..dlc-1 of dst_p = w, little-endian. */
static void emit_word_store(out_t *o, unsigned dlc)
{
    emit(o, "    store_le(dst_p, %uu, w);\n", dlc);
}

/* Emits the statements for the signals of one group: plain (group -1) or m<value>. */
static void emit_group(out_t *o, const msg_info_t *mi, bool pack, bool muxed, uint32_t value, unsigned width,
                       const char *indent)
{
    for (size_t i = 0; i < mi->msg->signal_count; i++) {
        const dbc_signal_t *s = mi->sigs[i].sig;
        bool in =
            muxed ? (s->mux == DBC_MUX_MULTIPLEXED && s->mux_value == value) : s->mux != DBC_MUX_MULTIPLEXED;
        if (!in)
            continue;
        if (word_form(mi->msg)) {
            if (pack)
                emit_pack_signal_word(o, &mi->sigs[i], indent);
            else
                emit_unpack_signal_word(o, &mi->sigs[i], width, indent);
        } else if (pack)
            emit_pack_signal(o, &mi->sigs[i], indent);
        else
            emit_unpack_signal(o, &mi->sigs[i], indent);
    }
}

/* The distinct multiplexor values of a message, sorted. Returns the count. */
static size_t mux_values(const dbc_message_t *m, uint32_t *vals)
{
    size_t n = 0;
    for (size_t i = 0; i < m->signal_count; i++) {
        if (m->signals[i].mux != DBC_MUX_MULTIPLEXED)
            continue;
        uint32_t v = m->signals[i].mux_value;
        size_t j = 0;
        while (j < n && vals[j] < v)
            j++;
        if (j < n && vals[j] == v)
            continue;
        memmove(&vals[j + 1], &vals[j], (n - j) * sizeof(*vals));
        vals[j] = v;
        n++;
    }
    return n;
}

/* The argument check of the byte form: every pointer and the size before anything is read or written. */
static void emit_size_check(out_t *o, unsigned dlc)
{
    if (dlc > 0)
        emit(o, "    if (dst_p == NULL || src_p == NULL || size < %uu)\n        return -EINVAL;\n", dlc);
    else
        emit(o, "    (void)size;\n    if (dst_p == NULL || src_p == NULL)\n        return -EINVAL;\n");
}

/*
 * The word form's checks, in two steps: first (@first) the source and the size, before anything is read;
 * then the destination, before the first write. The same checks and -EINVAL as the byte form's, nothing
 * written before they pass. Apart, each pointer test is one compare and branch: side by side, gcc turns
 * the two into flag arithmetic that costs more than the branch it saves (docs/BENCH.md, "The codec
 * against shift-and-mask").
 */
static void emit_word_check(out_t *o, bool first, unsigned dlc)
{
    if (first)
        emit(o, "    if (CODEC_UNLIKELY(src_p == NULL || size < %uu))\n        return -EINVAL;\n", dlc);
    else
        emit(o, "    if (CODEC_UNLIKELY(dst_p == NULL))\n        return -EINVAL;\n");
}

/* Unpack's zeroing of the multiplexed fields outside group @value (all of them when @all): what a memset
 * of the whole struct gave, without storing twice the fields unpack writes anyway. */
static void emit_zero_groups(out_t *o, const msg_info_t *mi, bool all, uint32_t value, const char *indent)
{
    for (size_t i = 0; i < mi->msg->signal_count; i++) {
        const dbc_signal_t *s = mi->sigs[i].sig;

        if (s->mux == DBC_MUX_MULTIPLEXED && (all || s->mux_value != value))
            emit(o, "%sdst_p->%s = 0;\n", indent, mi->sigs[i].field);
    }
}

/*
 * The 8-byte form (@whole, named @local_pack8_body/@local_unpack8_body) works on the whole payload buffer of
 * a classical CAN frame: it loads and stores all 8 bytes, has no size argument and no pointer checks (its
 * callers pass a frame's data[8]), and leaves the frame-length check to the receive path, which knows the
 * length before it decodes. Pack zeroes the bytes past LENGTH. A message without the word form wraps the
 * checked body.
 */
/* The body of pack, named @local_pack_body (@local_pack8_body); the typed and the table's function both
 * inline it. */
static void emit_pack_body(out_t *o, const msg_info_t *mi, const char *local, const uint32_t *vals, size_t nv,
                           const sig_info_t *mux, bool whole)
{
    const dbc_message_t *m = mi->msg;
    bool has_sigs = m->signal_count > 0, word = has_sigs && word_form(m), muxed = mux != NULL && nv > 0;

    if (whole) {
        emit(o, "CODEC_BODY int %s_pack8_body(uint8_t *dst_p, const %s_t *src_p)\n{\n", local, mi->func);
        if (!word) {
            emit(o, "    int n = %s_pack_body(dst_p, src_p, 8u);\n\n", local);
            if (m->dlc < 8)
                emit(o, "    if (n >= 0)\n        memset(dst_p + %u, 0, %uu);\n", (unsigned)m->dlc,
                     8u - (unsigned)m->dlc);
            emit(o, "    return n;\n}\n\n");
            return;
        }
    } else {
        emit(o, "CODEC_BODY int %s_pack_body(uint8_t *dst_p, const %s_t *src_p, size_t size)\n{\n", local,
             mi->func);
    }
    if (word)
        emit(o, "    uint64_t w = 0;\n\n");
    else if (has_sigs)
        emit(o, "    uint64_t u;\n\n");
    if (word && !whole)
        emit_word_check(o, true, m->dlc);
    else if (!word)
        emit_size_check(o, m->dlc);
    /* The byte form writes dst_p as it goes, so it checks the multiplexor first; the word form stores
     * once at the end, and its one switch both checks and packs. */
    if (muxed && !word) {
        emit(o, "    switch (src_p->%s) {\n", mux->field);
        for (size_t v = 0; v < nv; v++)
            emit(o, "    case %u:\n", (unsigned)vals[v]);
        emit(o, "        break;\n    default:\n        return -EINVAL;\n    }\n");
    }
    if (!word)
        emit(o, "    memset(dst_p, 0, %uu);\n", (unsigned)m->dlc);
    emit_group(o, mi, true, false, 0, m->dlc, "    ");
    if (muxed) {
        emit(o, "    switch (src_p->%s) {\n", mux->field);
        for (size_t v = 0; v < nv; v++) {
            emit(o, "    case %u:\n", (unsigned)vals[v]);
            emit_group(o, mi, true, true, vals[v], m->dlc, "        ");
            emit(o, "        break;\n");
        }
        emit(o, "    default:\n        %s\n    }\n", word ? "return -EINVAL;" : "break;");
    }
    if (word && !whole)
        emit_word_check(o, false, m->dlc);
    if (word)
        emit_word_store(o, whole ? 8u : m->dlc);
    emit(o, "    return %u;\n}\n\n", (unsigned)m->dlc);
}

/* The body of unpack, named @local_unpack_body (@local_unpack8_body). Every field is written once: the
 * frame's signals, 0 for the other multiplex groups' fields (no memset of the struct first). */
static void emit_unpack_body(out_t *o, const msg_info_t *mi, const char *local, const uint32_t *vals,
                             size_t nv, const sig_info_t *mux, bool whole)
{
    const dbc_message_t *m = mi->msg;
    bool has_sigs = m->signal_count > 0, word = has_sigs && word_form(m), muxed = mux != NULL && nv > 0;
    unsigned width = whole ? 8u : m->dlc; /* the bytes unpack may read */

    if (whole) {
        emit(o, "CODEC_BODY int %s_unpack8_body(%s_t *dst_p, const uint8_t *src_p)\n{\n", local, mi->func);
        if (!word) {
            emit(o, "    return %s_unpack_body(dst_p, src_p, 8u);\n}\n\n", local);
            return;
        }
    } else {
        emit(o, "CODEC_BODY int %s_unpack_body(%s_t *dst_p, const uint8_t *src_p, size_t size)\n{\n", local,
             mi->func);
    }
    bool uses_word = word && unpack_uses_word(m, width);

    if (uses_word)
        emit(o, "    uint64_t w;\n\n");
    else if (has_sigs && !word)
        emit(o, "    uint64_t u;\n\n");
    if (word) {
        if (!whole)
            emit_word_check(o, true, m->dlc);
        if (uses_word)
            emit_word_load(o, width);
        if (!whole)
            emit_word_check(o, false, m->dlc);
    } else {
        emit_size_check(o, m->dlc);
    }
    if (!has_sigs)
        emit(o, "    memset(dst_p, 0, sizeof(*dst_p));\n");
    emit_group(o, mi, false, false, 0, width, "    ");
    if (muxed) {
        emit(o, "    switch (dst_p->%s) {\n", mux->field);
        for (size_t v = 0; v < nv; v++) {
            emit(o, "    case %u:\n", (unsigned)vals[v]);
            emit_group(o, mi, false, true, vals[v], width, "        ");
            emit_zero_groups(o, mi, false, vals[v], "        ");
            emit(o, "        break;\n");
        }
        emit(o, "    default:\n");
        emit_zero_groups(o, mi, true, 0, "        ");
        emit(o, "        return -EINVAL;\n    }\n");
    }
    emit(o, "    return 0;\n}\n\n");
}

static void emit_codec(gen_t *g, out_t *o, const msg_info_t *mi)
{
    const dbc_message_t *m = mi->msg;
    uint32_t *vals = calloc(m->signal_count + 1, sizeof(*vals));
    size_t nv = vals != NULL ? mux_values(m, vals) : 0;
    if (vals == NULL)
        o->failed = 1;
    const sig_info_t *mux = NULL;
    for (size_t i = 0; i < m->signal_count; i++)
        if (mi->sigs[i].sig == m->multiplexor)
            mux = &mi->sigs[i];
    const char *local = mi->func + strlen(g->pfx.snake) + 1;

    emit(o, "/* %s */\n\n", m->name);
    for (int whole = 0; whole <= 1; whole++) {
        emit_pack_body(o, mi, local, vals, nv, mux, whole);
        emit_unpack_body(o, mi, local, vals, nv, mux, whole);
    }
    emit(o,
         "int %s_pack(uint8_t *dst_p, const %s_t *src_p, size_t size)\n{\n"
         "    return %s_pack_body(dst_p, src_p, size);\n}\n\n",
         mi->func, mi->func, local);
    emit(o,
         "int %s_unpack(%s_t *dst_p, const uint8_t *src_p, size_t size)\n{\n"
         "    return %s_unpack_body(dst_p, src_p, size);\n}\n\n",
         mi->func, mi->func, local);

    emit(o,
         "int %s_pack8(uint8_t dst_p[static 8], const %s_t *src_p)\n{\n"
         "    return %s_pack8_body(dst_p, src_p);\n}\n\n",
         mi->func, mi->func, local);
    emit(o,
         "int %s_unpack8(%s_t *dst_p, const uint8_t src_p[static 8])\n{\n"
         "    return %s_unpack8_body(dst_p, src_p);\n}\n\n",
         mi->func, mi->func, local);
    emit(o,
         "void %s_init(%s_t *msg_p)\n{\n    if (msg_p != NULL)\n        memset(msg_p, 0, "
         "sizeof(*msg_p));\n}\n\n",
         mi->func, mi->func);

    emit(o,
         "CODEC_TABLE_FN int %s_pack_any(uint8_t *dst_p, const void *src_p, size_t size)\n{\n"
         "    return %s_pack_body(dst_p, src_p, size);\n}\n\n",
         local, local);
    emit(o,
         "CODEC_TABLE_FN int %s_unpack_any(void *dst_p, const uint8_t *src_p, size_t size)\n{\n"
         "    return %s_unpack_body(dst_p, src_p, size);\n}\n\n",
         local, local);
    emit(o,
         "CODEC_TABLE_FN int %s_pack8_any(uint8_t dst_p[static 8], const void *src_p)\n{\n"
         "    return %s_pack8_body(dst_p, src_p);\n}\n\n",
         local, local);
    emit(o,
         "CODEC_TABLE_FN int %s_unpack8_any(void *dst_p, const uint8_t src_p[static 8])\n{\n"
         "    return %s_unpack8_body(dst_p, src_p);\n}\n\n",
         local, local);

    for (size_t i = 0; i < m->signal_count; i++) {
        const sig_info_t *si = &mi->sigs[i];
        const dbc_signal_t *s = si->sig;
        char f[64], off[64];
        fmt_double(s->factor, f, sizeof(f));
        fmt_double(s->offset, off, sizeof(off));
        unsigned n = s->length;
        long double rmin = s->is_signed ? -ldexpl(1.0L, (int)n - 1) : 0.0L;
        long double rmax = s->is_signed ? ldexpl(1.0L, (int)n - 1) - 1.0L : ldexpl(1.0L, (int)n) - 1.0L;

        /* encode */
        emit(o, "%s %s_encode(double value)\n{\n", si->type, si->func);
        if (s->offset != 0.0)
            emit(o, "    double raw = ecbs_round((value - %s) / %s);\n\n", off, f);
        else if (s->factor != 1.0)
            emit(o, "    double raw = ecbs_round(value / %s);\n\n", f);
        else
            emit(o, "    double raw = ecbs_round(value);\n\n");
        emit(o, "    if (isnan(raw))\n        return 0;\n");
        emit(o, "    if (raw < %.1Lf)\n        return (%s)", rmin, si->type);
        emit_int_literal(o, s, rmin);
        emit(o, ";\n");
        /* rmax + 1 is exactly representable; compare >= it to avoid rounding at 2^64. */
        emit(o, "    if (raw >= %.1Lf)\n        return (%s)", rmax + 1.0L, si->type);
        emit_int_literal(o, s, rmax);
        emit(o, ";\n");
        emit(o, "    return (%s)raw;\n}\n\n", si->type);

        /* decode */
        emit(o, "double %s_decode(%s value)\n{\n", si->func, si->type);
        if (s->factor == 1.0 && s->offset == 0.0)
            emit(o, "    return (double)value;\n}\n\n");
        else if (s->offset == 0.0)
            emit(o, "    return (double)value * %s;\n}\n\n", f);
        else if (s->factor == 1.0)
            emit(o, "    return (double)value + %s;\n}\n\n", off);
        else
            emit(o, "    return (double)value * %s + %s;\n}\n\n", f, off);

        /* is_in_range */
        long double lo, hi;
        bool have_lo, have_hi;
        raw_bounds(s, &lo, &hi, &have_lo, &have_hi);
        emit(o, "bool %s_is_in_range(%s value)\n{\n", si->func, si->type);
        if (lo > hi) {
            emit(o, "    (void)value;\n    return false; /* the physical range holds no raw value */\n}\n\n");
        } else if (!have_lo && !have_hi) {
            emit(o, "    (void)value;\n    return true;\n}\n\n");
        } else {
            emit(o, "    return ");
            if (have_lo) {
                emit(o, "value >= ");
                emit_int_literal(o, s, lo);
            }
            if (have_lo && have_hi)
                emit(o, " && ");
            if (have_hi) {
                emit(o, "value <= ");
                emit_int_literal(o, s, hi);
            }
            emit(o, ";\n}\n\n");
        }
        const char *sig_local = si->func + strlen(g->pfx.snake) + 1;
        emit(o,
             "static uint64_t %s_encode_any(double value)\n{\n    return (uint64_t)%s_encode(value);\n}\n\n",
             sig_local, si->func);
        emit(o, "static double %s_decode_any(uint64_t raw)\n{\n    return %s_decode((%s)raw);\n}\n\n",
             sig_local, si->func, si->type);
        emit(o, "static bool %s_is_in_range_any(uint64_t raw)\n{\n    return %s_is_in_range((%s)raw);\n}\n\n",
             sig_local, si->func, si->type);
    }
    free(vals);
}

/* The physical view of one message: X_to_phys() and X_from_phys() (declared in emit_header()). */
static void emit_phys(gen_t *g, out_t *o, const msg_info_t *mi)
{
    const char *local = mi->func + strlen(g->pfx.snake) + 1;
    const dbc_message_t *m = mi->msg;
    const sig_info_t *mux = NULL;

    for (size_t i = 0; i < m->signal_count; i++)
        if (mi->sigs[i].sig == m->multiplexor)
            mux = &mi->sigs[i];
    emit(o,
         "int %s_to_phys(const %s_t *raw, %s_phys_t *phys)\n{\n    int outside = 0;\n\n    (void)raw;\n    "
         "(void)phys;\n",
         mi->func, mi->func, mi->func);
    for (size_t i = 0; i < m->signal_count; i++) {
        const sig_info_t *si = &mi->sigs[i];
        const dbc_signal_t *s = si->sig;
        const char *invalid = si->phys_kind == PHYS_REAL ? "NAN" : "-1";
        if (si->phys_kind == PHYS_SKIP)
            continue;
        emit(o, "    if (");
        if (s->mux == DBC_MUX_MULTIPLEXED && mux != NULL)
            emit(o, "raw->%s != %uu) {\n        phys->%s = %s;\n    } else if (", mux->field,
                 (unsigned)s->mux_value, si->phys_field, invalid);
        emit(o, "%s_is_in_range(raw->%s)) {\n", si->func, si->field);
        if (si->phys_kind == PHYS_REAL)
            emit(o, "        phys->%s = %s_decode(raw->%s);\n", si->phys_field, si->func, si->field);
        else
            emit(o, "        phys->%s = (%s)raw->%s;\n", si->phys_field, si->phys_type, si->field);
        emit(o, "    } else {\n        phys->%s = %s;\n        outside++;\n    }\n", si->phys_field, invalid);
    }
    emit(o, "    return outside;\n}\n\n");

    emit(o, "void %s_from_phys(const %s_phys_t *phys, %s_t *raw)\n{\n    double v;\n\n", mi->func, mi->func,
         mi->func);
    emit(o, "    (void)phys;\n    %s_init(raw);\n", mi->func);
    for (size_t i = 0; i < m->signal_count; i++) {
        const sig_info_t *si = &mi->sigs[i];
        const dbc_signal_t *s = si->sig;
        char mn[64], mx[64];
        if (si->phys_kind == PHYS_SKIP)
            continue;
        fmt_double(s->minimum, mn, sizeof(mn));
        fmt_double(s->maximum, mx, sizeof(mx));
        emit(o, "    v = (double)phys->%s;\n", si->phys_field);
        if (!(s->minimum == 0.0 && s->maximum == 0.0))
            emit(o, "    v = !(v >= %s) ? %s : (v > %s ? %s : v);\n", mn, mn, mx, mx);
        emit(o, "    raw->%s = %s_encode(v);\n", si->field, si->func);
    }
    emit(o, "    (void)v;\n}\n\n");
    emit(
        o,
        "static int %s_to_phys_any(const void *raw, void *phys)\n{\n    return %s_to_phys(raw, phys);\n}\n\n",
        local, mi->func);
    emit(o,
         "static void %s_from_phys_any(const void *phys, void *raw)\n{\n    %s_from_phys(phys, raw);\n}\n\n",
         local, mi->func);
}

static void emit_c_string(out_t *o, const char *s)
{
    emit(o, "\"");
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            emit(o, "\\%c", *s);
        else if ((unsigned char)*s < 0x20 || (unsigned char)*s >= 0x7f)
            emit(o, "\\%03o", (unsigned char)*s);
        else
            emit(o, "%c", *s);
    }
    emit(o, "\"");
}

static void emit_source(gen_t *g, out_t *o)
{
    const char *p = g->pfx.snake;
    emit(o, "/* %s_msgs.c - generated by dbc2c from %s. Do not edit: change the DBC. */\n", p,
         g->source_name);
    /* exact_math.h (common/): libm's round without libm, so that a node using nothing else from libm
     * does not map it. */
    emit(o, "#include \"%s_msgs.h\"\n\n#include <errno.h>\n#include <math.h>\n#include <string.h>\n\n", p);
    emit(o, "#include \"exact_math.h\"\n\n");
    emit(o,
         "/* gcc and clang: a failed argument check is the rare path, and each message's codec body is\n"
         " * inlined into both its typed function and the table's generic one, so a call through the table\n"
         " * is one call, not a call and then a jump on to the typed function. (gcc would fold the two\n"
         " * equal bodies back into one and a jump to it, hence no_icf on the table's.) */\n"
         "#if defined(__GNUC__)\n#define CODEC_UNLIKELY(x) __builtin_expect(!!(x), 0)\n"
         "#define CODEC_BODY static inline __attribute__((always_inline))\n#else\n"
         "#define CODEC_UNLIKELY(x) (x)\n#define CODEC_BODY static inline\n#endif\n"
         "#if defined(__has_attribute)\n#if __has_attribute(no_icf)\n"
         "#define CODEC_TABLE_FN static __attribute__((no_icf))\n#endif\n#endif\n"
         "#ifndef CODEC_TABLE_FN\n#define CODEC_TABLE_FN static\n#endif\n\n");
    emit(
        o,
        "/* The word form sign-extends a signed signal by shifting its top bit to bit 63 and back with an\n"
        " * arithmetic shift. Converting such a uint64_t to int64_t and shifting a negative value right\n"
        " * are implementation-defined in C11 (two's complement and arithmetic in gcc and clang); a\n"
        " * compiler that did otherwise stops here. */\n"
        "_Static_assert((int64_t)UINT64_C(0x8000000000000000) == INT64_MIN, \"uint64_t to int64_t wraps\");\n"
        "_Static_assert((INT64_C(-8) >> 2) == -2, \"the right shift of a negative value is "
        "arithmetic\");\n\n");
    /* The word form's load and store (word_form()): whole words on a little-endian target; left to
     * itself the compiler reads a word built from bytes back byte by byte. */
    emit(
        o,
        "/* The first n (1..8) bytes of a payload as a little-endian word, and back. n is a constant at\n"
        " * every call. On a little-endian target 8, 4, 2 and 1 bytes are one load or store; 5 to 7 are two\n"
        " * 4-byte ones that overlap, 3 two 2-byte ones (the bytes in both are read twice, or written twice\n"
        " * with the same value): never a byte outside the n, and no narrow store a wide load must wait for. "
        "*/\n"
        "static inline uint64_t load_le(const uint8_t *p, size_t n)\n{\n"
        "#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__\n"
        "    uint64_t w;\n    uint32_t a, b;\n    uint16_t c, d;\n\n"
        "    switch (n) {\n"
        "    case 8:\n        memcpy(&w, p, 8);\n        return w;\n"
        "    case 5:\n    case 6:\n    case 7:\n        memcpy(&a, p, 4);\n        memcpy(&b, p + n - 4, "
        "4);\n"
        "        return a | (uint64_t)b << (8u * (n - 4));\n"
        "    case 4:\n        memcpy(&a, p, 4);\n        return a;\n"
        "    case 3:\n        memcpy(&c, p, 2);\n        memcpy(&d, p + 1, 2);\n"
        "        return c | (uint64_t)d << 8;\n"
        "    case 2:\n        memcpy(&c, p, 2);\n        return c;\n"
        "    case 1:\n        return p[0];\n"
        "    default:\n        return 0; /* n is 1..8 */\n    }\n"
        "#else\n    uint64_t w = 0;\n\n    for (size_t b = n; b-- > 0;)\n        w = w << 8 | p[b];\n"
        "    return w;\n#endif\n}\n\n"
        "static inline void store_le(uint8_t *p, size_t n, uint64_t w)\n{\n"
        "#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__\n"
        "    uint32_t a = (uint32_t)w, b;\n    uint16_t c = (uint16_t)w, d;\n\n"
        "    switch (n) {\n"
        "    case 8:\n        memcpy(p, &w, 8);\n        break;\n"
        "    case 5:\n    case 6:\n    case 7:\n        b = (uint32_t)(w >> (8u * (n - 4)));\n"
        "        memcpy(p, &a, 4);\n        memcpy(p + n - 4, &b, 4);\n        break;\n"
        "    case 4:\n        memcpy(p, &a, 4);\n        break;\n"
        "    case 3:\n        d = (uint16_t)(w >> 8);\n        memcpy(p, &c, 2);\n        memcpy(p + 1, &d, "
        "2);\n"
        "        break;\n"
        "    case 2:\n        memcpy(p, &c, 2);\n        break;\n"
        "    case 1:\n        p[0] = (uint8_t)w;\n        break;\n"
        "    default:\n        break; /* n is 1..8 */\n    }\n"
        "#else\n    for (size_t b = 0; b < n; b++, w >>= 8)\n        p[b] = (uint8_t)w;\n#endif\n}\n\n");
    for (size_t k = 0; k < g->count; k++) {
        emit_codec(g, o, &g->msgs[k]);
        emit_phys(g, o, &g->msgs[k]);
    }

    size_t sig_index = 0;
    emit(o, "const %s_msg_info_t %s_msg_table[] = {\n", p, p);
    for (size_t k = 0; k < g->count; k++) {
        const msg_info_t *mi = &g->msgs[k];
        const dbc_message_t *m = mi->msg;
        const char *local = mi->func + strlen(g->pfx.snake) + 1;
        emit(o, "    { 0x%03Xu, %s, %uu, %uu, %s, 0x%04Xu, %uu, %uu, ", (unsigned)m->id,
             m->extended ? "true" : "false", (unsigned)m->dlc, (unsigned)m->cycle_time_ms,
             m->e2e ? "true" : "false", m->e2e ? (unsigned)m->e2e_data_id : 0u,
             m->e2e ? (unsigned)m->e2e_max_delta : 0u, m->e2e ? (unsigned)m->e2e_timeout_cycles : 0u);
        emit_c_string(o, m->name);
        emit(o, ", ");
        emit_c_string(o, m->sender);
        emit(o,
             ",\n      sizeof(%s_t), %s_pack_any, %s_unpack_any, %s_pack8_any, %s_unpack8_any, %zuu, %zuu,\n"
             "      sizeof(%s_phys_t), %s_to_phys_any, %s_from_phys_any, %uu, %uu },\n",
             mi->func, local, local, local, local, sig_index, m->signal_count, mi->func, local, local,
             m->e2e ? (unsigned)m->e2e_max_errors : 0u, m->e2e ? (unsigned)m->e2e_window_cycles : 0u);
        sig_index += m->signal_count;
    }
    emit(o, "};\n\nconst size_t %s_msg_count = %zuu;\n\n", p, g->count);

    emit(o, "const %s_sig_info_t %s_sig_table[] = {\n", p, p);
    for (size_t k = 0; k < g->count; k++) {
        const msg_info_t *mi = &g->msgs[k];
        for (size_t i = 0; i < mi->msg->signal_count; i++) {
            const sig_info_t *si = &mi->sigs[i];
            const dbc_signal_t *s = si->sig;
            char f[64], off[64], mn[64], mx[64];
            fmt_double(s->factor, f, sizeof(f));
            fmt_double(s->offset, off, sizeof(off));
            fmt_double(s->minimum, mn, sizeof(mn));
            fmt_double(s->maximum, mx, sizeof(mx));
            emit(o, "    { %zuu, ", k);
            emit_c_string(o, s->name);
            emit(o, ", offsetof(%s_t, %s), %uu, %s, %uu, %uu, %s, %s, %s, %s, %s, ", mi->func, si->field,
                 type_bits(s) / 8u, s->is_signed ? "true" : "false", (unsigned)s->start_bit,
                 (unsigned)s->length, s->byte_order == DBC_INTEL ? "true" : "false", f, off, mn, mx);
            emit_c_string(o, s->unit);
            emit(o, ",\n      %d, %uu, %s_encode_any, %s_decode_any, %s_is_in_range_any },\n", (int)s->mux,
                 (unsigned)s->mux_value, si->func + strlen(p) + 1, si->func + strlen(p) + 1,
                 si->func + strlen(p) + 1);
        }
    }
    if (sig_index == 0)
        emit(
            o,
            "    { 0, \"\", 0, 0, false, 0, 0, false, 0.0, 0.0, 0.0, 0.0, \"\", 0, 0, NULL, NULL, NULL },\n");
    emit(o, "};\n\nconst size_t %s_sig_count = %zuu;\n\n", p, sig_index);

    emit(o, "const %s_msg_info_t *%s_msg_find(uint32_t frame_id, bool is_extended)\n{\n", p, p);
    emit(o, "    for (size_t i = 0; i < %s_msg_count; i++)\n", p);
    emit(o,
         "        if (%s_msg_table[i].frame_id == frame_id && %s_msg_table[i].is_extended == is_extended)\n",
         p, p);
    emit(o, "            return &%s_msg_table[i];\n    return NULL;\n}\n\n", p);
    emit_rx_lists_def(g, o);
}

/* ------------------------------------------------------------------------- */

static int gen_error(const dbc_t *dbc, int line, int column, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int gen_error(const dbc_t *dbc, int line, int column, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s:%d:%d: ", dbc->name, line, column);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 2;
}

/* Computes all C names and rejects collisions (two DBC names that map to one C name). */
static int prepare(gen_t *g)
{
    const dbc_t *dbc = g->dbc;
    g->msgs = calloc(dbc->message_count + 1, sizeof(*g->msgs));
    if (g->msgs == NULL)
        return 1;
    g->count = 0;
    for (size_t d = 0; d < dbc->message_count; d++) {
        const dbc_message_t *m = &dbc->messages[d];
        if (m->independent)
            continue; /* not a frame: nothing to generate */
        size_t k = g->count++;
        msg_info_t *mi = &g->msgs[k];
        mi->msg = m;
        if (to_cname(m->name, &mi->cname) != 0)
            return gen_error(dbc, m->line, m->column, "message name '%s' gives no C identifier", m->name);
        snprintf(mi->func, sizeof(mi->func), "%s_%s", g->pfx.snake, mi->cname.snake);
        snprintf(mi->macro, sizeof(mi->macro), "%s_%s", g->pfx.upper, mi->cname.upper);
        for (size_t j = 0; j < k; j++)
            if (strcmp(g->msgs[j].cname.snake, mi->cname.snake) == 0)
                return gen_error(dbc, m->line, m->column, "message '%s' and '%s' both become C name '%s'",
                                 m->name, g->msgs[j].msg->name, mi->cname.snake);
        mi->sigs = calloc(m->signal_count + 1, sizeof(*mi->sigs));
        if (mi->sigs == NULL)
            return 1;
        for (size_t i = 0; i < m->signal_count; i++) {
            sig_info_t *si = &mi->sigs[i];
            const dbc_signal_t *s = &m->signals[i];
            si->sig = s;
            if (to_cname(s->name, &si->cname) != 0)
                return gen_error(dbc, s->line, s->column, "signal name '%s' gives no C identifier", s->name);
            field_name(&si->cname, si->field, sizeof(si->field));
            type_name(s, si->type, sizeof(si->type));
            snprintf(si->func, sizeof(si->func), "%s_%s", mi->func, si->cname.snake);
            phys_classify(m, si, mi->func, mi->macro);
            for (size_t j = 0; j < i; j++)
                if (strcmp(mi->sigs[j].cname.snake, si->cname.snake) == 0)
                    return gen_error(dbc, s->line, s->column, "signals '%s' and '%s' both become C name '%s'",
                                     s->name, mi->sigs[j].sig->name, si->cname.snake);
            for (size_t v = 0; v < s->value_count; v++) {
                cname_t a, b;
                if (to_cname(s->values[v].name, &a) != 0)
                    continue;
                for (size_t w = 0; w < v; w++)
                    if (to_cname(s->values[w].name, &b) == 0 && strcmp(a.snake, b.snake) == 0)
                        return gen_error(dbc, s->line, s->column,
                                         "value names \"%s\" and \"%s\" of signal '%s' both become %s",
                                         s->values[v].name, s->values[w].name, s->name, a.upper);
            }
        }
    }
    return 0;
}

/* Writes to path via a temporary file and rename(), so a reader never sees half a file. */
static int write_file(gen_t *g, const char *path, void (*fn)(gen_t *, out_t *))
{
    size_t n = strlen(path) + 8;
    char *tmp = malloc(n);
    if (tmp == NULL)
        return -ENOMEM;
    snprintf(tmp, n, "%s.tmp", path);
    out_t o = { .f = fopen(tmp, "w"), .failed = 0 };
    if (o.f == NULL) {
        int e = errno;
        fprintf(stderr, "%s: cannot create %s: %s\n", prog, tmp, strerror(e));
        free(tmp);
        return -e;
    }
    fn(g, &o);
    if (fclose(o.f) != 0)
        o.failed = 1;
    if (o.failed || rename(tmp, path) != 0) {
        fprintf(stderr, "%s: cannot write %s: %s\n", prog, path, strerror(errno));
        remove(tmp);
        free(tmp);
        return -EIO;
    }
    free(tmp);
    return 0;
}

static void free_gen(gen_t *g)
{
    for (size_t k = 0; k < g->count && g->msgs != NULL; k++)
        free(g->msgs[k].sigs);
    free(g->msgs);
}

static void print_warning(void *ctx, const dbc_error_t *w)
{
    (void)ctx;
    fprintf(stderr, "%s:%d:%d: warning: %s\n", w->file, w->line, w->column, w->message);
}

int main(int argc, char **argv)
{
    const char *prefix = "ecbs", *outdir = NULL, *input = NULL;
    dbc_options_t opt = { .warn = print_warning };
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--strict") == 0) {
            opt.strict = true;
        } else if (strcmp(argv[i], "--prefix") == 0 && i + 1 < argc) {
            prefix = argv[++i];
        } else if (strncmp(argv[i], "--prefix=", 9) == 0) {
            prefix = argv[i] + 9;
        } else if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) {
            outdir = argv[++i];
        } else if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
            fprintf(stderr, "%s: unknown or incomplete option '%s'\n", prog, argv[i]);
            usage(stderr);
            return 2;
        } else if (input == NULL) {
            input = argv[i];
        } else {
            fprintf(stderr, "%s: more than one input file ('%s')\n", prog, argv[i]);
            return 2;
        }
    }
    if (input == NULL || outdir == NULL) {
        usage(stderr);
        return 2;
    }
    gen_t g = { 0 };
    if (to_cname(prefix, &g.pfx) != 0 || strcmp(g.pfx.snake, prefix) != 0) {
        fprintf(stderr, "%s: prefix '%s' must be a lower-case C identifier\n", prog, prefix);
        return 2;
    }
    dbc_t *dbc = NULL;
    if (dbc_cli_load(NULL, input, &opt, &dbc) != 0)
        return 2; /* the error as "file:line:col: message", the form tests/dbc/errors.txt holds */
    g.dbc = dbc;
    const char *slash = strrchr(input, '/');
    g.source_name = slash != NULL ? slash + 1 : input;
    int status = prepare(&g);
    if (status == 0) {
        size_t n = strlen(outdir) + strlen(prefix) + 16;
        char *path = malloc(n);
        if (path == NULL) {
            status = 1;
        } else {
            snprintf(path, n, "%s/%s_msgs.h", outdir, prefix);
            if (write_file(&g, path, emit_header) != 0)
                status = 1;
            snprintf(path, n, "%s/%s_msgs.c", outdir, prefix);
            if (status == 0 && write_file(&g, path, emit_source) != 0)
                status = 1;
            free(path);
        }
    }
    free_gen(&g);
    dbc_free(dbc);
    return status;
}
