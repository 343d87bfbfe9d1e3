/* ctl_fast.c - the fast law fw_step runs: HZD / CTC fused into one pass (shared trig, cofactors, reciprocals, Bezier basis), held to the readable law of ctl_hzd.c */
/* SPDX-License-Identifier: MIT */
#include "firmware/ctl.h"

#include <stddef.h>

/*
 * The law of docs/controller.md that ctl_hzd.c writes out step by step (the specification:
 * tests/test_ctl_ref.c holds this one to it within a derived bound), arranged so that a tick
 * costs a few hundred instructions on a Cortex-M. ctl_law_fast runs six static inline stages
 * in order: outputs (y, dy, h, the curvature coefficient), bias (C dq + G), solve_d (x1 of
 * D x = b for B e1, B e2 and the bias), decoupling (Lg Lf h and its determinant), commands
 * (Lf^2 h, v, w) and torques (u); a stage that finds an intermediate beyond its format ends
 * the evaluation (numeric). The arrangement:
 *  - trig: sin/cos of theta1..3 once (fx_sincos3_q2_29: the core inlined, no calls);
 *    those of theta1 - theta2, theta1 - theta3 by the difference identities (one
 *    multiply-add each).
 *  - D x = b with D23 = 0 (eq 3): x1 = n(b) / det D, n(b) = ef b1 + k2 b2 - k3 b3
 *    (k2 = cf12 c12, k3 = cf13 c13), x2 = b2 / D22 + e12 x1, x3 = b3 / D33 - e13 x1
 *    (e12 = r12 c12, e13 = r13 c13). With H = [[h0, 0, 1], [h1, 1, 0]]:
 *      H D^-1 b = (g0 x1 + b3 / D33, g1 x1 + b2 / D22),  g0 = h0 - e13, g1 = h1 + e12,
 *    so Lg Lf h = H D^-1 B needs only n(B e1) = -ef - k3, n(B e2) = -k2 - k3, and
 *    H D^-1 bias only n(bias): three numerators sharing k2, k3 and one 1 / det D.
 *  - 1 / det D and 1 / det Lg Lf h: ctl_recip (normalise, one 32/32 UDIV, one Newton step).
 *  - Bezier: the preparation (ctl_prep.c) elevates the gait to degree 6 (the same polynomials), differences
 *    and scales the weights once and elevates the derivative weights to degree 6 too; each
 *    set is stored minus its middle weight w_3, so with sum_i B_i = 1 the middle basis value
 *    is not needed: a tick computes six Bernstein basis values of degree 6 (B_0..B_2,
 *    B_4..B_6: 12 products, shared by both outputs and all three sums, straight-line code),
 *    and b, h = -b' s', -b'' s'^2 are six-term dot products, each started from its set's
 *    offset (ctl_prep_t).
 *  - the phase s comes from the caller (the estimator computes it anyway); model and gain
 *    constants come negated / scaled / with the rounding half folded in (ctl_prep.c), so
 *    that most terms are one load and one multiply-accumulate; the law (HZD or CTC) is the
 *    preparation's too (its Coriolis coefficients, zero for CTC), so a tick does not branch
 *    on it.
 * Rounding: products are rounded to nearest by adding half and shifting, or at 2^32 by
 * fx_mulh.h's high-word products (ties toward +inf, documented exception to fx.h's
 * ties-away rule; ties are exact binary halves and never matter to the bounds). Every sum is
 * bounded in the comments; a model intermediate that does not fit its format ends the
 * evaluation as CTL_ENUMERIC (u = 0, every output 0); the commands saturate quietly.
 */

#include "firmware/ctl_fast_ops.h"
#include "model/fx_mulh.h"

/* sin and cos of theta1 - theta2 and theta1 - theta3 by the difference identities
 * sin(a - b) = sa cb - ca sb, cos(a - b) = ca cb + sa sb, in Q3.28: each product rounded at
 * 2^32 (fx_mulh.h: Q1.30 x Q1.30 = Q3.60 -> Q3.28; one instruction each on the M4F). Error:
 * two roundings (1/2 LSB each) plus the inputs' (FX_TRIG_MAX_ERR_LSB = 2 LSB of Q1.30 =
 * 1/2 LSB of Q3.28, weighted by |sa| + |ca| <= sqrt 2 and |sb| + |cb| <= sqrt 2): <= 2.5 LSB
 * of Q3.28 (9.3e-9). Range: |.| <= 2^28 + 3 (no wrap in the accumulation). */
typedef struct {
    int32_t s12, c12, s13, c13; /* Q3.28 */
} ctl_diff_t;
static inline void trig_diff(const ctl_trig_t *t, ctl_diff_t *d)
{
    const int32_t s1 = t->sin_q[0], c1 = t->cos_q[0], s2 = t->sin_q[1], c2 = t->cos_q[1];
    const int32_t s3 = t->sin_q[2], c3 = t->cos_q[2];
    d->s12 = fx_mlshr(fx_mulhr(s1, c2), c1, s2);
    d->c12 = fx_mlahr(fx_mulhr(c1, c2), s1, s2);
    d->s13 = fx_mlshr(fx_mulhr(s1, c3), c1, s3);
    d->c13 = fx_mlahr(fx_mulhr(c1, c3), s1, s3);
}

/* round(a b / 2^32), half up, unsigned: the high word plus the low word's top bit (UMULL and
 * one add; (p + 2^31) >> 32 = hi + carry of lo + 2^31) */
static inline uint32_t umh(uint32_t a, uint32_t b)
{
    const uint64_t p = (uint64_t)a * b;
    return (uint32_t)(p >> 32) + ((uint32_t)p >> 31);
}

