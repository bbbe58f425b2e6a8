/*
 * test_bms_state.c - the BMS state file (nodes/bms/bms_state.c).
 *
 * Files live in a fresh mkdtemp() directory per test. fsync() is wrapped
 * (-Wl,--wrap=fsync) so a test can make the Nth call fail. The last tests
 * drive the node shell (bms_node.c) the way node_daemon does, without a
 * socket: options, configuration, on_start (restore), on_tick, on_stop.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "node_daemon.h"
#include "nodes/bms/bms.h"
#include "nodes/bms/bms_node.h"
#include "nodes/bms/bms_state.h"

/* ------------------------------------------------------------------ fsync fault injection */

int __real_fsync(int fd);
int __wrap_fsync(int fd);

static int fsync_fail_at; /* 0: never; n: the n-th call from now fails with EIO */
static int fsync_calls;

int __wrap_fsync(int fd)
{
    fsync_calls++;
    if (fsync_fail_at != 0 && fsync_calls == fsync_fail_at) {
        errno = EIO;
        return -1;
    }
    return __real_fsync(fd);
}

/* ------------------------------------------------------------------ helpers */

typedef struct {
    char dir[64];
    char path[128];
} tmp_t;

static int setup(void **state)
{
    tmp_t *t = calloc(1, sizeof(*t));

    if (t == NULL)
        return -1;
    snprintf(t->dir, sizeof(t->dir), "/tmp/test_bms_state.XXXXXX");
    if (mkdtemp(t->dir) == NULL) {
        free(t);
        return -1;
    }
    snprintf(t->path, sizeof(t->path), "%s/bms.state", t->dir);
    fsync_fail_at = 0;
    fsync_calls = 0;
    *state = t;
    return 0;
}

static int teardown(void **state)
{
    tmp_t *t = *state;
    char p[160];

    unlink(t->path);
    snprintf(p, sizeof(p), "%s.tmp", t->path);
    unlink(p);
    snprintf(p, sizeof(p), "%s.prev", t->path);
    unlink(p);
    snprintf(p, sizeof(p), "%s.journal", t->path);
    unlink(p);
    rmdir(t->dir);
    free(t);
    return 0;
}

static void sample(bms_snapshot_t *s)
{
    memset(s, 0, sizeof(*s));
    s->seq = 123456789012ull;
    s->soc[0] = 0.1 + 0.2; /* 0.30000000000000004: a double that only %.17g brings back */
    s->soc[1] = 2.0 / 3.0;
    s->discharge_pack = 1;
    s->swaps = 17;
    s->fault_count = 3;
    s->regen_Ah = 1.23456789;
    s->regen_Wh = 88.8;
    s->solar_Ah = 0.001;
    s->solar_Wh = 1e-7;
    s->charged_Ah[0] = 10.5;
    s->charged_Ah[1] = 0.0;
    s->discharged_Ah[0] = 7.25;
    s->discharged_Ah[1] = 1e3;
}

static void write_text(const char *path, const char *text, size_t len)
{
    FILE *f = fopen(path, "wb");

    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    fclose(f);
}

/* A body with a correct crc32 line appended (the CRC itself is checked against its standard value below). */
static size_t with_crc(char *buf, size_t cap, const char *body)
{
    const size_t n = strlen(body);
    const int m = snprintf(buf, cap, "%scrc32 %08x\n", body, (unsigned)bms_crc32(body, n));

    assert_true(m > 0 && (size_t)m < cap);
    return (size_t)m;
}

static const char good_body[] = "ecbs-bms-state 1\n"
                                "seq 5\n"
                                "soc_a 0.5\n"
                                "soc_b 0.25\n"
                                "discharge_pack a\n"
                                "swaps 2\n"
                                "fault_count 0\n"
                                "regen_Ah 1\n"
                                "regen_Wh 72\n"
                                "solar_Ah 0\n"
                                "solar_Wh 0\n"
                                "charged_Ah_a 0\n"
                                "charged_Ah_b 0\n"
                                "discharged_Ah_a 0\n"
                                "discharged_Ah_b 0\n";

/* ------------------------------------------------------------------ tests */

