/* ctl_prep.c - the fast law's preparation (ctl_prepare_hzd / ctl_prepare_ctc): the gait elevated to degree 6, differenced and scaled, model and gain constants in the form a tick uses them, the law's Coriolis coefficients */
/* SPDX-License-Identifier: MIT */
#include "firmware/ctl.h"
#include "firmware/ctl_fast_ops.h"

/* Prep time only (fw_init, fw_set_model_params): the MCU builds compile this file for size
 * (linker/mcu.mk); ctl_fast.c (docs/controller.md) uses what it leaves in ctl_prep_t. */

/* round(n / d), ties away from zero, d > 0 (prep time only: one 64-bit division) */
static int64_t div_rnd(int64_t n, int64_t d) { return n >= 0 ? (2 * n + d) / (2 * d) : -((-2 * n + d) / (2 * d)); }

/* Degree elevation of a Bezier curve from degree m to GAIT_MAX_DEGREE, in place (the same
 * polynomial): a'_i = (i a_{i-1} + (n + 1 - i) a_i) / (n + 1), each step rounded to
 * nearest. Used on Q18.45 points (16 guard bits below Q2.29; |a| < 2^55): each step rounds by
 * 2^-46, negligible against the int32 weights derived from them. Prep time only. */
static void elevate(int64_t a[GAIT_MAX_DEGREE + 1], int32_t m)
{
    for (int32_t n = m; n < GAIT_MAX_DEGREE; n++) {
        int64_t prev = a[0];
        for (int32_t i = 1; i <= n; i++) {
            const int64_t cur = a[i];
            a[i] = div_rnd(i * prev + (n + 1 - i) * cur, n + 1);
            prev = cur;
        }
        a[n + 1] = prev;
    }
}

/* sat() out of line, for the prep-time code (keeps the preparation small; not per tick) */
static int32_t __attribute__((noinline)) psat(int64_t x, int *bad) { return sat(x, bad); }

