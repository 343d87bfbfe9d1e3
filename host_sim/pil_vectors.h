/* pil_vectors.h - layout of the processor-in-the-loop vectors that biped-pilgen generates and the MCU test images replay */
/* SPDX-License-Identifier: MIT */
#ifndef PIL_VECTORS_H
#define PIL_VECTORS_H

#include <stdint.h>

#include "model/fx.h"

/*
 * biped-pilgen (host_sim/cmd_pilgen.c) runs the control code built for x86-64 and writes its
 * inputs and outputs as a C array; the MCU image (tests/mcu/pil_*.c) runs the same C code
 * built for the Cortex-M on the same inputs and compares every output bit for bit.
 */

/* model_fx_qddot: state and input -> ddq and the error code. */
typedef struct {
    q2_29_t q_rad[3];
    q5_26_t dq_rad_s[3];
    q9_22_t u_nm[2];
    q8_23_t ddq_rad_s2[3]; /* expected: the host's output */
    int32_t err;           /* expected: the host's return value */
} pil_qddot_vec_t;

extern const uint32_t pil_qddot_count;
extern const pil_qddot_vec_t pil_qddot_vec[];

/*
 * fw_step: one control tick of a recorded walk (host simulator, hal/sim, firmware in the
 * loop). The inputs are the hal_sensors_t the firmware read and the tick's now_us, packed
 * losslessly (biped-pilgen checks that every tick unpacks to exactly what was read);
 * the expected output is the torque pair the host build of fw_step produced.
 */
#define PIL_FW_VALID_HIP_A 0x01u    /* hip[HAL_LEG_A].valid */
#define PIL_FW_VALID_HIP_B 0x02u
#define PIL_FW_VALID_IMU 0x04u      /* imu_pitch.valid */
#define PIL_FW_CONTACT_A 0x08u      /* foot_contact[HAL_LEG_A] */
#define PIL_FW_CONTACT_B 0x10u
#define PIL_FW_CONTACT_VALID 0x20u
#define PIL_FW_CMD_WALK 0x40u       /* fw_command(FW_CMD_WALK) was issued before this tick */
typedef struct {
    int32_t angle_rad[3];  /* q2_29_t: hip A, hip B, IMU pitch */
    int32_t rate_rad_s[3]; /* q5_26_t, same order */
    int32_t torque_nm[2];  /* expected: q9_22_t, indexed by HAL_LEG_* */
    uint32_t now_us;       /* the tick's time stamp (a trace is far shorter than 71 min) */
    uint16_t age_us[3];    /* same order as angle_rad */
    uint8_t flags;         /* PIL_FW_* */
    uint8_t drive_fault[2];
} pil_fw_vec_t;

/* The firmware's telemetry after the last tick, as the host computed it. */
typedef struct {
    int32_t state;         /* fw_state_t */
    uint32_t stance_swaps;
    uint32_t fault_code;
    uint32_t ticks;
    uint32_t walk_ticks;   /* ticks that ended in WALK */
} pil_fw_final_t;

extern const uint32_t pil_fw_count;
extern const pil_fw_vec_t pil_fw_vec[];
extern const pil_fw_final_t pil_fw_final;

#endif /* PIL_VECTORS_H */