/*
 * CRC-32/ISO-HDLC. Cases: the catalogue check value over "123456789" is 0xCBF43926; the empty input
 * gives 0; one flipped bit changes the value.
 */
static void test_crc32(void **state)
{
    (void)state;
    assert_int_equal(bms_crc32("123456789", 9), 0xCBF43926u);
    assert_int_equal(bms_crc32("", 0), 0u);
    assert_int_not_equal(bms_crc32("123456788", 9), 0xCBF43926u);
}

/*
 * Round trip through a file. Cases: every field comes back bit for bit (doubles like 0.1 + 0.2 and 2/3
 * included, a 40-bit sequence); the file is text starting with the magic line; no .tmp file is left;
 * writing again replaces the content (a second snapshot reads back as the second).
 */
static void test_round_trip(void **state)
{
    tmp_t *t = *state;
    bms_snapshot_t a, b;
    char err[256], tmp[160], head[32] = { 0 };

    sample(&a);
    assert_int_equal(bms_state_write(t->path, &a, err, sizeof(err)), 0);
    assert_int_equal(bms_state_read(t->path, &b, err, sizeof(err)), 0);
    assert_memory_equal(&a, &b, sizeof(a));
    snprintf(tmp, sizeof(tmp), "%s.tmp", t->path);
    assert_int_equal(access(tmp, F_OK), -1);
    FILE *f = fopen(t->path, "r");

    assert_non_null(f);
    assert_non_null(fgets(head, sizeof(head), f));
    fclose(f);
    assert_string_equal(head, "ecbs-bms-state 1\n");

    a.seq++;
    a.soc[0] = 0.9;
    assert_int_equal(bms_state_write(t->path, &a, err, sizeof(err)), 0);
    assert_int_equal(bms_state_read(t->path, &b, err, sizeof(err)), 0);
    assert_true(b.seq == 123456789013ull && b.soc[0] == 0.9);
}

/* Cases: no file -> -ENOENT with the path in the message; the output snapshot is untouched. */
static void test_missing(void **state)
{
    tmp_t *t = *state;
    bms_snapshot_t s;
    char err[256];

    memset(&s, 0x5a, sizeof(s));
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -ENOENT);
    assert_non_null(strstr(err, t->path));
    assert_non_null(strstr(err, "no state file"));
    assert_int_equal(((unsigned char *)&s)[0], 0x5a);
}

/*
 * Corruption. Cases, each -EBADMSG with a message naming the problem and the path:
 *  a digit changed in a value (checksum mismatch); the file cut in the middle (no crc32 line at the end);
 *  the last line cut (incomplete); an empty file; binary junk; another program's text; a file bigger than
 *  BMS_STATE_MAX_BYTES.
 */
static void test_corrupt(void **state)
{
    tmp_t *t = *state;
    bms_snapshot_t s, good;
    char buf[1024], err[256];
    size_t n = with_crc(buf, sizeof(buf), good_body);

    write_text(t->path, buf, n);
    assert_int_equal(bms_state_read(t->path, &good, err, sizeof(err)), 0);
    assert_true(good.soc[0] == 0.5 && good.soc[1] == 0.25 && good.seq == 5 && good.regen_Wh == 72.0);

    char *digit = strstr(buf, "soc_a 0.5") + 8;

    *digit = '6';
    write_text(t->path, buf, n);
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "checksum"));
    assert_non_null(strstr(err, t->path));
    *digit = '5';

    write_text(t->path, buf, n / 2);
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "truncated"));

    write_text(t->path, buf, n - 1);
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "truncated"));

    write_text(t->path, "", 0);
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "empty"));

    static const unsigned char junk[] = { 0x00, 0xff, 0x13, 0x37, '\n', 0x80 };

    write_text(t->path, (const char *)junk, sizeof(junk));
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "not a BMS state file"));

    write_text(t->path, "[bms]\nswap_band_pct = 2\n", 24);
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);

    static char big[BMS_STATE_MAX_BYTES + 10];

    memset(big, 'x', sizeof(big));
    memcpy(big, "ecbs-bms-state 1\n", 17);
    write_text(t->path, big, sizeof(big));
    assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "larger than"));
}

