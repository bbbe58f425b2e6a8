/*
 * test_node_rx_index.c - node_rx's look-up of a frame's entry (common/node_rx.c):
 * a table per standard identifier instead of a walk over the receiver list.
 *
 * For each node's generated receiver list, every one of the 2 048 standard
 * identifiers is offered: a valid frame (built with the message's own sender
 * side, msg_io) for an identifier the list reads must come back as the index
 * a walk over the list finds first; every other identifier, a
 * CyclicIfActive entry, the same identifier as an extended, RTR or error
 * frame must come back -ENOENT and be counted as foreign.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <errno.h>

#include <cmocka.h>

#include "ecbs_msgs.h"
#include "msg_io.h"
#include "node_rx.h"

/* The entry a walk over @ids finds for standard identifier @id, or -ENOENT. */
static int walk(const ecbs_rx_id_t *ids, size_t n, uint32_t id)
{
    for (size_t i = 0; i < n; i++)
        if (ids[i].frame_id == id && !ids[i].is_extended && !ids[i].if_active)
            return (int)i;
    return -ENOENT;
}

/* A frame of message @id the receiver accepts: zero raw values, counter and CRC from msg_io's sender. */
static void valid_frame(uint32_t id, struct can_frame *f)
{
    msg_tx_t tx;
    uint64_t raw[64] = { 0 };

    assert_int_equal(msg_tx_init(&tx, id), 0);
    assert_int_equal(msg_tx_frame(&tx, raw, f), 0);
}

static void check_list(const ecbs_rx_id_t *ids, size_t n)
{
    static node_rx_t r; /* 2 KiB of table: not on the stack */
    uint64_t phys[64];
    uint32_t foreign = 0;
    int found = 0;

    assert_int_equal(node_rx_init(&r, ids, n), 0);
    for (uint32_t id = 0; id <= CAN_SFF_MASK; id++) {
        int want = walk(ids, n, id);
        struct can_frame f = { .can_id = id, .len = 8 };

        if (want >= 0) {
            valid_frame(id, &f);
            assert_int_equal(node_rx_frame(&r, &f, 1000, phys), want);
            found++;
            /* the same identifier with a flag is never this entry */
            const canid_t flags[] = { CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG };
            for (size_t k = 0; k < sizeof flags / sizeof flags[0]; k++) {
                struct can_frame g = f;

                g.can_id |= flags[k];
                assert_int_equal(node_rx_frame(&r, &g, 1000, phys), -ENOENT);
                assert_int_equal(r.foreign, ++foreign);
            }
        } else {
            assert_int_equal(node_rx_frame(&r, &f, 1000, phys), -ENOENT);
            assert_int_equal(r.foreign, ++foreign);
        }
    }
    for (size_t i = 0; i < n; i++)
        if (!ids[i].if_active)
            found--;
    assert_int_equal(found, 0); /* every entry of the list was reached */
}

/* Cases: the four nodes' receiver lists from the DBC (the plant's: 13 entries, CyclicIfActive among them). */
static void test_every_standard_id(void **state)
{
    (void)state;
    check_list(ecbs_ebc_rx_ids, ECBS_EBC_RX_COUNT);
    check_list(ecbs_gen_rx_ids, ECBS_GEN_RX_COUNT);
    check_list(ecbs_bms_rx_ids, ECBS_BMS_RX_COUNT);
    check_list(ecbs_plant_rx_ids, ECBS_PLANT_RX_COUNT);
}

/* Cases: a list whose one entry is CyclicIfActive: its identifier is foreign, as for the walk. */
static void test_if_active_entry_is_foreign(void **state)
{
    static node_rx_t r;
    ecbs_rx_id_t one = ecbs_ebc_rx_ids[0];
    struct can_frame f;
    uint64_t phys[64];

    (void)state;
    one.if_active = true;
    assert_int_equal(node_rx_init(&r, &one, 1), 0);
    valid_frame(one.frame_id, &f);
    assert_int_equal(node_rx_frame(&r, &f, 1000, phys), -ENOENT);
    assert_int_equal(r.foreign, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_standard_id),
        cmocka_unit_test(test_if_active_entry_is_foreign),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
