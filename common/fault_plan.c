/*
 * fault_plan.c - [fault] entries parsed, and decided frame by frame. See fault_plan.h.
 */
#include "fault_plan.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ecbs_assert.h"
#include "ecbs_msgs.h"
#include "errmsg.h"
#include "exact_math.h"

#define FAULT_FILE_MAX (1u << 20) /* a scenario file is a few kB; refuse anything absurd */

static const char *const kind_names[FAULT_KIND_COUNT] = {
    [FAULT_DROP] = "drop",     [FAULT_DELAY] = "delay",     [FAULT_CORRUPT] = "corrupt",
    [FAULT_CRC] = "crc",       [FAULT_REPEAT] = "repeat",   [FAULT_REORDER] = "reorder",
    [FAULT_BABBLE] = "babble", [FAULT_SILENCE] = "silence", [FAULT_KILL] = "kill",
    [FAULT_STOP] = "stop",     [FAULT_RESTART] = "restart", [FAULT_LINK_DOWN] = "link_down",
};

static const char *const node_names[] = { "EBC", "GEN", "BMS", "PLANT", NULL };

const char *fault_kind_name(fault_kind_t k)
{
    return (unsigned)k < FAULT_KIND_COUNT ? kind_names[k] : "?";
}

bool fault_kind_is_bus(fault_kind_t k)
{
    return k <= FAULT_SILENCE;
}

/* ---- parsing ------------------------------------------------------------- */

typedef struct {
    const char *fname;
    int line;
    char *err;
    size_t errlen;
} where_t;

static int bad(const where_t *w, const char *key, const char *value, const char *must)
{
    errmsg(w->err, w->errlen, 0, "%s:%d: [fault] %s = %s: %s", w->fname, w->line, key, value, must);
    return -EINVAL;
}

static int parse_double(const char *s, double *out)
{
    char *end;

    errno = 0;
    *out = strtod(s, &end);
    return (end == s || *end != '\0' || errno != 0 || !isfinite(*out)) ? -EINVAL : 0;
}

static int parse_u64(const char *s, uint64_t *out)
{
    char *end;

    if (*s == '-' || *s == '\0')
        return -EINVAL;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 0);

    if (end == s || *end != '\0' || errno != 0)
        return -EINVAL;
    *out = v;
    return 0;
}

static int parse_node(const char *s, char out[FAULT_NAME_MAX])
{
    for (const char *const *n = node_names; *n != NULL; n++)
        if (strcmp(*n, s) == 0) {
            snprintf(out, FAULT_NAME_MAX, "%s", *n);
            return 0;
        }
    return -EINVAL;
}

/* "0x100, 0x110 272": separated by commas and/or blanks, each an 11-bit id. */
static int parse_ids(fault_entry_t *e, char *s)
{
    e->n_ids = 0;
    for (char *tok = strtok(s, ", \t"); tok != NULL; tok = strtok(NULL, ", \t")) {
        uint64_t v;

        if (parse_u64(tok, &v) != 0 || v > CAN_SFF_MASK || e->n_ids == FAULT_IDS_MAX)
            return -EINVAL;
        e->ids[e->n_ids++] = (uint32_t)v;
    }
    return e->n_ids > 0 ? 0 : -EINVAL;
}

static int seconds_to_us(const char *s, uint64_t *us)
{
    double v;

    if (parse_double(s, &v) != 0 || v < 0.0 || v > 1e6)
        return -EINVAL;
    *us = (uint64_t)ecbs_llround(v * 1e6);
    return 0;
}

