/* fuzz_can_rx.c - libFuzzer: every decoder of bus bytes (reply, command, special, IMU, policy rx, drive rx) */
/* SPDX-License-Identifier: MIT */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "hal/can/can_policy.h"
#include "host_sim/world/drive.h"
#include "hal/can/can_config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Input: a sequence of 13-byte records (id 4 bytes LE, dlc 1, data 8), fed to the host
 * policy and to a drive, with decoded values checked against their ranges. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    can_policy_config_t pc;
    can_policy_config_default(&pc);
    can_policy_t p;
    can_policy_init(&p, &pc, 0);
    (void)can_policy_set_motor(&p, true, 0);
    drive_config_t dc;
    drive_config_default(&dc, 1);
    drive_t d;
    drive_init(&d, &dc);
    uint64_t t = 0;
    for (size_t off = 0; off + 13 <= size && off < 13 * 256; off += 13) {
        can_frame8_t f;
        f.id = (uint32_t)data[off] | (uint32_t)data[off + 1] << 8 | (uint32_t)data[off + 2] << 16 |
               (uint32_t)data[off + 3] << 24;
        f.dlc = data[off + 4] % 9u;
        memcpy(f.data, data + off + 5, 8);
        if (f.id & CAN_PROTO_FLAG_ERR) can_policy_error_frame(&p, f.id);
        else (void)can_policy_rx(&p, &f, t);
        can_reply_t r;
        can_proto_unpack_reply(&CAN_PROTO_JOINT_RANGES[0], f.data, &r);
        if (r.p_rad < CAN_PROTO_JOINT_RANGES[0].p_min_rad || r.p_rad > CAN_PROTO_JOINT_RANGES[0].p_max_rad) __builtin_trap();
        can_cmd_t c;
        can_proto_unpack_cmd(&CAN_PROTO_JOINT_RANGES[0], f.data, &c);
        if (c.t_ff_nm < CAN_PROTO_JOINT_RANGES[0].t_min_nm || c.t_ff_nm > CAN_PROTO_JOINT_RANGES[0].t_max_nm) __builtin_trap();
        (void)can_proto_special_kind(f.data);
        (void)can_proto_pos_to_q2_29(r.p_rad);
        can_imu_msg_t m;
        (void)can_imu_unpack(&f, &m);
        can_frame8_t rep;
        f.id &= 0x7FFu | CAN_PROTO_FLAG_EFF | CAN_PROTO_FLAG_RTR;
        if (drive_on_frame(&d, &f, t, &rep) && rep.dlc != 8) __builtin_trap();
        double tau = drive_torque_nm(&d, t);
        if (!(tau >= -65.0 && tau <= 65.0)) __builtin_trap();
        t += 1000;
        can_policy_end_tick(&p, t);
    }
    return 0;
}
