/* ctl_fast.c - the HZD / CTC law fused into one pass for the microcontroller: shared trig, cofactors, reciprocals, Bezier basis */
/* SPDX-License-Identifier: MIT */
#include "ctl.h"

/*
 * The same law as ctl_hzd.c (docs/controller.md), arranged so that a tick costs a few
 * hundred instructions on a Cortex-M:
 *  - trig: sin/cos of theta1..3 once; those of theta1 - theta2, theta1 - theta3 by the
 *    difference identities (one multiply-add each).
 *  - D x = b with D23 = 0 (eq 3): x1 = n(b) / det D, n(b) = ef b1 + k2 b2 - k3 b3
 *    (k2 = cf12 c12, k3 = cf13 c13), x2 = b2 / D22 + e12 x1, x3 = b3 / D33 - e13 x1
 *    (e12 = r12 c12, e13 = r13 c13). With H = [[h0, 0, 1], [h1, 1, 0]]:
 *      H D^-1 b = (g0 x1 + b3 / D33, g1 x1 + b2 / D22),  g0 = h0 - e13, g1 = h1 + e12,
 *    so Lg Lf h = H D^-1 B needs only n(B e1) = -ef - k3, n(B e2) = -k2 - k3, and
 *    H D^-1 bias only n(bias): three numerators sharing k2, k3 and one 1 / det D.
 *  - 1 / det D and 1 / det Lg Lf h: ctl_recip (normalise, one 32/32 UDIV, one Newton step).
 *  - Bezier: ctl_prepare elevates the gait to degree 6 (the same polynomials) and
 *    differences and scales the weights once; a tick computes the Bernstein bases of
 *    degrees 6, 5, 4 from the powers of s and 1 - s (shared by both outputs, straight-line
 *    code), and b, h = -b' s', -b'' s'^2 are dot products.
 * Rounding: products are rounded to nearest by adding half and shifting (ties toward
 * +inf, documented exception to fx.h's ties-away rule; ties are exact binary halves and
 * never matter to the bounds). Every int64 sum is bounded in the comments; a value that
 * does not fit its int32 format marks the result CTL_ENUMERIC (u = 0).
 */

#if (-1 >> 1) != -1
#error "ctl_fast.c needs an arithmetic right shift of negative integers"
#endif

#define ONE30 ((int32_t)1 << 30)

/* An empty asm that hides a value's range from the optimiser (no instruction): GCC 12
 * knows the basis values are >= 0 and multiplies by them with umull + mla (plus the
 * sign fix-ups) instead of one smlal. */
#define OPAQUE(x) __asm__("" : "+r"(x))

/* round(p / 2^n) (half up), n >= 1 */
static inline int64_t rs(int64_t p, unsigned n) { return (p + ((int64_t)1 << (n - 1u))) >> n; }
/* a * b / 2^n rounded, as int64; one SMULL */
static inline int64_t mr(int32_t a, int32_t b, unsigned n)
{
    OPAQUE(a); /* see OPAQUE: keeps this one SMULL when GCC knows a range of a or b */
    OPAQUE(b);
    return rs((int64_t)a * (int64_t)b, n);
}

/* a * b as int64, one SMULL (OPAQUE: see above) */
static inline int64_t mul(int32_t a, int32_t b)
{
    OPAQUE(a);
    OPAQUE(b);
    return (int64_t)a * (int64_t)b;
}

/* x saturated to int32 (*bad set when it does not fit). The fit test compares the high
 * word with the low word's sign (asr, cmp, branch) instead of two 64-bit compares. */
static inline int32_t sat(int64_t x, int *bad)
{
    const int32_t lo = (int32_t)(uint32_t)(uint64_t)x, hi = (int32_t)(x >> 32);
    if (__builtin_expect(hi != (lo >> 31), 0)) {
        *bad = 1;
        return hi < 0 ? INT32_MIN : INT32_MAX;
    }
    return lo;
}

