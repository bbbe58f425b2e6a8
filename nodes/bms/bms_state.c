/*
 * bms_state.c - the BMS state file. See bms_state.h.
 */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <limits.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bms_state.h"
#include "errmsg.h"

#define MAGIC   "ecbs-bms-state"
#define CRC_KEY "crc32 "

uint32_t bms_crc32(const void *data, size_t len)
{
    const unsigned char *b = data;
    uint32_t crc = 0xFFFFFFFFu;

    /* Bitwise, LSB first with the reflected polynomial: a few hundred bytes every few seconds. */
    for (size_t i = 0; i < len; i++) {
        crc ^= b[i];
        for (int k = 0; k < 8; k++)
            crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    return crc ^ 0xFFFFFFFFu;
}

/* The keys after the magic line, in file order. */
typedef enum { T_U64, T_U32, T_DBL, T_PACK } key_type_t;

typedef struct {
    const char *name;
    key_type_t type;
    size_t offset;
} key_t_;

static const key_t_ keys[] = {
    { "seq", T_U64, offsetof(bms_snapshot_t, seq) },
    { "soc_a", T_DBL, offsetof(bms_snapshot_t, soc[0]) },
    { "soc_b", T_DBL, offsetof(bms_snapshot_t, soc[1]) },
    { "discharge_pack", T_PACK, offsetof(bms_snapshot_t, discharge_pack) },
    { "swaps", T_U32, offsetof(bms_snapshot_t, swaps) },
    { "fault_count", T_U32, offsetof(bms_snapshot_t, fault_count) },
    { "regen_Ah", T_DBL, offsetof(bms_snapshot_t, regen_Ah) },
    { "regen_Wh", T_DBL, offsetof(bms_snapshot_t, regen_Wh) },
    { "solar_Ah", T_DBL, offsetof(bms_snapshot_t, solar_Ah) },
    { "solar_Wh", T_DBL, offsetof(bms_snapshot_t, solar_Wh) },
    { "charged_Ah_a", T_DBL, offsetof(bms_snapshot_t, charged_Ah[0]) },
    { "charged_Ah_b", T_DBL, offsetof(bms_snapshot_t, charged_Ah[1]) },
    { "discharged_Ah_a", T_DBL, offsetof(bms_snapshot_t, discharged_Ah[0]) },
    { "discharged_Ah_b", T_DBL, offsetof(bms_snapshot_t, discharged_Ah[1]) },
};
#define NKEYS (sizeof(keys) / sizeof(keys[0]))

/* Append to buf at *pos; false when it does not fit. */
static bool put(char *buf, size_t len, size_t *pos, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static bool put(char *buf, size_t len, size_t *pos, const char *fmt, ...)
{
    if (*pos >= len)
        return false;
    va_list ap;

    va_start(ap, fmt);
    const int n = vsnprintf(buf + *pos, len - *pos, fmt, ap);

    va_end(ap);
    if (n < 0 || (size_t)n >= len - *pos)
        return false;
    *pos += (size_t)n;
    return true;
}

int bms_state_format(const bms_snapshot_t *snap, char *buf, size_t buf_len)
{
    const unsigned char *base = (const unsigned char *)snap;
    size_t pos = 0;
    bool ok = put(buf, buf_len, &pos, "%s %d\n", MAGIC, BMS_STATE_VERSION);

    for (size_t i = 0; ok && i < NKEYS; i++) {
        const void *f = base + keys[i].offset;

        switch (keys[i].type) {
        case T_U64: {
            uint64_t v;

            memcpy(&v, f, sizeof(v));
            ok = put(buf, buf_len, &pos, "%s %" PRIu64 "\n", keys[i].name, v);
            break;
        }
        case T_U32: {
            uint32_t v;

            memcpy(&v, f, sizeof(v));
            ok = put(buf, buf_len, &pos, "%s %" PRIu32 "\n", keys[i].name, v);
            break;
        }
        case T_DBL: {
            double v;

            memcpy(&v, f, sizeof(v));
            ok = put(buf, buf_len, &pos, "%s %.17g\n", keys[i].name, v);
            break;
        }
        case T_PACK: {
            int v;

            memcpy(&v, f, sizeof(v));
            ok = put(buf, buf_len, &pos, "%s %c\n", keys[i].name, v == 1 ? 'b' : 'a');
            break;
        }
        }
    }
    if (ok) {
        const uint32_t crc = bms_crc32(buf, pos);

        ok = put(buf, buf_len, &pos, CRC_KEY "%08" PRIx32 "\n", crc);
    }
    return ok ? (int)pos : -ENOSPC;
}

/* One value of type @t from @v (NUL-terminated, whole) into @dst. */
static bool parse_value(key_type_t t, const char *v, void *dst)
{
    char *end = NULL;

    /* strtoull() would take " 7" and "-1"; a value is exactly its digits. */
    if (*v == '\0' || isspace((unsigned char)*v))
        return false;
    if ((t == T_U64 || t == T_U32) && !isdigit((unsigned char)*v))
        return false;
    errno = 0;
    switch (t) {
    case T_U64: {
        const unsigned long long x = strtoull(v, &end, 10);
        const uint64_t u = x;

        if (errno != 0 || *end != '\0')
            return false;
        memcpy(dst, &u, sizeof(u));
        return true;
    }
    case T_U32: {
        const unsigned long long x = strtoull(v, &end, 10);

        if (errno != 0 || *end != '\0' || x > UINT32_MAX)
            return false;
        const uint32_t u = (uint32_t)x;

        memcpy(dst, &u, sizeof(u));
        return true;
    }
    case T_DBL: {
        const double x = strtod(v, &end);

        if (errno != 0 || *end != '\0')
            return false;
        memcpy(dst, &x, sizeof(x));
        return true;
    }
    case T_PACK: {
        if (strcmp(v, "a") != 0 && strcmp(v, "b") != 0)
            return false;
        const int p = v[0] == 'b' ? 1 : 0;

        memcpy(dst, &p, sizeof(p));
        return true;
    }
    }
    return false;
}

int bms_state_parse(const char *text, size_t len, bms_snapshot_t *snap, char *err, size_t err_len)
{
    char line[256];
    bool seen[NKEYS] = { false };
    size_t pos = 0, body_end = 0;
    int lineno = 0;
    bms_snapshot_t out;

    memset(&out, 0, sizeof(out));
    if (len == 0) {
        errmsg(err, err_len, 0, "empty file");
        return -EBADMSG;
    }
    if (len < sizeof(MAGIC) || memcmp(text, MAGIC " ", sizeof(MAGIC)) != 0) {
        errmsg(err, err_len, 0, "line 1: not a BMS state file (no \"" MAGIC "\" header)");
        return -EBADMSG;
    }
    /* The checksum line is the last line; find its start. */
    if (text[len - 1] != '\n') {
        errmsg(err, err_len, 0, "truncated: the last line is incomplete");
        return -EBADMSG;
    }
    for (size_t i = len - 1; i > 0; i--)
        if (text[i - 1] == '\n') {
            body_end = i;
            break;
        }
    if (body_end == 0 || len - body_end < sizeof(CRC_KEY) ||
        memcmp(text + body_end, CRC_KEY, sizeof(CRC_KEY) - 1) != 0) {
        errmsg(err, err_len, 0, "truncated: no \"crc32\" line at the end");
        return -EBADMSG;
    }
    {
        const size_t n = len - body_end - (sizeof(CRC_KEY) - 1) - 1;
        char hex[16];
        char *end = NULL;

        if (n != 8) {
            errmsg(err, err_len, 0, "crc32 line: want 8 hex digits");
            return -EBADMSG;
        }
        memcpy(hex, text + body_end + sizeof(CRC_KEY) - 1, n);
        hex[n] = '\0';
        const unsigned long want = strtoul(hex, &end, 16);
        const uint32_t got = bms_crc32(text, body_end);

        if (*end != '\0' || want != got) {
            errmsg(err, err_len, 0, "checksum mismatch (file says %s, content gives %08" PRIx32 "): corrupt",
                   hex, got);
            return -EBADMSG;
        }
    }
    /* Line by line up to the checksum. */
    while (pos < body_end) {
        const char *nl = memchr(text + pos, '\n', body_end - pos);
        const size_t n = (size_t)(nl - (text + pos));

        lineno++;
        if (n >= sizeof(line) || memchr(text + pos, '\0', n) != NULL) {
            errmsg(err, err_len, 0, "line %d: too long or not text", lineno);
            return -EBADMSG;
        }
        memcpy(line, text + pos, n);
        line[n] = '\0';
        pos += n + 1;
        char *sp = strchr(line, ' ');

        if (sp == NULL) {
            errmsg(err, err_len, 0, "line %d: \"%s\": want \"key value\"", lineno, line);
            return -EBADMSG;
        }
        *sp = '\0';
        const char *value = sp + 1;

        if (lineno == 1) {
            char *end = NULL;
            const long v = strtol(value, &end, 10);

            if (*value == '\0' || *end != '\0') {
                errmsg(err, err_len, 0, "line 1: bad format version \"%s\"", value);
                return -EBADMSG;
            }
            if (v != BMS_STATE_VERSION) {
                errmsg(err, err_len, 0, "format version %ld, this program reads version %d", v,
                       BMS_STATE_VERSION);
                return -EPROTONOSUPPORT;
            }
            continue;
        }
        size_t k = 0;

        while (k < NKEYS && strcmp(keys[k].name, line) != 0)
            k++;
        if (k == NKEYS) {
            errmsg(err, err_len, 0, "line %d: unknown key \"%s\"", lineno, line);
            return -EBADMSG;
        }
        if (seen[k]) {
            errmsg(err, err_len, 0, "line %d: \"%s\" given twice", lineno, line);
            return -EBADMSG;
        }
        if (!parse_value(keys[k].type, value, (unsigned char *)&out + keys[k].offset)) {
            errmsg(err, err_len, 0, "line %d: %s = \"%s\": not a valid value", lineno, line, value);
            return -EBADMSG;
        }
        seen[k] = true;
    }
    for (size_t k = 0; k < NKEYS; k++)
        if (!seen[k]) {
            errmsg(err, err_len, 0, "key \"%s\" missing", keys[k].name);
            return -EBADMSG;
        }
    *snap = out;
    return 0;
}

static int fail_errno(char *err, size_t err_len, const char *what, const char *path)
{
    const int e = errno != 0 ? errno : EIO;

    errmsg(err, err_len, 0, "%s: %s: %s", path, what, strerror(e));
    return -e;
}

static int write_all(int fd, const char *buf, size_t len)
{
    while (len > 0) {
        const ssize_t n = write(fd, buf, len);

        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            if (n == 0)
                errno = EIO;
            return -1;
        }
        buf += n;
        len -= (size_t)n;
    }
    return 0;
}

int bms_state_write(const char *path, const bms_snapshot_t *snap, char *err, size_t err_len)
{
    char buf[BMS_STATE_MAX_BYTES], tmp[PATH_MAX], dir[PATH_MAX];
    const int len = bms_state_format(snap, buf, sizeof(buf));

    if (len < 0) {
        errmsg(err, err_len, 0, "%s: state does not fit %d bytes", path, BMS_STATE_MAX_BYTES);
        return len;
    }
    if ((size_t)snprintf(tmp, sizeof(tmp), "%s.tmp", path) >= sizeof(tmp)) {
        errmsg(err, err_len, 0, "%s: path too long", path);
        return -ENAMETOOLONG;
    }
    const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);

    if (fd < 0)
        return fail_errno(err, err_len, "create", tmp);
    if (write_all(fd, buf, (size_t)len) < 0 || fsync(fd) < 0) {
        const int rc = fail_errno(err, err_len, "write", tmp);

        close(fd);
        unlink(tmp);
        return rc;
    }
    if (close(fd) < 0) {
        const int rc = fail_errno(err, err_len, "close", tmp);

        unlink(tmp);
        return rc;
    }
    /* Keep the copy before it: a torn new file then still leaves one good state. */
    char prev[PATH_MAX];

    if ((size_t)snprintf(prev, sizeof(prev), "%s%s", path, BMS_STATE_PREV_SUFFIX) >= sizeof(prev)) {
        unlink(tmp);
        errmsg(err, err_len, 0, "%s: path too long", path);
        return -ENAMETOOLONG;
    }
    /*
     * Only a good file becomes the previous copy: after a torn write was detected (and .prev used), the torn
     * file must not push the one good copy out.
     */
    bms_snapshot_t old;

    if (bms_state_read(path, &old, NULL, 0) == 0) {
        if (rename(path, prev) < 0) {
            const int rc = fail_errno(err, err_len, "rename", path);

            unlink(tmp);
            return rc;
        }
    }
    if (rename(tmp, path) < 0) {
        const int rc = fail_errno(err, err_len, "rename", tmp);

        unlink(tmp);
        return rc;
    }
    /* Make the rename itself durable. */
    snprintf(dir, sizeof(dir), "%s", path);
    char *slash = strrchr(dir, '/');

    if (slash == NULL)
        snprintf(dir, sizeof(dir), ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    const int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);

    if (dfd < 0)
        return fail_errno(err, err_len, "open directory", dir);
    if (fsync(dfd) < 0) {
        const int rc = fail_errno(err, err_len, "fsync directory", dir);

        close(dfd);
        return rc;
    }
    close(dfd);
    return 0;
}