static int set_key(fault_entry_t *e, const char *key, char *value, const where_t *w)
{
    char copy[256];

    snprintf(copy, sizeof(copy), "%s", value); /* for the message: parse_ids() cuts value up */
    if (strcmp(key, "what") == 0) {
        for (int k = 0; k < FAULT_KIND_COUNT; k++)
            if (strcmp(kind_names[k], value) == 0) {
                e->what = (fault_kind_t)k;
                return 0;
            }
        return bad(w, key, copy,
                   "must be drop, delay, corrupt, crc, repeat, reorder, babble, silence, kill, stop, restart "
                   "or link_down");
    }
    if (strcmp(key, "ids") == 0)
        return parse_ids(e, value) == 0 ? 0 : bad(w, key, copy, "must be 1..16 message ids 0..0x7FF");
    if (strcmp(key, "from") == 0 || strcmp(key, "to") == 0 || strcmp(key, "node") == 0) {
        char *dst = key[0] == 'f' ? e->from : key[0] == 't' ? e->to : e->node;

        return parse_node(value, dst) == 0 ? 0 : bad(w, key, copy, "must be EBC, GEN, BMS or PLANT");
    }
    if (strcmp(key, "at_s") == 0)
        return seconds_to_us(value, &e->at_us) == 0 ? 0 : bad(w, key, copy, "must be seconds 0..1e6");
    if (strcmp(key, "for_s") == 0)
        return seconds_to_us(value, &e->for_us) == 0 ? 0 : bad(w, key, copy, "must be seconds 0..1e6");
    if (strcmp(key, "rate") == 0)
        return (parse_double(value, &e->rate) == 0 && e->rate >= 0.0 && e->rate <= 1.0)
                   ? 0
                   : bad(w, key, copy, "must be a probability 0..1");
    if (strcmp(key, "seed") == 0)
        return parse_u64(value, &e->seed) == 0 ? 0 : bad(w, key, copy, "must be an unsigned integer");
    if (strcmp(key, "delay_ms") == 0) {
        uint64_t v;

        if (parse_u64(value, &v) != 0 || v < 1 || v > 10000)
            return bad(w, key, copy, "must be 1..10000 ms");
        e->delay_ms = (uint32_t)v;
        return 0;
    }
    errmsg(w->err, w->errlen, 0,
           "%s:%d: [fault] %s: unknown key (what, ids, from, to, node, at_s, for_s, rate, seed, delay_ms)",
           w->fname, w->line, key);
    return -EINVAL;
}

/* An entry is complete: the keys its kind needs are there. */
static int check_entry(const fault_entry_t *e, bool has_what, const where_t *w)
{
    const char *why = NULL;

    if (!has_what)
        why = "no 'what ='";
    else if ((e->what == FAULT_SILENCE || e->what == FAULT_KILL || e->what == FAULT_STOP ||
              e->what == FAULT_RESTART) &&
             e->node[0] == '\0')
        why = "needs 'node ='";
    else if (e->what == FAULT_DELAY && e->delay_ms == 0)
        why = "delay needs 'delay_ms ='";
    else if ((e->what == FAULT_STOP || e->what == FAULT_LINK_DOWN) && e->for_us == 0)
        why = "needs 'for_s =' above 0";
    else if (e->what == FAULT_BABBLE && e->n_ids > 1)
        why = "babble floods one id ('ids =' at most one)";
    if (why == NULL)
        return 0;
    errmsg(w->err, w->errlen, 0, "%s:%d: [fault] %s: %s", w->fname, e->line, fault_kind_name(e->what), why);
    return -EINVAL;
}

static char *trim(char *s)
{
    char *end;

    while (isspace((unsigned char)*s))
        s++;
    end = s + strlen(s);
    while (end > s && isspace((unsigned char)end[-1]))
        *--end = '\0';
    return s;
}

/* Cut an inline comment: ';' or '#' at the start or after a blank (as the other config readers do). */
static void cut_comment(char *s)
{
    for (char *p = s; *p; p++)
        if ((*p == ';' || *p == '#') && (p == s || isspace((unsigned char)p[-1]))) {
            *p = '\0';
            return;
        }
}

static void entry_defaults(fault_entry_t *e, int line)
{
    memset(e, 0, sizeof(*e));
    e->rate = 1.0;
    e->seed = 1;
    e->line = line;
}

