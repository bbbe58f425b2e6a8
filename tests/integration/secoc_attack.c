/*
 * secoc_attack.c - ecbs-secoc-attack: a device on the bus without the key,
 * for the security profile's live test (tests/integration/test_secoc_attack.sh).
 *
 *   ecbs-secoc-attack -i IF [--replay LOG] [--start T] [--burst K] [--every N] [--gap G]
 *
 * It listens to the bus and paces itself on the lockstep PLANT_Sync frames
 * it sees (one a tick), so that its frames fall at the same model times in
 * every run however fast the machine is. Then, against EBC_BrakeCmd, three
 * bursts of K frames, one every N ticks, the bursts G ticks apart, the first
 * at tick T:
 *   1. forged: the last genuine frame with another torque request, the next
 *      E2E counter and a right CRC-8, its freshness the next one, a random MAC;
 *   2. replayed: the frames of an earlier trip, from the candump -L LOG of
 *      that run (the one the receivers expect next, as it was sent then);
 *   3. fresher: the last genuine frame again, its truncated freshness raised
 *      by one, the old MAC.
 * A frame falls due at its tick, and goes out at the first wake-up from then
 * on that has seen 5 genuine frames of the message since the last one sent:
 * an attacker that falls behind never sends two back to back. Without
 * --replay the second burst is left out. It prints what it sent and
 * exits 0 after the last burst; 1 if the bus fails or it saw no genuine
 * frame to start from; 2 on a bad argument.
 */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can_socket.h"
#include "tools/decode/candump_line.h"
#include "e2e.h"
#include "ecbs_msgs.h"
#include "secoc_link.h"

#define REPLAY_MAX  4096 /* frames of the target kept from the earlier trip's log */
#define MIN_GENUINE 5    /* genuine frames of the target between two of ours, at least */

typedef struct {
    const char *ifname, *replay_path;
    uint32_t start, burst, every, gap;
} opts_t;

typedef struct {
    struct canfd_frame frames[REPLAY_MAX];
    size_t n;
} replay_t;

static void usage(FILE *out)
{
    fprintf(out,
            "Usage: ecbs-secoc-attack -i IF [options]\n"
            "Forged, replayed and re-freshened EBC_BrakeCmd frames on a secured bus, paced on PLANT_Sync.\n"
            "\n"
            "  -i, --interface IF  the CAN interface (required)\n"
            "  -r, --replay LOG    candump -L log of an earlier trip: its frames are the second burst\n"
            "      --start T       tick of the first burst (default 100)\n"
            "      --burst K       frames per burst (default 8)\n"
            "      --every N       ticks between the frames of a burst (default 10)\n"
            "      --gap G         ticks from one burst's start to the next (default 250)\n"
            "  -h, --help\n"
            "\n"
            "Exit status: 0 every burst sent, 1 bus failure or no genuine frame seen, 2 bad usage.\n");
}

static int parse_u32(const char *what, const char *s, uint32_t min, uint32_t *out)
{
    char *end;
    unsigned long v;

    errno = 0;
    v = strtoul(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < min || v > 1000000ul) {
        fprintf(stderr, "ecbs-secoc-attack: %s '%s': want a whole number from %" PRIu32 " to 1000000\n", what,
                s, min);
        return -EINVAL;
    }
    *out = (uint32_t)v;
    return 0;
}

/* The CAN FD frames of @id in a candump -L log. Return: 0, or -errno with a message. */
static int load_replay(replay_t *r, const char *path, uint32_t id)
{
    FILE *f = fopen(path, "r");
    char line[512];
    int lineno = 0;

    if (f == NULL) {
        fprintf(stderr, "ecbs-secoc-attack: %s: %s\n", path, strerror(errno));
        return -errno;
    }
    r->n = 0;
    while (fgets(line, sizeof(line), f) != NULL && r->n < REPLAY_MAX) {
        cd_frame_t cd;
        cd_error_t e;
        int got = cd_parse_line(line, &cd, &e);

        lineno++;
        if (got < 0) {
            fprintf(stderr, "ecbs-secoc-attack: %s:%d:%d: %s\n", path, lineno, e.column, e.message);
            fclose(f);
            return -EINVAL;
        }
        if (got == 0 || !cd.fd || cd.extended || cd.id != id)
            continue;
        struct canfd_frame *fr = &r->frames[r->n++];

        memset(fr, 0, sizeof(*fr));
        fr->can_id = id;
        fr->len = cd.len;
        fr->flags = CANFD_FDF | CANFD_BRS; /* as the profile sends them */
        memcpy(fr->data, cd.data, cd.len);
    }
    fclose(f);
    if (r->n == 0) {
        fprintf(stderr, "ecbs-secoc-attack: %s: no CAN FD frame of 0x%03" PRIX32 "\n", path, id);
        return -ENOENT;
    }
    return 0;
}

