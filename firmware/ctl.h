/* ctl.h - the control law in fixed point: Bezier virtual constraints, HZD and joint-space CTC, torque limit */
/* SPDX-License-Identifier: MIT */
#ifndef CTL_H
#define CTL_H

#include <stdbool.h>
#include <stdint.h>

#include "model/fx.h"
#include "model/model_fx.h"
#include "firmware/gait.h"

/*
 * docs/controller.md is the math. Two fixed-point implementations: the readable law
 * (ctl_hzd.c: ctl_hzd_ref, ctl_ctc_ref), one formula a step through the model's own pieces,
 * is the specification; the fast law (ctl_fast.c: ctl_law_fast on a ctl_prep_t) is what
 * fw_step runs, and tests/test_ctl_ref.c holds it to the readable one within a derived LSB
 * bound. host_sim/ref_ctl.c computes the same in double.
 * Formats: q, y in Q2.29 rad; rates in Q5.26; accelerations, v, Lf^2 h in Q8.23;
 * Lg Lf h in Q7.24; det Lg Lf h in Q5.26; u in Q9.22 N m; phase s in Q1.30.
 * No floating point; constant loop bounds; every result saturates.
 */

/* Bezier value and derivatives in s. */
typedef struct {
    q2_29_t b_rad;          /* b(s) */
    q5_26_t db_ds_rad;      /* b'(s) */
    q8_23_t d2b_ds2_rad;    /* b''(s) */
} ctl_bezier_t;

/*
 * b(s) = sum_i alpha_i C(M,i) s^i (1-s)^(M-i), b' and b'' (docs/controller.md), by de
 * Casteljau on alpha, on its first differences (Q3.28) and its second differences
 * (Q5.26) with 64-bit lerps rounded to nearest. degree M in [3, GAIT_MAX_DEGREE]
 * (others: everything 0); s in [0, 1] Q1.30 (clamped). Ranges: b' saturates beyond
 * +-32 and b'' beyond +-256 (gaits stay far inside). Error bound: tests/test_ctl_bezier.c.
 */
void ctl_bezier_eval(const q2_29_t alpha_rad[GAIT_MAX_DEGREE + 1], int32_t degree, q1_30_t s,
                     ctl_bezier_t *out);

/* Phase s = (theta1 - theta1_plus) * ds_dtheta1, clamped to [0, 1] (Q1.30). */
q1_30_t ctl_phase(const gait_fx_t *gait, q2_29_t theta1_rad);

/* Gains of v = -Kp y - Kd dy. */
typedef struct {
    q16_15_t kp_per_s2;
    q16_15_t kd_per_s;
} ctl_gains_t;

typedef enum {
    CTL_OK = 0,
    CTL_ESINGULAR = -2, /* |det Lg Lf h| < CTL_DET_MIN; u set to 0 */
    CTL_ENUMERIC = -3   /* a model intermediate beyond its format; every output 0 but s */
} ctl_err_t;

#define CTL_DET_MIN_Q5_26 FX_Q5_26(0.1)

/* Everything a control evaluation computes (telemetry and tests). */
typedef struct {
    q1_30_t s;
    q2_29_t y_rad[2];          /* (theta3 - b0(s), theta2 - b1(s)) */
    q5_26_t dy_rad_s[2];       /* H dq */
    q5_26_t h1_rad[2];         /* H's first column -b_k' s' (the rest is constant) */
    q7_24_t lglfh[2][2];       /* H D^-1 B */
    q5_26_t det_lglfh;
    q8_23_t lf2h_rad_s2[2];
    q8_23_t v_rad_s2[2];
    q9_22_t u_nm[2];           /* before saturation */
} ctl_out_t;

/*
 * The readable law (ctl_hzd.c): the specification. Each formula of docs/controller.md in
 * its own step, through the model's pieces (model_fx_inertia, model_fx_bias,
 * model_fx_solve) and ctl_bezier_eval. ctl_hzd_ref: HZD input-output linearisation u =
 * (Lg Lf h)^-1 (v - Lf^2 h); ctl_ctc_ref: joint-space computed torque, the same with C dq
 * replaced by 0 in Lf^2 h. q = (theta1, theta2, theta3) Q2.29, dq Q5.26. Returns CTL_OK,
 * CTL_ESINGULAR (u = 0) or CTL_ENUMERIC (every output 0 but s). What fw_step runs is the
 * fast law below (ctl_law_fast); tests/test_ctl_ref.c holds it to this one.
 */
