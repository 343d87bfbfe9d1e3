/* ctl_hzd.c - HZD input-output linearisation u = (Lg Lf h)^-1 (v - Lf^2 h) in fixed point */
/* SPDX-License-Identifier: MIT */
#include "ctl.h"

/*
 * docs/controller.md. With the outputs y = (theta3 - b0(s), theta2 - b1(s)):
 *   H = [[h0, 0, 1], [h1, 1, 0]], h_k = -b_k'(s) s'        (H's first column)
 *   dy = H dq
 *   Lg Lf h = H D^-1 B,  B = [[-1, 0], [0, -1], [1, 1]]     (eq 6)
 *   Lf^2 h = -b''(s) (s' dtheta1)^2 - H D^-1 bias            (bias = C dq + G, eqs 4-5)
 *   v = -Kp y - Kd dy,  u = (Lg Lf h)^-1 (v - Lf^2 h)
 * D^-1 B is obtained by solving D x = 64 N m * B e_j (model_fx_solve, Q8.23): the raw
 * integer x is then D^-1 B e_j in Q2.29 (|entries of D^-1 B| <= 2.1, 64 * 2.1 < 256),
 * 6 bits finer than solving for 1 N m. The 2x2 inverse is Cramer's rule with one
 * rounding 64-bit division.
 */

/* Row k of H times a vector x (x[0..2] for theta1..3): h_k x1 + x_{a_k}, with a_0 = theta3,
 * a_1 = theta2. h in Q5.26, x with fx fraction bits; the result has fx + 26 - shift. */
static int32_t h_row(q5_26_t h_k, int k, const int32_t x[3], unsigned shift)
{
    int64_t acc = (int64_t)h_k * (int64_t)x[0];                  /* fx + 26, < 2^62 */
    acc += (int64_t)x[k == 0 ? 2 : 1] * ((int64_t)1 << 26);       /* < 2^57 */
    return fx_sat32(ctl_round_shift64(acc, shift));
}

/* s, y, dy, H and the -b'' (s' dtheta1)^2 term of Lf^2 h. */
static void outputs(const gait_fx_t *gait, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out,
                    q8_23_t curv_rad_s2[2])
{
    out->s = ctl_phase(gait, q_rad[0]);
    q5_26_t sdot = fx_mul(gait->ds_dtheta1_per_rad, dq_rad_s[0], 26u);   /* s' dtheta1, Q5.26 */
    q8_23_t sdot2 = fx_mul(sdot, sdot, 29u);                              /* Q8.23 */
    for (int k = 0; k < 2; k++) {
        ctl_bezier_t b;
        ctl_bezier_eval(gait->alpha_rad[k], gait->degree, out->s, &b);
        int qa = (k == 0) ? 2 : 1; /* actuated coordinate: theta3 (torso), theta2 (swing) */
        out->y_rad[k] = fx_sub(q_rad[qa], b.b_rad);
        out->h1_rad[k] = fx_neg(fx_mul(b.db_ds_rad, gait->ds_dtheta1_per_rad, 26u));
        out->dy_rad_s[k] = h_row(out->h1_rad[k], k, dq_rad_s, 26u);
        curv_rad_s2[k] = fx_neg(fx_mul(b.d2b_ds2_rad, sdot2, 23u));
    }
}

/* Lg Lf h = H D^-1 B (Q7.24) and its determinant (Q5.26). */
static ctl_err_t decoupling(const model_fx_params_t *model, const model_fx_inertia_t *in, ctl_out_t *out)
{
    static const q9_22_t b_col_nm[2][3] = {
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
    int64_t p = (int64_t)out->lglfh[0][0] * (int64_t)out->lglfh[1][1];
    int64_t r = (int64_t)out->lglfh[0][1] * (int64_t)out->lglfh[1][0];
    int64_t det47 = ctl_round_shift64(p, 1u) - ctl_round_shift64(r, 1u);
    out->det_lglfh = fx_sat32(ctl_round_shift64(det47, 21u)); /* 47 -> 26 */
    if (fx_abs(out->det_lglfh) < CTL_DET_MIN_Q5_26) return CTL_ESINGULAR;
    return CTL_OK;
}

/* u = A^-1 w by Cramer: u0 = (a11 w0 - a01 w1) / det, u1 = (a00 w1 - a10 w0) / det.
 * A Q7.24, w Q8.23: numerators 47 fraction bits (halved to 46); det Q5.26 -> u Q9.22
 * needs num(46) / (det(26) / 2^2): num x 4 / det. */
static void solve2(const ctl_out_t *out, const q8_23_t w[2], q9_22_t u_nm[2])
{
    const q7_24_t (*a)[2] = out->lglfh;
    int64_t n0 = ctl_round_shift64((int64_t)a[1][1] * w[0], 1u) - ctl_round_shift64((int64_t)a[0][1] * w[1], 1u);
    int64_t n1 = ctl_round_shift64((int64_t)a[0][0] * w[1], 1u) - ctl_round_shift64((int64_t)a[1][0] * w[0], 1u);
    const int64_t den = out->det_lglfh; /* halved: |n| < 2^61, x 4 fits */
    u_nm[0] = ctl_div_round_sat(n0 * 4, den);
    u_nm[1] = ctl_div_round_sat(n1 * 4, den);
}

ctl_err_t ctl_linearise(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                        const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], const q9_22_t bias_nm[3],
                        ctl_out_t *out)
{
    q8_23_t curv[2];
    outputs(gait, q_rad, dq_rad_s, out, curv);
    out->u_nm[0] = 0;
    out->u_nm[1] = 0;
    model_fx_inertia_t in;
    if (model_fx_inertia(model, q_rad, &in) != MODEL_FX_OK) return CTL_ENUMERIC;
    ctl_err_t err = decoupling(model, &in, out);
    q8_23_t a_bias[3];
    if (model_fx_solve(model, &in, bias_nm, a_bias) != MODEL_FX_OK) return CTL_ENUMERIC;
    q8_23_t w[2];
    for (int k = 0; k < 2; k++) {
        out->lf2h_rad_s2[k] = fx_sub(curv[k], h_row(out->h1_rad[k], k, a_bias, 26u));
        q8_23_t kp_y = fx_mul(gains->kp_per_s2, out->y_rad[k], 21u);     /* 15 + 29 - 21 = 23 */
        q8_23_t kd_dy = fx_mul(gains->kd_per_s, out->dy_rad_s[k], 18u);  /* 15 + 26 - 18 = 23 */
        out->v_rad_s2[k] = fx_neg(fx_add(kp_y, kd_dy));
        w[k] = fx_sub(out->v_rad_s2[k], out->lf2h_rad_s2[k]);
    }
    if (err != CTL_OK) return err;
    solve2(out, w, out->u_nm);
    return CTL_OK;
}

/* Both laws run the fused one-pass version (ctl_fast.c); ctl_linearise above is the
 * step-by-step form through model_fx_solve, for a bias computed elsewhere. */
static ctl_err_t law(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains, bool coriolis,
                     const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    ctl_prep_t prep;
    ctl_prepare(gait, model, gains, &prep);
    ctl_trig_t t;
    ctl_trig(q_rad, &t);
    const ctl_state_t x = ctl_state(q_rad, dq_rad_s, ctl_phase(gait, q_rad[0]));
    return ctl_law_fast(&prep, coriolis, &x, &t, out);
}

ctl_err_t ctl_hzd(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    return law(gait, model, gains, true, q_rad, dq_rad_s, out);
}

ctl_err_t ctl_ctc(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    return law(gait, model, gains, false, q_rad, dq_rad_s, out);
}
