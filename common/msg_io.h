/*
 * msg_io.h - one message of the DBC, sent or received with its checks.
 *
 * Every node's I/O layer does the same three things per frame: look the
 * message up in the generated table (build/gen/ecbs_msgs.h), pack or unpack
 * it, and protect or check it end to end (common/e2e.h). This module does
 * them once, from the DBC's own attributes (DLC, cycle time, E2E data ID,
 * max counter step, timeout cycles), so no node writes them again.
 *
 * A message without E2E protection still gets a receive status: RX_OK while
 * frames of the right length keep arriving within timeout_cycles x cycle
 * time, RX_TIMEOUT otherwise, RX_ERROR after a frame of the wrong length
 * (until a good one arrives).
 *
 * Pure logic: frames and time come in as arguments.
 */
#ifndef ECBS_MSG_IO_H
#define ECBS_MSG_IO_H

#include <stdbool.h>
#include <stdint.h>

#include <linux/can.h>

#include "e2e.h"
#include "ecbs_msgs.h"
#include "rx_stall.h"
#include "rx_status.h"

typedef struct {
    const ecbs_msg_info_t *info;
    e2e_rx_t e2e;             /* protected messages */
    uint64_t timeout_us;      /* unprotected messages: derived from the DBC */
    uint64_t last_ok_us;      /* unprotected: last good frame */
    bool seen;                /* unprotected: a good frame arrived since the last timeout */
    rx_status_t plain_status; /* unprotected: the status */
    rx_stall_t stall;         /* unprotected: the receiver's stalls since last_ok_us */
    uint32_t frames;          /* frames offered */
    uint32_t accepted;        /* frames whose signals were usable */
    uint32_t rejected;        /* frames refused (length, CRC, counter, unpack) */
} msg_rx_t;

typedef struct {
    const ecbs_msg_info_t *info;
    e2e_cfg_t cfg;
    e2e_tx_t e2e;
    uint32_t sent; /* frames built */
} msg_tx_t;

/*
 * msg_rx_init() - receiver of message @frame_id (11-bit).
 * Return: 0; -ENOENT if the DBC has no such message; -EINVAL if its E2E
 * attributes are unusable.
 */
int msg_rx_init(msg_rx_t *m, uint32_t frame_id);

/*
 * msg_rx_frame() - check and unpack one received frame into @msg (the
 * message's generated struct, e.g. ecbs_ebc_brake_cmd_t).
 * Return: 0 if the signals may be used; -EBADMSG if the E2E check refused it
 * (CRC, stale or jumping counter); -EINVAL for a wrong length or id.
 * @msg is written only on success.
 */
int msg_rx_frame(msg_rx_t *m, const struct can_frame *f, uint64_t now_us, void *msg);

/* msg_rx_poll() - timeout check, once per tick; Return: the status. */
rx_status_t msg_rx_poll(msg_rx_t *m, uint64_t now_us);

/*
 * msg_rx_note_stall() - the receiver was not running from @from_us to @to_us:
 * not counted as silence of this input (e2e_note_stall(), common/rx_stall.h).
 */
void msg_rx_note_stall(msg_rx_t *m, uint64_t from_us, uint64_t to_us);

/* msg_rx_status() - the present receive status. */
rx_status_t msg_rx_status(const msg_rx_t *m);

/* msg_tx_init() - sender of message @frame_id. Return: 0, -ENOENT or -EINVAL as msg_rx_init(). */
int msg_tx_init(msg_tx_t *m, uint32_t frame_id);

/*
 * msg_tx_frame() - pack @msg (the generated struct) into @f and, for a
 * protected message, stamp counter and CRC. Return: 0 or -EINVAL.
 */
int msg_tx_frame(msg_tx_t *m, const void *msg, struct can_frame *f);

/*
 * msg_tx_phys() - the message's physical values @phys (its generated _phys_t)
 * to a frame: each value clamped into the DBC's [min|max] (NaN -> min), packed
 * and, when protected, stamped with counter and CRC; the payload into
 * @data[0..7] and its length into @len (the form tx_sched builders take).
 * Return: 0 or -EINVAL.
 */
int msg_tx_phys(msg_tx_t *m, const void *phys, uint8_t data[8], uint8_t *len);

#endif /* ECBS_MSG_IO_H */