/*
 * 1/x for 0 < x < 2^31: returns R in (2^30, 2^31) and *e with 1/x = R 2^-*e, relative
 * error < 3e-9 (always below). xh = x normalised to [2^30, 2^31); seed r0 = (2^32 - 1) /
 * (xh >> 15) ~ 2^47 / xh to 2^-15 (one UDIV); one Newton step r0 (2 - xh r0 / 2^47)
 * squares that error to 2^-30; the truncations add < 2 LSB of R.
 */
static inline int32_t ctl_recip(uint32_t x, unsigned *e)
{
    const unsigned n = (unsigned)__builtin_clz(x); /* x > 0: n in [1, 31] */
    const int32_t xh = (int32_t)(x << (n - 1u));   /* [2^30, 2^31) */
    const int32_t r0 = (int32_t)(0xFFFFFFFFu / ((uint32_t)xh >> 15));
    const int64_t er = ((int64_t)1 << 47) - (int64_t)xh * (int64_t)r0; /* [-2^32.1, 2^31] */
    const int32_t e3 = (int32_t)(er >> 3);
    *e = 62u - n;
    return (int32_t)(((int64_t)r0 << 14) + (((int64_t)r0 * (int64_t)e3) >> 30));
}

void ctl_trig(const q2_29_t q[3], ctl_trig_t *t)
{
    fx_sincos_q2_29(q[0], &t->s1, &t->c1);
    fx_sincos_q2_29(q[1], &t->s2, &t->c2);
    fx_sincos_q2_29(q[2], &t->s3, &t->c3);
    /* sin(a - b) = sa cb - ca sb, cos(a - b) = ca cb + sa sb: Q.60, |.| <= 2^61 */
    t->s12 = (int32_t)rs((int64_t)t->s1 * t->c2 - (int64_t)t->c1 * t->s2, 30u);
    t->c12 = (int32_t)rs((int64_t)t->c1 * t->c2 + (int64_t)t->s1 * t->s2, 30u);
    t->s13 = (int32_t)rs((int64_t)t->s1 * t->c3 - (int64_t)t->c1 * t->s3, 30u);
    t->c13 = (int32_t)rs((int64_t)t->c1 * t->c3 + (int64_t)t->s1 * t->s3, 30u);
}

/* round(n / d), ties away from zero, d > 0 (prep time only: one 64-bit division) */
static int64_t div_rnd(int64_t n, int64_t d) { return n >= 0 ? (2 * n + d) / (2 * d) : -((-2 * n + d) / (2 * d)); }

/* Degree elevation of a Bezier curve from degree m to GAIT_MAX_DEGREE (the same
 * polynomial): a'_i = (i a_{i-1} + (n + 1 - i) a_i) / (n + 1), in Q.45 (16 guard bits,
 * each step rounds by 2^-46, negligible against the Q2.29 weights derived from it). */
static void elevate(const q2_29_t *alpha, int32_t m, int64_t a45[GAIT_MAX_DEGREE + 1])
{
    for (int32_t i = 0; i <= GAIT_MAX_DEGREE; i++) a45[i] = (i <= m) ? (int64_t)alpha[i] * 65536 : 0;
    for (int32_t n = m; n < GAIT_MAX_DEGREE; n++) {
        int64_t prev = a45[0];
        for (int32_t i = 1; i <= n; i++) {
            const int64_t cur = a45[i];
            a45[i] = div_rnd(i * prev + (n + 1 - i) * cur, n + 1);
            prev = cur;
        }
        a45[n + 1] = prev;
    }
}