ctl_err_t ctl_hzd_ref(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                      const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out);
ctl_err_t ctl_ctc_ref(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                      const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out);

/* Clip each |u_i| to u_max_nm (> 0) in place; true when any was clipped. Inline: fw_step
 * calls it every tick. */
static inline bool ctl_saturate(q9_22_t u_nm[2], q9_22_t u_max_nm)
{
    bool clipped = false;
    for (int i = 0; i < 2; i++) {
        if (u_nm[i] > u_max_nm) {
            u_nm[i] = u_max_nm;
            clipped = true;
        } else if (u_nm[i] < -u_max_nm) {
            u_nm[i] = -u_max_nm;
            clipped = true;
        }
    }
    return clipped;
}

/* 64-bit helpers (ctl_math.c): round(x / 2^n) ties away from zero, n in [0, 62]; and
 * round(num / den) saturated to int32 (den == 0 gives 0). */
int64_t ctl_round_shift64(int64_t x, unsigned n);
int32_t ctl_div_round_sat(int64_t num, int64_t den);

/* ---- the fast fused law (ctl_fast.c): what fw_step runs every tick ---- */

/* Everything of gait, model and gains the law needs, precomputed once (ctl_prepare_hzd /
 * ctl_prepare_ctc, ctl_prep.c) so a
 * tick does no per-gait arithmetic: the Bezier weights already differenced and scaled by
 * s' (so the sums give b_k, h_k = -b_k' s' and -b_k'' s'^2 directly). */
typedef struct {
    /* all three the weights of the degree-6 basis B_{i,6} (M = 6 after elevation), each
     * set stored minus its offset c = its middle weight w_3 (sum_i B_i = 1, so the sum is c +
     * sum_{i != 3} (w_i - c) B_i: B_3's term is zero, and the basis rounding errors scale only
     * with |w_i - c|) and doubled (with the doubled basis the dot kernel's sums are high
     * words, ctl_fast.c); weights i = 0, 1, 2, 4, 5, 6 in that order (w_3 - c = 0 is not
     * stored). The weights come first and off_hw right after them: the Thumb-2 dot-product
     * kernel (ctl_dots6, ctl_fast.c) addresses them from the struct's start (layout asserted
     * there). */
    /* (the names give the unit of the sum each set gives: b in rad, h = -b' s' in rad/s,
     * -b'' s'^2 in rad/s^2; the stored values are doubled, the type gives the format) */
    q2_29_t w0_rad[GAIT_NOUT][GAIT_MAX_DEGREE];       /* 2 (alpha_i - c) */
    q5_26_t w1_rad_s[GAIT_NOUT][GAIT_MAX_DEGREE];     /* 2 (-M (alpha_{i+1} - alpha_i) s' - c), elevated 5 -> 6 */
    q9_22_t w2_rad_s2[GAIT_NOUT][GAIT_MAX_DEGREE];    /* 2 (-M (M-1) (2nd difference) s'^2 - c), elevated 4 -> 6 */
    int64_t off_hw[GAIT_NOUT][3];                     /* c 2^32 + 2^31 of w0, w1, w2 (|c| < 2^31 - 2^10) */
    int32_t degree;                                   /* M; 0 when the gait is invalid */
    q2_29_t theta1_plus_rad;
    q5_26_t ds_dtheta1_per_rad;
    model_fx_params_t model;
    ctl_gains_t gains;
    /* model and gain constants in the form a tick uses them (negated, scaled, with the
     * rounding half folded in), so that each is one load into a multiply-accumulate: */
    q9_22_t ng1c, ng3c;                               /* -g1c, -g3c */
    int32_t ef_q25, nef_q25;                          /* ef, -ef in Q6.25 (rounded) */
    q4_27_t ncf13;                                    /* -cf13 */
    q7_24_t np12, np13;                               /* -p12, -p13 */
    int32_t p0_q20;                                   /* p0 in Q11.20 (det D's format, rounded) */
    int64_t a00_q56, a11_q56;                         /* inv_d33, -inv_d22 in Q7.56 plus the high word's rounding half 2^31 */
    q16_15_t nkp, nkd8;                               /* -Kp, -8 Kd (raw: Kd < 8192 /s, else bad) */
    q4_27_t ninv_d33, ninv_d22;                       /* -1/D33, -1/D22 */
    /* the law: C dq (eq 4) = (-k12 dq2^2 + k13 dq3^2, k12 dq1^2, -k13 dq1^2) with k12 = cdq12
     * sin(t1 - t2), k13 = cdq13 sin(t1 - t3); d12c, d13c for HZD (ctl_prepare_hzd), 0 for CTC
     * (ctl_prepare_ctc: C dq = 0 exactly, the bias is G) */
    q6_25_t cdq12, cdq13;
    bool bad;                                         /* a weight or constant saturated: the law returns ENUMERIC */
} ctl_prep_t;