/*
 * Well-formed but wrong content, checksum correct. Cases: version 2 -> -EPROTONOSUPPORT naming both
 * versions; a missing key, a key given twice, an unknown key, a value with trailing junk, a negative
 * unsigned, a pack letter "c", a line without a value -> -EBADMSG naming the key or line.
 */
static void test_wrong_content(void **state)
{
    tmp_t *t = *state;
    static const struct {
        const char *from, *to; /* replace in good_body */
        int rc;
        const char *msg;
    } cases[] = {
        { "ecbs-bms-state 1\n", "ecbs-bms-state 2\n", -EPROTONOSUPPORT, "version 2" },
        { "swaps 2\n", "", -EBADMSG, "\"swaps\" missing" },
        { "swaps 2\n", "swaps 2\nswaps 3\n", -EBADMSG, "given twice" },
        { "swaps 2\n", "swaps 2\ncolour blue\n", -EBADMSG, "unknown key \"colour\"" },
        { "soc_a 0.5\n", "soc_a 0.5x\n", -EBADMSG, "soc_a" },
        { "swaps 2\n", "swaps -2\n", -EBADMSG, "swaps" },
        { "discharge_pack a\n", "discharge_pack c\n", -EBADMSG, "discharge_pack" },
        { "seq 5\n", "seq\n", -EBADMSG, "line 2" },
    };

    for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
        char body[1024], buf[1200], err[256];
        const char *at = strstr(good_body, cases[k].from);
        bms_snapshot_t s;

        assert_non_null(at);
        snprintf(body, sizeof(body), "%.*s%s%s", (int)(at - good_body), good_body, cases[k].to,
                 at + strlen(cases[k].from));
        const size_t n = with_crc(buf, sizeof(buf), body);

        write_text(t->path, buf, n);
        assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), cases[k].rc);
        if (strstr(err, cases[k].msg) == NULL)
            fail_msg("case %zu: \"%s\" not in \"%s\"", k, cases[k].msg, err);
    }
}

/*
 * Write failures. Cases: fsync of the temporary file fails -> -EIO naming the .tmp path, the previous
 * file still reads back as before and no .tmp is left; fsync of the directory fails -> -EIO (the new file
 * is in place but its durability not assured); a directory that does not exist -> -ENOENT.
 */
static void test_write_failures(void **state)
{
    tmp_t *t = *state;
    bms_snapshot_t a, b, c;
    char err[256], tmp[160];

    sample(&a);
    assert_int_equal(bms_state_write(t->path, &a, err, sizeof(err)), 0);
    b = a;
    b.seq = 1;
    fsync_calls = 0;
    fsync_fail_at = 1;
    assert_int_equal(bms_state_write(t->path, &b, err, sizeof(err)), -EIO);
    snprintf(tmp, sizeof(tmp), "%s.tmp", t->path);
    assert_non_null(strstr(err, tmp));
    assert_int_equal(access(tmp, F_OK), -1);
    assert_int_equal(bms_state_read(t->path, &c, err, sizeof(err)), 0);
    assert_memory_equal(&a, &c, sizeof(a));

    fsync_calls = 0;
    fsync_fail_at = 2;
    assert_int_equal(bms_state_write(t->path, &b, err, sizeof(err)), -EIO);
    assert_non_null(strstr(err, "directory"));
    fsync_fail_at = 0;
    assert_int_equal(bms_state_read(t->path, &c, err, sizeof(err)), 0);
    assert_true(c.seq == 1);

    assert_int_equal(bms_state_write("/nonexistent-dir-ecbs/bms.state", &a, err, sizeof(err)), -ENOENT);
    assert_non_null(strstr(err, "/nonexistent-dir-ecbs/bms.state.tmp"));
}

/*
 * The daemon's start-up path: a file read back is handed to bms_restore(). Cases: a checksummed file with
 * soc_a 1.5 parses (syntax is fine) but bms_restore() refuses it with -EINVAL, so the BMS falls back to
 * OCV; "nan" likewise.
 */
