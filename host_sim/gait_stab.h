/* gait_stab.h - closed-loop Poincare map (plant + reference controller): fixed point by Newton, eigenvalues */
/* SPDX-License-Identifier: MIT */
#ifndef GAIT_STAB_H
#define GAIT_STAB_H

#include "host_sim/world/plant.h"
#include "host_sim/ref_ctl.h"

/*
 * The Poincare section is the impact surface; the map P takes the state just before an
 * impact, applies the impact (model_impact, eqs 7-8), and runs the plant of plant.h
 * with the reference controller until the next impact, returning that pre-impact
 * state. Control is continuous-time in effect: ref_ctl_step is evaluated at every
 * plant step (dt = plant h_s, one RK4 step each, so the torque is held for 1e-4 s).
 *
 * Coordinates on the section (5 numbers): contact rule (theta2 = -theta1 at impact):
 * (theta1, theta3, dtheta1, dtheta2, dtheta3); theta rule (theta1 = theta1d):
 * (theta2, theta3, dtheta1, dtheta2, dtheta3).
 */

#define GAIT_STAB_N 5

typedef struct {
    ref_gait_t gait;
    ref_ctl_cfg_t ctl;
    plant_config_t plant;
    double max_step_s;   /* a step longer than this is a failure (5 s) */
} gait_stab_cfg_t;

typedef struct {
    double period_s, step_length_m, peak_u_nm[2];
    uint32_t invalid;     /* PLANT_INV_* of the impact that ended the step */
    char why[200];        /* failure text */
} gait_stab_step_t;

/* Defaults: gait zeroed (caller fills), ref_ctl defaults, plant defaults. */
void gait_stab_cfg_default(gait_stab_cfg_t *cfg);

/* Full pre-impact state <-> section coordinates. */
void gait_stab_to_section(const gait_stab_cfg_t *cfg, const double q[3], const double dq[3], double x[GAIT_STAB_N]);
void gait_stab_from_section(const gait_stab_cfg_t *cfg, const double x[GAIT_STAB_N], double q[3], double dq[3]);

/* One application of P. Returns 0, or -1 (fall, invalid impact, no impact in max_step_s; see info->why). */
int gait_stab_map(const gait_stab_cfg_t *cfg, const double x[GAIT_STAB_N], double xnext[GAIT_STAB_N], gait_stab_step_t *info);

/* Newton on P(x) - x = 0 from x (in/out), finite-difference Jacobian (central, steps
 * 1e-6). J receives dP/dx at the fixed point. Returns the number of iterations, or -1. */
int gait_stab_fixed_point(const gait_stab_cfg_t *cfg, double x[GAIT_STAB_N], double J[GAIT_STAB_N][GAIT_STAB_N],
                          int max_iter, double *residual);

/* Eigenvalues (re, im) of a real 5x5 matrix (Hessenberg QR with shifts). Returns 0 or -1. */
int gait_stab_eigenvalues(double A[GAIT_STAB_N][GAIT_STAB_N], double re[GAIT_STAB_N], double im[GAIT_STAB_N]);

#endif /* GAIT_STAB_H */