int fault_plan_parse(fault_plan_t *p, const char *text, size_t len, const char *fname, char *err,
                     size_t errlen)
{
    where_t w = { fname ? fname : "(text)", 0, err, errlen };
    bool in_fault = false, has_what = false;
    size_t pos = 0;
    char line[512];

    ECBS_ASSERT(p != NULL && (text != NULL || len == 0));
    memset(p, 0, sizeof(*p));
    while (pos < len) {
        size_t n = 0;

        w.line++;
        while (pos < len && text[pos] != '\n') {
            if (n + 1 >= sizeof(line) || text[pos] == '\0') {
                errmsg(err, errlen, 0, "%s:%d: %s", w.fname, w.line,
                       text[pos] == '\0' ? "NUL byte in the text" : "line longer than 510 characters");
                return -EINVAL;
            }
            line[n++] = text[pos++];
        }
        pos++; /* the newline */
        line[n] = '\0';
        cut_comment(line);
        char *s = trim(line);

        if (*s == '\0')
            continue;
        if (*s == '[') {
            char *close = strchr(s, ']');

            if (close == NULL || trim(close + 1)[0] != '\0') {
                errmsg(err, errlen, 0, "%s:%d: %s: a section header is [name]", w.fname, w.line, s);
                return -EINVAL;
            }
            *close = '\0';
            if (in_fault && check_entry(&p->e[p->n - 1], has_what, &w) != 0)
                return -EINVAL;
            in_fault = strcmp(trim(s + 1), "fault") == 0;
            has_what = false;
            if (in_fault) {
                if (p->n == FAULT_PLAN_MAX) {
                    errmsg(err, errlen, 0, "%s:%d: more than %d [fault] sections", w.fname, w.line,
                           FAULT_PLAN_MAX);
                    return -EINVAL;
                }
                entry_defaults(&p->e[p->n++], w.line);
            }
            continue;
        }
        if (!in_fault)
            continue; /* another program's key */
        char *eq = strchr(s, '=');

        if (eq == NULL) {
            errmsg(err, errlen, 0, "%s:%d: [fault] %s: expected key = value", w.fname, w.line, s);
            return -EINVAL;
        }
        *eq = '\0';
        char *key = trim(s), *value = trim(eq + 1);

        if (set_key(&p->e[p->n - 1], key, value, &w) != 0)
            return -EINVAL;
        if (strcmp(key, "what") == 0)
            has_what = true;
    }
    if (in_fault && check_entry(&p->e[p->n - 1], has_what, &w) != 0)
        return -EINVAL;
    return 0;
}

int fault_plan_load(fault_plan_t *p, const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t n = 0, cap = 0;
    int rc = 0;

    if (f == NULL) {
        rc = -errno;
        errmsg(err, errlen, 0, "%s: %s", path, strerror(-rc));
        return rc;
    }
    /* Grown as it is read: a scenario file is a few kB, the limit is there for what is not one. */
    for (;;) {
        if (n == cap) {
            char *nb = realloc(buf, cap = cap ? 2 * cap : 4096);

            if (nb == NULL) {
                errmsg(err, errlen, 0, "%s: out of memory", path);
                rc = -ENOMEM;
                break;
            }
            buf = nb;
        }
        size_t r = fread(buf + n, 1, cap - n, f);

        n += r;
        if (n > FAULT_FILE_MAX) {
            errmsg(err, errlen, 0, "%s: larger than 1 MiB", path);
            rc = -EINVAL;
            break;
        }
        if (r == 0) {
            if (ferror(f)) {
                errmsg(err, errlen, 0, "%s: read error", path);
                rc = -EIO;
            }
            break;
        }
    }
    if (rc == 0)
        rc = fault_plan_parse(p, buf, n, path, err, errlen);
    free(buf);
    fclose(f);
    return rc;
}

/* ---- deciding ------------------------------------------------------------ */

bool fault_entry_active(const fault_entry_t *e, uint64_t now_us)
{
    return now_us >= e->at_us && (e->for_us == 0 || now_us - e->at_us < e->for_us);
}

