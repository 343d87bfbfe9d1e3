/* can_imu.c - the torso IMU frame: int24 pitch and rate, counter, CRC-8/SAE-J1850 */
/* SPDX-License-Identifier: MIT */
#include "hal/can/can_imu.h"

#include "hal/can/can_config.h"

uint8_t can_imu_crc8(const uint8_t *bytes, unsigned n)
{
    uint32_t crc = 0xFFu;
    for (unsigned i = 0; i < n && i < 64u; i++) {
        crc ^= bytes[i];
        for (unsigned b = 0; b < 8u; b++)
            crc = (crc & 0x80u) ? ((crc << 1) ^ 0x1Du) & 0xFFu : (crc << 1) & 0xFFu;
    }
    return (uint8_t)(crc ^ 0xFFu);
}

/* q >> 8 rounded to nearest and saturated to int24. */
static uint32_t to_int24(int32_t q)
{
    int64_t v = ((int64_t)q + 128) >> 8; /* arithmetic shift: floor((q + 128) / 256) */
    if (v > 0x7FFFFF) v = 0x7FFFFF;
    if (v < -0x800000) v = -0x800000;
    return (uint32_t)v & 0xFFFFFFu;
}

static int32_t from_int24(const uint8_t *b)
{
    uint32_t u = ((uint32_t)b[0] << 16) | ((uint32_t)b[1] << 8) | b[2];
    int32_t v = (int32_t)(u & 0x7FFFFFu) - (int32_t)(u & 0x800000u);
    return v * 256; /* |v| <= 2^23: the product fits int32 */
}

static uint8_t frame_crc(const can_frame8_t *f)
{
    uint8_t buf[9];
    buf[0] = (uint8_t)((f->id >> 8) & 0x07u);
    buf[1] = (uint8_t)(f->id & 0xFFu);
    for (unsigned i = 0; i < 7u; i++) buf[2u + i] = f->data[i];
    return can_imu_crc8(buf, 9u);
}

void can_imu_pack(const can_imu_msg_t *m, can_frame8_t *f)
{
    uint32_t p = to_int24(m->pitch_rad), r = to_int24(m->pitch_rate_rad_s);
    f->id = CAN_CFG_ID_IMU;
    f->dlc = 8u;
    f->data[0] = (uint8_t)(p >> 16);
    f->data[1] = (uint8_t)(p >> 8);
    f->data[2] = (uint8_t)p;
    f->data[3] = (uint8_t)(r >> 16);
    f->data[4] = (uint8_t)(r >> 8);
    f->data[5] = (uint8_t)r;
    f->data[6] = (uint8_t)(((m->counter & 0xFu) << 4) | (m->status & 0xFu));
    f->data[7] = frame_crc(f);
}

can_proto_err_t can_imu_unpack(const can_frame8_t *f, can_imu_msg_t *m)
{
    if (f->id != CAN_CFG_ID_IMU) return CAN_PROTO_EID; /* also rejects EFF/RTR/ERR flags */
    if (f->dlc != 8u) return CAN_PROTO_EDLC;
    if (frame_crc(f) != f->data[7]) return CAN_PROTO_ECRC;
    m->pitch_rad = from_int24(&f->data[0]);
    m->pitch_rate_rad_s = from_int24(&f->data[3]);
    m->counter = (uint8_t)(f->data[6] >> 4);
    m->status = (uint8_t)(f->data[6] & 0xFu);
    return CAN_PROTO_OK;
}

can_proto_err_t can_imu_rx(can_imu_rx_t *rx, const can_frame8_t *f, can_imu_msg_t *m)
{
    can_imu_msg_t tmp;
    can_proto_err_t e = can_imu_unpack(f, &tmp);
    if (e != CAN_PROTO_OK) return e;
    if (rx->have_last) {
        uint32_t step = (uint32_t)(tmp.counter - rx->last_counter) & 0xFu;
        if (step == 0u) {
            rx->repeats++;
            return CAN_PROTO_ESTALE;
        }
        rx->gaps += step - 1u;
    }
    rx->have_last = true;
    rx->last_counter = tmp.counter;
    *m = tmp;
    return CAN_PROTO_OK;
}
