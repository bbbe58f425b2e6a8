/*
 * secoc_keys.c - key file reading with owner and permission checks. See secoc_keys.h.
 */
#include "secoc_keys.h"

#include <errno.h>
#include <stdbool.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "errmsg.h"

#define KEY_FILE_MAX 4096 /* a key file is a few lines; anything longer is not one */

void secoc_key_clear(secoc_key_t *key)
{
    explicit_bzero(key, sizeof(*key));
}

static int hex_digit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

static char *trim(char *s)
{
    char *end;

    while (*s == ' ' || *s == '\t')
        s++;
    end = s + strlen(s);
    while (end > s && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r'))
        *--end = '\0';
    return s;
}

static int parse_key_hex(const char *v, uint8_t out[SECOC_KEY_LEN])
{
    if (strlen(v) != 2 * SECOC_KEY_LEN)
        return -EINVAL;
    for (size_t i = 0; i < SECOC_KEY_LEN; i++) {
        int hi = hex_digit(v[2 * i]), lo = hex_digit(v[2 * i + 1]);

        if (hi < 0 || lo < 0)
            return -EINVAL;
        out[i] = (uint8_t)(hi << 4 | lo);
    }
    return 0;
}

static int parse_id(const char *v, uint8_t *id)
{
    char *end;
    unsigned long n;

    errno = 0;
    n = strtoul(v, &end, 10);
    if (errno != 0 || end == v || *end != '\0' || v[0] == '-' || n < 1 || n > SECOC_KEY_ID_MAX)
        return -EINVAL;
    *id = (uint8_t)n;
    return 0;
}

/* Parse the text @buf (NUL-terminated, modified in place). */
static int parse(const char *path, char *buf, secoc_key_t *key, char *err, size_t err_len)
{
    bool have_id = false, have_key = false;
    unsigned line_no = 0;

    for (char *line = buf, *next; line != NULL; line = next) {
        char *eq, *name, *value;

        next = strchr(line, '\n');
        if (next != NULL)
            *next++ = '\0';
        line_no++;
        line = trim(line);
        if (*line == '\0' || *line == '#')
            continue;
        eq = strchr(line, '=');
        if (eq == NULL)
            return errmsg(err, err_len, -EINVAL, "%s:%u: expected NAME = VALUE", path, line_no);
        *eq = '\0';
        name = trim(line);
        value = trim(eq + 1);
        if (strcmp(name, "key_id") == 0) {
            if (have_id || parse_id(value, &key->id) != 0)
                return errmsg(err, err_len, -EINVAL, "%s:%u: key_id must be given once, an integer 1..%u",
                              path, line_no, SECOC_KEY_ID_MAX);
            have_id = true;
        } else if (strcmp(name, "key") == 0) {
            if (have_key || parse_key_hex(value, key->key) != 0)
                return errmsg(err, err_len, -EINVAL, "%s:%u: key must be given once, %u hex digits", path,
                              line_no, 2 * SECOC_KEY_LEN);
            have_key = true;
        } else {
            return errmsg(err, err_len, -EINVAL, "%s:%u: unknown setting '%.32s' (key_id, key)", path,
                          line_no, name);
        }
    }
    if (!have_id || !have_key)
        return errmsg(err, err_len, -EINVAL, "%s: no %s", path, have_id ? "key" : "key_id");
    return 0;
}

static int check_file(const char *path, int fd, char *err, size_t err_len)
{
    struct stat st;

    if (fstat(fd, &st) != 0)
        return errmsg(err, err_len, -errno, "%s: %s", path, strerror(errno));
    if (!S_ISREG(st.st_mode))
        return errmsg(err, err_len, -EPERM, "%s: not a regular file", path);
    if (st.st_uid != geteuid())
        return errmsg(err, err_len, -EPERM, "%s: owned by uid %u, not by this user (uid %u): refused", path,
                      (unsigned)st.st_uid, (unsigned)geteuid());
    if (st.st_mode & (S_IRWXG | S_IRWXO))
        return errmsg(err, err_len, -EPERM,
                      "%s: mode %04o gives group or others access to the key: refused (chmod 600)", path,
                      (unsigned)(st.st_mode & 07777));
    return 0;
}

int secoc_key_load(const char *path, unsigned want_id, secoc_key_t *key, char *err, size_t err_len)
{
    char buf[KEY_FILE_MAX + 1];
    int rc, fd;

    secoc_key_clear(key);
    fd = open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY);
    if (fd < 0)
        return errmsg(err, err_len, -errno, "key file %s: %s", path, strerror(errno));
    rc = check_file(path, fd, err, err_len);
    if (rc == 0) {
        ssize_t n = read(fd, buf, sizeof(buf));

        if (n < 0)
            rc = errmsg(err, err_len, -errno, "key file %s: %s", path, strerror(errno));
        else if (n > KEY_FILE_MAX)
            rc = errmsg(err, err_len, -EINVAL, "key file %s: longer than %d bytes: not a key file", path,
                        KEY_FILE_MAX);
        else {
            buf[n] = '\0';
            rc = parse(path, buf, key, err, err_len);
        }
    }
    close(fd);
    explicit_bzero(buf, sizeof(buf));
    if (rc == 0 && want_id != 0 && key->id != want_id)
        rc = errmsg(err, err_len, -EKEYREJECTED, "key file %s holds key id %u, the configuration expects %u",
                    path, key->id, want_id);
    if (rc != 0)
        secoc_key_clear(key);
    return rc;
}

int secoc_key_format(const secoc_key_t *key, char *buf, size_t buf_len)
{
    char hex[2 * SECOC_KEY_LEN + 1];
    int n;

    for (size_t i = 0; i < SECOC_KEY_LEN; i++)
        snprintf(hex + 2 * i, 3, "%02x", key->key[i]);
    n = snprintf(buf, buf_len,
                 "# ECBS security profile key (AES-128-CMAC). Secret: mode 0600, owned by the node's user.\n"
                 "key_id = %u\nkey = %s\n",
                 key->id, hex);
    explicit_bzero(hex, sizeof(hex));
    if (n < 0 || (size_t)n >= buf_len) {
        if (buf_len > 0)
            explicit_bzero(buf, buf_len);
        return -ENOSPC;
    }
    return n;
}
