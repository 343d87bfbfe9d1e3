/* model_fx.c - fixed-point forward dynamics of the three-link walker: D, C dq + G, closed-form solve, eqs (1)-(6) */
/* SPDX-License-Identifier: MIT */
#include <stddef.h>
#include <stdint.h>

#include "model/model_fx.h"

/*
 * Formats (f = fraction bits; LSB = 2^-f; int64 intermediates are exact products):
 *  inputs   q Q2.29 rad (LSB 1.9e-9), dq Q5.26 rad/s (1.5e-8, |dq| < 32), u Q9.22 N m
 *  trig     s12, c12 = sin, cos(t1 - t2); s13, c13; s1, s2, s3: Q1.30, <= 2 LSB error
 *           (fx_trig.c); the differences t1 - t2, t1 - t3 are formed exactly.
 *  D        d12 = -d12c c12, d13 = d13c c13: Q6.25, rounded once.
 *  det D    p0 - p12 c12^2 - p13 c13^2 summed in int64 with 54 fraction bits, rounded
 *           once to Q7.24 (LSB 6e-8); det <= 0 -> ESINGULAR; >= 128 saturates (ESAT).
 *  C dq     eq (4) cheap form: w = k dq (k = d12c s12 or d13c s13 in Q6.25; w in
 *           Q8.23, |w| < 256 always since |k| <= 5 and |dq| < 32 for the defaults,
 *           saturating otherwise), then w dq: Q14.49, rounded to Q17.46.
 *  G        eq (5): g_c sin in Q11.52, rounded to Q17.46.
 *  b        B u - C dq - G (eq 6) in int64 with 46 fraction bits (exact sums; every
 *           term < 2^59, so no int64 overflow for any input). The solve takes b as
 *           int32 with fb fraction bits, fb the largest in [21, 30] that holds every
 *           |b_i| (a shared block exponent: |b| < 2 N m keeps 30 bits, |b| < 1024
 *           keeps 21); |b_i| >= 1024 N m saturates (ESAT).
 *  solve    eq (1) with D23 = 0:  x1 = (ef b1 + cf12 c12 b2 - cf13 c13 b3) / det,
 *           x2 = inv_d22 b2 + r12 c12 x1,  x3 = inv_d33 b3 - r13 c13 x1.
 *           Coefficients Q4.27; the numerator in int64 (27 + fb fraction bits, < 3 2^61);
 *           one 64-bit division, rounded to nearest into Q8.23; x2, x3 summed with 48
 *           fraction bits and rounded once to Q8.23 (LSB 1.2e-7 rad/s^2).
 *           |x_i| >= 256 rad/s^2 saturates (ESAT).
 * Rounding everywhere: to nearest, ties away from zero (fx.c). Nothing wraps.
 */

/* Defaults of model_params.c (r = 1, l = 0.5, m = 5, MH = 15, MT = 10, g = 9.81); the
 * test checks this table against model_fx_params_from(&MODEL_PARAMS_DEFAULT). */
#define DR 1.0
#define DL 0.5
#define DM 5.0
#define DMH 15.0
#define DMT 10.0
#define DG 9.81
#define D11_ ((1.25 * DM + DMH + DMT) * DR * DR)
#define D12C_ (0.5 * DM * DR * DR)
#define D13C_ (DMT * DR * DL)
#define D22_ (0.25 * DM * DR * DR)
#define D33_ (DMT * DL * DL)