/* Fresher: the truncated freshness value + 1 (message counter), the old MAC kept. */
static void refresh(struct canfd_frame *f, const ecbs_secoc_msg_t *m)
{
    uint8_t *d = f->data;
    size_t n = m->payload_len;
    uint16_t tfv = (uint16_t)(d[n] << 8 | d[n + 1]);

    tfv = (uint16_t)((tfv & 0xF000) | ((tfv + 1) & 0x0FFF));
    d[n] = (uint8_t)(tfv >> 8);
    d[n + 1] = (uint8_t)tfv;
}

/* Forged: another torque request, the next E2E counter, a right CRC, the next freshness, a random MAC. */
static void forge(struct canfd_frame *f, const ecbs_secoc_msg_t *m)
{
    uint8_t *d = f->data;
    size_t n = m->payload_len;

    for (size_t i = 2; i < n; i++)
        d[i] ^= (uint8_t)(0x5A + i); /* any other payload: the mode, the request, the split */
    d[1] = (uint8_t)((d[1] & 0xF0) | (((d[1] & 0x0F) + 1) % 15));
    d[0] = e2e_crc((uint16_t)m->data_id, d, n);
    refresh(f, m);
    for (size_t i = 0; i < SECOC_MAC_LEN; i++)
        d[n + 2 + i] = (uint8_t)rand();
}

