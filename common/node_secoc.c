/*
 * node_secoc.c - the security profile in the daemon shell. See node_secoc.h.
 */
#include "node_secoc.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>

#include "errmsg.h"
#include "log.h"

/* DIR/NODE.EXT, DIR the configured one or the default. */
static int path_or_default(char *out, size_t len, const char *given, const char *dir, const char *node,
                           const char *ext)
{
    int n = snprintf(out, len, "%s/%s.%s", given[0] != '\0' ? given : dir, node, ext);

    return n < 0 || (size_t)n >= len ? -ENAMETOOLONG : 0;
}

int node_secoc_open(node_secoc_t *ns, const bus_cfg_t *cfg, const char *node, char *err, size_t err_len)
{
    secoc_key_t key;
    int r;

    memset(ns, 0, sizeof(*ns));
    if (path_or_default(ns->key_path, sizeof(ns->key_path), cfg->key_dir, NODE_SECOC_KEY_DIR, node, "key") ||
        path_or_default(ns->fv_path, sizeof(ns->fv_path), cfg->freshness_dir, NODE_SECOC_FRESHNESS_DIR, node,
                        "fv"))
        return errmsg(err, err_len, -ENAMETOOLONG, "[bus] key_dir / freshness_dir: path too long");
    r = secoc_key_load(ns->key_path, (unsigned)cfg->key_id, &key, err, err_len);
    if (r < 0)
        return r;
    r = secoc_state_start(ns->fv_path, key.id, &ns->state, err, err_len);
    if (r == 0) {
        r = secoc_link_init(&ns->link, node, &key, &ns->state);
        if (r == -ELIBACC)
            r = errmsg(err, err_len, r, "security profile: %s", secoc_crypto_error());
        else if (r != 0)
            r = errmsg(err, err_len, -EIO, "libcrypto has no AES-128-CMAC: the security profile cannot run");
    }
    secoc_key_clear(&key);
    if (r == 0)
        log_info("security profile on: key id %d from %s, trip %" PRIu32 " (%s)", cfg->key_id, ns->key_path,
                 ns->state.trip, ns->fv_path);
    return r;
}

void node_secoc_close(node_secoc_t *ns)
{
    const secoc_link_counters_t *c = &ns->link.cnt;

    log_info("security: %s: %" PRIu32 " frames signed, %" PRIu32 " authentic, refused: %" PRIu32
             " MAC, %" PRIu32 " replayed, %" PRIu32 " unsynchronised, %" PRIu32 " out of window, %" PRIu32
             " layout, %" PRIu32 " classical; syncs %" PRIu32 " taken, %" PRIu32 " refused (%" PRIu32
             " other key id)",
             ns->link.node, c->signed_frames, c->rx[SECOC_RX_OK], c->rx[SECOC_RX_BAD_MAC],
             c->rx[SECOC_RX_REPLAY], c->rx[SECOC_RX_NOT_SYNCED], c->rx[SECOC_RX_FV_RANGE],
             c->rx[SECOC_RX_BAD_LAYOUT], c->downgraded, c->sync_ok, c->sync_refused, c->sync_key_id);
    secoc_link_free(&ns->link);
}

size_t node_secoc_sign(node_secoc_t *ns, const struct can_frame *f, size_t n, uint64_t now_us,
                       struct canfd_frame *out, bool *synced)
{
    size_t k = 0;
    int r = secoc_link_sync(&ns->link, now_us, &out[0]);

    *synced = r == 1;
    if (r == 1)
        k++;
    else if (r < 0)
        log_warn("security: no sync sent: %s", strerror(-r));
    for (size_t i = 0; i < n; i++)
        if (secoc_link_protect(&ns->link, &f[i], &out[k]) == 0)
            k++; /* a frame that cannot be signed is not sent (counted in sign_failed) */
    return k;
}

int node_secoc_send_many(node_secoc_t *ns, can_sock_t *s, const struct can_frame *f, size_t n,
                         uint64_t now_us)
{
    struct canfd_frame out[1 + CAN_SOCK_BATCH_MAX];
    bool sync;
    size_t k, synced;
    int r;

    if (n > CAN_SOCK_BATCH_MAX)
        n = CAN_SOCK_BATCH_MAX;
    k = node_secoc_sign(ns, f, n, now_us, out, &sync);
    synced = sync ? 1 : 0;
    if (synced) /* the sync alone: lost, the next one is a cycle away */
        (void)can_sock_send_fd_many(s, out, 1);
    if (k == synced)
        return n > 0 ? -EIO : 0;
    r = can_sock_send_fd_many(s, out + synced, k - synced);
    return r < 0 ? r : (r == (int)(k - synced) ? (int)n : r);
}

int node_secoc_rx(node_secoc_t *ns, const can_rx_t *rx, uint64_t now_us, struct can_frame *out)
{
    const ecbs_secoc_msg_t *m;

    switch (secoc_link_accept(&ns->link, &rx->fdframe, rx->fd != 0, now_us, out)) {
    case SECOC_LINK_PASS:
    case SECOC_LINK_OK:
        return 1;
    case SECOC_LINK_REFUSED:
        /* The message's frame, made to fail its E2E check: the node's tolerance decides. */
        m = secoc_link_find(out->can_id & CAN_SFF_MASK);
        out->len = m->payload_len;
        memcpy(out->data, rx->fdframe.data, m->payload_len);
        out->data[0] ^= 0xFF; /* byte 0 is the E2E CRC (docs/E2E.md) */
        return 1;
    default:
        return 0;
    }
}

void node_secoc_resync(node_secoc_t *ns)
{
    ns->link.next_sync_us = 0;
}

void node_secoc_poll(node_secoc_t *ns, uint64_t now_us)
{
    uint32_t n;

    switch (secoc_link_burst(&ns->link, now_us, &n)) {
    case 1:
        log_warn("security: frames refused (forged, replayed or unsynchronised): a burst begins; counted, "
                 "logged again when it ends");
        break;
    case 2:
        log_warn("security: burst of %" PRIu32 " refused frames ended (%" PRIu32 " in all)", n,
                 secoc_link_failures(&ns->link));
        break;
    default:
        break;
    }
    if (ns->link.persist_due) {
        char err[512];

        secoc_link_save_peers(&ns->link, &ns->state);
        if (secoc_state_save(ns->fv_path, &ns->state, err, sizeof(err)) != 0)
            log_warn("security: %s (a restart of this node may accept a sender's earlier trip)", err);
    }
}