/* everything but the Coriolis coefficients (left 0: the CTC law) */
static void __attribute__((noinline)) prepare(const gait_fx_t *g, const model_fx_params_t *model, const ctl_gains_t *gains, ctl_prep_t *p)
{
    static const ctl_prep_t zero = {0};
    *p = zero;
    p->model = *model;
    p->gains = *gains;
    p->theta1_plus_rad = g->theta1_plus_rad;
    p->ds_dtheta1_per_rad = g->ds_dtheta1_per_rad;
    const int32_t m = g->degree;
    if (m < 3 || m > GAIT_MAX_DEGREE) { p->bad = true; return; }
    p->degree = m;
    int bad = 0;
    if (model->g1c > CTL_G_MAX || model->g1c < -CTL_G_MAX || model->g2c > CTL_G_MAX || model->g2c < -CTL_G_MAX ||
        model->g3c > CTL_G_MAX || model->g3c < -CTL_G_MAX)
        bad = 1; /* the law's G x 4 in 32 bits (ctl_fast.c bias) */
    p->ng1c = psat(-(int64_t)model->g1c, &bad);
    p->ng3c = psat(-(int64_t)model->g3c, &bad);
    p->ef_q25 = psat(rs(model->ef, 2u), &bad);
    p->nef_q25 = psat(-rs(model->ef, 2u), &bad);
    p->ncf13 = psat(-(int64_t)model->cf13, &bad);
    p->np12 = psat(-(int64_t)model->p12, &bad);
    p->np13 = psat(-(int64_t)model->p13, &bad);
    p->p0_q20 = psat(rs(model->p0, 4u), &bad);
    p->a00_q56 = (int64_t)model->inv_d33 * ((int64_t)1 << 29) + ((int64_t)1 << 31); /* Q4.27 -> Q7.56: < 2^60 */
    p->a11_q56 = -(int64_t)model->inv_d22 * ((int64_t)1 << 29) + ((int64_t)1 << 31);
    p->ninv_d33 = psat(-(int64_t)model->inv_d33, &bad);
    p->ninv_d22 = psat(-(int64_t)model->inv_d22, &bad);
    p->nkp = psat(-(int64_t)gains->kp_per_s2, &bad);
    p->nkd8 = psat(-(int64_t)gains->kd_per_s * 8, &bad);
    const int32_t sp2 = psat(mr(g->ds_dtheta1_per_rad, g->ds_dtheta1_per_rad, 26u), &bad); /* Q5.26 */
    const int64_t mm = GAIT_MAX_DEGREE;
    for (int k = 0; k < GAIT_NOUT; k++) {
        /* a: alpha (Q18.45, |a| < 2^47) elevated to degree M = 6; d1: M (a_{i+1} - a_i), the
         * degree-5 points of b' (< 2^51); d2: M (M - 1) (a_{i+2} - 2 a_{i+1} + a_i), the
         * degree-4 points of b'' (< 2^54); both elevated to degree 6 so that one basis
         * serves all three sums (elevation keeps each point inside the hull of the old
         * ones: the same ranges) */
        int64_t a[GAIT_MAX_DEGREE + 1], d1[GAIT_MAX_DEGREE + 1] = {0}, d2[GAIT_MAX_DEGREE + 1] = {0};
        for (int32_t i = 0; i <= GAIT_MAX_DEGREE; i++) a[i] = (i <= m) ? (int64_t)g->alpha_rad[k][i] * 65536 : 0;
        elevate(a, m);
        for (int32_t i = 0; i < GAIT_MAX_DEGREE; i++) d1[i] = (a[i + 1] - a[i]) * mm;
        for (int32_t i = 0; i < GAIT_MAX_DEGREE - 1; i++) d2[i] = (a[i + 2] - 2 * a[i + 1] + a[i]) * mm * (mm - 1);
        elevate(d1, GAIT_MAX_DEGREE - 1);
        elevate(d2, GAIT_MAX_DEGREE - 2);
        int32_t w[3][GAIT_MAX_DEGREE + 1];
        for (int32_t i = 0; i <= GAIT_MAX_DEGREE; i++) {
            w[0][i] = psat(rs(a[i], 16u), &bad);
            /* -M d1 s': (Q18.45) -> Q5.26, x s' (Q5.26) = Q11.52 -> Q5.26 */
            const int32_t d1m = psat(rs(d1[i], 19u), &bad);
            w[1][i] = psat(-mr(d1m, g->ds_dtheta1_per_rad, 26u), &bad);
            /* -M (M-1) d2 s'^2: (Q18.45) -> Q8.23, x s'^2 (Q5.26) = Q14.49 -> Q9.22 */
            const int32_t d2m = psat(rs(d2[i], 22u), &bad);
            w[2][i] = psat(-mr(d2m, sp2, 27u), &bad);
        }
        int32_t *dst[3] = {p->w0_rad[k], p->w1_rad_s[k], p->w2_rad_s2[k]};
        for (int j = 0; j < 3; j++) { /* offset c = the middle weight (B_3's term vanishes) */
            const int32_t c = w[j][CTL_MID];
            /* the dot kernel's sums are high words (ctl_fast.c): it needs R = max |w_i - c|
             * < 2^30 (w stored doubled: every weight within 2 rad, 16 rad/s, 256 rad/s^2 of
             * the middle one) and |c| + R <= 2^31 - 2^10 (the weights inside int32 with a
             * margin for the basis rounding: the 64-bit sums then never overflow) */
            int64_t r = 0;
            for (int32_t i = 0; i <= GAIT_MAX_DEGREE; i++) {
                const int64_t d = (int64_t)w[j][i] - c;
                r = (d > r) ? d : (-d > r) ? -d : r;
            }
            if (r >= CTL_MID_SPAN || (c < 0 ? -(int64_t)c : (int64_t)c) + r > INT32_MAX - 1023) bad = 1;
            for (int32_t i = 0, o = 0; i <= GAIT_MAX_DEGREE; i++) {
                if (i == CTL_MID) continue; /* stored: i = 0, 1, 2, 4, 5, 6 */
                const int64_t dw = ((int64_t)w[j][i] - c) * 2; /* fits unless bad */
                dst[j][o++] = (dw > INT32_MAX || dw < INT32_MIN) ? 0 : (int32_t)dw;
            }
            p->off_hw[k][j] = (int64_t)c * ((int64_t)1 << 32) + ((int64_t)1 << 31);
        }
    }
    p->bad = bad != 0;
}

void ctl_prepare_hzd(const gait_fx_t *g, const model_fx_params_t *model, const ctl_gains_t *gains, ctl_prep_t *p)
{
    prepare(g, model, gains, p);
    p->cdq12 = model->d12c;
    p->cdq13 = model->d13c;
}

void ctl_prepare_ctc(const gait_fx_t *g, const model_fx_params_t *model, const ctl_gains_t *gains, ctl_prep_t *p)
{
    prepare(g, model, gains, p);
}