void ctl_prepare(const gait_fx_t *g, const model_fx_params_t *model, const ctl_gains_t *gains, ctl_prep_t *p)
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
    const int32_t sp2 = sat(mr(g->ds_dtheta1_per_rad, g->ds_dtheta1_per_rad, 26u), &bad); /* Q5.26 */
    const int64_t mm = GAIT_MAX_DEGREE;
    for (int k = 0; k < GAIT_NOUT; k++) {
        int64_t a[GAIT_MAX_DEGREE + 1];
        elevate(g->alpha_rad[k], m, a);
        for (int32_t i = 0; i <= GAIT_MAX_DEGREE; i++) {
            p->w0_rad[k][i] = sat(rs(a[i], 16u), &bad);
            if (i < GAIT_MAX_DEGREE) { /* -M d1 s': M d1 (Q.45, < 2^51) -> Q5.26, x s' (Q5.26) = Q.52 -> Q5.26 */
                const int32_t d1m = sat(rs((a[i + 1] - a[i]) * mm, 19u), &bad);
                p->w1_rad[k][i] = sat(-mr(d1m, g->ds_dtheta1_per_rad, 26u), &bad);
            }
            if (i < GAIT_MAX_DEGREE - 1) { /* -M (M-1) d2 s'^2: (Q.45, < 2^54) -> Q8.23, x s'^2 (Q5.26) = Q.49 -> Q9.22 */
                const int32_t d2m = sat(rs((a[i + 2] - 2 * a[i + 1] + a[i]) * mm * (mm - 1), 22u), &bad);
                p->w2_rad[k][i] = sat(-mr(d2m, sp2, 27u), &bad);
            }
        }
    }
    p->bad = bad != 0;
}

/* Bernstein bases of degrees 6, 5, 4 at s (Q1.30, each in [0, 1], summing to 1):
 * C(n, i) s^i (1 - s)^(n - i) from the powers, each product rounded once. */
static void bases(q1_30_t s, int32_t b6[7], int32_t b5[6], int32_t b4[5])
{
    const int32_t t = ONE30 - s;
    const int32_t s2 = (int32_t)mr(s, s, 30u), t2 = (int32_t)mr(t, t, 30u);
    const int32_t s3 = (int32_t)mr(s2, s, 30u), t3 = (int32_t)mr(t2, t, 30u);
    const int32_t s4 = (int32_t)mr(s2, s2, 30u), t4 = (int32_t)mr(t2, t2, 30u);
    const int32_t s5 = (int32_t)mr(s4, s, 30u), t5 = (int32_t)mr(t4, t, 30u);
    b4[0] = t4;
    b4[1] = 4 * (int32_t)mr(s, t3, 30u);
    b4[2] = 6 * (int32_t)mr(s2, t2, 30u);
    b4[3] = 4 * (int32_t)mr(s3, t, 30u);
    b4[4] = s4;
    b5[0] = t5;
    b5[1] = 5 * (int32_t)mr(s, t4, 30u);
    b5[2] = 10 * (int32_t)mr(s2, t3, 30u);
    b5[3] = 10 * (int32_t)mr(s3, t2, 30u);
    b5[4] = 5 * (int32_t)mr(s4, t, 30u);
    b5[5] = s5;
    b6[0] = (int32_t)mr(t5, t, 30u);
    b6[1] = 6 * (int32_t)mr(s, t5, 30u);
    b6[2] = 15 * (int32_t)mr(s2, t4, 30u);
    b6[3] = 20 * (int32_t)mr(s3, t3, 30u);
    b6[4] = 15 * (int32_t)mr(s4, t2, 30u);
    b6[5] = 6 * (int32_t)mr(s5, t, 30u);
    b6[6] = (int32_t)mr(s5, s, 30u);
}

/* sum_i w[i] b[i] / 2^30 rounded, written out (GCC -O2 keeps the loop otherwise);
 * |w| < 2^31 and sum b ~ 2^30: |sum| < 2^61.1 */
#define P_(i) acc += mul(w[i], b[i])
static inline int64_t wsum5(const int32_t *w, const int32_t *b)
{
    int64_t acc = mul(w[0], b[0]);
    P_(1); P_(2); P_(3); P_(4);
    return rs(acc, 30u);
}
static inline int64_t wsum6(const int32_t *w, const int32_t *b)
{
    int64_t acc = mul(w[0], b[0]);
    P_(1); P_(2); P_(3); P_(4); P_(5);
    return rs(acc, 30u);
}
static inline int64_t wsum7(const int32_t *w, const int32_t *b)
{
    int64_t acc = mul(w[0], b[0]);
    P_(1); P_(2); P_(3); P_(4); P_(5); P_(6);
    return rs(acc, 30u);
}
#undef P_