static void test_restore_range(void **state)
{
    tmp_t *t = *state;
    static const char *const bad[] = { "soc_a 1.5\n", "soc_a nan\n" };

    for (size_t k = 0; k < sizeof(bad) / sizeof(bad[0]); k++) {
        char body[1024], buf[1200], err[256];
        const char *at = strstr(good_body, "soc_a 0.5\n");
        bms_snapshot_t s;
        bms_cfg_t cfg;
        bms_t bms;

        snprintf(body, sizeof(body), "%.*s%s%s", (int)(at - good_body), good_body, bad[k], at + 10);
        const size_t n = with_crc(buf, sizeof(buf), body);

        write_text(t->path, buf, n);
        assert_int_equal(bms_state_read(t->path, &s, err, sizeof(err)), 0);
        bms_cfg_default(&cfg);
        bms_init(&bms, &cfg);
        assert_int_equal(bms_restore(&bms, &s), -EINVAL);
        assert_false(bms.pack[0].soc_valid);
    }
}

/* Cases: bms_state_format() into a buffer too small returns -ENOSPC; into one exactly large enough, the
 * length. */
static void test_format_space(void **state)
{
    (void)state;
    bms_snapshot_t s;
    char big[BMS_STATE_MAX_BYTES], small[64];

    sample(&s);
    const int n = bms_state_format(&s, big, sizeof(big));

    assert_true(n > 100);
    assert_int_equal(bms_state_format(&s, small, sizeof(small)), -ENOSPC);
    char *exact = malloc((size_t)n + 1);

    assert_non_null(exact);
    assert_int_equal(bms_state_format(&s, exact, (size_t)n + 1), n);
    assert_int_equal(bms_state_format(&s, exact, (size_t)n), -ENOSPC);
    free(exact);
}

/* ------------------------------------------------------------------ the node shell */

static int sent_frames;

static int fake_send(void *io, const struct can_frame *f)
{
    (void)io;
    (void)f;
    sent_frames++;
    return 0;
}

/* Parse and configure @argv with the BMS descriptor into @d. Return configure's result (or parse's). */
static int node_setup(node_daemon_t *d, int argc, char **argv, char *err, size_t len)
{
    const int r = node_daemon_parse_args(d, bms_node_desc(), argc, argv, err, len);

    if (r != NODE_ARGS_RUN)
        return r < 0 ? r : -EINVAL;
    return node_daemon_configure(d, err, len);
}

/*
 * Options and configuration through the descriptor. Cases: an empty --state-file is refused naming the
 * option; a cross-row error (a_uv_V 90 above a_ov_V 85) is refused by the check_config hook naming the key;
 * a good command line configures (the [bms] value of a --set arrives in the config in effect).
 */
static void test_node_options(void **state)
{
    (void)state;
    static node_daemon_t d;
    char err[256];
    char *bad1[] = { "ecbs-bms", "--state-file", "", NULL };
    char *bad2[] = { "ecbs-bms", "--set", "bms.a_uv_V=90", NULL };
    char *good[] = { "ecbs-bms", "--set", "bms.swap_band_pct=3", NULL };

    assert_int_equal(node_setup(&d, 3, bad1, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "--state-file"));
    assert_int_equal(node_setup(&d, 3, bad2, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "a_uv_V"));
    assert_int_equal(node_setup(&d, 3, good, err, sizeof(err)), 0);
    const bms_cfg_t *cfg = bms_node_desc()->params[1].cfg;

    assert_true(cfg->swap_band_pct == 3.0);
}

/*
 * Start-up and persistence through the shell. Cases:
 *  - a valid state file (SOC A 40 %, B 70 %) is restored by on_start: the first tick reports those SOCs
 *    although no pack has been sensed;
 *  - with SOCs known, ticks every 10 ms for 2 s bring one periodic write (seq 5 -> 6), and on_stop another
 *    (the file still reads back, SOCs unchanged without current);
 *  - a corrupt file (checksum) without a previous copy is not restored: no SOC is known, the cyclic frames
 * still go out, and neither the periodic write nor on_stop replaces the file (it stays byte for byte as it
 * was).
 */