/* every Bezier weight set's weights lie within CTL_MID_SPAN (2^30 LSB: 2 rad, 16 rad/s,
 * 256 rad/s^2) of its middle one (w_3 of degree 6) and within +-(2^31 - 2^10), else
 * the preparation is marked bad: the dot kernel's sums are then high words that cannot
 * overflow (ctl_fast.c) */
#define CTL_MID_SPAN ((int32_t)1 << 30)
#define CTL_MID 3 /* the weight each set is stored relative to: w_3 of degree 6 */
/* |g1c|, |g2c|, |g3c| (Q9.22) at most CTL_G_MAX (511.999999 N m), else the preparation is bad */
#define CTL_G_MAX (INT32_MAX - 3)

/* sin and cos of theta1..3 (Q1.30, fx_sincos3_q2_29: error <= FX_TRIG_MAX_ERR_LSB); the
 * law forms those of theta1 - theta2 and theta1 - theta3 by the angle-difference
 * identities (error <= 2 x 2 x FX_TRIG_MAX_ERR_LSB + 1/2 LSB). */
typedef struct {
    q1_30_t sin_q[3], cos_q[3];                       /* sin, cos of theta1, theta2, theta3 */
} ctl_trig_t;

/* The preparation of the HZD law (C dq + G in Lf^2 h) and of CTC (G only): the law is chosen
 * here, once (fw_init: fw_config_t.controller), and ctl_law_fast runs the prepared one. */
void ctl_prepare_hzd(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                     ctl_prep_t *prep);
void ctl_prepare_ctc(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                     ctl_prep_t *prep);
/* inline: fw_step calls it every tick (no wrapper call) */
static inline void ctl_trig(const q2_29_t q_rad[3], ctl_trig_t *trig) { fx_sincos3_q2_29(q_rad, trig->sin_q, trig->cos_q); }

/* The state the law reads: q, dq and the phase s = ctl_phase(gait, q[0]) (the estimator's,
 * fw_est_t: it holds one as its q_rad, dq_rad_s, s). One pointer instead of three arguments
 * (fewer stack arguments a tick). */
typedef struct {
    q2_29_t q_rad[3];
    q5_26_t dq_rad_s[3];
    q1_30_t s;
} ctl_state_t;

static inline ctl_state_t ctl_state(const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], q1_30_t s)
{
    ctl_state_t x;
    for (int i = 0; i < 3; i++) {
        x.q_rad[i] = q_rad[i];
        x.dq_rad_s[i] = dq_rad_s[i];
    }
    x.s = s;
    return x;
}

/* The prepared law (HZD or CTC: ctl_prepare_hzd / ctl_prepare_ctc) in one pass: D^-1 B and
 * D^-1 bias share the cofactors, one reciprocal of det D and one of det Lg Lf h (normalised
 * 32-bit divide plus a Newton step, relative error < 7e-9), the Bezier basis shared by both
 * outputs. x->s is the phase ctl_phase(gait, x->q_rad[0]) (the estimator's fw_est_t.s: the
 * same value). The outputs of ctl_hzd_ref / ctl_ctc_ref within the bound of
 * tests/test_ctl_ref.c, and their error codes; CTL_ENUMERIC also where an intermediate of
 * this law's own formats does not fit (the range tests of ctl_fast.c: a prepared constant,
 * y, G + C dq, det D, g = h -+ e, det Lg Lf h). */
ctl_err_t ctl_law_fast(const ctl_prep_t *prep, const ctl_state_t *x, const ctl_trig_t *trig, ctl_out_t *out);

/* The fast law stateless (tests, host tools): ctl_prepare_hzd / _ctc, ctl_trig and ctl_phase
 * on every call, then ctl_law_fast; bit for bit what fw_step computes from the same state. */
ctl_err_t ctl_hzd(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out);
ctl_err_t ctl_ctc(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out);

#endif /* CTL_H */
