/* ctl_hzd.c - the readable fixed-point law, the specification the fast law (ctl_fast.c) is tested against: HZD and CTC step by step through model_fx and ctl_bezier_eval */
/* SPDX-License-Identifier: MIT */
#include "firmware/ctl.h"

/*
 * docs/controller.md, with the model of model/model.h: D q'' + C q' + G = B u (eq 1),
 * D (eq 3), C q' (eq 4), G (eq 5), B = [[-1, 0], [0, -1], [1, 1]] (eq 6). With the
 * outputs y = h(q) = (theta3 - b0(s), theta2 - b1(s)):
 *   s  = (theta1 - theta1_plus) s',  s' = ds/dtheta1     (ctl_phase, clamped to [0, 1])
 *   H  = dh/dq = [[h0, 0, 1], [h1, 1, 0]],  h_k = -b_k'(s) s'
 *   dy = H q'
 *   Lg Lf h = H D^-1 B
 *   Lf^2 h  = -b''(s) (s' dtheta1)^2 - H D^-1 bias,  bias = C q' + G (HZD) or G (CTC)
 *   v  = -Kp y - Kd dy,  u = (Lg Lf h)^-1 (v - Lf^2 h)
 * Each line below is one of these, through the model's own fixed-point pieces (model_fx.h:
 * model_fx_inertia, model_fx_bias, model_fx_solve) and ctl_bezier_eval. No shortcut is
 * shared with the fast law: the two are independent evaluations of the same formulas, and
 * tests/test_ctl_ref.c holds the fast law to this one within stated LSB bounds.
 *
 * Precision choices: D^-1 B comes from solving D x = 64 N m B e_j (model_fx_solve, Q8.23):
 * the raw x is then D^-1 B e_j in Q2.29 (|entries of D^-1 B| <= 2.1, 64 x 2.1 < 256), 6
 * bits finer than solving for 1 N m. The 2x2 inverse is Cramer's rule with one rounding
 * 64-bit division. Rounding: to nearest, ties away from zero (fx.h), everywhere.
 * Errors: like the fast law's, ENUMERIC leaves every output 0 but s, ESINGULAR u = 0; v, Lf^2 h
 * and w = v - Lf^2 h are commands and saturate quietly (the torque limit clips u).
 */

/* Row k of H times a vector x (x[0..2] for theta1..3): h_k x1 + x_{a_k}, with a_0 = theta3,
 * a_1 = theta2. h in Q5.26, x with fx fraction bits: exact, fx + 26 fraction bits (|.| < 2^62). */
static int64_t h_row64(q5_26_t h_k, int k, const int32_t x[3])
{
    return (int64_t)h_k * (int64_t)x[0] + (int64_t)x[k == 0 ? 2 : 1] * ((int64_t)1 << 26);
}

/* The same rounded to fx + 26 - shift fraction bits and saturated to int32. */
static int32_t h_row(q5_26_t h_k, int k, const int32_t x[3], unsigned shift)
{
    return fx_sat32(ctl_round_shift64(h_row64(h_k, k, x), shift));
}

/* s, y, H's first column, dy = H q' and the curvature term -b''(s) (s' dtheta1)^2 of Lf^2 h
 * (Q17.46, exact product: Lf^2 h is rounded and saturated once, in linearise). */
static void outputs(const gait_fx_t *gait, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out,
                    int64_t curv_q46[2])
{
    out->s = ctl_phase(gait, q_rad[0]);
    const q5_26_t sdot = fx_mul(gait->ds_dtheta1_per_rad, dq_rad_s[0], 26u); /* s' dtheta1, Q5.26 */
    const q8_23_t sdot2 = fx_mul(sdot, sdot, 29u);                           /* Q8.23 */
    for (int k = 0; k < 2; k++) {
        ctl_bezier_t b;
        ctl_bezier_eval(gait->alpha_rad[k], gait->degree, out->s, &b);
        const int qa = (k == 0) ? 2 : 1; /* actuated coordinate: theta3 (torso), theta2 (swing) */
        out->y_rad[k] = fx_sub(q_rad[qa], b.b_rad);
        out->h1_rad[k] = fx_neg(fx_mul(b.db_ds_rad, gait->ds_dtheta1_per_rad, 26u));
        out->dy_rad_s[k] = h_row(out->h1_rad[k], k, dq_rad_s, 26u);
        curv_q46[k] = -(int64_t)b.d2b_ds2_rad * sdot2; /* Q8.23 x Q8.23 = Q17.46, |.| <= 2^62 */
    }
}

/* Lg Lf h = H D^-1 B (Q7.24) and its determinant (Q5.26). */
static ctl_err_t decoupling(const model_fx_params_t *model, const model_fx_inertia_t *in, ctl_out_t *out)
{
    static const q9_22_t b_col_nm[2][3] = { /* 64 N m x the columns of B (eq 6) */
        {FX_Q9_22(-64.0), 0, FX_Q9_22(64.0)},
        {0, FX_Q9_22(-64.0), FX_Q9_22(64.0)},
    };
    for (int j = 0; j < 2; j++) {
        q8_23_t x[3];
        if (model_fx_solve(model, in, b_col_nm[j], x) != MODEL_FX_OK) return CTL_ENUMERIC;
        /* x raw = D^-1 B e_j in Q2.29; 29 + 26 - 31 = 24: Q7.24 */
        for (int k = 0; k < 2; k++) out->lglfh[k][j] = h_row(out->h1_rad[k], k, x, 31u);
    }
    /* det = a00 a11 - a01 a10: products 48 fraction bits, each < 2^62; halve before subtracting */
    const int64_t p = (int64_t)out->lglfh[0][0] * (int64_t)out->lglfh[1][1];
    const int64_t r = (int64_t)out->lglfh[0][1] * (int64_t)out->lglfh[1][0];
    const int64_t det47 = ctl_round_shift64(p, 1u) - ctl_round_shift64(r, 1u);
    out->det_lglfh = fx_sat32(ctl_round_shift64(det47, 21u)); /* 47 -> 26 */
    return fx_abs(out->det_lglfh) < CTL_DET_MIN_Q5_26 ? CTL_ESINGULAR : CTL_OK;
}