/* Bernstein basis of degree 6 at s (Q1.30): B_i = C(6, i) s^i t^(6 - i), t = 1 - s, each
 * in [0, 1]; all but B_3 (B_3 = 20 u^3 is not needed: the weights are stored minus the
 * middle one, ctl_prep_t), from 12 products of s^2, t^2 and u = s t:
 *   B0 = t^4 t^2, B1 = 6 u t^4, B2 = 15 u^2 t^2, B4 = 15 u^2 s^2, B5 = 6 u s^4,
 *   B6 = s^4 s^2  (t^4 = t^2 t^2, s^4 = s^2 s^2), returned in the order B0, B1, B2, B4, B5, B6.
 * Formats: s^2, t^2, s^4, t^4 in Q1.30; u <= 1/4 and u^2 <= 1/16 leave room for finer
 * ones: u in Q0.32 (< 2^30) and u^2 with an LSB of 2^-34 (< 2^30), so B1, B5 (Q0.32 x Q1.30 = Q1.62 -> Q1.30)
 * round at 2^32 and B2, B4 (Q0.64 -> Q1.30) at 2^34. Each product is
 * rounded once (half up, 0.5 LSB of its format), the binomial factor applied after the
 * last rounding. Errors in LSB of Q1.30: s^2, t^2 0.5; s^4, t^4 1.5; u 0.125; u^2 0.094; so
 * |err B_i| <= 2.5, 6.0, 9.4, -, 9.4, 6.0, 2.5 (sum 35.8 LSB = 3.3e-8).
 * Every product rounds at 2^32 (umh) or from its high word: a product rounded at 2^(32 - k)
 * is the same value as one operand scaled by 2^k rounded at 2^32, and for 0 < s < 1 the
 * scaled operands fit uint32: S = 4 s, T = 4 t = 2^32 - S (< 2^32), 4 s^2, 4 t^2 (s^2, t^2 <=
 * 2^30 - 2), 2 u (u <= 2^30), 4 s^4, 4 t^4; round(p / 2^34) = (hi + 2) >> 2 for p = hi
 * 2^32 + lo. For 0 < s < 1 only (returned doubled, Q0.31:
 * the dot kernel's sums are then high words); the ends s = 0, s = 1 (the unit vectors) are
 * taken by the caller (outputs); s is clamped to [0, 1] (ctl_phase, fw_est). */
static inline void basis6(q1_30_t s, int32_t B[6])
{
    uint32_t s1 = (uint32_t)s;
    OPAQUE(s1); /* GCC 12 knows s > 0 here and widens S s1 as signed: umull + mla */
    const uint32_t t1 = (uint32_t)ONE30 - s1, S = s1 << 2, T = 0u - S;
    const uint32_t u = umh(S, T);                    /* Q0.32 */
    /* the products whose scaled operands are below 2^31 as signed ones (fx_mulhr: the same
     * value, round(a b / 2^32) ties up, for a, b >= 0; one SMMULR on the M4F): a x 4b = 2a x 2b */
    const int32_t s1x = (int32_t)(s1 * 2u), t1x = (int32_t)(t1 * 2u); /* < 2^31 */
    const uint32_t s2 = (uint32_t)fx_mulhr(s1x, s1x), t2 = (uint32_t)fx_mulhr(t1x, t1x); /* Q1.30 */
    const int32_t s2x = (int32_t)(s2 * 2u), t2x = (int32_t)(t2 * 2u); /* s^2, t^2 <= 2^30 - 2 */
    const uint32_t s4 = (uint32_t)fx_mulhr(s2x, s2x), t4 = (uint32_t)fx_mulhr(t2x, t2x);
    const uint32_t u2 = umh(u << 1, u << 1);         /* LSB 2^-34 (u = 2^30 at s = 1/2: unsigned) */
    const uint64_t p2 = (uint64_t)u2 * t2, p4 = (uint64_t)u2 * s2;
    /* 2 B_i (Q0.31; B_i < 1 for 0 < s < 1, so 2 B_i < 2^31): the factor 2 with the binomial */
    B[0] = (int32_t)(2u * (uint32_t)fx_mulhr((int32_t)(t4 * 2u), t2x));
    B[1] = (int32_t)(12u * (uint32_t)fx_mulhr((int32_t)u, (int32_t)t4));
    B[2] = (int32_t)(30u * (((uint32_t)(p2 >> 32) + 2u) >> 2));
    B[3] = (int32_t)(30u * (((uint32_t)(p4 >> 32) + 2u) >> 2));   /* B4 */
    B[4] = (int32_t)(12u * (uint32_t)fx_mulhr((int32_t)u, (int32_t)s4)); /* B5 */
    B[5] = (int32_t)(2u * (uint32_t)fx_mulhr((int32_t)(s4 * 2u), s2x)); /* B6 */
}

/* The six Bezier sums of a tick: the high word of acc[m] = off + sum_{i != 3} w[i] B_i for the
 * weight sets in memory order m = (w0 k0, w0 k1, w1 k0, w1 k1, w2 k0, w2 k1), with the weights
 * and the basis both doubled (w = 2 (alpha_i - c), B = 2 B_i) and off = c 2^32 + 2^31 (the
 * set's offset c = alpha_3 and the rounding half: ctl_prep.c), so hi(acc) = c +
 * round(sum_i (alpha_i - c) B_i / 2^30), half up: the same value as (c 2^30 + 2^29 +
 * sum (alpha_i - c) B_i) >> 30. R = max |alpha_i - c| < 2^30 and |c| + R <= 2^31 - 2^10
 * (ctl_prep.c), sum B_i <= 2^30 + 2^7: |acc| <= |c| 2^32 + 4 R (2^30 + 2^7) + 2^31 < 2^63. */
