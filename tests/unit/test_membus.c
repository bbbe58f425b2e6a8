/*
 * test_membus.c - the simulator's in-memory bus keeps vcan's ordering rules.
 */
#include <errno.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "tools/sim/membus.h"

typedef struct {
    membus_t *bus;
    int self;
    canid_t seen[64];
    int n;
    canid_t reply_to; /* send id+1 when this id arrives */
} probe_t;

static void deliver(void *ctx, const struct can_frame *f)
{
    probe_t *p = ctx;

    p->seen[p->n++] = f->can_id;
    if (p->reply_to && f->can_id == p->reply_to) {
        struct can_frame r = { .can_id = f->can_id + 1, .len = 0 };

        membus_send(p->bus, p->self, &r);
    }
}

/*
 * Cases: a sender never receives its own frame; every other port sees
 * frames in the one global order; a frame sent from inside a delivery is
 * queued behind the frames already in flight (B's reply 0x11 to 0x10 comes
 * after 0x20, which A queued before the run); filters drop what they must
 * (C takes only 0x1x); a full queue refuses with -ENOBUFS and counts it.
 */
static void test_order_filters_and_replies(void **state)
{
    (void)state;
    static membus_t bus;
    probe_t a = { .bus = &bus }, b = { .bus = &bus, .reply_to = 0x10 }, c = { .bus = &bus };
    static const struct can_filter only_1x = { .can_id = 0x10, .can_mask = 0x7f0 };

    membus_init(&bus);
    a.self = membus_add_port(&bus, &(membus_port_t){ .name = "A", .deliver = deliver, .ctx = &a });
    b.self = membus_add_port(&bus, &(membus_port_t){ .name = "B", .deliver = deliver, .ctx = &b });
    c.self = membus_add_port(
        &bus,
        &(membus_port_t){ .name = "C", .filters = &only_1x, .n_filters = 1, .deliver = deliver, .ctx = &c });
    struct can_frame f10 = { .can_id = 0x10 }, f20 = { .can_id = 0x20 };

    membus_send(&bus, a.self, &f10);
    membus_send(&bus, a.self, &f20);
    assert_int_equal(membus_run(&bus), 2 + 1 + 2); /* B: 10, 20; C: 10; then 11 to A and C */
    assert_int_equal(a.n, 1);
    assert_int_equal(a.seen[0], 0x11);
    assert_int_equal(b.n, 2);
    assert_int_equal(b.seen[0], 0x10);
    assert_int_equal(b.seen[1], 0x20);
    assert_int_equal(c.n, 2);
    assert_int_equal(c.seen[0], 0x10);
    assert_int_equal(c.seen[1], 0x11);

    for (int i = 0; i < MEMBUS_QUEUE; i++)
        assert_int_equal(membus_send(&bus, a.self, &f20), 0);
    assert_int_equal(membus_send(&bus, a.self, &f20), -ENOBUFS);
    assert_int_equal(bus.dropped, 1);
}

/* What an FD-capable port saw: ids, the FD flag and the length of each frame. */
typedef struct {
    canid_t id[16];
    bool fd[16];
    uint8_t len[16];
    uint8_t last_byte[16];
    int n;
} fd_probe_t;

static void deliver_fd(void *ctx, const struct canfd_frame *f, bool fd)
{
    fd_probe_t *p = ctx;

    p->id[p->n] = f->can_id;
    p->fd[p->n] = fd;
    p->len[p->n] = f->len;
    p->last_byte[p->n++] = f->len > 0 ? f->data[f->len - 1] : 0;
}

/*
 * Cases: CAN FD frames keep their place in the one order; a port with
 * deliver_fd gets both kinds (the classical ones flagged as such, their
 * bytes intact), a port with only deliver never an FD frame (a socket
 * without CAN_RAW_FD_FRAMES); filters apply to FD frames too; the sender
 * gets neither.
 */
static void test_fd_frames(void **state)
{
    (void)state;
    static membus_t bus;
    fd_probe_t x = { 0 }, z = { 0 };
    probe_t y = { .bus = &bus };
    static const struct can_filter only_1x = { .can_id = 0x10, .can_mask = 0x7f0 };

    membus_init(&bus);
    int px = membus_add_port(&bus, &(membus_port_t){ .name = "X", .deliver_fd = deliver_fd, .ctx = &x });
    y.self = membus_add_port(&bus, &(membus_port_t){ .name = "Y", .deliver = deliver, .ctx = &y });
    (void)membus_add_port(
        &bus, &(membus_port_t){
                  .name = "Z", .filters = &only_1x, .n_filters = 1, .deliver_fd = deliver_fd, .ctx = &z });
    struct can_frame c = { .can_id = 0x10, .len = 8, .data = { 1, 2, 3, 4, 5, 6, 7, 8 } };
    struct canfd_frame fd = { .can_id = 0x11, .len = 16, .flags = CANFD_FDF | CANFD_BRS };

    fd.data[15] = 0xAB;
    assert_int_equal(membus_send(&bus, y.self, &c), 0);
    assert_int_equal(membus_send_fd(&bus, y.self, &fd), 0);
    fd.can_id = 0x20;
    assert_int_equal(membus_send_fd(&bus, px, &fd), 0);
    assert_int_equal(membus_run(&bus), 2 + 2 + 0); /* X: 10, 11; Z: 10, 11; 20 (FD, from X) to nobody */
    assert_int_equal(x.n, 2);
    assert_int_equal(x.id[0], 0x10);
    assert_false(x.fd[0]);
    assert_int_equal(x.len[0], 8);
    assert_int_equal(x.last_byte[0], 8);
    assert_int_equal(x.id[1], 0x11);
    assert_true(x.fd[1]);
    assert_int_equal(x.len[1], 16);
    assert_int_equal(x.last_byte[1], 0xAB);
    assert_int_equal(z.n, 2);
    assert_int_equal(y.n, 0); /* Y sent 10 and 11 and takes no FD frame: not 0x20 either */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order_filters_and_replies),
        cmocka_unit_test(test_fd_frames),
    };

    return cmocka_run_group_tests_name("membus", tests, NULL, NULL);
}