/* u = A^-1 w by Cramer: u0 = (a11 w0 - a01 w1) / det, u1 = (a00 w1 - a10 w0) / det.
 * A Q7.24, w Q8.23: numerators 47 fraction bits (halved to 46); det Q5.26 -> u Q9.22
 * needs num(46) / (det(26) / 2^2): num x 4 / det. */
static void cramer(const ctl_out_t *out, const q8_23_t w[2], q9_22_t u_nm[2])
{
    const q7_24_t(*a)[2] = out->lglfh;
    const int64_t n0 = ctl_round_shift64((int64_t)a[1][1] * w[0], 1u) - ctl_round_shift64((int64_t)a[0][1] * w[1], 1u);
    const int64_t n1 = ctl_round_shift64((int64_t)a[0][0] * w[1], 1u) - ctl_round_shift64((int64_t)a[1][0] * w[0], 1u);
    const int64_t den = out->det_lglfh; /* halved: |n| < 2^61, x 4 fits */
    u_nm[0] = ctl_div_round_sat(n0 * 4, den);
    u_nm[1] = ctl_div_round_sat(n1 * 4, den);
}

/* every output 0 but s: a failed evaluation leaves nothing for the telemetry */
static ctl_err_t numeric(ctl_out_t *out)
{
    const q1_30_t s = out->s;
    static const ctl_out_t zero = {0};
    *out = zero;
    out->s = s;
    return CTL_ENUMERIC;
}

/* The law given the bias vector (C q' + G or G, N m): Lg Lf h, Lf^2 h, v, u. */
static ctl_err_t linearise(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                           const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], model_fx_err_t bias_err,
                           const q9_22_t bias_nm[3], ctl_out_t *out)
{
    int64_t curv_q46[2];
    outputs(gait, q_rad, dq_rad_s, out, curv_q46);
    out->u_nm[0] = 0;
    out->u_nm[1] = 0;
    /* D(q), eq (3) */
    model_fx_inertia_t in;
    if (bias_err != MODEL_FX_OK || model_fx_inertia(model, q_rad, &in) != MODEL_FX_OK) return numeric(out);
    /* Lg Lf h = H D^-1 B */
    const ctl_err_t err = decoupling(model, &in, out);
    if (err == CTL_ENUMERIC) return numeric(out);
    /* D^-1 bias */
    q8_23_t d_inv_bias[3];
    if (model_fx_solve(model, &in, bias_nm, d_inv_bias) != MODEL_FX_OK) return numeric(out);
    q8_23_t w[2];
    for (int k = 0; k < 2; k++) {
        /* Lf^2 h = -b'' (s' dtheta1)^2 - H D^-1 bias: H_k D^-1 bias (Q5.26 x Q8.23 = Q14.49) rounded
         * to Q17.46 (|.| < 2^58), the difference (< 2^63) rounded and saturated once into Q8.23 */
        const int64_t hdb_q46 = ctl_round_shift64(h_row64(out->h1_rad[k], k, d_inv_bias), 3u);
        out->lf2h_rad_s2[k] = fx_sat32(ctl_round_shift64(curv_q46[k] - hdb_q46, 23u));
        /* v = -Kp y - Kd dy */
        const q8_23_t kp_y = fx_mul(gains->kp_per_s2, out->y_rad[k], 21u);    /* 15 + 29 - 21 = 23 */
        const q8_23_t kd_dy = fx_mul(gains->kd_per_s, out->dy_rad_s[k], 18u); /* 15 + 26 - 18 = 23 */
        out->v_rad_s2[k] = fx_neg(fx_add(kp_y, kd_dy));
        w[k] = fx_sub(out->v_rad_s2[k], out->lf2h_rad_s2[k]);
    }
    if (err != CTL_OK) return err; /* singular: u stays 0 */
    /* u = (Lg Lf h)^-1 (v - Lf^2 h) */
    cramer(out, w, out->u_nm);
    return CTL_OK;
}

ctl_err_t ctl_hzd_ref(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                      const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    q9_22_t bias_nm[3]; /* C q' + G, eqs (4)-(5) */
    const model_fx_err_t e = model_fx_bias(model, q_rad, dq_rad_s, bias_nm);
    return linearise(gait, model, gains, q_rad, dq_rad_s, e, bias_nm, out);
}

ctl_err_t ctl_ctc_ref(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                      const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    static const q5_26_t at_rest[3] = {0, 0, 0};
    q9_22_t g_nm[3]; /* G, eq (5): the bias at q' = 0 (C q' = 0) */
    const model_fx_err_t e = model_fx_bias(model, q_rad, at_rest, g_nm);
    return linearise(gait, model, gains, q_rad, dq_rad_s, e, g_nm, out);
}
