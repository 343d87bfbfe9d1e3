/* gait.h (host) - a gait in double precision, and its text file format */
/* SPDX-License-Identifier: MIT */
#ifndef HOST_GAIT_H
#define HOST_GAIT_H

#define GAIT_D_MAX_DEGREE 6

/* Informative facts the gait tool found (0 when unknown); the controller never reads them. */
typedef struct {
    double step_length_m;
    double speed_m_s;
    double delta2;            /* restricted Poincare map slope delta^2 (docs/gait.md) */
    double peak_u1_nm;        /* peak |u1|, |u2| along the zero dynamics */
    double peak_u2_nm;
    double min_clearance_m;   /* min swing-foot height away from the two touches */
    double impact_fz_ns;      /* vertical ground impulse at impact (N s) */
    double impact_friction;   /* |Fx/Fz| of the impact impulse */
    double g_m_s2;            /* gravity the facts were computed with */
} gait_facts_t;

/* Same meaning as firmware/gait.h's gait_fx_t, in double (rad). File format: docs/gait.md. */
typedef struct {
    int degree;                                /* M, 3..6 */
    double alpha_rad[2][GAIT_D_MAX_DEGREE + 1]; /* [0] torso theta3, [1] swing theta2 */
    double theta1_plus_rad;                    /* s = 0 */
    double theta1_minus_rad;                   /* s = 1 */
    /* Optional facts the gait tool found (0 when unknown): */
    double dtheta1_minus_rad_s;                /* fixed-point pre-impact stance rate */
    double period_s;
    char name[32];
    gait_facts_t facts;
} gait_t;

#endif /* HOST_GAIT_H */