const model_fx_params_t MODEL_FX_PARAMS_DEFAULT = {
    .d11 = FX_Q6_25(D11_),
    .d12c = FX_Q6_25(D12C_),
    .d13c = FX_Q6_25(D13C_),
    .d22 = FX_Q6_25(D22_),
    .d33 = FX_Q6_25(D33_),
    .g1c = FX_Q9_22(0.5 * DG * (2.0 * DMH + 3.0 * DM + 2.0 * DMT) * DR),
    .g2c = FX_Q9_22(0.5 * DG * DM * DR),
    .g3c = FX_Q9_22(DG * DMT * DL),
    .ef = FX_Q4_27(D22_ * D33_),
    .cf12 = FX_Q4_27(D12C_ * D33_),
    .cf13 = FX_Q4_27(D13C_ * D22_),
    .inv_d22 = FX_Q4_27(1.0 / D22_),
    .inv_d33 = FX_Q4_27(1.0 / D33_),
    .r12 = FX_Q4_27(D12C_ / D22_),
    .r13 = FX_Q4_27(D13C_ / D33_),
    .p0 = FX_Q7_24(D11_ * D22_ * D33_),
    .p12 = FX_Q7_24(D12C_ * D12C_ * D33_),
    .p13 = FX_Q7_24(D13C_ * D13C_ * D22_),
};

/* round(p / 2^s), ties away from zero; s >= 1 (arithmetic >>, checked in fx.c) */
static int64_t rsh(int64_t p, unsigned s) { return (p + ((int64_t)1 << (s - 1u)) - (p < 0 ? 1 : 0)) >> s; }

/* Saturate to int32 and note it. */
static int32_t sat(int64_t x, int *saturated)
{
    if (x > INT32_MAX || x < INT32_MIN) *saturated = 1;
    return fx_sat32(x);
}

typedef struct {
    q1_30_t s12, c12, s13, c13, s1, s2, s3;
} trig_t;

static void trig_all(const q2_29_t q[3], trig_t *t)
{
    fx_sincos_diff_q2_29(q[0], q[1], &t->s12, &t->c12);
    fx_sincos_diff_q2_29(q[0], q[2], &t->s13, &t->c13);
    fx_sincos_q2_29(q[0], &t->s1, NULL);
    fx_sincos_q2_29(q[1], &t->s2, NULL);
    fx_sincos_q2_29(q[2], &t->s3, NULL);
}

/* D entries and det D, eq (3), from c12 and c13. */
static model_fx_err_t inertia_from(const model_fx_params_t *p, q1_30_t c12, q1_30_t c13, model_fx_inertia_t *out)
{
    int s = 0;
    out->c12 = c12;
    out->c13 = c13;
    out->d12 = fx_neg(fx_mul(p->d12c, c12, 30u));
    out->d13 = fx_mul(p->d13c, c13, 30u);
    const int32_t c12sq = (int32_t)rsh((int64_t)c12 * (int64_t)c12, 30u); /* Q1.30, <= 2^30 */
    const int32_t c13sq = (int32_t)rsh((int64_t)c13 * (int64_t)c13, 30u);
    /* Q9.54: each term < 2^61, the sum < 3 2^61 */
    const int64_t det54 = (int64_t)p->p0 * (INT64_C(1) << 30) - (int64_t)p->p12 * (int64_t)c12sq
                          - (int64_t)p->p13 * (int64_t)c13sq;
    out->det = sat(rsh(det54, 30u), &s);
    if (out->det <= 0) return MODEL_FX_ESINGULAR;
    return s ? MODEL_FX_ESAT : MODEL_FX_OK;
}

model_fx_err_t model_fx_inertia(const model_fx_params_t *p, const q2_29_t q_rad[3], model_fx_inertia_t *out)
{
    if (p == NULL || q_rad == NULL || out == NULL) return MODEL_FX_ENULL;
    q1_30_t c12 = 0, c13 = 0;
    fx_sincos_diff_q2_29(q_rad[0], q_rad[1], NULL, &c12);
    fx_sincos_diff_q2_29(q_rad[0], q_rad[2], NULL, &c13);
    return inertia_from(p, c12, c13, out);
}