/* Up to @cap bytes of @fd into @buf (*@len of them); -1 with errno on a read error. */
static int read_upto(int fd, char *buf, size_t cap, size_t *len)
{
    *len = 0;
    while (*len < cap) {
        const ssize_t n = read(fd, buf + *len, cap - *len);

        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            return -1;
        if (n == 0)
            break;
        *len += (size_t)n;
    }
    return 0;
}

int bms_state_read(const char *path, bms_snapshot_t *snap, char *err, size_t err_len)
{
    char buf[BMS_STATE_MAX_BYTES + 1];
    size_t len = 0;
    const int fd = open(path, O_RDONLY | O_CLOEXEC);

    if (fd < 0) {
        if (errno == ENOENT) {
            errmsg(err, err_len, 0, "%s: no state file", path);
            return -ENOENT;
        }
        return fail_errno(err, err_len, "open", path);
    }
    if (read_upto(fd, buf, sizeof(buf), &len) < 0) {
        const int rc = fail_errno(err, err_len, "read", path);

        close(fd);
        return rc;
    }
    close(fd);
    if (len > BMS_STATE_MAX_BYTES) {
        errmsg(err, err_len, 0, "%s: larger than %d bytes: not a BMS state file", path, BMS_STATE_MAX_BYTES);
        return -EBADMSG;
    }
    char why[200];
    const int rc = bms_state_parse(buf, len, snap, why, sizeof(why));

    if (rc < 0)
        errmsg(err, err_len, 0, "%s: %s", path, why);
    return rc;
}