#define DOT_OFF_BYTES 144 /* offsetof(ctl_prep_t, off_hw), w0_rad at 0: asserted below */
_Static_assert(offsetof(ctl_prep_t, w0_rad) == 0 && offsetof(ctl_prep_t, off_hw) == DOT_OFF_BYTES, "dot kernel layout");
_Static_assert(offsetof(ctl_prep_t, w1_rad_s) - offsetof(ctl_prep_t, w0_rad) == 48 &&
                   offsetof(ctl_prep_t, w2_rad_s2) - offsetof(ctl_prep_t, w0_rad) == 96,
               "dot kernel layout");
#if defined(__GNUC__) && defined(__thumb2__)
/* Thumb-2 (M3, M4F): the six basis values stay in r2-r7, the weights come four and two at a
 * time (LDM), each accumulator starts from its offset (LDRD at a fixed distance from the
 * advancing weight pointer) and leaves as its high word: 10 instructions a set. GCC keeps the
 * basis in stack slots and reloads it per set. The same sums as the C below, which the host
 * and the RV32 image run: the PIL holds the M3 and M4F images (this kernel) and the RV32 image
 * (the C) to the host bit for bit. */
void ctl_dots6(const ctl_prep_t *p, const int32_t basis[6], int32_t sum30[6]);
#define DOT_SET(off)                                                                             \
    "ldrd r12, lr, [r0, #" #off "]\n\t"                                                           \
    "ldmia r0!, {r8, r9, r10, r11}\n\t"                                                          \
    "smlal r12, lr, r8, r2\n\tsmlal r12, lr, r9, r3\n\tsmlal r12, lr, r10, r4\n\t"               \
    "smlal r12, lr, r11, r5\n\t"                                                                  \
    "ldmia r0!, {r8, r9}\n\t"                                                                    \
    "smlal r12, lr, r8, r6\n\tsmlal r12, lr, r9, r7\n\t"                                         \
    "str lr, [r1], #4\n\t"
/* r0 = p (w0_rad at 0): at set m, r0 = p + 24 m and its offset off_hw[m % 2][m / 2] lies
 * 144 + 8 (3 (m % 2) + m / 2) - 24 m bytes on */
__asm__(".section .text.ctl_dots6,\"ax\",%progbits\n\t"
        ".syntax unified\n\t.thumb\n\t.align 2\n\t"
        ".global ctl_dots6\n\t.type ctl_dots6, %function\n\t.thumb_func\n"
        "ctl_dots6:\n\t"
        "push {r4-r11, lr}\n\t"
        "mov r12, r2\n\t"
        "ldmia r1, {r2-r7}\n\t"
        "mov r1, r12\n\t"
        DOT_SET(144) DOT_SET(144) DOT_SET(104) DOT_SET(104) DOT_SET(64) DOT_SET(64)
        "pop {r4-r11, pc}\n\t"
        ".size ctl_dots6, .-ctl_dots6\n\t"
        ".text");
#else
/* elsewhere (host, RV32) the same six sums in C, in the kernel's order m = 2 j + k (weight set
 * j = 0: w0, 1: w1, 2: w2 of output k), each the high word of its accumulation; written out
 * (GCC -O2 keeps a loop otherwise) */
#define CTL_DOT6(w, off)                                                                                     \
    ((off) + mul((w)[0], basis[0]) + mul((w)[1], basis[1]) + mul((w)[2], basis[2]) + mul((w)[3], basis[3]) + \
     mul((w)[4], basis[4]) + mul((w)[5], basis[5]))
static inline int64_t ctl_dot(const ctl_prep_t *p, const int32_t basis[6], int k, int j)
{
    const int32_t *w = (j == 0) ? p->w0_rad[k] : (j == 1) ? p->w1_rad_s[k] : p->w2_rad_s2[k];
    return CTL_DOT6(w, p->off_hw[k][j]);
}
static inline void ctl_dots6(const ctl_prep_t *p, const int32_t basis[6], int32_t sum30[6])
{
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 2; k++) sum30[2 * j + k] = (int32_t)(ctl_dot(p, basis, k, j) >> 32);
}
#endif

/* The law's range tests (not the commands', which saturate quietly): a model intermediate
 * that does not fit its format ends the evaluation as CTL_ENUMERIC (u = 0, every output 0:
 * ctl_law_fast's "numeric" exit), so a failed test needs no saturated value, only a branch
 * to that exit. */

/* x fits int32: its high word is its low word's sign */
static inline bool fits(int64_t x) { return (int32_t)(x >> 32) == ((int32_t)(uint32_t)(uint64_t)x >> 31); }

/* the low word of x (x known to fit int32) and the high word (floor(x / 2^32): always fits) */
static inline int32_t lo32(int64_t x) { return (int32_t)(uint32_t)(uint64_t)x; }
static inline int32_t hi32(int64_t x) { return (int32_t)(x >> 32); }
#define HALF32 ((int64_t)1 << 31) /* the rounding half of a high word */

/* a - b (*r) in int32; false when it does not fit (one SUBS and the overflow flag) */
static inline bool sub_ok(int32_t a, int32_t b, int32_t *r) { return !__builtin_sub_overflow(a, b, r); }
static inline bool add_ok(int32_t a, int32_t b, int32_t *r) { return !__builtin_add_overflow(a, b, r); }

/* a - b saturated to int32, *clipped set on overflow (the commands); on overflow the true
 * difference has a's sign */