/* k dq dq for the cheap C dq, Q17.46; k Q6.25 (|k| <= the param), dq Q5.26. */
static int64_t kdqdq(q6_25_t k, q5_26_t dq, int *s)
{
    const int32_t w_q23 = sat(rsh((int64_t)k * (int64_t)dq, 28u), s); /* Q6.25 x Q5.26 = Q12.51 -> Q8.23 */
    return rsh((int64_t)w_q23 * (int64_t)dq, 3u);                      /* Q14.49 -> Q17.46 */
}

/* C dq + G, eqs (4)-(5), int64 with 46 fraction bits; every term < 2^59. */
static void bias46(const model_fx_params_t *p, const trig_t *t, const q5_26_t dq[3], int64_t out[3], int *s)
{
    const q6_25_t k12 = fx_mul(p->d12c, t->s12, 30u); /* 1/2 m r^2 sin(t1 - t2) */
    const q6_25_t k13 = fx_mul(p->d13c, t->s13, 30u); /* MT r l sin(t1 - t3) */
    /* eq (4): C dq = (-k12 dq2^2 + k13 dq3^2, k12 dq1^2, -k13 dq1^2) */
    const int64_t k12_11 = kdqdq(k12, dq[0], s);
    const int64_t k13_11 = kdqdq(k13, dq[0], s);
    const int64_t c1 = -kdqdq(k12, dq[1], s) + kdqdq(k13, dq[2], s);
    /* eq (5): G = (-g1c s1, g2c s2, -g3c s3); Q9.22 x Q1.30 = Q11.52 -> Q17.46 */
    out[0] = c1 - rsh((int64_t)p->g1c * (int64_t)t->s1, 6u);
    out[1] = k12_11 + rsh((int64_t)p->g2c * (int64_t)t->s2, 6u);
    out[2] = -k13_11 - rsh((int64_t)p->g3c * (int64_t)t->s3, 6u);
}

model_fx_err_t model_fx_bias(const model_fx_params_t *p, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3],
                             q9_22_t cdq_g_nm[3])
{
    if (p == NULL || q_rad == NULL || dq_rad_s == NULL || cdq_g_nm == NULL) return MODEL_FX_ENULL;
    trig_t t;
    trig_all(q_rad, &t);
    int s = 0;
    int64_t b[3];
    bias46(p, &t, dq_rad_s, b, &s);
    for (int i = 0; i < 3; i++) cdq_g_nm[i] = sat(rsh(b[i], 24u), &s);
    return s ? MODEL_FX_ESAT : MODEL_FX_OK;
}

/* round(n / d), ties away from zero, d > 0, |n| < 2^63. */
static int64_t div_round(int64_t n, int64_t d)
{
    const uint64_t un = (uint64_t)(n < 0 ? -n : n);
    const uint64_t ud = (uint64_t)d;
    uint64_t q = un / ud;
    const uint64_t r = un % ud; /* one __aeabi_uldivmod gives both */
    if (r >= ud - r) q++;
    return n < 0 ? -(int64_t)q : (int64_t)q;
}

static int coef_ok(int32_t c) { return c < (1 << 30) && c > -(1 << 30); }

