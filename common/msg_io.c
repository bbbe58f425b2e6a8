/*
 * msg_io.c - table-driven pack/unpack with E2E. See msg_io.h.
 */
#include "msg_io.h"

#include <errno.h>
#include <string.h>

static const ecbs_msg_info_t *lookup(uint32_t frame_id)
{
    return ecbs_msg_find(frame_id, false);
}

static e2e_cfg_t cfg_of(const ecbs_msg_info_t *info)
{
    e2e_cfg_t c = e2e_cfg_make(info->e2e_data_id, info->length, info->e2e_max_delta_counter,
                               info->e2e_timeout_cycles, info->cycle_time_ms);

    e2e_cfg_set_tolerance(&c, info->e2e_max_errors, info->e2e_window_cycles, info->cycle_time_ms);
    return c;
}

int msg_rx_init(msg_rx_t *m, uint32_t frame_id)
{
    const ecbs_msg_info_t *info = lookup(frame_id);

    memset(m, 0, sizeof(*m));
    if (info == NULL)
        return -ENOENT;
    m->info = info;
    m->plain_status = RX_TIMEOUT;
    if (info->e2e) {
        e2e_cfg_t cfg = cfg_of(info);

        return e2e_rx_init(&m->e2e, &cfg);
    }
    /* The same rule as E2E's default: three cycles without a frame is a timeout. */
    uint32_t cycles = info->e2e_timeout_cycles ? info->e2e_timeout_cycles : E2E_DEFAULT_TIMEOUT_CYC;

    m->timeout_us = (uint64_t)cycles * info->cycle_time_ms * 1000u;
    return 0;
}

int msg_rx_frame(msg_rx_t *m, const struct can_frame *f, uint64_t now_us, void *msg)
{
    const ecbs_msg_info_t *info = m->info;

    m->frames++;
    if ((f->can_id & CAN_SFF_MASK) != info->frame_id || (f->can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) ||
        f->len != info->length) {
        m->rejected++;
        if (info->e2e)
            (void)e2e_check(&m->e2e, f->data, f->len, now_us); /* counts WRONG_DLC, sets RX_ERROR */
        else if (m->plain_status == RX_OK)
            m->plain_status = RX_ERROR;
        return -EINVAL;
    }
    if (info->e2e && !e2e_result_is_good(e2e_check(&m->e2e, f->data, f->len, now_us))) {
        m->rejected++;
        return -EBADMSG;
    }
    /* The 8-byte form: the length was checked above (a short frame is refused and counted there). */
    if (info->unpack8(msg, f->data) != 0) {
        m->rejected++;
        return -EINVAL;
    }
    if (!info->e2e) {
        m->last_ok_us = now_us;
        rx_stall_frame(&m->stall);
        m->seen = true;
        m->plain_status = RX_OK;
    }
    m->accepted++;
    return 0;
}

rx_status_t msg_rx_poll(msg_rx_t *m, uint64_t now_us)
{
    if (m->info->e2e)
        return e2e_poll(&m->e2e, now_us);
    if (!m->seen ||
        (m->timeout_us > 0 && rx_stall_silence_us(&m->stall, m->last_ok_us, now_us) > m->timeout_us)) {
        m->plain_status = RX_TIMEOUT;
        m->seen = false;
    }
    return m->plain_status;
}

void msg_rx_note_stall(msg_rx_t *m, uint64_t from_us, uint64_t to_us)
{
    if (m->info->e2e)
        e2e_note_stall(&m->e2e, from_us, to_us);
    else if (m->seen)
        rx_stall_note(&m->stall, m->last_ok_us, from_us, to_us);
}

rx_status_t msg_rx_status(const msg_rx_t *m)
{
    return m->info->e2e ? e2e_rx_status(&m->e2e) : m->plain_status;
}

int msg_tx_init(msg_tx_t *m, uint32_t frame_id)
{
    const ecbs_msg_info_t *info = lookup(frame_id);

    memset(m, 0, sizeof(*m));
    if (info == NULL)
        return -ENOENT;
    m->info = info;
    e2e_tx_init(&m->e2e);
    if (info->e2e) {
        m->cfg = cfg_of(info);
        return e2e_cfg_valid(&m->cfg);
    }
    return 0;
}

int msg_tx_frame(msg_tx_t *m, const void *msg, struct can_frame *f)
{
    const ecbs_msg_info_t *info = m->info;

    memset(f, 0, sizeof(*f));
    f->can_id = info->frame_id;
    f->len = info->length;
    if (info->pack8(f->data, msg) != (int)info->length) /* all 8 bytes: 0 past the length */
        return -EINVAL;
    if (info->e2e && e2e_protect(&m->cfg, &m->e2e, f->data, f->len) != 0)
        return -EINVAL;
    m->sent++;
    return 0;
}

int msg_tx_phys(msg_tx_t *m, const void *phys, uint8_t data[8], uint8_t *len)
{
    uint64_t raw[64]; /* room for the raw struct of any message */
    struct can_frame f;

    if (m->info->struct_size > sizeof(raw))
        return -EINVAL;
    m->info->from_phys(phys, raw);
    if (msg_tx_frame(m, raw, &f) != 0)
        return -EINVAL;
    memcpy(data, f.data, sizeof(f.data));
    *len = f.len;
    return 0;
}