/* s, y, dy, h and the curvature term -b'' (s' dtheta1)^2 (Q8.23) of both outputs. */
static void outputs(const ctl_prep_t *p, const q2_29_t q[3], const q5_26_t dq[3], ctl_out_t *out, q8_23_t curv[2],
                    int *bad)
{
    out->s = 0;
    const int64_t d = (int64_t)q[0] - (int64_t)p->theta1_plus_rad;
    const int64_t prod = d * (int64_t)p->ds_dtheta1_per_rad; /* Q.55, < 2^63 */
    if (prod > 0) {
        const int64_t sv = rs(prod, 25u);
        out->s = sv > (int64_t)ONE30 ? ONE30 : (q1_30_t)sv;
    }
    int32_t b6[7], b5[6], b4[5];
    bases(out->s, b6, b5, b4);
    /* theta1-dot^2, dy and the curvature term feed only the commands v and Lf^2 h: they
     * saturate quietly like those (a stale rate at an impact sends them past their
     * formats); the model intermediates below still flag a numeric fault. */
    int quiet = 0;
    const int32_t dq0sq = sat(mr(dq[0], dq[0], 29u), &quiet); /* Q8.23 */
    for (int k = 0; k < 2; k++) {
        const int qa = (k == 0) ? 2 : 1; /* theta3 (torso), theta2 (swing) */
        const int64_t bk = wsum7(p->w0_rad[k], b6), hk = wsum6(p->w1_rad[k], b5), ck = wsum5(p->w2_rad[k], b4);
        out->y_rad[k] = sat((int64_t)q[qa] - bk, bad);
        out->h1_rad[k] = sat(hk, bad);
        /* dy = h dtheta1 + dq_a: Q5.26 x Q5.26 = Q.52, + dq_a 2^26 */
        out->dy_rad_s[k] = sat(rs(mul(out->h1_rad[k], dq[0]) + (int64_t)dq[qa] * ((int64_t)1 << 26), 26u), &quiet);
        const int32_t c2 = sat(ck, bad); /* Q9.22 */
        curv[k] = sat(mr(c2, dq0sq, 22u), &quiet); /* Q9.22 x Q8.23 = Q.45 -> Q8.23 */
    }
}

/* bias = C dq (eq 4, when coriolis) + G (eq 5), Q9.22 N m; each term rounded to Q9.22 and
 * summed in int64 (|term| < 2^35), the row saturated once. */
static void bias(const model_fx_params_t *p, bool coriolis, const ctl_trig_t *t, const q5_26_t dq[3], int32_t b[3],
                 int *bad)
{
    /* G = (-g1c s1, g2c s2, -g3c s3): Q9.22 x Q1.30 = Q.52 -> Q9.22 */
    int64_t b1 = -mr(p->g1c, t->s1, 30u), b2 = mr(p->g2c, t->s2, 30u), b3 = -mr(p->g3c, t->s3, 30u);
    if (coriolis) {
        /* C dq = (-k12 dq2^2 + k13 dq3^2, k12 dq1^2, -k13 dq1^2), k = d_c sin (Q6.25) */
        const int32_t k12 = (int32_t)mr(p->d12c, t->s12, 30u), k13 = (int32_t)mr(p->d13c, t->s13, 30u);
        const int32_t w12_1 = sat(mr(k12, dq[0], 28u), bad), w13_1 = sat(mr(k13, dq[0], 28u), bad); /* Q8.23 */
        const int32_t w12_2 = sat(mr(k12, dq[1], 28u), bad), w13_3 = sat(mr(k13, dq[2], 28u), bad);
        /* w dq: Q8.23 x Q5.26 = Q.49 -> Q9.22 */
        b1 += mr(w13_3, dq[2], 27u) - mr(w12_2, dq[1], 27u);
        b2 += mr(w12_1, dq[0], 27u);
        b3 -= mr(w13_1, dq[0], 27u);
    }
    b[0] = sat(b1, bad);
    b[1] = sat(b2, bad);
    b[2] = sat(b3, bad);
}

