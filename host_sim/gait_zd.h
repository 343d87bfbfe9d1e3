/* gait_zd.h - hybrid zero dynamics of a Bezier gait: invariance, restricted Poincare map, constraint figures */
/* SPDX-License-Identifier: MIT */
#ifndef GAIT_ZD_H
#define GAIT_ZD_H

#include <stddef.h>

#include "host_sim/gait.h"
#include "model/model.h"
#include "host_sim/ref_ctl.h"

/*
 * On the constraint surface y = 0 (docs/gait.md): q = (theta1, b_swing(s), b_torso(s)),
 * dq = c(theta1) dtheta1 with c = (1, b_swing' s', b_torso' s'). The zero-dynamics
 * coordinate is sigma = (1,1,1) D(q) dq = I(theta1) dtheta1, the angular momentum about
 * the stance foot (B of eq 6 has (1,1,1) B = 0, and T depends only on angle
 * differences, so d sigma/dt = -(1,1,1) G(q)). With zeta = sigma^2 / 2:
 *   d zeta / d theta1 = -I(theta1) (1,1,1) G(q(theta1)),
 *   V_zero(theta1) = int_{theta1+}^{theta1} I (1,1,1) G dtheta,
 *   zeta(theta1) = zeta+ - V_zero(theta1),
 * and the impact (eqs 7-8) maps sigma- to sigma+ = delta sigma-, so the restricted
 * Poincare map on zeta- is rho(zeta) = delta^2 zeta - V_zero(theta1-), with fixed
 * point zeta* = -V_zero(theta1-) / (1 - delta^2), stable iff 0 < delta^2 < 1.
 */

typedef struct {
    int ok;                       /* 1: a periodic orbit exists (0 < delta2 < 1, zeta > 0 all step) */
    char why[96];                 /* when !ok: the reason */
    double delta2;                /* restricted Poincare map slope */
    double vzero_minus_j;         /* V_zero(theta1-) (kg^2 m^4 / s^2 units of zeta) */
    double zeta_star;             /* fixed point zeta- */
    double zeta_min;              /* min zeta along the orbit (> 0 needed) */
    double dtheta1_minus_rad_s;   /* at the fixed point */
    double dtheta1_plus_rad_s;
    double min_dtheta1_rad_s;
    double period_s, step_length_m, speed_m_s;
    double peak_u_nm[2];          /* peak |u1|, |u2| on the orbit (decoupling law, y = 0) */
    double u2_int_nm2_s;          /* int (u1^2 + u2^2) dt over the step */
    double det_min_abs;           /* min |det Lg Lf h| on the orbit */
    double min_height_m;          /* min swing-foot height over the whole step (touches are 0) */
    double min_clearance_m;       /* min swing-foot height for s in [0.1,0.4] and [0.6,0.9] */
    double mid_slope;             /* d theta2 / d theta1 where theta1 = 0 (< -1: foot above ground) */
    double mid_theta2_rad;        /* theta2 where theta1 = 0 (0 for the mid-stance touch) */
    double liftoff_rate;          /* 1 + b_swing'(0) s': > 0 iff the new swing foot lifts after impact */
    double landing_rate;          /* 1 + b_swing'(1) s': > 0 iff the foot moves down at landing */
    double impulse_ns[2];         /* impact impulse (Fx, Fz) at the fixed point */
    double impact_friction;       /* |Fx / Fz| */
    double stance_fz_min_n;       /* stance-foot vertical force, min over the step */
    double stance_friction_max;   /* max |Fx / Fz| of the stance foot over the step */
    double invariance_residual;   /* gait_zd_invariance_residual */
    double closure_rel;           /* time integration of the reduced dynamics vs the quadrature */
} gait_zd_t;

/* A reference-controller configuration for the model parameters p (HZD, PD, no saturation). */
void gait_zd_ref_cfg(const model_params_t *p, ref_ctl_cfg_t *cfg);

/* Make g hybrid invariant and landing on the ground (docs/gait.md): theta1+ = -theta1-,
 * swing alpha_M = -theta1-, alpha_0 from alpha_M through the relabelling R (eq 7), alpha_1
 * from the direction of Delta(q-) c(theta1-) (eq 8). Returns 0, or -1 when the
 * post-impact stance rate is not positive. */
int gait_zd_make_invariant(gait_t *g, const model_params_t *p);

/* Max of: |R q- - q+(s=0)| entries, |foot height at s=1|, and the mismatch of the
 * post-impact velocity direction |dq+_k / dq+_1 - c_k(theta1+)|. 0 for an invariant gait. */
double gait_zd_invariance_residual(const gait_t *g, const model_params_t *p);

#define GAIT_ZD_MIN_INTERVALS 20   /* the grid of gait_zd_analyse: an even number in this range */
#define GAIT_ZD_MAX_INTERVALS 4000

/* Analyse the zero dynamics on n_intervals (even, 20..4000) uniform theta1 intervals.
 * Returns 0 when computed (see out->ok for whether an orbit exists), -1 on bad input. */
int gait_zd_analyse(const gait_t *g, const model_params_t *p, int n_intervals, gait_zd_t *out);

/* A gait file's dtheta1_minus fact (gait_t.dtheta1_minus_rad_s, docs/gait.md) must be the
 * rate of the gait's own orbit within this relative tolerance (0.1 %: facts written by
 * biped-gait agree to 1e-15; a fact rounded to 4 digits still passes). */
#define GAIT_ZD_FACT_REL_TOL 1e-3

/* Check g's dtheta1_minus fact against z, the analysis of g at gravity g_m_s2: 0 when it
 * agrees within GAIT_ZD_FACT_REL_TOL or does not apply (no fact, or facts of another g: the
 * file's `g`); -1 with the disagreement in why (a fact for a gait with no orbit disagrees). */
int gait_zd_check_fact(const gait_t *g, const gait_zd_t *z, double g_m_s2, char *why, size_t why_len);

#endif /* GAIT_ZD_H */
