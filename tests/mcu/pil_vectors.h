/* pil_vectors.h - layout of the processor-in-the-loop vectors that biped-pilgen generates and the MCU test images replay */
/* SPDX-License-Identifier: MIT */
#ifndef PIL_VECTORS_H
#define PIL_VECTORS_H

#include <stdint.h>

#include "../../model/fx.h"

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

#endif /* PIL_VECTORS_H */