int bms_state_load(const char *path, bms_snapshot_t *snap, bool *from_prev, char *err, size_t err_len)
{
    char first[PATH_MAX + 256], second[PATH_MAX + 256], prev[PATH_MAX];
    const int rc = bms_state_read(path, snap, first, sizeof(first));

    *from_prev = false;
    if (err_len > 0)
        err[0] = '\0';
    if (rc == 0)
        return 0;
    if ((size_t)snprintf(prev, sizeof(prev), "%s%s", path, BMS_STATE_PREV_SUFFIX) >= sizeof(prev)) {
        errmsg(err, err_len, 0, "%s", first);
        return rc;
    }
    if (bms_state_read(prev, snap, second, sizeof(second)) == 0) {
        *from_prev = true;
        errmsg(err, err_len, 0, "%s; the previous copy %s is used", first, prev);
        return 0;
    }
    if (rc == -ENOENT)
        errmsg(err, err_len, 0, "%s", first);
    else
        errmsg(err, err_len, 0, "%s; and the previous copy: %s", first, second);
    return rc;
}

/* ------------------------------------------------------------------ journal */

int bms_journal_open(const char *path, char *err, size_t err_len)
{
    const int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0644);

    if (fd < 0)
        return fail_errno(err, err_len, "open", path);
    return fd;
}

