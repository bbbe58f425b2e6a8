/*
 * node_sched.c - a node's cyclic transmit side from its DBC transmit list. See node_sched.h.
 */
#include "node_sched.h"

#include <errno.h>
#include <string.h>

#include "ecbs_assert.h"
#include "node_heartbeat.h"

/* A fresh grid from @now_us, with every entry's GenMsgDelayTime as its event gap. */
static int sched_reset(node_sched_t *t, uint64_t now_us)
{
    int rc = tx_sched_init(&t->sched, t->table, t->n, t->slots, t->late_tol_us, now_us);

    for (size_t i = 0; rc == 0 && i < t->n; i++)
        rc = tx_sched_set_min_gap(&t->sched, i, t->ids[i].if_active ? 0u : t->ids[i].delay_time_ms);
    return rc;
}

int node_sched_init(node_sched_t *t, const ecbs_tx_id_t *ids, size_t n, node_fill_fn fill,
                    uint64_t late_tol_us)
{
    ECBS_ASSERT(t != NULL && ids != NULL && fill != NULL);
    memset(t, 0, sizeof(*t));
    if (n == 0 || n > NODE_SCHED_MAX)
        return -E2BIG;
    t->ids = ids;
    t->n = t->hb_index = n;
    t->fill = fill;
    t->late_tol_us = late_tol_us;
    for (size_t i = 0; i < n; i++) {
        /* An if_active entry keeps its index with period 0: event-only, never triggered here. */
        t->table[i] =
            (tx_sched_entry_t){ ids[i].frame_id, ids[i].if_active ? 0u : ids[i].cycle_time_ms, 0, NULL };
        int rc = ids[i].if_active ? 0 : msg_tx_init(&t->tx[i], ids[i].frame_id);
        if (rc != 0)
            return rc;
    }
    /* A valid (not yet started) schedule, so that a trigger before the first send is harmless. */
    return sched_reset(t, 0);
}

int node_sched_heartbeat(node_sched_t *t, size_t index, const node_rx_t *rx)
{
    ECBS_ASSERT(t != NULL && rx != NULL);
    if (index >= t->n || t->ids[index].if_active || !node_heartbeat_fits(t->tx[index].info))
        return -EINVAL;
    t->hb_index = index;
    t->hb_rx = rx;
    return 0;
}

int node_sched_start(node_sched_t *t, uint64_t now_us)
{
    ECBS_ASSERT(t != NULL);
    int rc = sched_reset(t, now_us);

    t->started = rc == 0;
    return rc;
}

/* Entry @index's payload into @f: the heartbeat from t->hb, any other from the node's fill. */
static int build(node_sched_t *t, size_t index, void *ctx, struct can_frame *f)
{
    uint8_t len = 0;
    int rc;

    if (index >= t->n || t->ids[index].if_active)
        return -EINVAL;
    if (index == t->hb_index) {
        rc = node_heartbeat_build(&t->tx[index], t->hb.state, t->hb.fault_code, t->hb.fault_count,
                                  node_rx_errors(t->hb_rx), f->data, &len);
    } else {
        ecbs_any_phys_t phys;

        ECBS_ASSERT(t->tx[index].info->phys_size <= sizeof(phys));
        memset(&phys, 0, t->tx[index].info->phys_size); /* what from_phys reads of it, not the whole union */
        rc = t->fill(ctx, index, &phys);
        if (rc == 0)
            rc = msg_tx_phys(&t->tx[index], &phys, f->data, &len);
    }
    f->can_id = t->table[index].frame_id;
    f->len = len;
    return rc;
}

int node_sched_build(node_sched_t *t, size_t index, void *ctx, struct can_frame *f)
{
    ECBS_ASSERT(t != NULL && f != NULL);
    memset(f, 0, sizeof(*f));
    if (build(t, index, ctx, f) != 0) {
        t->build_errors += t->build_errors < UINT32_MAX ? 1u : 0u;
        return -EINVAL;
    }
    return 0;
}

int node_sched_frames(node_sched_t *t, uint64_t now_us, void *ctx, struct can_frame *frames, size_t max)
{
    size_t due[NODE_SCHED_MAX];
    int k = 0;

    ECBS_ASSERT(t != NULL && (frames != NULL || max == 0));
    if (!t->started && node_sched_start(t, now_us) != 0)
        return 0;
    int n = tx_sched_due(&t->sched, now_us, due, max < NODE_SCHED_MAX ? max : NODE_SCHED_MAX);
    for (int i = 0; i < n; i++)
        if (node_sched_build(t, due[i], ctx, &frames[k]) == 0)
            k++;
    return k;
}
