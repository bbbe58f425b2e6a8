/*
 * node_heartbeat.h - the one heartbeat of every node.
 *
 * EBC_, GEN_, BMS_ and PLANT_Heartbeat have one layout in the DBC and one
 * meaning everywhere, written here once:
 *   State        the node's heartbeat state (its VAL_ table: INIT, RUNNING,
 *                DEGRADED, FAULT);
 *   FaultCode    the node's highest-priority fault (its own VAL_ table; NONE
 *                = 0), never NONE in DEGRADED or FAULT;
 *   FaultCount   fault events (rising edges) since start, saturating at the
 *                signal's maximum;
 *   RxErrorCount node_rx_errors() of the node's receive side: frames refused
 *                + frames with a value out of range + timeouts of the
 *                protected sources + frames the bus layer lost (node_rx.h).
 * The fields are found by these names in the generated signal table, so the
 * four messages share one builder; common/node_sched.h calls it for the
 * entry a node names as its heartbeat (node_sched_heartbeat()).
 */
#ifndef ECBS_NODE_HEARTBEAT_H
#define ECBS_NODE_HEARTBEAT_H

#include <stdbool.h>
#include <stdint.h>

#include "msg_io.h"

/* node_heartbeat_fits() - @info (a message of the generated table) has the four signals. */
bool node_heartbeat_fits(const ecbs_msg_info_t *info);

/*
 * node_heartbeat_build() - the heartbeat frame of sender @tx (a *_Heartbeat
 * message) as a tx_sched payload in @data[0..7] and @len.
 * Return: 0, or -EINVAL when @tx's message lacks one of the four signals or
 * cannot be packed.
 */
int node_heartbeat_build(msg_tx_t *tx, int state, int fault_code, uint32_t fault_count, uint16_t rx_errors,
                         uint8_t data[8], uint8_t *len);

#endif /* ECBS_NODE_HEARTBEAT_H */
