/* pil_link_vec.h - a walk's CAN bus as the host side saw it (biped-pilgen link), replayed to the MCU's drive link by tests/mcu/pil_link.c */
/* SPDX-License-Identifier: MIT */
#ifndef PIL_LINK_VEC_H
#define PIL_LINK_VEC_H

#include <stdint.h>

/*
 * biped-pilgen link runs the firmware in hal/sim with the in-process CAN wire (biped-sim
 * --wire can: the same can_policy as the MCU's link_can.c) and records, in bus order, every
 * frame the host side sent (commands and polls) and took in (replies, IMU frames), each tagged
 * with its drain: the number of ticks the host side had ended before the frame (a frame
 * received is tagged with the drain that took it in). The MCU image feeds the received frames
 * to its drive link drain by drain and requires every frame the link sends to be the next
 * recorded one of the same drain, bit for bit.
 */
#define PIL_LINK_RX 0x80000000u /* in drain: received by the host side (else sent by it) */
typedef struct {
    uint32_t drain; /* PIL_LINK_RX | drain index */
    uint16_t id;
    uint8_t dlc;
    uint8_t data[8];
} pil_link_frame_t;

/* the end of the recorded run: the firmware's telemetry and the host side's policy */
typedef struct {
    int32_t state;
    uint32_t stance_swaps, fault_code, fw_ticks, walk_ticks;
    uint32_t walk_cmd_drain; /* FW_CMD_WALK was issued right after this drain's tick */
    int32_t policy_mode;
    uint32_t tx_frames, rx_frames, rx_replies, rx_imu;
} pil_link_final_t;

extern const uint32_t pil_link_ticks;   /* hal_wait_next_tick calls of the run */
extern const uint32_t pil_link_nframes;
extern const pil_link_frame_t pil_link_frames[];
extern const pil_link_final_t pil_link_final;

#endif /* PIL_LINK_VEC_H */