/* splitmix64's finaliser: a good 64-bit mix, so nearby keys give unrelated draws. */
static uint64_t mix(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

static uint64_t draw(const fault_entry_t *e, size_t index, uint32_t id, uint32_t ordinal)
{
    return mix(mix(mix(e->seed ^ ((uint64_t)index << 48)) ^ id) ^ ordinal);
}

static bool hit(const fault_entry_t *e, uint64_t r)
{
    return (double)(r >> 11) * 0x1.0p-53 < e->rate;
}

void fault_bus_init(fault_bus_t *b, const fault_plan_t *plan)
{
    ECBS_ASSERT(b != NULL);
    memset(b, 0, sizeof(*b));
    b->plan = plan;
}

int fault_bus_add_receiver(fault_bus_t *b, const char *name)
{
    if (b->n_rx == FAULT_RECEIVERS_MAX)
        return -ENOSPC;
    snprintf(b->rx_names[b->n_rx], FAULT_NAME_MAX, "%s", name);
    return b->n_rx++;
}

static uint32_t all_rx(const fault_bus_t *b)
{
    return b->n_rx >= 32 ? UINT32_MAX : (1u << b->n_rx) - 1u;
}

static uint32_t rx_mask(const fault_bus_t *b, const char *to)
{
    if (to[0] == '\0')
        return all_rx(b);
    for (int i = 0; i < b->n_rx; i++)
        if (strcmp(b->rx_names[i], to) == 0)
            return 1u << i;
    return 0;
}

static bool is_clock(uint32_t id)
{
    return id == ECBS_PLANT_SYNC_FRAME_ID || id == ECBS_EBC_ACK_FRAME_ID || id == ECBS_GEN_ACK_FRAME_ID ||
           id == ECBS_BMS_ACK_FRAME_ID;
}

static const char *sender_of(uint32_t id)
{
    const ecbs_msg_info_t *m = ecbs_msg_find(id, false);

    return m ? m->sender : "";
}

static bool entry_matches(const fault_entry_t *e, uint32_t id)
{
    if (e->from[0] != '\0' && strcmp(e->from, sender_of(id)) != 0)
        return false;
    if (e->n_ids == 0)
        return true;
    for (size_t k = 0; k < e->n_ids; k++)
        if (e->ids[k] == id)
            return true;
    return false;
}

static uint32_t babble_id(const fault_entry_t *e)
{
    return e->n_ids ? e->ids[0] : 0u;
}

static void put(fault_out_t *out, size_t *n, const struct can_frame *f, uint32_t mask)
{
    if (mask == 0 || *n >= FAULT_OUT_MAX)
        return;
    out[*n].f = *f;
    out[*n].mask = mask;
    (*n)++;
}

/* A Sync: the model time moves on; what was delayed until now, then the babble flood. */
static size_t on_sync(fault_bus_t *b, const struct can_frame *f, uint32_t everyone, fault_out_t *out)
{
    ecbs_plant_sync_t m;
    size_t n = 0, keep = 0;

    if (ecbs_plant_sync_unpack(&m, f->data, f->len) == 0)
        b->now_us = (uint64_t)m.tick * m.tick_period * 1000u;
    put(out, &n, f, everyone);
    for (size_t i = 0; i < b->n_delayed; i++) {
        if (b->delayed[i].due_us <= b->now_us)
            put(out, &n, &b->delayed[i].f, b->delayed[i].mask);
        else
            b->delayed[keep++] = b->delayed[i];
    }
    b->n_delayed = keep;
    for (size_t i = 0; b->plan && i < b->plan->n; i++) {
        const fault_entry_t *e = &b->plan->e[i];

        if (e->what != FAULT_BABBLE || !fault_entry_active(e, b->now_us))
            continue;
        for (int k = 0; k < FAULT_BABBLE_PER_TICK; k++) {
            struct can_frame g = { .can_id = babble_id(e), .len = 8 };
            uint64_t r = draw(e, i, 0x800u, (uint32_t)(b->babble_sent + (uint64_t)k));

            memcpy(g.data, &r, 8);
            put(out, &n, &g, all_rx(b));
        }
        b->babble_sent += FAULT_BABBLE_PER_TICK;
    }
    return n;
}

size_t fault_bus_frame(fault_bus_t *b, const struct can_frame *f, int sender, fault_out_t *out)
{
    ECBS_ASSERT(b != NULL && f != NULL && out != NULL);

    size_t n = 0;
    uint32_t id = f->can_id & CAN_SFF_MASK;
    /* A sender never receives its own frame, delayed or not. */
    uint32_t everyone = all_rx(b) & ~(sender >= 0 && sender < 32 ? 1u << sender : 0u);
    if (f->can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG) || b->plan == NULL || b->plan->n == 0) {
        put(out, &n, f, everyone);
        return n;
    }
    if (id == ECBS_PLANT_SYNC_FRAME_ID)
        return on_sync(b, f, everyone, out);
    if (is_clock(id)) {
        put(out, &n, f, everyone);
        return n;
    }

    uint32_t ord = b->ordinal[id]++;
    struct can_frame prev = b->last[id];
    bool had_prev = b->have_last[id];
    uint32_t main_mask = everyone;
    fault_out_t extra[FAULT_PLAN_MAX], released[FAULT_PLAN_MAX];
    size_t n_extra = 0, n_released = 0;

    b->have_last[id] = 1;
    b->last[id] = *f; /* unless a repeat below replays the old one again */
    /* A frame held for reordering goes out right after the next one of its id. */
    for (size_t i = 0; i < b->plan->n; i++)
        if (b->reorder_has[i] && (b->reorder_held[i].f.can_id & CAN_SFF_MASK) == id) {
            released[n_released++] = b->reorder_held[i];
            b->reorder_has[i] = false;
        }
    for (size_t i = 0; i < b->plan->n; i++) {
        const fault_entry_t *e = &b->plan->e[i];

        if (!fault_kind_is_bus(e->what) || !fault_entry_active(e, b->now_us))
            continue;
        if (e->what == FAULT_BABBLE) {
            if (id > babble_id(e)) { /* lost arbitration to the flood */
                main_mask = 0;
                b->hits[i]++;
            }
            continue;
        }
        if (e->what == FAULT_SILENCE) {
            if (strcmp(e->node, sender_of(id)) == 0) {
                main_mask = 0;
                b->hits[i]++;
            }
            continue;
        }
        if (!entry_matches(e, id))
            continue;
        uint64_t r = draw(e, i, id, ord);
        uint32_t aff = rx_mask(b, e->to) & main_mask;

        if (!hit(e, r) || aff == 0)
            continue;
        struct can_frame g = *f;

        switch (e->what) {
        case FAULT_DROP:
            break;
        case FAULT_CORRUPT:
        case FAULT_CRC: {
            size_t byte = e->what == FAULT_CRC || f->len == 0 ? 0 : (size_t)((r >> 8) % f->len);
            uint8_t x = (uint8_t)(r >> 32);

            g.data[byte] ^= x ? x : 0x01;
            extra[n_extra].f = g;
            extra[n_extra++].mask = aff;
            break;
        }
        case FAULT_REPEAT:
            if (!had_prev)
                continue;
            extra[n_extra].f = prev;
            extra[n_extra++].mask = aff;
            b->last[id] = prev; /* a stuck sender: the same old frame again next time */
            break;
        case FAULT_DELAY:
            if (b->n_delayed == FAULT_DELAYED_MAX)
                continue; /* no room: on time */
            b->delayed[b->n_delayed].f = g;
            b->delayed[b->n_delayed].mask = aff;
            b->delayed[b->n_delayed++].due_us = b->now_us + (uint64_t)e->delay_ms * 1000u;
            break;
        case FAULT_REORDER:
            if (n_released > 0 || b->reorder_has[i])
                continue; /* this one passes the frame released now: alternate */
            b->reorder_held[i].f = g;
            b->reorder_held[i].mask = aff;
            b->reorder_has[i] = true;
            break;
        default:
            continue;
        }
        main_mask &= ~aff;
        b->hits[i]++;
    }
    put(out, &n, f, main_mask);
    for (size_t k = 0; k < n_extra; k++)
        put(out, &n, &extra[k].f, extra[k].mask);
    for (size_t k = 0; k < n_released; k++)
        put(out, &n, &released[k].f, released[k].mask);
    return n;
}