static int parse_args(int argc, char **argv, opts_t *o)
{
    static const struct option longopts[] = {
        { "interface", required_argument, NULL, 'i' },
        { "replay", required_argument, NULL, 'r' },
        { "start", required_argument, NULL, 1 },
        { "burst", required_argument, NULL, 2 },
        { "every", required_argument, NULL, 3 },
        { "gap", required_argument, NULL, 4 },
        { "help", no_argument, NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    int c;

    *o = (opts_t){ .start = 100, .burst = 8, .every = 10, .gap = 250 };
    while ((c = getopt_long(argc, argv, "i:r:h", longopts, NULL)) != -1) {
        int r = 0;

        switch (c) {
        case 'i':
            o->ifname = optarg;
            break;
        case 'r':
            o->replay_path = optarg;
            break;
        case 1:
            r = parse_u32("--start", optarg, 1, &o->start);
            break;
        case 2:
            r = parse_u32("--burst", optarg, 1, &o->burst);
            break;
        case 3:
            r = parse_u32("--every", optarg, 1, &o->every);
            break;
        case 4:
            r = parse_u32("--gap", optarg, 1, &o->gap);
            break;
        case 'h':
            usage(stdout);
            return 1;
        default:
            usage(stderr);
            return -EINVAL;
        }
        if (r < 0)
            return r;
    }
    if (o->ifname == NULL || optind != argc) {
        fprintf(stderr, "ecbs-secoc-attack: %s\n",
                o->ifname == NULL ? "-i IF is required" : "unexpected argument");
        return -EINVAL;
    }
    if ((uint64_t)o->burst * o->every > o->gap) {
        fprintf(stderr,
                "ecbs-secoc-attack: --burst x --every (%" PRIu32 ") is longer than --gap (%" PRIu32 ")\n",
                o->burst * o->every, o->gap);
        return -EINVAL;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static replay_t rep;
    opts_t o;
    can_sock_t s;
    const ecbs_secoc_msg_t *m = secoc_link_find(ECBS_EBC_BRAKE_CMD_FRAME_ID);
    const canid_t exact = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    const struct can_filter filt[2] = { { ECBS_PLANT_SYNC_FRAME_ID, exact },
                                        { ECBS_EBC_BRAKE_CMD_FRAME_ID, exact } };
    struct canfd_frame last = { 0 };
    int have_last = 0, r = parse_args(argc, argv, &o);
    uint32_t tick = 0, sent[3] = { 0 }, seen_cmds = 0;
    unsigned bursts = 2;

    if (r != 0)
        return r > 0 ? 0 : 2;
    if (m == NULL) {
        fprintf(stderr, "ecbs-secoc-attack: EBC_BrakeCmd is not secured in this build's DBC\n");
        return 2;
    }
    if (o.replay_path != NULL) {
        if (load_replay(&rep, o.replay_path, m->frame_id) != 0)
            return 2;
        bursts = 3;
    }
    srand(12345u); /* the MACs need not be secret: only unknown to the receivers' key */
    if ((r = can_sock_open(&s, o.ifname)) < 0 || (r = can_sock_enable_fd(&s)) < 0 ||
        (r = can_sock_set_filters(&s, filt, 2)) < 0) {
        fprintf(stderr, "ecbs-secoc-attack: %s: %s\n", o.ifname, strerror(-r));
        return 1;
    }
    uint32_t b = 0, k = 0, since = 0; /* the burst, the frame in it, genuine commands since the last send */

    while (b < bursts) {
        struct pollfd pfd = { .fd = s.fd, .events = POLLIN };
        can_rx_t rx;

        if (poll(&pfd, 1, 30000) <= 0) {
            fprintf(stderr,
                    "ecbs-secoc-attack: no PLANT_Sync for 30 s at tick %" PRIu32 " (the run ended?): %" PRIu32
                    " of %" PRIu32 " frames sent\n",
                    tick, sent[0] + sent[1] + sent[2], bursts * o.burst);
            can_sock_close(&s);
            return 1;
        }
        while ((r = can_sock_recv(&s, &rx)) >= 0) { /* everything queued first: we may be late */
            if (r == 0 || !rx.fd)
                continue;
            if (rx.fdframe.can_id == m->frame_id && rx.fdframe.len == m->fd_len) {
                last = rx.fdframe;
                have_last = 1;
                seen_cmds++;
                since++;
            } else if (rx.fdframe.can_id == ECBS_PLANT_SYNC_FRAME_ID) {
                tick++;
            }
        }
        if (r != -EAGAIN) {
            fprintf(stderr, "ecbs-secoc-attack: %s: %s\n", o.ifname, strerror(-r));
            can_sock_close(&s);
            return 1;
        }
        /*
         * One frame a wake-up at most, and only after MIN_GENUINE genuine
         * ones since the last: an attacker that fell behind must not send
         * its frames back to back, which the receivers' E2E tolerance would
         * take as a lost input (a detected denial of service, not this test).
         */
        if (tick < o.start + b * o.gap + k * o.every || since < MIN_GENUINE)
            continue;
        unsigned kind = bursts == 3 ? b : (b == 0 ? 0 : 2); /* 0 forged, 1 replayed, 2 fresher */
        struct canfd_frame f = last;

        if (!have_last) {
            fprintf(stderr, "ecbs-secoc-attack: no genuine EBC_BrakeCmd seen by tick %" PRIu32 "\n", tick);
            can_sock_close(&s);
            return 1;
        }
        if (kind == 0)
            forge(&f, m);
        else if (kind == 1)
            f = rep.frames[seen_cmds < rep.n ? seen_cmds : rep.n - 1]; /* the next one, as sent then */
        else
            refresh(&f, m);
        if (can_sock_send_fd_many(&s, &f, 1) != 1)
            continue; /* not taken (a full queue under load): again at the next wake-up */
        sent[kind]++;
        since = 0;
        if (++k == o.burst) {
            k = 0;
            b++;
        }
    }
    can_sock_close(&s);
    printf("ecbs-secoc-attack: EBC_BrakeCmd: %" PRIu32 " forged, %" PRIu32 " replayed, %" PRIu32
           " re-freshened sent by tick %" PRIu32 "\n",
           sent[0], sent[1], sent[2], tick);
    return 0;
}