static void test_node_startup(void **state)
{
    tmp_t *t = *state;
    static node_daemon_t d;
    const node_desc_t *desc = bms_node_desc();
    node_tx_t tx = { .send = fake_send };
    bms_snapshot_t snap, back;
    char err[256];
    char *argv[] = { "ecbs-bms", "-q", "-q", "--state-file", t->path, NULL };

    memset(&snap, 0, sizeof(snap));
    snap.seq = 5;
    snap.soc[0] = 0.40;
    snap.soc[1] = 0.70;
    snap.discharge_pack = 1;
    assert_int_equal(bms_state_write(t->path, &snap, err, sizeof(err)), 0);
    assert_int_equal(node_setup(&d, 5, argv, err, sizeof(err)), 0);
    assert_int_equal(desc->on_start(desc->ctx, &d), 0);
    sent_frames = 0;
    uint64_t now = 1000000000u; /* a monotonic clock that does not start at 0 */

    desc->on_tick(desc->ctx, now, &tx);
    assert_true(fabs(bms_node_out()->pack[0].soc_pct - 40.0) < 1e-9);
    assert_true(fabs(bms_node_out()->pack[1].soc_pct - 70.0) < 1e-9);
    assert_int_equal(sent_frames, 5); /* everything is due at the first tick */
    for (int i = 0; i < 200; i++) {
        now += 10000;
        desc->on_tick(desc->ctx, now, &tx);
    }
    assert_int_equal(bms_state_read(t->path, &back, err, sizeof(err)), 0);
    assert_int_equal(back.seq, 6);
    desc->on_stop(desc->ctx, &tx);
    assert_int_equal(bms_state_read(t->path, &back, err, sizeof(err)), 0);
    assert_true(back.soc[0] == 0.40 && back.soc[1] == 0.70 && back.discharge_pack == 1);

    /* corrupt it: change a digit of soc_a */
    FILE *f = fopen(t->path, "r+");
    char text[BMS_STATE_MAX_BYTES];
    size_t n;

    assert_non_null(f);
    n = fread(text, 1, sizeof(text), f);
    char *digit = strstr(text, "soc_a 0.") + 8;

    *digit = *digit == '9' ? '8' : (char)(*digit + 1);
    rewind(f);
    assert_int_equal(fwrite(text, 1, n, f), n);
    fclose(f);
    assert_int_equal(bms_state_read(t->path, &back, err, sizeof(err)), -EBADMSG);
    char prev[160];

    snprintf(prev, sizeof(prev), "%s.prev", t->path); /* no good copy at all (the fallback: its own test) */
    assert_int_equal(unlink(prev), 0);
    snprintf(prev, sizeof(prev), "%s.journal", t->path); /* (nor the journal's: test_journal) */
    unlink(prev);

    assert_int_equal(desc->on_start(desc->ctx, &d), 0);
    sent_frames = 0;
    for (int i = 0; i < 300; i++) {
        now += 10000;
        desc->on_tick(desc->ctx, now, &tx);
    }
    assert_true(sent_frames > 600); /* 10 ms frames keep going: 2 x 300 plus the slower ones */
    assert_true(bms_node_out()->pack[0].soc_pct == 0.0);
    desc->on_stop(desc->ctx, &tx);
    f = fopen(t->path, "r");
    assert_non_null(f);
    char again[BMS_STATE_MAX_BYTES];
    const size_t m = fread(again, 1, sizeof(again), f);

    fclose(f);
    assert_int_equal(m, n);
    assert_memory_equal(again, text, n);
}

/*
 * SIGHUP reload through the descriptor. Cases: a config file with swap_band_pct = 4 configures; rewritten
 * with 5, node_daemon_reload() takes it (the live value becomes 5); rewritten with a cross-row error
 * (a_uv_V = 90) the reload is refused naming the key and the live configuration keeps 5 (and its
 * [vehicle] part is untouched).
 */
