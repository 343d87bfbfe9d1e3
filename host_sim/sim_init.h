/* sim_init.h - biped-sim's gait choice (compiled-in or file) and its documented initial state: the gait's orbit just after an impact */
/* SPDX-License-Identifier: MIT */
#ifndef SIM_INIT_H
#define SIM_INIT_H

#include <stdbool.h>
#include <stddef.h>

#include "gait.h"
#include "model.h"
#include "plant.h"
#include "../firmware/gait.h"

/*
 * A gait as biped-sim uses it: the fixed-point gait the firmware runs (fx) and the same
 * gait in double (g) for the host side (initial state, reference controller).
 *   "default": fx = GAIT_DEFAULT (firmware/gaits.h), g = fx converted exactly to double;
 *   "book":    fx = GAIT_BOOK, g = gait_book() (host_sim/gait_textbook.h);
 *   else a .gait file (docs/gait.md) read by gait_read, fx = gait_to_fx(g).
 * is_book: the name is "book" (or the file's `name` is book): a gait defined with the
 * theta impact rule at pi/8 (docs/model.md, reference gaits).
 */
typedef struct {
    gait_t g;
    gait_fx_t fx;
    bool is_book;
    char label[80];
} sim_gait_t;

/* Returns 0, or -1 with a message ("file:line: ..." from gait_io) in err. */
int sim_gait_load(const char *name_or_path, sim_gait_t *out, char *err, size_t errlen);

/* gait_fx_t -> gait_t, exact (every Q2.29 value is a double); no facts. */
void sim_gait_from_fx(const gait_fx_t *fx, gait_t *out);

/*
 * The documented initial state (docs/walking.md), leg A in stance at x = 0, t = 0:
 *  - the book gait: the impact map (eqs 7-8) applied to the published pre-impact state
 *    q- = (pi/8, -pi/8, 0.49647), dq- = (1.5499, -2.03162, -0.43151) (docs/model.md);
 *  - any other gait: its periodic orbit of the hybrid zero dynamics. Pre-impact state on
 *    the constraint surface at s = 1: q- = (theta1-, b_swing(1), b_torso(1)),
 *    dq- = (1, b_swing'(1) s', b_torso'(1) s') dtheta1-, s' = 1 / (theta1- - theta1+),
 *    with dtheta1- the gait file's dtheta1_minus fact when its g matches p->g_m_s2,
 *    else the fixed point of the restricted Poincare map (gait_zd_analyse); then the
 *    impact map. *dth1_minus_rad_s (may be NULL) receives the dtheta1- used.
 * Returns 0, or -1 (no periodic orbit, failed impact map) with a message in err.
 */
int sim_init_state(const sim_gait_t *gait, const model_params_t *p, plant_state_t *out, double *dth1_minus_rad_s,
                   char *err, size_t errlen);

/* The same with the pre-impact velocity dq- scaled by vel_scale (a perturbation of the
 * orbit, e.g. 1.2 or 0.8) before the impact map. */
int sim_init_state_scaled(const sim_gait_t *gait, const model_params_t *p, double vel_scale, plant_state_t *out,
                          char *err, size_t errlen);

/* The pre-impact state of the above (before the impact map). Same returns. */
int sim_init_pre_impact(const sim_gait_t *gait, const model_params_t *p, double q_rad[3], double dq_rad_s[3],
                        char *err, size_t errlen);

#endif /* SIM_INIT_H */
