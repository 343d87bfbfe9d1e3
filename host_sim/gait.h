/* gait.h (host) - a gait in double precision, and its text file format */
/* SPDX-License-Identifier: MIT */
#ifndef HOST_GAIT_H
#define HOST_GAIT_H

#define GAIT_D_MAX_DEGREE 6

/* Same meaning as firmware/gait.h's gait_fx_t, in double (rad). */
typedef struct {
    int degree;                                /* M, 3..6 */
    double alpha_rad[2][GAIT_D_MAX_DEGREE + 1]; /* [0] torso theta3, [1] swing theta2 */
    double theta1_plus_rad;                    /* s = 0 */
    double theta1_minus_rad;                   /* s = 1 */
    /* Optional facts the gait tool found (0 when unknown): */
    double dtheta1_minus_rad_s;                /* fixed-point pre-impact stance rate */
    double period_s;
    char name[32];
} gait_t;

#endif /* HOST_GAIT_H */