/* The closed-form solve of eq (1) with D23 = 0, b with fb in [21, 30] fraction bits. */
static model_fx_err_t solve_fb(const model_fx_params_t *p, const model_fx_inertia_t *in, const int32_t b[3],
                               unsigned fb, q8_23_t x[3])
{
    if (in->det <= 0) return MODEL_FX_ESINGULAR;
    const q4_27_t c2 = fx_mul(p->cf12, in->c12, 30u);
    const q4_27_t c3 = fx_mul(p->cf13, in->c13, 30u);
    if (!coef_ok(p->ef) || !coef_ok(c2) || !coef_ok(c3)) return MODEL_FX_ESAT;
    int s = 0;
    /* det D x1, 27 + fb fraction bits; |.| < 3 2^61 */
    const int64_t num = (int64_t)p->ef * (int64_t)b[0] + (int64_t)c2 * (int64_t)b[1] - (int64_t)c3 * (int64_t)b[2];
    /* (27 + fb) - 24 - (fb - 20) = 23 fraction bits */
    const int64_t den = (int64_t)((uint64_t)(uint32_t)in->det << (fb - 20u)); /* det > 0 here */
    x[0] = sat(div_round(num, den), &s);
    const q4_27_t k2 = fx_mul(p->r12, in->c12, 30u); /* -D12 / D22 */
    const q4_27_t k3 = fx_mul(p->r13, in->c13, 30u); /* D13 / D33 */
    /* 48 fraction bits: (27 + fb) - (fb - 21); Q4.27 x Q8.23 = 50, -> 48 */
    const int64_t t2 = (fb > 21u ? rsh((int64_t)p->inv_d22 * (int64_t)b[1], fb - 21u)
                                 : (int64_t)p->inv_d22 * (int64_t)b[1]);
    const int64_t t3 = (fb > 21u ? rsh((int64_t)p->inv_d33 * (int64_t)b[2], fb - 21u)
                                 : (int64_t)p->inv_d33 * (int64_t)b[2]);
    x[1] = sat(rsh(t2 + rsh((int64_t)k2 * (int64_t)x[0], 2u), 25u), &s);
    x[2] = sat(rsh(t3 - rsh((int64_t)k3 * (int64_t)x[0], 2u), 25u), &s);
    return s ? MODEL_FX_ESAT : MODEL_FX_OK;
}

model_fx_err_t model_fx_solve(const model_fx_params_t *p, const model_fx_inertia_t *in, const q9_22_t b_nm[3],
                              q8_23_t x_rad_s2[3])
{
    if (p == NULL || in == NULL || b_nm == NULL || x_rad_s2 == NULL) return MODEL_FX_ENULL;
    return solve_fb(p, in, b_nm, 22u, x_rad_s2);
}

/* b (46 fraction bits) to int32 with the largest shared fb in [21, 30] that fits. */
static unsigned block_scale(const int64_t b46[3], int32_t b[3], int *s)
{
    int64_t m = 0;
    for (int i = 0; i < 3; i++) {
        const int64_t a = b46[i] < 0 ? -b46[i] : b46[i];
        if (a > m) m = a;
    }
    unsigned fb = 30u;
    while (fb > 21u && (m >> (46u - fb)) >= (int64_t)INT32_MAX) fb--;
    for (int i = 0; i < 3; i++) b[i] = sat(rsh(b46[i], 46u - fb), s);
    return fb;
}

model_fx_err_t model_fx_qddot(const model_fx_params_t *p, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3],
                              const q9_22_t u_nm[2], q8_23_t ddq_rad_s2[3])
{
    if (p == NULL || q_rad == NULL || dq_rad_s == NULL || u_nm == NULL || ddq_rad_s2 == NULL)
        return MODEL_FX_ENULL;
    trig_t t;
    trig_all(q_rad, &t);
    model_fx_inertia_t in;
    model_fx_err_t e = inertia_from(p, t.c12, t.c13, &in);
    if (e == MODEL_FX_ESINGULAR) return e;
    int s = (e == MODEL_FX_ESAT);
    int64_t bias[3];
    bias46(p, &t, dq_rad_s, bias, &s);
    /* eq (6): B u = (-u1, -u2, u1 + u2); Q9.22 -> Q17.46 is exact (x 2^24) */
    const int64_t u1 = (int64_t)u_nm[0] * (INT64_C(1) << 24);
    const int64_t u2 = (int64_t)u_nm[1] * (INT64_C(1) << 24);
    const int64_t b46[3] = {-u1 - bias[0], -u2 - bias[1], u1 + u2 - bias[2]};
    int32_t b[3];
    const unsigned fb = block_scale(b46, b, &s);
    e = solve_fb(p, &in, b, fb, ddq_rad_s2);
    if (e != MODEL_FX_OK) return e;
    return s ? MODEL_FX_ESAT : MODEL_FX_OK;
}
