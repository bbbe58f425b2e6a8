/*
 * sim_secoc.c - the security profile on ecbs-sim's bus. See sim_secoc.h.
 */
#include "sim_secoc.h"

#include <errno.h>
#include <string.h>

#include "ecbs_secoc.h"

#define SIM_SECOC_CHUNK 32 /* frames signed per call: more than a tick of one program sends */

int sim_secoc_config(bus_cfg_t *cfg, const char *config, const char *const *sets, int nsets, char *err,
                     size_t err_len)
{
    return bus_cfg_load(cfg, config, sets, nsets > 0 ? (unsigned)nsets : 0u, err, err_len);
}

int sim_secoc_send(node_secoc_t *ns, membus_t *b, int port, const struct can_frame *f, size_t n,
                   uint64_t now_us)
{
    struct canfd_frame out[SIM_SECOC_CHUNK + 1];
    bool synced;
    int r = 0;

    while (n > 0) { /* in chunks the sign buffer holds; the sync can come only with the first */
        size_t chunk = n < SIM_SECOC_CHUNK ? n : SIM_SECOC_CHUNK;
        size_t k = node_secoc_sign(ns, f, chunk, now_us, out, &synced);

        for (size_t i = 0; i < k; i++) {
            int e;

            if (out[i].flags & CANFD_FDF) {
                e = membus_send_fd(b, port, &out[i]);
            } else {
                struct can_frame c = { .can_id = out[i].can_id, .len = out[i].len };

                memcpy(c.data, out[i].data, c.len);
                e = membus_send(b, port, &c);
            }
            if (e < 0)
                r = e;
        }
        f += chunk;
        n -= chunk;
    }
    return r;
}

int sim_secoc_rx(node_secoc_t *ns, const struct canfd_frame *in, bool fd, uint64_t now_us,
                 struct can_frame *out)
{
    can_rx_t rx;

    memset(&rx, 0, sizeof(rx));
    rx.fdframe = *in;
    rx.fd = fd;
    return node_secoc_rx(ns, &rx, now_us, out);
}

int sim_secoc_add_sync_filters(struct can_filter *filt, size_t n, size_t max)
{
    if (n + ECBS_SECOC_SYNC_COUNT > max)
        return -ENOSPC;
    for (size_t i = 0; i < ECBS_SECOC_SYNC_COUNT; i++)
        filt[n++] =
            (struct can_filter){ ecbs_secoc_syncs[i].sync_id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG };
    return (int)n;
}
