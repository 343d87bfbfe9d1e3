/* ctl_states.h - the controller tests' states and gaits (test_ctl_hzd.c, test_ctl_ref.c): near the book gait, and gaits with a near-singular decoupling matrix */
/* SPDX-License-Identifier: MIT */
#ifndef CTL_STATES_H
#define CTL_STATES_H

/* Header only (static inline), included after <cmocka.h> and testutil.h. */
#include <math.h>
#include <string.h>

#include "firmware/ctl.h"
#include "firmware/gaits.h"
#include "host_sim/ref_ctl.h"
#include "tests/testutil.h"

#define P29 (1.0 / 536870912.0)
#define P30 (0.5 * P29)
#define P28 (2.0 * P29)
#define P26 (8.0 * P29)
#define P23 (64.0 * P29)
#define P22 (128.0 * P29)

/* The firmware gait as the double reference sees it: the same (already rounded) numbers. */
static inline ref_gait_t ref_gait_of(const gait_fx_t *g)
{
    ref_gait_t r;
    memset(&r, 0, sizeof r);
    r.degree = g->degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree; i++) r.alpha_rad[k][i] = g->alpha_rad[k][i] * P29;
    r.theta1_plus_rad = g->theta1_plus_rad * P29;
    r.theta1_minus_rad = g->theta1_minus_rad * P29;
    return r;
}

/* A state near a gait: phase s on the constraint surface plus output errors up to ey rad and
 * rate errors up to edy rad/s, stance rate d1 in [d1_lo, d1_hi] rad/s. Returned both as the
 * fixed-point inputs and as the doubles they represent exactly. rand() (seed with srand). */
static inline void state_near(const ref_gait_t *rg, double s, double ey, double edy, double d1_lo, double d1_hi,
                              q2_29_t qf[3], q5_26_t dqf[3], double q[3], double dq[3])
{
    double b0[3], b1[3];
    const double sp = 1.0 / (rg->theta1_minus_rad - rg->theta1_plus_rad);
    ref_bezier(rg->alpha_rad[0], rg->degree, s, b0);
    ref_bezier(rg->alpha_rad[1], rg->degree, s, b1);
    const double qq[3] = {rg->theta1_plus_rad + s / sp, b1[0] + test_urand_libc(-ey, ey), b0[0] + test_urand_libc(-ey, ey)};
    const double d1 = test_urand_libc(d1_lo, d1_hi);
    const double dd[3] = {d1, b1[1] * sp * d1 + test_urand_libc(-edy, edy), b0[1] * sp * d1 + test_urand_libc(-edy, edy)};
    for (int i = 0; i < 3; i++) {
        qf[i] = (q2_29_t)lround(qq[i] / P29);
        dqf[i] = (q5_26_t)lround(dd[i] / P26);
        q[i] = qf[i] * P29;
        dq[i] = dqf[i] * P26;
    }
}

/* The states of test_ctl_hzd's comparisons with the double reference: s in [0.02, 0.98],
 * output errors up to 0.05 rad, rate errors up to 0.5 rad/s, stance rate 0.8 .. 2.2 rad/s. */
static inline void random_state(const ref_gait_t *rg, q2_29_t qf[3], q5_26_t dqf[3], double q[3], double dq[3])
{
    const double s = test_urand_libc(0.02, 0.98);
    state_near(rg, s, 0.05, 0.5, 0.8, 2.2, qf, dqf, q, dq);
}

/* det Lg Lf h with H = [[h0, 0, 1], [h1, 1, 0]] and rows r_i of D^-1 B is
 * det(h0 r1 + r3, h1 r1 + r2) = h0 det(r1, r2) + h1 det(r3, r1) + det(r3, r2): linear in
 * (h0, h1). A gait with H's first column lambda (h0, h1), (h0, h1) the minimum-norm column
 * making it 0 at the phase-0.5 state of the book gait (D^-1 B from the double model), so that
 * det Lg Lf h = (1 - lambda) det(r3, r2) there: linear Bezier curves through that state with
 * slopes b_k' = -lambda h_k / s'. Returns the gait and the state q. */
static inline gait_fx_t singular_gait_scaled(double q[3], double lambda)
{
    gait_fx_t g = GAIT_BOOK;
    ref_gait_t rg = ref_gait_of(&g);
    double sp = 1.0 / (rg.theta1_minus_rad - rg.theta1_plus_rad), b0[3], b1[3];
    ref_bezier(rg.alpha_rad[0], rg.degree, 0.5, b0);
    ref_bezier(rg.alpha_rad[1], rg.degree, 0.5, b1);
    q[0] = rg.theta1_plus_rad + 0.5 / sp;
    q[1] = b1[0];
    q[2] = b0[0];
    double h[2];
    test_singular_h(q, h);
    h[0] *= lambda;
    h[1] *= lambda;
    double slope[2] = {-h[0] / sp, -h[1] / sp};
    const double mid[2] = {q[2], q[1]};
    /* inside Q5.26, and the linear curves within 2 rad of their middle points (CTL_MID_SPAN:
     * the torso's spans 3.7 rad) */
    assert_true(fabs(slope[0]) < 3.9 && fabs(slope[1]) < 3.9);
    g.degree = 3;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= 6; i++)
            g.alpha_rad[k][i] = (i <= 3) ? (q2_29_t)lround((mid[k] + slope[k] * (i / 3.0 - 0.5)) / P29) : 0;
    return g;
}

#endif /* CTL_STATES_H */