static void test_node_reload(void **state)
{
    tmp_t *t = *state;
    static node_daemon_t d;
    char err[256], ini[160];
    char *argv[] = { "ecbs-bms", "--config", ini, NULL };

    snprintf(ini, sizeof(ini), "%s/ecbs.ini", t->dir);
    write_text(ini, "[bms]\nswap_band_pct = 4\n", 24);
    assert_int_equal(node_setup(&d, 3, argv, err, sizeof(err)), 0);
    const bms_cfg_t *cfg = bms_node_desc()->params[1].cfg;

    assert_true(cfg->swap_band_pct == 4.0);
    write_text(ini, "[bms]\nswap_band_pct = 5\n", 24);
    assert_int_equal(node_daemon_reload(&d, err, sizeof(err)), 0);
    assert_true(cfg->swap_band_pct == 5.0);
    write_text(ini, "[bms]\na_uv_V = 90\n", 18);
    assert_int_equal(node_daemon_reload(&d, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "a_uv_V"));
    assert_true(cfg->swap_band_pct == 5.0 && cfg->pack[0].uv_V == 60.0);
    assert_true(cfg->veh.pack_Ah == 30.0);
    unlink(ini);
}

/*
 * Cases: two writes leave the second in the file and the first in ".prev";
 * the file torn (cut in half, as a storage that lost the write order would
 * leave it): bms_state_load() detects it and gives the first, saying so and
 * naming both; the write after it keeps that good copy as ".prev" (not the
 * torn file); the file gone (a crash between the two renames): the
 * previous copy too; both torn: the file's error, both reasons named; neither
 * there: -ENOENT.
 */
static void test_torn_write_previous_copy(void **state)
{
    tmp_t *t = *state;
    bms_snapshot_t a, b, got;
    char err[600], prev[160], buf[BMS_STATE_MAX_BYTES];
    bool from_prev;

    sample(&a);
    b = a;
    b.seq = a.seq + 1;
    b.soc[0] = 0.75;
    snprintf(prev, sizeof(prev), "%s.prev", t->path);
    assert_int_equal(bms_state_write(t->path, &a, err, sizeof(err)), 0);
    assert_int_equal(access(prev, F_OK), -1); /* nothing before the first */
    assert_int_equal(bms_state_write(t->path, &b, err, sizeof(err)), 0);
    assert_int_equal(bms_state_load(t->path, &got, &from_prev, err, sizeof(err)), 0);
    assert_false(from_prev);
    assert_true(got.seq == b.seq && got.soc[0] == 0.75);

    int n = bms_state_format(&b, buf, sizeof(buf));
    assert_true(n > 0);
    write_text(t->path, buf, (size_t)n / 2);
    assert_int_equal(bms_state_load(t->path, &got, &from_prev, err, sizeof(err)), 0);
    assert_true(from_prev);
    assert_true(got.seq == a.seq && got.soc[0] == a.soc[0]);
    assert_non_null(strstr(err, "truncated"));
    assert_non_null(strstr(err, prev));

    /* the next write after the fallback keeps the good copy as .prev, not the torn file */
    bms_snapshot_t c = a;

    c.seq = b.seq + 1;
    assert_int_equal(bms_state_write(t->path, &c, err, sizeof(err)), 0);
    write_text(t->path, buf, (size_t)n / 3);
    assert_int_equal(bms_state_load(t->path, &got, &from_prev, err, sizeof(err)), 0);
    assert_true(from_prev && got.seq == a.seq);

    unlink(t->path);
    assert_int_equal(bms_state_load(t->path, &got, &from_prev, err, sizeof(err)), 0);
    assert_true(from_prev && got.seq == a.seq);

    write_text(t->path, buf, (size_t)n / 2);
    write_text(prev, buf, (size_t)n - 3);
    assert_int_equal(bms_state_load(t->path, &got, &from_prev, err, sizeof(err)), -EBADMSG);
    assert_false(from_prev);
    assert_non_null(strstr(err, "and the previous copy"));

    unlink(t->path);
    unlink(prev);
    assert_int_equal(bms_state_load(t->path, &got, &from_prev, err, sizeof(err)), -ENOENT);
}

/* Overwrite @n bytes at @off of @path with 'x' (a torn or garbled slot). */
static void garble(const char *path, long off, size_t n)
{
    FILE *f = fopen(path, "r+b");

    assert_non_null(f);
    assert_int_equal(fseek(f, off, SEEK_SET), 0);
    for (size_t i = 0; i < n; i++)
        fputc('x', f);
    fclose(f);
}