static inline int32_t sub_sat(int32_t a, int32_t b, int *clipped)
{
    int32_t r;
    if (__builtin_expect(__builtin_sub_overflow(a, b, &r), 0)) {
        *clipped = 1;
        return a < 0 ? INT32_MIN : INT32_MAX;
    }
    return r;
}

/* 2 x (Q5.26 -> Q4.27) into *r; false when |x| >= 16 (does not fit) */
static inline bool x2_ok(int32_t x, int32_t *r)
{
    *r = (int32_t)((uint32_t)x * 2u);
    return x <= (INT32_MAX >> 1) && x >= (INT32_MIN >> 1);
}

/* The six sums at the ends of the step (s = 0: B = e0, s = 1: B = e6; 2 B_i = 2^31 does not
 * fit the kernel's operands): c + (alpha_i - c), i.e. hi(off) + w_i / 2 (w_i is even; stored
 * first and last), the values the sums take there. */
static void __attribute__((noinline)) ends(const ctl_prep_t *p, q1_30_t s, int32_t sum30[6])
{
    const int i = s <= 0 ? 0 : GAIT_MAX_DEGREE - 1;
    for (int k = 0; k < 2; k++) {
        sum30[k] = hi32(p->off_hw[k][0]) + p->w0_rad[k][i] / 2;
        sum30[2 + k] = hi32(p->off_hw[k][1]) + p->w1_rad_s[k][i] / 2;
        sum30[4 + k] = hi32(p->off_hw[k][2]) + p->w2_rad_s2[k][i] / 2;
    }
}

/* ---- the stages of a tick, in order (each static inline: one function on the target) ---- */

/* Stage 1, the outputs: y, dy, h and c = -b'' s'^2 (Q9.22, the curvature coefficient: Lf^2
 * h's term c dtheta1^2) of both outputs at the phase s (the estimator's, fw_est: the same
 * value as ctl_phase). b, h = -b' s' and -b'' s'^2 are all three dot products with the
 * degree-6 basis (ctl_prep.c elevated the derivative weights to degree 6). False: y does
 * not fit Q2.29 (a numeric fault). */
static inline bool outputs(const ctl_prep_t *p, q1_30_t s, const q2_29_t q[3], const q5_26_t dq[3], ctl_out_t *out,
                           int32_t c[2])
{
    out->s = s;
    int32_t basis[6], sum30[6]; /* sum30[2 j + k]: set j (b, h, c) of output k */
    if (__builtin_expect(s > 0 && s < ONE30, 1)) {
        basis6(s, basis);
        ctl_dots6(p, basis, sum30);
    } else {
        ends(p, s, sum30);
    }
    /* dy feeds only the commands v and Lf^2 h: it saturates quietly like those (a stale
     * rate at an impact sends it past Q5.26); y is a model intermediate (numeric fault). */
    int quiet = 0;
#pragma GCC unroll 2 /* straight-line (GCC and clang): no loop counter, every offset a constant */
    for (int k = 0; k < 2; k++) {
        const int qa = (k == 0) ? 2 : 1; /* theta3 (torso), theta2 (swing) */
        const int32_t bk = sum30[k], hk = sum30[2 + k];
        c[k] = sum30[4 + k];
        if (__builtin_expect(!sub_ok(q[qa], bk, &out->y_rad[k]), 0)) return false;
        out->h1_rad[k] = hk;
        /* dy = h dtheta1 + dq_a: Q5.26 x Q5.26 = Q11.52 rounded to Q5.26 (|.| < 2^37), + dq_a;
         * the same value as rounding (h dtheta1 + dq_a 2^26) / 2^26 (an exact multiple of
         * 2^26 adds after the rounding), without the second product */
        out->dy_rad_s[k] = sat(mr(hk, dq[0], 26u) + dq[qa], &quiet);
    }
    return true;
}

/* Stage 2, the bias: C dq (eq 4) + G (eq 5), Q9.22 N m, summed in int64 and the row
 * saturated once; C dq from the preparation's coefficients (ctl_prep_t cdq12, cdq13: 0 for
 * CTC, so C dq = 0 exactly and the bias is G). G = (-g1c s1, g2c s2, -g3c s3): Q9.22 x Q1.30 = Q11.52 rounded at
 * 2^32 to Q11.20 (fx_mulhr; |.| < 2^29), then x 4 (exact) into Q9.22: 1/2 LSB of Q11.20 =
 * 4.8e-7 N m per entry (negated constants from ctl_prep.c). False: an entry or a row beyond
 * +-512 N m (a numeric fault). */
