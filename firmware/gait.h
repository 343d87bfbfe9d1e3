/* gait.h - a gait as the firmware compiles it in: Bezier virtual constraints in fixed point */
/* SPDX-License-Identifier: MIT */
#ifndef GAIT_H
#define GAIT_H

#include <stdint.h>

#include "model/fx.h"

/*
 * Virtual constraints (docs/controller.md): actuated outputs q_a = (theta3, theta2),
 * desired values h_d(s) = (b_torso(s), b_swing(s)), Bezier polynomials of degree M
 * (3..6) in the phase s = (theta1 - theta1_plus) / (theta1_minus - theta1_plus),
 * clamped to [0, 1]. y = q_a - h_d(s).
 *
 * Coefficients alpha[k][i], k = 0 torso (theta3), k = 1 swing (theta2), i = 0..M, in
 * rad. Generated headers (firmware/gait_*.h, written by biped-gait) fill this struct.
 */
#define GAIT_MAX_DEGREE 6
#define GAIT_NOUT 2
#define GAIT_OUT_TORSO 0
#define GAIT_OUT_SWING 1

typedef struct {
    int32_t degree;                                  /* M, 3..GAIT_MAX_DEGREE */
    q2_29_t alpha_rad[GAIT_NOUT][GAIT_MAX_DEGREE + 1]; /* unused entries are 0 */
    q2_29_t theta1_plus_rad;                         /* stance angle at s = 0 (step start) */
    q2_29_t theta1_minus_rad;                        /* stance angle at s = 1 (step end) */
    q5_26_t ds_dtheta1_per_rad;                      /* 1 / (theta1_minus - theta1_plus) */
} gait_fx_t;

#endif /* GAIT_H */