int bms_journal_write(int fd, const bms_snapshot_t *snap, char *err, size_t err_len)
{
    char slot[BMS_JOURNAL_SLOT_BYTES] = { 0 }; /* the NUL padding ends the text */
    const int len = bms_state_format(snap, slot, sizeof(slot));

    if (len < 0 || (size_t)len >= sizeof(slot)) {
        errmsg(err, err_len, 0, "journal: state does not fit a %d-byte slot", BMS_JOURNAL_SLOT_BYTES);
        return -ENOSPC;
    }
    const off_t at = (off_t)(snap->seq % BMS_JOURNAL_SLOTS) * BMS_JOURNAL_SLOT_BYTES;
    ssize_t n;

    do
        n = pwrite(fd, slot, sizeof(slot), at);
    while (n < 0 && errno == EINTR);
    if (n != (ssize_t)sizeof(slot)) {
        if (n >= 0)
            errno = EIO;
        return fail_errno(err, err_len, "write", "journal");
    }
    return 0;
}

int bms_journal_read(const char *path, bms_snapshot_t *snap, char *err, size_t err_len)
{
    char buf[BMS_JOURNAL_SLOTS * BMS_JOURNAL_SLOT_BYTES];
    size_t len = 0, pos = 0;
    const int fd = open(path, O_RDONLY | O_CLOEXEC);

    if (err_len > 0)
        err[0] = '\0';
    if (fd < 0)
        return errno == ENOENT ? -ENOENT : fail_errno(err, err_len, "open", path);
    if (read_upto(fd, buf, sizeof(buf), &len) < 0) {
        const int rc = fail_errno(err, err_len, "read", path);

        close(fd);
        return rc;
    }
    close(fd);
    memset(buf + len, 0, sizeof(buf) - len); /* a slot the file does not reach was never written */
    int rc = -ENOENT;

    for (int k = 0; k < BMS_JOURNAL_SLOTS; k++) {
        const char *text = buf + (size_t)k * BMS_JOURNAL_SLOT_BYTES;
        const char *nul = memchr(text, '\0', BMS_JOURNAL_SLOT_BYTES);
        const size_t n = nul != NULL ? (size_t)(nul - text) : BMS_JOURNAL_SLOT_BYTES;
        bms_snapshot_t s;
        char why[200];

        if (n == 0)
            continue; /* never written */
        if (bms_state_parse(text, n, &s, why, sizeof(why)) != 0) {
            if (rc == -ENOENT)
                rc = -EBADMSG;
            if (pos < err_len)
                pos += (size_t)snprintf(err + pos, err_len - pos, "%s%s slot %d: %s", pos ? "; " : "", path,
                                        k, why);
            continue;
        }
        if (rc != 0 || s.seq > snap->seq)
            *snap = s;
        rc = 0;
    }
    return rc;
}
