/*
 * node_master.c - the lockstep time master as a mode of the daemon shell.
 * See node_master.h.
 */
#include "node_master.h"

#include <inttypes.h>

#include "log.h"
#include "node_daemon.h"
#include "node_secoc.h"

/* One master step: the tick's frames, PLANT_Sync last, in one send batch; the Sync kept for repeats. */
static void master_step(node_daemon_t *d)
{
    const node_desc_t *desc = d->desc;

    bool synced = false;

    d->tx.batching = 1;
    d->ticks++;
    if (desc->on_tick != NULL)
        desc->on_tick(desc->ctx, 0, &d->tx); /* model time: the master keeps its own */
    if (desc->master->model_now_us != NULL)
        d->last_now_us = desc->master->model_now_us(desc->ctx);
    for (size_t i = 0; i < d->tx.n_batch; i++)
        if (d->tx.batch[i].can_id == desc->sync_id) {
            d->master_sync = d->tx.batch[i];
            d->have_master_sync = 1;
            synced = true;
        }
    (void)node_tx_flush(&d->tx);
    if (d->secoc != NULL) /* burst logging on model time, as the profile's checks run on it */
        node_secoc_poll(d->secoc, d->last_now_us);
    if (synced) /* our own Sync moves the [fault] entries' model time on */
        node_daemon_faults_own(d, &d->master_sync);
    d->tx.batching = 0;
    d->master_waiting = 1;
    d->master_clock_started = 0;
}

int node_master_turn(node_daemon_t *d, int timeout_ms)
{
    const node_master_t *m = d->desc->master;

    if (!d->master_waiting) {
        if (m->done != NULL && m->done(d->desc->ctx)) {
            node_daemon_stop(d);
            return 0;
        }
        master_step(d);
    }
    return timeout_ms < 0 || timeout_ms > NODE_MASTER_POLL_ms ? NODE_MASTER_POLL_ms : timeout_ms;
}

static void master_fail(node_daemon_t *d)
{
    const lockstep_master_t *ls = d->desc->master->ls;
    char missing[64];

    lockstep_master_missing(ls, missing, sizeof(missing));
    log_error("lockstep: no ack for tick %" PRIu32 " from %s within %" PRIu64
              " ms; is it running with --lockstep on %s?",
              ls->tick, missing, ls->timeout_us / 1000u, d->ifname);
    d->failed = 1;
    node_daemon_stop(d);
}

/*
 * The clock is read only when a wake-up leaves the tick unanswered (normally
 * the bell of the chain's last Ack completes it at once), so the Ack timeout
 * counts from that first unanswered wake-up: at most one poll later than the
 * Sync.
 */
void node_master_woken(node_daemon_t *d)
{
    const node_master_t *m = d->desc->master;

    if (!d->master_waiting)
        return;
    if (!lockstep_master_complete(m->ls))
        node_daemon_drain(d); /* no bell: the Acks that did come are on the data socket */
    if (lockstep_master_complete(m->ls)) {
        d->master_waiting = 0;
        return;
    }
    uint64_t now_us = node_daemon_clock_us(d);

    if (!d->master_clock_started) {
        lockstep_master_wait_from(m->ls, now_us);
        d->master_clock_started = 1;
    }
    /* The first tick: a node may still be opening its socket. Nodes ack a repeated Sync without stepping. */
    if (d->ticks == 1 && now_us - d->master_start_us < m->startup_timeout_us) {
        if (d->have_master_sync && now_us - d->master_last_sync_us > NODE_MASTER_RESYNC_us) {
            if (d->secoc !=
                NULL) /* model time stands still: a node that came late needs the profile's sync */
                node_secoc_resync(d->secoc);
            (void)node_tx_send(&d->tx, &d->master_sync);
            d->master_last_sync_us = now_us;
        }
        return;
    }
    if (d->ticks == 1 || lockstep_master_timed_out(m->ls, now_us))
        master_fail(d);
}

void node_master_rt_stepped(node_daemon_t *d)
{
    const node_master_t *m = d->desc->master;

    if (m->done != NULL && m->done(d->desc->ctx))
        node_daemon_stop(d);
}