/*
 * The journal. Cases: none there: -ENOENT; entries with seq 8 and 9 go to slots 0 and 1, the newest (9) is
 * read back bit for bit; slot 1 torn (garbled in the middle): slot 0's entry (seq 8), the slot named with
 * the checksum in the message; both torn: -EBADMSG naming both; the node shell with a state file at seq 5
 * and a journal entry at seq 9: on_start continues from the journal's SOC (the newer), and with the journal
 * at seq 4 from the state file's.
 */
static void test_journal(void **state)
{
    tmp_t *t = *state;
    bms_snapshot_t a, b, got;
    char err[600], jpath[160];

    snprintf(jpath, sizeof(jpath), "%s.journal", t->path);
    assert_int_equal(bms_journal_read(jpath, &got, err, sizeof(err)), -ENOENT);
    sample(&a);
    a.seq = 8;
    b = a;
    b.seq = 9;
    b.soc[0] = 0.25;
    const int fd = bms_journal_open(jpath, err, sizeof(err));

    assert_true(fd >= 0);
    assert_int_equal(bms_journal_write(fd, &a, err, sizeof(err)), 0);
    assert_int_equal(bms_journal_write(fd, &b, err, sizeof(err)), 0);
    close(fd);
    assert_int_equal(bms_journal_read(jpath, &got, err, sizeof(err)), 0);
    assert_string_equal(err, "");
    assert_memory_equal(&got, &b, sizeof(b));

    garble(jpath, BMS_JOURNAL_SLOT_BYTES + 100, 20);
    assert_int_equal(bms_journal_read(jpath, &got, err, sizeof(err)), 0);
    assert_true(got.seq == 8 && got.soc[0] == a.soc[0]);
    assert_non_null(strstr(err, "slot 1"));
    assert_non_null(strstr(err, "checksum"));
    garble(jpath, 50, 20);
    assert_int_equal(bms_journal_read(jpath, &got, err, sizeof(err)), -EBADMSG);
    assert_non_null(strstr(err, "slot 0"));
    assert_non_null(strstr(err, "slot 1"));

    /* through the shell: the newest good copy wins */
    static node_daemon_t d;
    const node_desc_t *desc = bms_node_desc();
    node_tx_t tx = { .send = fake_send };
    char *argv[] = { "ecbs-bms", "-q", "-q", "--state-file", t->path, NULL };
    bms_snapshot_t file;

    memset(&file, 0, sizeof(file));
    file.seq = 5;
    file.soc[0] = 0.40;
    file.soc[1] = 0.70;
    for (int newer = 1; newer >= 0; newer--) {
        bms_snapshot_t j = file;

        assert_int_equal(bms_state_write(t->path, &file, err, sizeof(err)), 0); /* (on_stop wrote it) */

        j.seq = newer ? 9 : 4;
        j.soc[0] = 0.33;
        unlink(jpath);
        const int jfd = bms_journal_open(jpath, err, sizeof(err));

        assert_true(jfd >= 0);
        assert_int_equal(bms_journal_write(jfd, &j, err, sizeof(err)), 0);
        close(jfd);
        assert_int_equal(node_setup(&d, 5, argv, err, sizeof(err)), 0);
        assert_int_equal(desc->on_start(desc->ctx, &d), 0);
        desc->on_tick(desc->ctx, 1000000000u, &tx);
        assert_true(fabs(bms_node_out()->pack[0].soc_pct - (newer ? 33.0 : 40.0)) < 1e-9);
        desc->on_stop(desc->ctx, &tx);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_torn_write_previous_copy, setup, teardown),
        cmocka_unit_test(test_crc32),
        cmocka_unit_test_setup_teardown(test_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_missing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_corrupt, setup, teardown),
        cmocka_unit_test_setup_teardown(test_wrong_content, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_failures, setup, teardown),
        cmocka_unit_test_setup_teardown(test_restore_range, setup, teardown),
        cmocka_unit_test(test_format_space),
        cmocka_unit_test(test_node_options),
        cmocka_unit_test_setup_teardown(test_node_startup, setup, teardown),
        cmocka_unit_test_setup_teardown(test_node_reload, setup, teardown),
        cmocka_unit_test_setup_teardown(test_journal, setup, teardown),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