static inline bool bias(const ctl_prep_t *p, const ctl_trig_t *t, const ctl_diff_t *td, const q5_26_t dq[3],
                        int32_t b[3])
{
    const model_fx_params_t *m = &p->model;
    /* x 4 in 32 bits: |g c| <= 2^31 - 4 (ctl_prep.c, CTL_G_MAX) keeps |round(g s / 2^32)| x 4
     * inside int32 */
    int32_t b1 = (int32_t)((uint32_t)fx_mulhr(p->ng1c, t->sin_q[0]) * 4u);
    int32_t b2 = (int32_t)((uint32_t)fx_mulhr(m->g2c, t->sin_q[1]) * 4u);
    int32_t b3 = (int32_t)((uint32_t)fx_mulhr(p->ng3c, t->sin_q[2]) * 4u);
    /* C dq = (-k12 dq2^2 + k13 dq3^2, k12 dq1^2, -k13 dq1^2), k = cdq sin (cdq = d12c, d13c:
     * eq 4).
     * dq_i^2: Q5.26 x Q5.26 = Q11.52 -> Q11.20 from the high word (|dq| < 32 rad/s, so
     * dq^2 < 1024 < 2^11: never saturates; rounding 2^-21 (rad/s)^2).
     * k: Q6.25 x Q1.30 (the Q3.28 sine x 4, exact) = Q8.55 -> Q8.23 (|k| < 2^29.1). */
    const int32_t w1 = fx_mulhr(dq[0], dq[0]), w2 = fx_mulhr(dq[1], dq[1]), w3 = fx_mulhr(dq[2], dq[2]);
    const int32_t k12 = fx_mulhr(p->cdq12, td->s12 * 4), k13 = fx_mulhr(p->cdq13, td->s13 * 4);
    /* k dq^2: Q8.23 x Q11.20 = Q20.43 (< 2^59.1) -> Q9.22; each C dq entry and each row
     * must fit (beyond +-512 N m: a numeric fault) */
    const int64_t c1 = rs(mac(mul(k13, w3), -k12, w2), 21u); /* |k12| < 2^30: -k12 fits */
    const int64_t c2 = mr(k12, w1, 21u), c3 = mr(k13, w1, 21u);
    if (__builtin_expect(!(fits(c1) && fits(c2) && fits(c3)), 0)) return false;
    if (__builtin_expect(!add_ok(b1, lo32(c1), &b1), 0)) return false;
    if (__builtin_expect(!add_ok(b2, lo32(c2), &b2), 0)) return false;
    if (__builtin_expect(!sub_ok(b3, lo32(c3), &b3), 0)) return false;
    b[0] = b1;
    b[1] = b2;
    b[2] = b3;
    return true;
}

/* x = n R 2^-sh rounded (half up) (n int32, R from ctl_recip, possibly negated: |R| < 2^31,
 * so |n R| < 2^62), for sh >= 32 (1/det D and 1/det Lg Lf h near the gait) from one rounded
 * high-word product (fx_mulhr: one SMMULR on the M4F): x = round(n R' / 2^32) with R' = R >>
 * (sh - 32) (floor: R' 2^(sh - 32) lies within 2^(sh - 32) below R, so x errs by less than
 * |n| 2^-32 < 1/2 LSB more than the exact rounding; |x| < 2^30 fits). recip_k returns
 * sh - 32 as an unsigned: below 32 exactly when sh >= 32 (sh <= 37 here). */
static inline unsigned recip_k(unsigned sh) { return sh - 32u; }
static inline int32_t recip_at32(int32_t r, unsigned k) { return r >> k; }

/* The same for sh < 32 (a det far from the gait's): the rounded 64-bit value; false when it
 * does not fit int32. */
static bool __attribute__((noinline)) scale_recip_wide(int32_t n, int32_t r, unsigned sh, int32_t *x)
{
    const int64_t v = rs(mul(n, r), sh);
    *x = lo32(v);
    return fits(v);
}

/* What the law needs of D^-1 (eq 3, D23 = 0): the first components x1 of D^-1 B e1, D^-1 B e2
 * (m1, m2: Q2.29) and of D^-1 bias (mb: Q8.23); the other rows follow from x1 (decoupling). */
typedef struct {
    int32_t m1, m2, mb;
} ctl_dinv_t;

/* Stage 3, D x = b (eq 3) for b = B e1, B e2 and the bias at once: x1 = n(b) / det D with
 * n(b) = ef b1 + k2 b2 - k3 b3 (k2 = cf12 c12, k3 = cf13 c13): n(B e1) = -ef - k3, n(B e2) =
 * -k2 - k3, and n(bias); one 1 / det D (ctl_recip). False: det D <= 0 or a value beyond its
 * format (a numeric fault). */
static inline bool solve_d(const ctl_prep_t *p, const ctl_diff_t *td, const int32_t be[3], ctl_dinv_t *d)
{
    const model_fx_params_t *mp = &p->model;
    /* det D = p0 - p12 c12^2 - p13 c13^2 (eq 3), Q11.20: c^2 from the Q3.28 cosines x 4 (Q1.30,
     * exact; |.| <= 2^30 + 12): Q3.60 -> Q3.28 (fx_mulhr, 1/2 LSB); -p (Q7.24) x c^2 (Q3.28) =
     * Q11.52 -> Q11.20, accumulated on p0 in Q11.20 (ctl_prep.c; each term < 2^27: no wrap).
     * For any q det lies in [p0 - p12 - p13, p0] (default model: [50.8, 97.7]). */
    const int32_t c12x = td->c12 * 4, c13x = td->c13 * 4; /* Q1.30 */
    const int32_t c12sq = fx_mulhr(c12x, c12x), c13sq = fx_mulhr(c13x, c13x);
    const int32_t det = fx_mlahr(fx_mlahr(p->p0_q20, p->np12, c12sq), p->np13, c13sq); /* Q11.20 */
    if (__builtin_expect(det <= 0, 0)) return false;
    unsigned ed = 0;
    const int32_t rd = ctl_recip((uint32_t)det, &ed); /* 1/det_raw = rd 2^-ed */
    /* cofactor terms, Q6.25: Q4.27 constant x Q1.30 cosine = Q6.57 -> Q6.25 (|.| < 2^29: the
     * constants are < 16, model_fx.h), nk3 = -k3 */
    const int32_t k2 = fx_mulhr(mp->cf12, c12x), nk3 = fx_mulhr(p->ncf13, c13x);
    /* -ef - k3, -k2 - k3 (Q6.25; |ef|, |cf| < 8 so |.| < 2^29: no overflow) */
    const int32_t n1 = p->nef_q25 + nk3, n2 = nk3 - k2;
    /* n(bias) = ef b1 + k2 b2 - k3 b3: Q6.25 x Q9.22 = Q16.47 (< 2^61) -> Q12.19 */
    const int64_t nb47 = rs(mac(mac(mul(p->ef_q25, be[0]), k2, be[1]), nk3, be[2]), 28u);
    if (__builtin_expect(!fits(nb47), 0)) return false;
    /* x1 = n / det: n R 2^-ed 2^20 (det Q11.20): Q6.25 n -> Q2.29 and Q12.19 nb -> Q8.23 both
     * need >> (ed - 24): >= 32 for det D >= 32 (default model: 32 or 33) */
    int32_t m1, m2, mb; /* locals (not d's fields): only the slow path takes their addresses */
    const unsigned kd = recip_k(ed - 24u);
    if (__builtin_expect(kd < 32u, 1)) {
        const int32_t rk = recip_at32(rd, kd);
        m1 = fx_mulhr(n1, rk);
        m2 = fx_mulhr(n2, rk);
        mb = fx_mulhr(lo32(nb47), rk);
    } else if (!(scale_recip_wide(n1, rd, ed - 24u, &m1) && scale_recip_wide(n2, rd, ed - 24u, &m2) &&
                 scale_recip_wide(lo32(nb47), rd, ed - 24u, &mb))) {
        return false;
    }
    d->m1 = m1;
    d->m2 = m2;
    d->mb = mb;
    return true;
}

