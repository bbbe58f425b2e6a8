/*
 * node_rx.c - one receive dispatch for every node, over its DBC receiver list. See node_rx.h.
 */
#include "node_rx.h"

#include <errno.h>
#include <string.h>

#include "ecbs_assert.h"

int node_rx_init(node_rx_t *r, const ecbs_rx_id_t *ids, size_t n)
{
    ECBS_ASSERT(r != NULL && (ids != NULL || n == 0));
    memset(r, 0, sizeof(*r));
    if (n > NODE_RX_MAX)
        return -E2BIG;
    r->ids = ids;
    r->n = n;
    for (size_t i = 0; i < n; i++) {
        int rc = ids[i].if_active ? 0 : msg_rx_init(&r->rx[i], ids[i].frame_id);
        if (rc != 0)
            return rc;
    }
    /* Backwards, so that of two entries with one identifier the first is found, as a walk finds it. */
    for (size_t i = n; i-- > 0;)
        if (!ids[i].is_extended && !ids[i].if_active && ids[i].frame_id <= CAN_SFF_MASK)
            r->std_index[ids[i].frame_id] = (uint8_t)(i + 1);
    return 0;
}

static int index_of(const node_rx_t *r, const struct can_frame *f)
{
    bool ext = (f->can_id & CAN_EFF_FLAG) != 0;
    uint32_t id = f->can_id & (ext ? CAN_EFF_MASK : CAN_SFF_MASK);

    if (f->can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG))
        return -ENOENT;
    if (!ext)
        return r->std_index[id] != 0 ? (int)r->std_index[id] - 1 : -ENOENT;
    for (size_t i = 0; i < r->n; i++)
        if (r->ids[i].frame_id == id && r->ids[i].is_extended == ext && !r->ids[i].if_active)
            return (int)i;
    return -ENOENT;
}

int node_rx_frame(node_rx_t *r, const struct can_frame *f, uint64_t now_us, void *phys)
{
    /* Room for the raw struct of any message: the largest has one field per signal, at most 8 bytes each. */
    uint64_t raw[64];
    int i, rc;

    ECBS_ASSERT(r != NULL && f != NULL && phys != NULL);
    r->frames++;
    if ((i = index_of(r, f)) < 0) {
        r->foreign++;
        return i;
    }
    const ecbs_msg_info_t *info = r->rx[i].info;
    ECBS_ASSERT(info->struct_size <= sizeof(raw));
    if ((rc = msg_rx_frame(&r->rx[i], f, now_us, raw)) != 0) {
        r->rejected++;
        return rc;
    }
    if (info->to_phys(raw, phys) != 0)
        r->out_of_range++;
    return i;
}

rx_status_t node_rx_poll(node_rx_t *r, size_t index, uint64_t now_us)
{
    /* rx[index].info is set exactly for the entries that are not if_active (node_rx_init()) */
    ECBS_ASSERT(r != NULL && index < r->n && r->rx[index].info != NULL);
    return msg_rx_poll(&r->rx[index], now_us);
}

void node_rx_note_stall(node_rx_t *r, uint64_t from_us, uint64_t to_us)
{
    ECBS_ASSERT(r != NULL);
    for (size_t i = 0; i < r->n; i++)
        if (!r->ids[i].if_active)
            msg_rx_note_stall(&r->rx[i], from_us, to_us);
}

rx_status_t node_rx_status(const node_rx_t *r, size_t index)
{
    ECBS_ASSERT(r != NULL && index < r->n && !r->ids[index].if_active);
    return msg_rx_status(&r->rx[index]);
}

/* One process, one bus: the shell's count of frames lost below every node_rx_t. */
static uint64_t bus_lost;

void node_rx_note_bus_lost(uint64_t total)
{
    bus_lost = total;
}

uint16_t node_rx_errors(const node_rx_t *r)
{
    uint64_t n = (uint64_t)r->rejected + r->out_of_range + bus_lost;

    for (size_t i = 0; i < r->n; i++)
        if (!r->ids[i].if_active && r->rx[i].info->e2e)
            n += e2e_rx_counters(&r->rx[i].e2e)->timeouts;
    return n > UINT16_MAX ? UINT16_MAX : (uint16_t)n;
}