/* x = n R 2^-sh rounded and saturated (n int32, R from ctl_recip). For sh >= 33 (the
 * usual case for 1/det D) from the product's high word with 32-bit shifts: then |x| <
 * 2^29 and the double rounding adds at most 2^-(sh-32) LSB. */
static inline int32_t scale_recip(int32_t n, int32_t r, unsigned sh, int *bad)
{
    const int64_t p = mul(n, r);
    if (sh >= 33u) {
        const int32_t hi = (int32_t)(p >> 32);
        return (hi + (1 << (sh - 33u))) >> (sh - 32u);
    }
    return sat(rs(p, sh), bad);
}

ctl_err_t ctl_law_fast(const ctl_prep_t *p, bool coriolis, const q2_29_t q[3], const q5_26_t dq[3],
                       const ctl_trig_t *t, ctl_out_t *out)
{
    const model_fx_params_t *mp = &p->model;
    int bad = p->bad ? 1 : 0;
    q8_23_t curv[2];
    outputs(p, q, dq, out, curv, &bad);
    out->u_nm[0] = 0;
    out->u_nm[1] = 0;
    int32_t be[3];
    bias(mp, coriolis, t, dq, be, &bad);
    /* det D = p0 - p12 c12^2 - p13 c13^2 (eq 3): Q.54, each term < 2^61 */
    const int32_t c12sq = (int32_t)mr(t->c12, t->c12, 30u), c13sq = (int32_t)mr(t->c13, t->c13, 30u);
    const int64_t det54 = (int64_t)mp->p0 * ONE30 - mul(mp->p12, c12sq) - mul(mp->p13, c13sq);
    const int32_t det = sat(rs(det54, 30u), &bad); /* Q7.24 */
    if (det <= 0) return CTL_ENUMERIC;
    unsigned ed = 0;
    const int32_t rd = ctl_recip((uint32_t)det, &ed); /* 1/det_raw = rd 2^-ed */
    /* cofactor terms, Q4.27 */
    const int32_t k2 = (int32_t)mr(mp->cf12, t->c12, 30u), k3 = (int32_t)mr(mp->cf13, t->c13, 30u);
    const int32_t e12 = (int32_t)mr(mp->r12, t->c12, 30u), e13 = (int32_t)mr(mp->r13, t->c13, 30u);
    const int32_t n1 = sat(-(int64_t)mp->ef - k3, &bad), n2 = sat(-(int64_t)k2 - k3, &bad);
    /* n(bias): Q4.27 x Q9.22 = Q.49 (< 2^61.2) -> Q.19 */
    const int64_t nb49 = mul(mp->ef, be[0]) + mul(k2, be[1]) - mul(k3, be[2]);
    const int32_t nb = sat(rs(nb49, 30u), &bad);
    /* x1 = n / det: Q4.27 n: n R 2^-ed 2^24 -> Q2.29 needs >> (ed - 26); Q.19 nb -> Q8.23: >> (ed - 28) */
    const int32_t m1 = scale_recip(n1, rd, ed - 26u, &bad), m2 = scale_recip(n2, rd, ed - 26u, &bad);
    const int32_t mb = scale_recip(nb, rd, ed - 28u, &bad);
    const int32_t g0 = sat((int64_t)out->h1_rad[0] - rs(e13, 1u), &bad); /* Q5.26 */
    const int32_t g1 = sat((int64_t)out->h1_rad[1] + rs(e12, 1u), &bad);
    /* Lg Lf h, Q3.28: Q5.26 x Q2.29 = Q.55 -> >> 27; 1/D33, 1/D22 Q4.27 -> x 2 */
    int32_t(*a)[2] = out->lglfh;
    a[0][0] = sat(mr(g0, m1, 27u) + 2 * (int64_t)mp->inv_d33, &bad);
    a[0][1] = sat(mr(g0, m2, 27u) + 2 * (int64_t)mp->inv_d33, &bad);
    a[1][0] = sat(mr(g1, m1, 27u), &bad);
    a[1][1] = sat(mr(g1, m2, 27u) - 2 * (int64_t)mp->inv_d22, &bad);
    /* det: Q.56 products, halved before subtracting -> Q.55 -> Q5.26 */
    const int64_t d55 = (mul(a[0][0], a[1][1]) >> 1) - (mul(a[0][1], a[1][0]) >> 1);
    out->det_lglfh = sat(rs(d55, 29u), &bad);
    /* H D^-1 bias (Q8.23): g x1 (Q5.26 x Q8.23 = Q.49) + b / D (Q4.27 x Q9.22 = Q.49) */
    q8_23_t w[2];
    /* Lf^2 h, v and w are commands, not model intermediates: like ctl_linearise they
     * saturate quietly (the torque limit then clips u); a single stale sample at an impact
     * drives them past Q8.23 and must not be a numeric fault. */
    int clipped = 0;
    for (int k = 0; k < 2; k++) {
        const int64_t l49 = mul(k == 0 ? g0 : g1, mb) + mul(k == 0 ? mp->inv_d33 : mp->inv_d22, be[k == 0 ? 2 : 1]);
        out->lf2h_rad_s2[k] = sat((int64_t)curv[k] - rs(l49, 26u), &clipped);
        /* v = -Kp y - Kd dy: Q16.15 x Q2.29 = Q.44; Q16.15 x Q5.26 = Q.41 (x 8 -> Q.44); < 2^61 */
        const int64_t v44 = mul(p->gains.kp_per_s2, out->y_rad[k]) + mul(p->gains.kd_per_s, out->dy_rad_s[k]) * 8;
        out->v_rad_s2[k] = sat(-rs(v44, 21u), &clipped);
        w[k] = sat((int64_t)out->v_rad_s2[k] - out->lf2h_rad_s2[k], &clipped);
    }
    if (bad) return CTL_ENUMERIC;
    const int32_t da = out->det_lglfh;
    if (da > -CTL_DET_MIN_Q5_26 && da < CTL_DET_MIN_Q5_26) return CTL_ESINGULAR;
    /* u = A^-1 w by Cramer: numerators Q3.28 x Q8.23 = Q.51 (halved: Q.50) -> Q.21 */
    const int64_t n0 = (mul(a[1][1], w[0]) >> 1) - (mul(a[0][1], w[1]) >> 1);
    const int64_t nn1 = (mul(a[0][0], w[1]) >> 1) - (mul(a[1][0], w[0]) >> 1);
    const int32_t u0n = sat(rs(n0, 29u), &bad), u1n = sat(rs(nn1, 29u), &bad);
    if (bad) { /* |numerator| >= 1024: the exact 64-bit division (never near the gait) */
        const int64_t den = (int64_t)da * 4; /* Q.50 / (Q.26 x 4) = Q.22 */
        out->u_nm[0] = ctl_div_round_sat(n0, den);
        out->u_nm[1] = ctl_div_round_sat(nn1, den);
        return CTL_OK;
    }
    unsigned ea = 0;
    const int32_t ra = ctl_recip((uint32_t)(da < 0 ? -da : da), &ea);
    /* u = n / det: Q.21 n R 2^-ea 2^26 -> Q9.22: >> (ea - 27); a saturated |u| >= 512 N m
     * is clipped by ctl_saturate like any other */
    const int64_t u0 = rs(mul(u0n, ra), ea - 27u), u1 = rs(mul(u1n, ra), ea - 27u);
    out->u_nm[0] = fx_sat32(da < 0 ? -u0 : u0);
    out->u_nm[1] = fx_sat32(da < 0 ? -u1 : u1);
    return CTL_OK;
}