/* Stage 4, the decoupling matrix Lg Lf h = H D^-1 B (Q7.24, into out with its determinant,
 * Q5.26). The rows of D x = b below x1 are x2 = b2 / D22 + e12 x1, x3 = b3 / D33 - e13 x1
 * (eq 3: e12 = r12 c12, e13 = r13 c13), so with H = [[h0, 0, 1], [h1, 1, 0]]
 *   H D^-1 b = (g0 x1 + b3 / D33, g1 x1 + b2 / D22),  g0 = h0 - e13, g1 = h1 + e12,
 * g in Q5.26 (e (Q6.25) x 2 exactly), returned in g. False: |g| >= 16 or the determinant
 * beyond Q5.26 (a numeric fault; near the gait |g| < 5). */
static inline bool decoupling(const ctl_prep_t *p, const ctl_diff_t *td, const ctl_dinv_t *d, ctl_out_t *out,
                              int32_t g[2])
{
    /* e12 = r12 c12, e13 = r13 c13: Q4.27 x Q1.30 = Q6.57 -> Q6.25 (|.| < 2^29) */
    const int32_t e12 = fx_mulhr(p->model.r12, td->c12 * 4), e13 = fx_mulhr(p->model.r13, td->c13 * 4);
    /* g = h -+ 2 e taken modulo 2^32: it lies in [-2^30, 2^30) (|g| < 16, x2_ok) exactly when
     * the true sum does, because the true sum stays inside (-3 2^30, 3 2^30), where wrapping
     * moves any value outside that range to another one outside it: |2 e| <= 2^30 + 12 and |h|
     * <= |c| + R + 2^7 + 1 < 2^31 - 2^9 (a Bezier sum: ctl_prep_t's margins, ctl_dots6) */
    const int32_t g0 = (int32_t)((uint32_t)out->h1_rad[0] - (uint32_t)e13 * 2u);
    const int32_t g1 = (int32_t)((uint32_t)out->h1_rad[1] + (uint32_t)e12 * 2u);
    int32_t g0x, g1x;
    if (__builtin_expect(!(x2_ok(g0, &g0x) && x2_ok(g1, &g1x)), 0)) return false;
    /* Q4.27 x Q2.29 = Q7.56, its high word; the constants 1/D33 and -1/D22 (Q4.27) enter at
     * Q7.56 with the rounding half (a00_q56, a11_q56; |.| < 2^61, and |g m| < 2^62: the sum
     * fits int64). One rounding per entry; every entry fits. */
    const int32_t a00 = hi32(mac(p->a00_q56, g0x, d->m1)), a01 = hi32(mac(p->a00_q56, g0x, d->m2));
    const int32_t a10 = hi32(mac(HALF32, g1x, d->m1)), a11 = hi32(mac(p->a11_q56, g1x, d->m2));
    out->lglfh[0][0] = a00;
    out->lglfh[0][1] = a01;
    out->lglfh[1][0] = a10;
    out->lglfh[1][1] = a11;
    /* det: Q15.48 products -> Q5.26. A difference of two int32 x int32 products never
     * overflows int64: a b <= 2^62 and c d >= -2^62 + 2^31, so |a b - c d| <= 2^63 - 2^31 */
    const int64_t d26 = rs(mul(a00, a11) - mul(a01, a10), 22u);
    if (__builtin_expect(!fits(d26), 0)) return false;
    out->det_lglfh = lo32(d26);
    g[0] = g0;
    g[1] = g1;
    return true;
}

/* Output k's Lf^2 h = c dtheta1^2 - H_k D^-1 bias, Q8.23, saturating quietly (*clipped),
 * H_k D^-1 bias = g x1 + b_a / D_aa. For |dtheta1| < 4 rad/s (sq27 = round(dtheta1^2 2^27),
 * < 2^29; walking: < 3 rad/s) in one accumulation rounded once: c (Q9.22) x sq27 = Q14.49
 * (< 2^60), -g (Q5.26, |g| < 16) x x1 (Q8.23) = Q14.49 (< 2^61), -inv_d (Q4.27) x b_a (Q9.22)
 * = Q14.49 (< 2^62): |sum| < 2^63. Beyond, c dtheta1^2 is formed first (Q8.23, dq0sq =
 * round(dtheta1^2 2^23), saturating) and then the rest subtracted. */
