/*
 * sim_secoc.h - the security profile ([bus] security = secoc,
 * docs/SECURITY.md) on ecbs-sim's in-memory bus.
 *
 * Each program of the simulation (EBC, GEN, BMS, PLANT) gets the profile
 * its daemon would get: the same key file and freshness file
 * (common/node_secoc.h), its frames signed into CAN FD frames at the model
 * time its daemon signs with in lockstep, its sync when due, every frame it
 * receives checked by the same link code before its I/O layer sees it. So
 * the in-memory bus carries the frames vcan carries: the secured messages
 * as CAN FD with their freshness and MAC, the syncs, the rest classical.
 */
#ifndef ECBS_SIM_SECOC_H
#define ECBS_SIM_SECOC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <linux/can.h>

#include "bus_supervise.h"
#include "membus.h"
#include "node_secoc.h"

/*
 * sim_secoc_config() - the [bus] section of @config (NULL: none) and the
 * --set bus.* of @sets into @cfg. Return: 0; -errno with a message in @err.
 */
int sim_secoc_config(bus_cfg_t *cfg, const char *config, const char *const *sets, int nsets, char *err,
                     size_t err_len);

/*
 * sim_secoc_send() - @n classical frames of the program behind @ns as its
 * daemon would put them on the bus at @now_us (the sync first when due,
 * secured ones signed), queued on @b from @port.
 * Return: 0, or -ENOBUFS if the bus queue was full.
 */
int sim_secoc_send(node_secoc_t *ns, membus_t *b, int port, const struct can_frame *f, size_t n,
                   uint64_t now_us);

/*
 * sim_secoc_rx() - a frame from the bus (@fd: CAN FD) checked at @now_us as
 * the daemon checks it. Return: 1 and @out for the program's I/O layer, 0
 * when there is nothing for it (a sync, a refused frame of no message).
 */
int sim_secoc_rx(node_secoc_t *ns, const struct canfd_frame *in, bool fd, uint64_t now_us,
                 struct can_frame *out);

/*
 * sim_secoc_add_sync_filters() - append the syncs' exact-id filters to
 * @filt (holding @n of @max), as the daemon's socket has them.
 * Return: the new count, or -ENOSPC.
 */
int sim_secoc_add_sync_filters(struct can_filter *filt, size_t n, size_t max);

#endif /* ECBS_SIM_SECOC_H */
