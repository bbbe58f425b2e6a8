/*
 * node_secoc.h - the security profile in a node daemon's shell
 * (common/node_daemon.c): key file and freshness file at start, the CAN FD
 * send path (the node's sync when due, its secured frames signed), the
 * receive path (frames checked and turned back into the classical frames
 * the node's I/O layer reads), burst logging and the peers' trips saved.
 *
 * An authentication failure of a secured message is handed on to the node
 * as that message's frame with its E2E CRC byte inverted: the node's E2E
 * receiver refuses it as it refuses any corrupt frame, so it goes through the
 * same tolerance (an isolated one is counted and held over, a stream of them
 * makes the input RX_ERROR and the node takes its safe reaction), and it is
 * counted in the node's receive errors (the heartbeat's RxErrorCount). The
 * security counters themselves are logged once per burst and at exit.
 */
#ifndef ECBS_NODE_SECOC_H
#define ECBS_NODE_SECOC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "bus_supervise.h"
#include "can_socket.h"
#include "secoc_link.h"

#define NODE_SECOC_KEY_DIR       "/etc/ecbs/keys"
#define NODE_SECOC_FRESHNESS_DIR "/var/lib/ecbs"

typedef struct node_secoc {
    secoc_link_t link;
    secoc_state_t state;
    char fv_path[256];
    char key_path[256];
} node_secoc_t;

/*
 * node_secoc_open() - load @cfg's key file (checked: owner, mode, key id) and
 * take the next trip from its freshness file, for DBC node @node.
 * Return: 0; -errno with a message naming the file in @err (the daemon
 * exits 2: a configuration error).
 */
int node_secoc_open(node_secoc_t *ns, const bus_cfg_t *cfg, const char *node, char *err, size_t err_len);

/* node_secoc_close() - log the counters, release the key. */
void node_secoc_close(node_secoc_t *ns);

/*
 * node_secoc_sign() - what @n classical frames become on the bus at @now_us,
 * into @out (room for @n + 1): the node's sync first when one is due
 * (*@synced then true), then each frame (a secured one signed as CAN FD, any
 * other unchanged); a frame that cannot be signed is left out. Return: how
 * many frames @out holds. ecbs-sim's bus takes them as they are.
 */
size_t node_secoc_sign(node_secoc_t *ns, const struct can_frame *f, size_t n, uint64_t now_us,
                       struct canfd_frame *out, bool *synced);

/*
 * node_secoc_send_many() - send @n classical frames through @s as the
 * profile wants (secured ones signed as CAN FD), the node's sync first when
 * one is due at @now_us. Return: as can_sock_send_many() for the @n frames.
 */
int node_secoc_send_many(node_secoc_t *ns, can_sock_t *s, const struct can_frame *f, size_t n,
                         uint64_t now_us);

/*
 * node_secoc_rx() - check a received frame. Return: 1 and @out to hand to
 * the node (authentic, unsecured, or a refused secured frame made to fail
 * its E2E check); 0 when there is nothing for the node (a sync, or a
 * refused frame of no message).
 */
int node_secoc_rx(node_secoc_t *ns, const can_rx_t *rx, uint64_t now_us, struct can_frame *out);

/* node_secoc_resync() - send the sync with the next frames, due or not (a sender repeating its start-up
 * frame). */
void node_secoc_resync(node_secoc_t *ns);

/* node_secoc_poll() - once a tick or so: log burst starts and ends, save new peer trips. */
void node_secoc_poll(node_secoc_t *ns, uint64_t now_us);

#endif /* ECBS_NODE_SECOC_H */
