/*
 * node_heartbeat.c - one heartbeat builder for every node. See node_heartbeat.h.
 */
#include "node_heartbeat.h"

#include <errno.h>
#include <string.h>

/* Write @phys, clamped into the signal's DBC range, into its raw field of @raw. */
static void put(const ecbs_sig_info_t *s, uint8_t *raw, double phys)
{
    if (!(phys >= s->minimum))
        phys = s->minimum;
    if (phys > s->maximum)
        phys = s->maximum;
    uint64_t v = s->encode(phys);
    uint8_t u8 = (uint8_t)v;
    uint16_t u16 = (uint16_t)v;
    uint32_t u32 = (uint32_t)v;

    switch (s->field_size) { /* the field's own width: the struct is the generated one */
    case 1:
        memcpy(raw + s->field_offset, &u8, 1);
        break;
    case 2:
        memcpy(raw + s->field_offset, &u16, 2);
        break;
    case 4:
        memcpy(raw + s->field_offset, &u32, 4);
        break;
    default:
        memcpy(raw + s->field_offset, &v, 8);
        break;
    }
}

static const char *const names[] = { "State", "FaultCode", "FaultCount", "RxErrorCount" };

/* Which of the four signals @info has (bit k for names[k]); with @values, also write them into @raw. */
static unsigned fields(const ecbs_msg_info_t *info, const double *values, uint8_t *raw)
{
    unsigned found = 0;

    for (size_t i = 0; i < info->signal_count; i++) {
        const ecbs_sig_info_t *s = &ecbs_sig_table[info->first_signal + i];
        for (unsigned k = 0; k < 4; k++) {
            if (strcmp(s->name, names[k]) == 0) {
                if (values != NULL)
                    put(s, raw, values[k]);
                found |= 1u << k;
            }
        }
    }
    return found;
}

bool node_heartbeat_fits(const ecbs_msg_info_t *info)
{
    return info != NULL && fields(info, NULL, NULL) == 0xFu;
}

int node_heartbeat_build(msg_tx_t *tx, int state, int fault_code, uint32_t fault_count, uint16_t rx_errors,
                         uint8_t data[8], uint8_t *len)
{
    const double values[] = { state, fault_code, fault_count, rx_errors };
    const ecbs_msg_info_t *info = tx->info;
    uint64_t raw_words[64]; /* room for the raw struct of any message, aligned */
    struct can_frame f;

    if (info->struct_size > sizeof(raw_words))
        return -EINVAL;
    memset(raw_words, 0, info->struct_size); /* what pack reads of it, not all 512 bytes a frame */
    if (fields(info, values, (uint8_t *)raw_words) != 0xFu || msg_tx_frame(tx, raw_words, &f) != 0)
        return -EINVAL;
    memcpy(data, f.data, sizeof(f.data));
    *len = f.len;
    return 0;
}