static inline q8_23_t lf2h_fast(int32_t c, int32_t sq27, q5_26_t g, q8_23_t x1, int32_t ninv_d, q9_22_t b_a,
                                int *clipped)
{
    return sat(rs(mac(mac(mul(c, sq27), -g, x1), ninv_d, b_a), 26u), clipped);
}
static q8_23_t lf2h_wide(int32_t c, int32_t dq0, q5_26_t g, q8_23_t x1, q4_27_t inv_d, q9_22_t b_a, int *clipped)
{
    const int32_t dq0sq = sat(mr(dq0, dq0, 29u), clipped); /* Q8.23 */
    const int32_t curv = sat(mr(c, dq0sq, 22u), clipped); /* Q9.22 x Q8.23 = Q18.45 -> Q8.23 */
    return sat((int64_t)curv - rs(mac(mul(g, x1), inv_d, b_a), 26u), clipped);
}

/* Output k's v = -Kp y - Kd dy and w = v - Lf^2 h (returned), Q8.23, saturating quietly:
 * Q16.15 x Q2.29 = Q19.44; 8 Kd (Q16.15) x Q5.26 = Q19.44; < 2^61 each; -Kp and -8 Kd from
 * ctl_prep.c. */
static inline q8_23_t command(const ctl_prep_t *p, ctl_out_t *out, int k, q8_23_t lf2h, int *clipped)
{
    out->lf2h_rad_s2[k] = lf2h;
    const int64_t v44 = mac(mul(p->nkp, out->y_rad[k]), p->nkd8, out->dy_rad_s[k]);
    out->v_rad_s2[k] = sat(rs(v44, 21u), clipped);
    return sub_sat(out->v_rad_s2[k], lf2h, clipped);
}

/* Stage 5, the commands: Lf^2 h, v and w = v - Lf^2 h of both outputs (into out, w returned).
 * They are commands, not model intermediates: they saturate quietly (the torque limit then
 * clips u); a single stale sample at an impact drives them past Q8.23 and must not be a
 * numeric fault. */
static inline void commands(const ctl_prep_t *p, const int32_t c[2], const int32_t g[2], const ctl_dinv_t *d,
                            const int32_t be[3], int32_t dq0, ctl_out_t *out, q8_23_t w[2])
{
    int clipped = 0;
    q8_23_t l0, l1;
    if (__builtin_expect((uint32_t)dq0 + (1u << 28) < (1u << 29), 1)) { /* |dtheta1| < 4 rad/s */
        const int32_t sq27 = lo32(rs(mul(dq0, dq0), 25u));
        l0 = lf2h_fast(c[0], sq27, g[0], d->mb, p->ninv_d33, be[2], &clipped);
        l1 = lf2h_fast(c[1], sq27, g[1], d->mb, p->ninv_d22, be[1], &clipped);
    } else {
        l0 = lf2h_wide(c[0], dq0, g[0], d->mb, p->model.inv_d33, be[2], &clipped);
        l1 = lf2h_wide(c[1], dq0, g[1], d->mb, p->model.inv_d22, be[1], &clipped);
    }
    w[0] = command(p, out, 0, l0, &clipped);
    w[1] = command(p, out, 1, l1, &clipped);
}

/* u = n / det (Q9.22) for a Cramer numerator n (Q16.47, int64) too large for the Q6.25 path
 * (|n| >= 2^53 - 2^21, so its high word h has |h| >= 2^21 - 1), with 1 / det = r 2^-ea (det
 * Q5.26, r signed): u = 2 n r 2^-ea. n is normalised from its high word: z = clz(|h|) - 1 in
 * [0, 10] (for h < 0 the leading ones, clz(~h)), nh = floor(n 2^z / 2^32) in +-[2^30, 2^31)
 * (relative error < 2^-30), q = round(nh r / 2^32) (one SMMULR; |q| in [2^28, 2^30), relative
 * error <= 2^-29), and u = q 2^k with k = 65 - z - ea: shifted left when k > 0 (saturated to
 * int32 with the sign of n / det when it does not fit), rounded right when k < 0 (half up).
 * Relative error about 1e-8 (r's 7e-9 and the two roundings): at most 5e-6 N m below the
 * 512 N m the format holds. About 20 instructions, where the exact 64-bit division
 * (ctl_div_round_sat with __udivmoddi4) takes about 84 a call on the M4F. */
static int32_t __attribute__((noinline)) div_wide(int64_t n, int32_t r, unsigned ea)
{
    const int32_t h = hi32(n);
    const uint32_t ah = (uint32_t)(h ^ (h >> 31)); /* |h| (h >= 0) or |h| - 1: >= 2^21 - 2 */
    const unsigned z = (unsigned)__builtin_clz(ah) - 1u; /* [0, 10] */
    const int32_t nh = hi32((int64_t)((uint64_t)n << z)); /* the sign bit kept: |n 2^z| < 2^63 */
    const int32_t q = fx_mulhr(nh, r);
    const int k = 65 - (int)z - (int)ea; /* [-6, 34] */
    if (k <= 0) {
        const unsigned sh = (unsigned)-k;
        return sh == 0u ? q : (q + (1 << (sh - 1u))) >> sh; /* |q| < 2^30: no overflow */
    }
    const int32_t sat_v = q < 0 ? INT32_MIN : INT32_MAX;
    if (k >= 31) return sat_v; /* |q| >= 2^28 */
    const int32_t lim = INT32_MAX >> k; /* q 2^k fits int32 exactly when -lim - 1 <= q <= lim */
    if (q > lim || q < -lim - 1) return sat_v;
    return (int32_t)((uint32_t)q << k);
}

/* Stage 6, the torques: u = (Lg Lf h)^-1 w by Cramer's rule with one reciprocal of det Lg Lf
 * h (ctl_recip). CTL_ESINGULAR (u = 0) when |det| < CTL_DET_MIN. */
