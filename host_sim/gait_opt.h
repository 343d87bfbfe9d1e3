/* gait_opt.h - design of a hybrid-invariant, periodic, stable Bezier gait by constrained optimisation (NLopt) */
/* SPDX-License-Identifier: MIT */
#ifndef GAIT_OPT_H
#define GAIT_OPT_H

#include <stdio.h>

#include "host_sim/gait.h"
#include "host_sim/gait_zd.h"
#include "model/model.h"

/* Limits of the design (docs/gait.md lists them and why). */
typedef struct {
    int degree;              /* 4..6 */
    model_params_t p;        /* model parameters (g = 9.81 by default) */
    int n_intervals;         /* zero-dynamics grid during the search (even) */
    int max_evals;           /* NLopt evaluation budget */
    double u_peak_nm;        /* peak |u| limit on the orbit (margin below the 65 N m drive) */
    double delta2_max;       /* stability margin: delta^2 <= this */
    double delta2_min;
    double dtheta1_min_rad_s;/* the stance rate never drops below this */
    double clearance_m;      /* swing foot at least this high for s in [0.1,0.4] and [0.6,0.9] */
    double mid_slope_max;    /* d theta2/d theta1 at mid-stance <= this (< -1) */
    double foot_rate_min;    /* liftoff and landing rates (1 + b_swing' s') >= this */
    double friction_max;     /* impact and stance |Fx/Fz| <= this (< 0.6) */
    double stance_fz_min_n;  /* stance foot vertical force >= this */
    double det_min;          /* |det Lg Lf h| >= this */
    double speed_min_m_s;    /* walking speed >= this */
} gait_opt_cfg_t;

void gait_opt_cfg_default(gait_opt_cfg_t *cfg);

/* The starting gait: the book gait at the requested degree, made hybrid invariant. */
int gait_opt_start(const gait_opt_cfg_t *cfg, gait_t *g);

/* Constraint values c_i <= 0 of a gait's analysis (n_out = GAIT_OPT_NCON); names in
 * gait_opt_con_name. Returns the largest. */
#define GAIT_OPT_NCON 14
double gait_opt_constraints(const gait_opt_cfg_t *cfg, const gait_zd_t *zd, double c[GAIT_OPT_NCON]);
const char *gait_opt_con_name(int i);

/* Run the search (COBYLA from the fixed start: deterministic). progress may be NULL.
 * On return *out is the best gait found (hybrid invariant by construction) and *zd its
 * analysis on a fine grid. Returns 0 when every constraint holds, 1 when the best gait
 * violates some (out still set), -1 on error. */
int gait_opt_run(const gait_opt_cfg_t *cfg, gait_t *out, gait_zd_t *zd, FILE *progress);

#endif /* GAIT_OPT_H */