static inline ctl_err_t torques(ctl_out_t *out, const q8_23_t w[2])
{
    const int32_t a00 = out->lglfh[0][0], a01 = out->lglfh[0][1], a10 = out->lglfh[1][0], a11 = out->lglfh[1][1];
    const int32_t da = out->det_lglfh;
    if (da > -CTL_DET_MIN_Q5_26 && da < CTL_DET_MIN_Q5_26) {
        out->u_nm[0] = 0;
        out->u_nm[1] = 0;
        return CTL_ESINGULAR;
    }
    /* numerators Q7.24 x Q8.23 = Q16.47 (a difference of two int32 products: no overflow, see
     * decoupling) -> Q6.25 */
    const int64_t n0 = mul(a11, w[0]) - mul(a01, w[1]);
    const int64_t nn1 = mul(a00, w[1]) - mul(a10, w[0]);
    const int64_t u0n = rs(n0, 22u), u1n = rs(nn1, 22u);
    unsigned ea = 0;
    const int32_t ra = ctl_recip((uint32_t)(da < 0 ? -da : da), &ea);
    const int32_t rs_a = da < 0 ? -ra : ra; /* 1 / det = rs_a 2^-ea; |rs_a| < 2^31 */
    if (__builtin_expect(!(fits(u0n) && fits(u1n)), 0)) {
        /* |numerator| >= 64 (|u| >= 64 / |det|: near the gait, |det| <= 0.66, beyond 97 N m,
         * past the default torque limit): the numerators normalised (div_wide) */
        out->u_nm[0] = div_wide(n0, rs_a, ea);
        out->u_nm[1] = div_wide(nn1, rs_a, ea);
        return CTL_OK;
    }
    /* u = n / det: Q6.25 n R 2^-ea 2^26 -> Q9.22: >> (ea - 23) (>= 32 for |det| >= 0.25: the
     * gaits' range, one product each); below, a |u| >= 512 N m saturates (the sign of
     * n / det) and is clipped by ctl_saturate like any other */
    const int32_t n0q = lo32(u0n), n1q = lo32(u1n);
    int32_t u0, u1;
    const unsigned ka = recip_k(ea - 23u);
    if (__builtin_expect(ka < 32u, 1)) {
        const int32_t rk = recip_at32(rs_a, ka);
        u0 = fx_mulhr(n0q, rk);
        u1 = fx_mulhr(n1q, rk);
    } else {
        if (!scale_recip_wide(n0q, rs_a, ea - 23u, &u0)) u0 = ((n0q < 0) != (rs_a < 0)) ? INT32_MIN : INT32_MAX;
        if (!scale_recip_wide(n1q, rs_a, ea - 23u, &u1)) u1 = ((n1q < 0) != (rs_a < 0)) ? INT32_MIN : INT32_MAX;
    }
    out->u_nm[0] = u0;
    out->u_nm[1] = u1;
    return CTL_OK;
}

/* A numeric fault: every output 0 (s kept), so nothing of a failed evaluation reaches the
 * telemetry. Out of line: the hot path only branches to it. */
static ctl_err_t __attribute__((noinline, cold)) numeric(ctl_out_t *out, q1_30_t s)
{
    static const ctl_out_t zero = {0};
    *out = zero;
    out->s = s;
    return CTL_ENUMERIC;
}

/* built for the MCUs with -frename-registers (Thumb-2: + -O3; RV32: + -fschedule-insns
 * -fsched-pressure), linker/mcu.mk: the same arithmetic with fewer register moves */
ctl_err_t ctl_law_fast(const ctl_prep_t *p, const ctl_state_t *x, const ctl_trig_t *t, ctl_out_t *out)
{
    const q5_26_t *dq = x->dq_rad_s;
    const q1_30_t s = x->s;
    int32_t c[2], be[3], g[2];
    ctl_diff_t td;
    ctl_dinv_t d;
    q8_23_t w[2];
    if (__builtin_expect(p->bad, 0) || __builtin_expect(!outputs(p, s, x->q_rad, dq, out, c), 0))
        return numeric(out, s);
    trig_diff(t, &td);
    if (__builtin_expect(!bias(p, t, &td, dq, be), 0)) return numeric(out, s);
    if (__builtin_expect(!solve_d(p, &td, be, &d), 0)) return numeric(out, s);
    if (__builtin_expect(!decoupling(p, &td, &d, out, g), 0)) return numeric(out, s);
    commands(p, c, g, &d, be, dq[0], out, w);
    return torques(out, w);
}

/* The stateless forms (tests, host tools): the preparation, the trig and the phase per call. */
static ctl_err_t law_once(const ctl_prep_t *prep, const gait_fx_t *gait, const q2_29_t q_rad[3],
                          const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    ctl_trig_t t;
    ctl_trig(q_rad, &t);
    const ctl_state_t x = ctl_state(q_rad, dq_rad_s, ctl_phase(gait, q_rad[0]));
    return ctl_law_fast(prep, &x, &t, out);
}

ctl_err_t ctl_hzd(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    ctl_prep_t prep;
    ctl_prepare_hzd(gait, model, gains, &prep);
    return law_once(&prep, gait, q_rad, dq_rad_s, out);
}

ctl_err_t ctl_ctc(const gait_fx_t *gait, const model_fx_params_t *model, const ctl_gains_t *gains,
                  const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], ctl_out_t *out)
{
    ctl_prep_t prep;
    ctl_prepare_ctc(gait, model, gains, &prep);
    return law_once(&prep, gait, q_rad, dq_rad_s, out);
}
