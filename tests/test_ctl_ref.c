/* test_ctl_ref.c - the fast law (ctl_law_fast, what fw_step runs) against the readable law (ctl_hzd_ref / ctl_ctc_ref) within a derived bound: random states of the walking envelope, the slow paths, whole simulated walks */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/ctl.h"
#include "model/fx_ops.h"
#include "firmware/gaits.h"
#include "model/model.h"
#include "model/model_fx.h"
#include "host_sim/ref_ctl.h"
#include "host_sim/sim_init.h"
#include "host_sim/sim_walk.h"
#include "tests/testutil.h"
#include "tests/ctl_states.h"

/*
 * The bound. Both laws evaluate the formulas of docs/controller.md (ctl_hzd.c) with the same
 * fixed-point inputs q, dq, s and the same constants (the gait, MODEL_FX_PARAMS, the gains,
 * the sines of theta1..3 from fx_sincos_q2_29). Let "exact" be those formulas in real
 * arithmetic on exactly these inputs and constants (cos and sin of theta1 - theta2, theta1 -
 * theta3 exact). Then |fast - readable| <= E_fast + E_ref, each E the law's own error against
 * exact, propagated to first order (the neglected products of two errors are below 1e-12 of
 * the terms) from the rounding budget of each step as its source states it:
 *
 *   step                        fast law (ctl_fast.c)                readable law (ctl_hzd.c)
 *   b, b' s', b'' s'^2 (Bezier) R_j E6 + weight roundings            de Casteljau: M/2 LSB29 (b),
 *                               (test_ctl_bezier: E6 = 35.8 2^-30,    M^2/2 LSB28 + 1/2 LSB26 (b'),
 *                               R_j = max |w - c| of the set)        M (M-1)^2/2 LSB26 + 1/2 LSB23
 *   cos, sin of t1 - t2, t1 - t3 2.5 LSB28 (difference identities)   FX_TRIG_MAX_ERR_LSB LSB30
 *   G entries                   1/2 LSB20                            1/2 LSB22
 *   C dq entries                dq^2 at 1/2 LSB20, k at 1/2 LSB23    k at 1/2 LSB25, k dq at 1/2 LSB23,
 *                               + |k| sin error, 1/2 LSB22           + final 1/2 LSB22
 *   det D                       1.5 LSB20 + (p12 + p13) 1/2 LSB28    1/2 LSB24 + (p12 + p13) 1/2 LSB30
 *   x1 of D x = b               1/det rel. 7e-9; numerators          coefficients 1/2 LSB27 x |b|;
 *                               1/2 LSB25 x |b| (+ 1/2 LSB19);       quotient 1/2 LSB of x
 *                               quotient 1 LSB of x
 *   x2, x3 / g = h -+ e         e at 1/2 LSB25 + r |cos error|       k at 1/2 LSB27, 1/2 LSB of x
 *   Lg Lf h, H D^-1 bias        1/2 LSB24, one final 1/2 LSB23       1/2 LSB24; 2^-47, final 1/2 LSB23
 *   v, dy                       1/2 LSB23, 1/2 LSB26                 1 LSB23, 1/2 LSB26
 *   u = (Lg Lf h)^-1 w          1/det rel. 1e-8, Cramer 1/2 LSB25,   Cramer 2^-46, det 1/2 LSB26,
 *                               det 1/2 LSB26, 1 LSB22               1/2 LSB22
 *
 * For u: with its own A = Lg Lf h (error dA) and w = v - Lf^2 h (error dw), A (A^-1 w - u) =
 * dw - dA u exactly, so |u_law - u| <= ||A^-1||inf (|dw| + ||dA||inf |u|) + the law's own
 * rounding of the quotient. Magnitudes (|x|, |h|, |u|, ...) are the readable law's values or
 * the closed form in double (their errors enter only at second order).
 * All values are asserted in their own units; the figures printed are in LSB of each format.
 */

static const ctl_gains_t GAINS = {FX_Q16_15(100.0), FX_Q16_15(20.0)};
#define LSB(f) ldexp(1.0, -(f))
#define E6 (35.8 * LSB(30)) /* the fast law's basis error sum (ctl_fast.c basis6, test_ctl_bezier) */
#define DC_FAST (2.5 * LSB(28))                  /* trig_diff */
#define DC_REF (FX_TRIG_MAX_ERR_LSB * LSB(30))    /* fx_sincos_diff_q2_29 */

/* the model constants as reals */
typedef struct {
    double ef, cf12, cf13, r12, r13, i22, i33, p0, p12, p13, d12c, d13c, g1c, g2c, g3c;
} kc_t;

static kc_t kc_of(const model_fx_params_t *m)
{
    kc_t k;
    k.ef = ldexp(m->ef, -27), k.cf12 = ldexp(m->cf12, -27), k.cf13 = ldexp(m->cf13, -27);
    k.r12 = ldexp(m->r12, -27), k.r13 = ldexp(m->r13, -27);
    k.i22 = ldexp(m->inv_d22, -27), k.i33 = ldexp(m->inv_d33, -27);
    k.p0 = ldexp(m->p0, -24), k.p12 = ldexp(m->p12, -24), k.p13 = ldexp(m->p13, -24);
    k.d12c = ldexp(m->d12c, -25), k.d13c = ldexp(m->d13c, -25);
    k.g1c = ldexp(m->g1c, -22), k.g2c = ldexp(m->g2c, -22), k.g3c = ldexp(m->g3c, -22);
    return k;
}

/* D x = b in closed form (eq 3, D23 = 0): the formula both laws evaluate */
static double det_d(const kc_t *k, double c12, double c13) { return k->p0 - k->p12 * c12 * c12 - k->p13 * c13 * c13; }
static void solve_cf(const kc_t *k, double c12, double c13, const double b[3], double x[3])
{
    const double det = det_d(k, c12, c13);
    x[0] = (k->ef * b[0] + k->cf12 * c12 * b[1] - k->cf13 * c13 * b[2]) / det;
    x[1] = k->i22 * b[1] + k->r12 * c12 * x[0];
    x[2] = k->i33 * b[2] - k->r13 * c13 * x[0];
}

/* |dx| from an error dc in c12 and one in c13 (first order, by differences) */
static void cos_sens(const kc_t *k, double c12, double c13, const double b[3], double dc, double sx[3])
{
    double x[3], x12[3], x13[3];
    solve_cf(k, c12, c13, b, x);
    solve_cf(k, c12 + dc, c13, b, x12);
    solve_cf(k, c12, c13 + dc, b, x13);
    for (int i = 0; i < 3; i++) sx[i] = fabs(x12[i] - x[i]) + fabs(x13[i] - x[i]);
}

/* everything the bound needs about one state */
typedef struct {
    double s_p, dth1, c12, c13, s12, s13, det;
    double dinv[3][3];   /* D^-1 */
    double xB[2][3];     /* D^-1 B e_j */
    double b[3], xb[3];  /* the bias (C dq + G or G) and D^-1 bias */
    double h[2], c[2], d2b[2], sdot; /* h = -b' s', c = -b'' s'^2, b'', s' dtheta1 */
} st_t;

/* one law's errors against the exact law */
typedef struct {
    double y[2], h[2], dy[2], a[2][2], det, l[2], v[2], w[2], u[2];
} err_t;

/* the bound for both laws at a state (prep: the fast law's preparation; r: the readable law's
 * outputs), into ef (fast) and er (readable) */
static void bound(const gait_fx_t *g, const ctl_prep_t *p, const model_fx_params_t *m, bool hzd, const q2_29_t qf[3],
                  const q5_26_t dqf[3], const ctl_out_t *r, err_t *ef, err_t *er)
{
    const kc_t k = kc_of(m);
    st_t x;
    const double th[3] = {qf[0] * P29, qf[1] * P29, qf[2] * P29}, dq[3] = {dqf[0] * P26, dqf[1] * P26, dqf[2] * P26};
    x.s_p = g->ds_dtheta1_per_rad * P26;
    x.dth1 = dq[0];
    x.c12 = cos(th[0] - th[1]), x.c13 = cos(th[0] - th[2]), x.s12 = sin(th[0] - th[1]), x.s13 = sin(th[0] - th[2]);
    x.det = det_d(&k, x.c12, x.c13);
    for (int j = 0; j < 3; j++) {
        double e[3] = {0, 0, 0}, col[3];
        e[j] = 1.0;
        solve_cf(&k, x.c12, x.c13, e, col);
        for (int i = 0; i < 3; i++) x.dinv[i][j] = col[i];
    }
    const double Bcol[2][3] = {{-1, 0, 1}, {0, -1, 1}};
    for (int j = 0; j < 2; j++) solve_cf(&k, x.c12, x.c13, Bcol[j], x.xB[j]);
    q1_30_t sn[3];
    for (int i = 0; i < 3; i++) fx_sincos_q2_29(qf[i], &sn[i], NULL);
    const double w[3] = {dq[0] * dq[0], dq[1] * dq[1], dq[2] * dq[2]};
    const double k12 = hzd ? k.d12c * x.s12 : 0.0, k13 = hzd ? k.d13c * x.s13 : 0.0;
    x.b[0] = -k.g1c * sn[0] * P30 - k12 * w[1] + k13 * w[2];
    x.b[1] = k.g2c * sn[1] * P30 + k12 * w[0];
    x.b[2] = -k.g3c * sn[2] * P30 - k13 * w[0];
    solve_cf(&k, x.c12, x.c13, x.b, x.xb);
    x.sdot = x.s_p * x.dth1;
    const int M = g->degree;
    for (int kk = 0; kk < 2; kk++) {
        x.h[kk] = r->h1_rad[kk] * P26;
        /* c and b'' from the readable law's Bezier (magnitudes only) */
        ctl_bezier_t bz;
        ctl_bezier_eval(g->alpha_rad[kk], M, r->s, &bz);
        x.d2b[kk] = bz.d2b_ds2_rad * P23;
        x.c[kk] = -x.d2b[kk] * x.s_p * x.s_p;
    }
    /* ---- Bezier, y, h, dy ---- */
    for (int kk = 0; kk < 2; kk++) {
        double R[3] = {0, 0, 0};
        for (int i = 0; i < GAIT_MAX_DEGREE; i++) {
            R[0] = fmax(R[0], fabs(p->w0_rad[kk][i] * 0.5 * P29));
            R[1] = fmax(R[1], fabs(p->w1_rad_s[kk][i] * 0.5 * P26));
            R[2] = fmax(R[2], fabs(p->w2_rad_s2[kk][i] * 0.5 * P22));
        }
        ef->y[kk] = R[0] * E6 + LSB(29);
        ef->h[kk] = R[1] * E6 + (1.0 + 0.5 * x.s_p) * LSB(26);
        er->y[kk] = 0.5 * M * LSB(29);
        er->h[kk] = x.s_p * (M * 0.5 * M * LSB(28) + 0.5 * LSB(26)) + 0.5 * LSB(26);
        ef->dy[kk] = fabs(x.dth1) * ef->h[kk] + 0.5 * LSB(26);
        er->dy[kk] = fabs(x.dth1) * er->h[kk] + 0.5 * LSB(26);
        /* the curvature term -b'' (s' dtheta1)^2 */
        const double ec_f = R[2] * E6 + (1.0 + 0.5 * x.s_p * x.s_p) * LSB(22);
        /* dtheta1^2 rounded to Q4.27 (|dtheta1| < 4) or Q8.23 (beyond): 0.5 LSB23 covers both */
        const double curv_f = ec_f * w[0] + fabs(x.c[kk]) * 0.5 * LSB(23);
        const double ed2b_r = M * (M - 1) * 0.5 * (M - 1) * LSB(26) + 0.5 * LSB(23);
        const double curv_r = ed2b_r * x.sdot * x.sdot + fabs(x.d2b[kk]) * (fabs(x.sdot) * LSB(26) + 0.5 * LSB(23));
        ef->l[kk] = curv_f; /* + H D^-1 bias below */
        er->l[kk] = curv_r;
        ef->v[kk] = ldexp(GAINS.kp_per_s2, -15) * ef->y[kk] + ldexp(GAINS.kd_per_s, -15) * ef->dy[kk] + 0.5 * LSB(23);
        er->v[kk] = ldexp(GAINS.kp_per_s2, -15) * er->y[kk] + ldexp(GAINS.kd_per_s, -15) * er->dy[kk] + LSB(23);
    }
    /* ---- the bias ---- */
    double ebf[3], ebr[3];
    {
        const double ekf12 = 0.5 * LSB(23) + k.d12c * DC_FAST, ekf13 = 0.5 * LSB(23) + k.d13c * DC_FAST;
        const double ekr12 = 0.5 * LSB(25) + k.d12c * DC_REF, ekr13 = 0.5 * LSB(25) + k.d13c * DC_REF;
        const double a12 = fabs(k12), a13 = fabs(k13);
        for (int i = 0; i < 3; i++) {
            ebf[i] = 0.5 * LSB(20);
            ebr[i] = 0.5 * LSB(22) + 3.0 * LSB(47); /* + the Q17.46 terms */
        }
        if (hzd) {
            const double wr = 0.5 * LSB(20); /* dq^2 in Q11.20 */
            ebf[0] += a13 * wr + w[2] * ekf13 + a12 * wr + w[1] * ekf12 + 0.5 * LSB(22);
            ebf[1] += a12 * wr + w[0] * ekf12 + 0.5 * LSB(22);
            ebf[2] += a13 * wr + w[0] * ekf13 + 0.5 * LSB(22);
            const double ad[3] = {fabs(dq[0]), fabs(dq[1]), fabs(dq[2])};
            ebr[0] += ad[1] * (0.5 * LSB(23) + ad[1] * ekr12) + ad[2] * (0.5 * LSB(23) + ad[2] * ekr13);
            ebr[1] += ad[0] * (0.5 * LSB(23) + ad[0] * ekr12);
            ebr[2] += ad[0] * (0.5 * LSB(23) + ad[0] * ekr13);
        }
    }
    /* ---- D^-1 b: x1 of B e1, B e2 and the bias; x_a ---- */
    const double ddet_f = 1.5 * LSB(20) + (k.p12 + k.p13) * 0.5 * LSB(28);
    const double ddet_r = 0.5 * LSB(24) + (k.p12 + k.p13) * 0.5 * LSB(30);
    /* per b (j = 0, 1: B e_j, 2: the bias): E(x1) fast, E(x1) readable, E(x_a) readable (a = 3, 2) */
    double ex1f[3], ex1r[3], exar[3][2];
    for (int j = 0; j < 3; j++) {
        const double *b = j < 2 ? Bcol[j] : x.b, *xx = j < 2 ? x.xB[j] : x.xb;
        const double ab = fabs(b[0]) + fabs(b[1]) + fabs(b[2]);
        double sf[3], sr[3];
        cos_sens(&k, x.c12, x.c13, b, DC_FAST, sf);
        cos_sens(&k, x.c12, x.c13, b, DC_REF, sr);
        double pf[3] = {0, 0, 0}, pr[3] = {0, 0, 0}; /* the bias errors through D^-1 */
        for (int i = 0; i < 3 && j == 2; i++)
            for (int l = 0; l < 3; l++) {
                pf[i] += fabs(x.dinv[i][l]) * ebf[l];
                pr[i] += fabs(x.dinv[i][l]) * ebr[l];
            }
        const double a1 = fabs(xx[0]);
        ex1f[j] = pf[0] + sf[0] + a1 * (ddet_f / x.det + 7e-9) + (0.5 * LSB(25) * ab + (j == 2 ? 0.5 * LSB(19) : 0.0)) / x.det +
                  (j == 2 ? LSB(23) : LSB(29));
        const double r1 = a1 * ddet_r / x.det + 0.5 * LSB(27) * (fabs(b[1]) + fabs(b[2])) / x.det +
                          (j == 2 ? 0.5 * LSB(23) : 0.5 * LSB(29)); /* x1's own roundings */
        ex1r[j] = pr[0] + sr[0] + r1;
        exar[j][0] = pr[2] + sr[2] + k.r13 * fabs(x.c13) * r1 + 0.5 * LSB(27) * a1 + (j == 2 ? 0.5 * LSB(23) : 0.5 * LSB(29)) + LSB(46);
        exar[j][1] = pr[1] + sr[1] + k.r12 * fabs(x.c12) * r1 + 0.5 * LSB(27) * a1 + (j == 2 ? 0.5 * LSB(23) : 0.5 * LSB(29)) + LSB(46);
    }
    /* ---- Lg Lf h and H D^-1 bias ---- */
    const double eg_f[2] = {ef->h[0] + k.r13 * DC_FAST + 0.5 * LSB(25), ef->h[1] + k.r12 * DC_FAST + 0.5 * LSB(25)};
    const double gk[2] = {x.h[0] - k.r13 * x.c13, x.h[1] + k.r12 * x.c12}; /* g = h -+ e */
    const double inv_da[2] = {k.i33, k.i22};
    for (int kk = 0; kk < 2; kk++) {
        for (int j = 0; j < 2; j++) {
            ef->a[kk][j] = fabs(x.xB[j][0]) * eg_f[kk] + fabs(gk[kk]) * ex1f[j] + 0.5 * LSB(24);
            er->a[kk][j] = fabs(x.xB[j][0]) * er->h[kk] + fabs(x.h[kk]) * ex1r[j] + exar[j][kk] + 0.5 * LSB(24);
        }
        /* one rounding of the sum (|dtheta1| < 4), or three (beyond: dtheta1^2, the curvature, the rest) */
        ef->l[kk] += fabs(x.xb[0]) * eg_f[kk] + fabs(gk[kk]) * ex1f[2] + inv_da[kk] * ebf[kk == 0 ? 2 : 1] + 1.5 * LSB(23);
        er->l[kk] += fabs(x.xb[0]) * er->h[kk] + fabs(x.h[kk]) * ex1r[2] + exar[2][kk] + 0.5 * LSB(23) + LSB(47);
        ef->w[kk] = ef->v[kk] + ef->l[kk];
        er->w[kk] = er->v[kk] + er->l[kk];
    }
    /* ---- det Lg Lf h and u ---- */
    const double A[2][2] = {{r->lglfh[0][0] * LSB(24), r->lglfh[0][1] * LSB(24)},
                            {r->lglfh[1][0] * LSB(24), r->lglfh[1][1] * LSB(24)}};
    const double dA = fabs(A[0][0] * A[1][1] - A[0][1] * A[1][0]);
    err_t *es[2] = {ef, er};
    const double wr[2] = {(r->v_rad_s2[0] - (double)r->lf2h_rad_s2[0]) * P23, (r->v_rad_s2[1] - (double)r->lf2h_rad_s2[1]) * P23};
    const double wc[2] = {fmax(-256.0, fmin(256.0, wr[0])), fmax(-256.0, fmin(256.0, wr[1]))};
    const double ul[2] = {(A[1][1] * wc[0] - A[0][1] * wc[1]) / dA, (A[0][0] * wc[1] - A[1][0] * wc[0]) / dA};
    const double umax = fmax(fabs(ul[0]), fabs(ul[1])) * (1.0 + 1e-6) + 1e-6;
    const double ainv = (fmax(fabs(A[1][1]) + fabs(A[0][1]), fabs(A[1][0]) + fabs(A[0][0]))) / dA; /* ||A^-1||inf */
    for (int z = 0; z < 2; z++) {
        err_t *e = es[z];
        e->det = fabs(A[1][1]) * e->a[0][0] + fabs(A[0][0]) * e->a[1][1] + fabs(A[1][0]) * e->a[0][1] +
                 fabs(A[0][1]) * e->a[1][0] + 0.5 * LSB(26) + (z == 1 ? LSB(47) : 0.0);
        const double da_row = fmax(e->a[0][0] + e->a[0][1], e->a[1][0] + e->a[1][1]);
        const double ew = fmax(e->w[0], e->w[1]);
        const double rho = z == 0 ? umax * (1e-8 + 0.5 * LSB(26) / dA) + 0.5 * LSB(25) / dA + LSB(22)
                                  : umax * (0.5 * LSB(26) + LSB(47)) / dA + LSB(46) / dA + 0.5 * LSB(22);
        for (int kk = 0; kk < 2; kk++) e->u[kk] = ainv * (ew + da_row * umax) + rho;
    }
}

/* the comparison's worst ratios |fast - readable| / bound and differences in LSB */
#define NW 8
typedef struct {
    double ratio[NW], lsb[NW];
    long n;
} worst_t;
enum { W_Y, W_H, W_DY, W_A, W_DET, W_L, W_V, W_U };
static const char *const W_NAME[NW] = {"y (LSB29)",      "h (LSB26)",      "dy (LSB26)", "Lg Lf h (LSB24)",
                                       "det (LSB26)",    "Lf^2 h (LSB23)", "v (LSB23)",  "u (LSB22)"};
static const int W_F[NW] = {29, 26, 26, 24, 26, 23, 23, 22};

static void note(worst_t *wst, int i, int32_t a, int32_t b, double bnd)
{
    const double d = fabs((double)a - (double)b) * LSB(W_F[i]);
    if (!(d <= bnd)) fail_msg("%s: fast %d, readable %d: |difference| %.4g > bound %.4g (%.1f LSB > %.1f LSB)", W_NAME[i], a, b, d,
                              bnd, d / LSB(W_F[i]), bnd / LSB(W_F[i]));
    wst->ratio[i] = fmax(wst->ratio[i], d / bnd);
    wst->lsb[i] = fmax(wst->lsb[i], d / LSB(W_F[i]));
}

/* The two laws at one state: the same error code and s; every output within the bound. The fast
 * law through its preparation (prep, as fw_step runs it) and the readable one stateless. */
static void compare(const gait_fx_t *g, const ctl_prep_t *prep, const model_fx_params_t *m, bool hzd, const q2_29_t qf[3],
                    const q5_26_t dqf[3], ctl_err_t want, worst_t *wst)
{
    ctl_trig_t t;
    ctl_trig(qf, &t);
    const ctl_state_t xs = ctl_state(qf, dqf, ctl_phase(g, qf[0]));
    ctl_out_t f, r;
    const ctl_err_t ef = ctl_law_fast(prep, &xs, &t, &f);
    /* cppcheck-suppress uninitvar ; r is written by the law the pointer selects */
    const ctl_err_t er = (hzd ? ctl_hzd_ref : ctl_ctc_ref)(g, m, &GAINS, qf, dqf, &r);
    assert_int_equal(ef, er);
    assert_int_equal(ef, want);
    assert_int_equal(f.s, r.s);
    if (ef == CTL_ENUMERIC) {
        assert_memory_equal(&f, &r, sizeof f); /* every output 0 but s */
        return;
    }
    err_t bf, br;
    bound(g, prep, m, hzd, qf, dqf, &r, &bf, &br);
    for (int k = 0; k < 2; k++) {
        note(wst, W_Y, f.y_rad[k], r.y_rad[k], bf.y[k] + br.y[k]);
        note(wst, W_H, f.h1_rad[k], r.h1_rad[k], bf.h[k] + br.h[k]);
        note(wst, W_DY, f.dy_rad_s[k], r.dy_rad_s[k], bf.dy[k] + br.dy[k]);
        for (int j = 0; j < 2; j++) note(wst, W_A, f.lglfh[k][j], r.lglfh[k][j], bf.a[k][j] + br.a[k][j]);
        note(wst, W_L, f.lf2h_rad_s2[k], r.lf2h_rad_s2[k], bf.l[k] + br.l[k]);
        note(wst, W_V, f.v_rad_s2[k], r.v_rad_s2[k], bf.v[k] + br.v[k]);
        if (ef == CTL_OK) note(wst, W_U, f.u_nm[k], r.u_nm[k], bf.u[k] + br.u[k]);
        else assert_true(f.u_nm[k] == 0 && r.u_nm[k] == 0);
    }
    note(wst, W_DET, f.det_lglfh, r.det_lglfh, bf.det + br.det);
    wst->n++;
}

static void report(const char *what, const worst_t *w)
{
    print_message("%s: %ld states; worst |fast - readable| (and its fraction of the bound):\n", what, w->n);
    for (int i = 0; i < NW; i++) print_message("    %-16s %8.1f  (%.2f)\n", W_NAME[i], w->lsb[i], w->ratio[i]);
}

/*
 * The walking envelope: both compiled-in gaits, phases over [0, 1] (one state in 50 at an end,
 * s = 0 or 1), output errors up to 0.1 rad, rate errors up to 1 rad/s, stance rates 0.3 .. 3.0
 * rad/s: it holds the simulated walks below (asserted there: |y| < 0.1, |dy| < 1, dtheta1 in
 * [0.3, 3.0] on every WALK tick). 10^5 states per law (HZD, CTC), every one CTL_OK.
 */
#define ENV_Y 0.1
#define ENV_DY 1.0
#define ENV_D1_LO 0.3
#define ENV_D1_HI 3.0
static void envelope(bool hzd)
{
    srand(hzd ? 2024 : 2025);
    const gait_fx_t *gs[2] = {&GAIT_BOOK, &GAIT_DEFAULT};
    ctl_prep_t prep[2];
    ref_gait_t rg[2];
    for (int i = 0; i < 2; i++) {
        (hzd ? ctl_prepare_hzd : ctl_prepare_ctc)(gs[i], &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep[i]);
        rg[i] = ref_gait_of(gs[i]);
    }
    worst_t w;
    memset(&w, 0, sizeof w);
    for (int n = 0; n < 100000; n++) {
        const int i = n & 1;
        const double s = (n % 50 == 3) ? 0.0 : (n % 50 == 28) ? 1.0 : test_urand_libc(0.0, 1.0);
        q2_29_t qf[3];
        q5_26_t dqf[3];
        double q[3], dq[3];
        state_near(&rg[i], s, ENV_Y, ENV_DY, ENV_D1_LO, ENV_D1_HI, qf, dqf, q, dq);
        compare(gs[i], &prep[i], &MODEL_FX_PARAMS_DEFAULT, hzd, qf, dqf, CTL_OK, &w);
    }
    report(hzd ? "hzd, walking envelope" : "ctc, walking envelope", &w);
}

static void test_fast_law_matches_readable_law_hzd(void **state)
{
    (void)state;
    envelope(true);
}

static void test_fast_law_matches_readable_law_ctc(void **state)
{
    (void)state;
    envelope(false);
}

/* The fast law's other paths, each against the readable law within the same bound:
 * (1) |det Lg Lf h| in [0.1, 0.25): 1 / det scales by less than 2^32 (scale_recip_wide), on
 * gaits made near-singular (ctl_states.h) at states on their constraints; (2) output errors of
 * 0.3 .. 0.6 rad and (2b) 1.0 .. 1.5 rad: Cramer numerators of 64 and more (div_wide), |u|
 * beyond 512 N m (saturated; saturation is a clamp, so the bound still holds); (3) a model with
 * det D < 32 (the masses halved), the wide scaling of x1; (4) stance rates of 4 .. 6 rad/s, the
 * wide Lf^2 h path; (5) a singular decoupling matrix: CTL_ESINGULAR from both with u = 0;
 * (6) C dq beyond 512 N m: CTL_ENUMERIC from both with every output 0 (s kept). */
static void test_fast_law_slow_paths_match_readable_law(void **state)
{
    (void)state;
    worst_t w;
    memset(&w, 0, sizeof w);
    ctl_prep_t prep;
    /* (1) */
    double q[3];
    const gait_fx_t g0 = singular_gait_scaled(q, 0.0);
    ctl_out_t out;
    q2_29_t qf[3];
    q5_26_t dqf[3] = {FX_Q5_26(0.5), 0, 0};
    for (int i = 0; i < 3; i++) qf[i] = (q2_29_t)lround(q[i] / P29);
    (void)ctl_hzd_ref(&g0, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out);
    const double c = out.det_lglfh * P26; /* det(r3, r2): lambda = 0 */
    int n_narrow = 0;
    for (int n = 0; n < 12; n++) {
        const double want = (0.11 + 0.012 * n) * (c < 0 ? -1.0 : 1.0); /* 0.11 .. 0.242 */
        const gait_fx_t g = singular_gait_scaled(q, 1.0 - want / c);
        (void)ctl_hzd_ref(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out);
        dqf[2] = (q5_26_t)lround(-out.h1_rad[0] * P26 * 0.5 / P26); /* dy = 0 */
        dqf[1] = (q5_26_t)lround(-out.h1_rad[1] * P26 * 0.5 / P26);
        ctl_prepare_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
        compare(&g, &prep, &MODEL_FX_PARAMS_DEFAULT, true, qf, dqf, CTL_OK, &w);
        (void)ctl_hzd_ref(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out);
        if (fabs(out.det_lglfh * P26) < 0.25 && fabs(out.det_lglfh * P26) >= 0.1) n_narrow++;
    }
    assert_int_equal(n_narrow, 12);
    /* (2), (2b) */
    srand(777);
    const ref_gait_t rg = ref_gait_of(&GAIT_BOOK);
    ctl_prepare_hzd(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    int n_big = 0, n_sat = 0;
    for (int n = 0; n < 600; n++) {
        const double lo = n < 400 ? 0.3 : 1.0, hi = n < 400 ? 0.6 : 1.5;
        double qd[3], dq[3];
        random_state(&rg, qf, dqf, qd, dq);
        qf[2] += (q2_29_t)lround(test_urand_libc(lo, hi) / P29) * (n % 2 ? 1 : -1);
        qf[1] += (q2_29_t)lround(test_urand_libc(lo, hi) / P29) * (n % 4 < 2 ? 1 : -1);
        compare(&GAIT_BOOK, &prep, &MODEL_FX_PARAMS_DEFAULT, true, qf, dqf, CTL_OK, &w);
        (void)ctl_hzd_ref(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out);
        const double w0 = (out.v_rad_s2[0] - (double)out.lf2h_rad_s2[0]) * P23;
        const double w1 = (out.v_rad_s2[1] - (double)out.lf2h_rad_s2[1]) * P23;
        if (fabs(out.lglfh[1][1] * P29 * 32.0 * w0 - out.lglfh[0][1] * P29 * 32.0 * w1) >= 64.0 ||
            fabs(out.lglfh[0][0] * P29 * 32.0 * w1 - out.lglfh[1][0] * P29 * 32.0 * w0) >= 64.0)
            n_big++;
        n_sat += (out.u_nm[0] == INT32_MIN || out.u_nm[0] == INT32_MAX) + (out.u_nm[1] == INT32_MIN || out.u_nm[1] == INT32_MAX);
    }
    assert_true(n_big >= 200 && n_sat >= 5); /* div_wide taken, and saturated quotients */
    /* (3) */
    model_params_t light = MODEL_PARAMS_DEFAULT;
    light.m_kg /= 2.0;
    light.mh_kg /= 2.0;
    light.mt_kg /= 2.0;
    model_fx_params_t mfx;
    assert_int_equal(model_fx_params_from(&light, &mfx), MODEL_FX_OK);
    assert_true(mfx.p0 < (32 << 24)); /* det D <= p0 < 32 (Q7.24) */
    ctl_prepare_hzd(&GAIT_BOOK, &mfx, &GAINS, &prep);
    for (int n = 0; n < 300; n++) {
        double qd[3], dq[3];
        random_state(&rg, qf, dqf, qd, dq);
        compare(&GAIT_BOOK, &prep, &mfx, true, qf, dqf, CTL_OK, &w);
    }
    /* (4) */
    ctl_prepare_hzd(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    for (int n = 0; n < 300; n++) {
        double qd[3], dq[3];
        state_near(&rg, test_urand_libc(0.0, 1.0), 0.05, 0.5, 4.0, 6.0, qf, dqf, qd, dq);
        compare(&GAIT_BOOK, &prep, &MODEL_FX_PARAMS_DEFAULT, true, qf, dqf, CTL_OK, &w);
    }
    /* (5) */
    const gait_fx_t gs = singular_gait_scaled(q, 1.0);
    for (int i = 0; i < 3; i++) qf[i] = (q2_29_t)lround(q[i] / P29);
    const q5_26_t dq_s[3] = {FX_Q5_26(1.5), 0, 0};
    ctl_prepare_hzd(&gs, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    compare(&gs, &prep, &MODEL_FX_PARAMS_DEFAULT, true, qf, dq_s, CTL_ESINGULAR, &w);
    ctl_prepare_ctc(&gs, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    compare(&gs, &prep, &MODEL_FX_PARAMS_DEFAULT, false, qf, dq_s, CTL_ESINGULAR, &w);
    /* (6) rates of 30 rad/s with theta1 - theta2 = 1 rad: C dq about 1900 N m (hzd) */
    const q2_29_t q_f[3] = {FX_Q2_29(0.5), FX_Q2_29(-0.5), FX_Q2_29(0.1)};
    const q5_26_t dq_f[3] = {FX_Q5_26(30.0), FX_Q5_26(30.0), FX_Q5_26(30.0)};
    ctl_prepare_hzd(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    compare(&GAIT_BOOK, &prep, &MODEL_FX_PARAMS_DEFAULT, true, q_f, dq_f, CTL_ENUMERIC, &w);
    report("slow paths", &w);
}

/* A whole simulated walk (biped-sim's default: the default gait, contact rule and
 * switches, 1 kHz, 6 steps): at every WALK tick the state the firmware estimated (fw.est)
 * through ctl_law_fast on fw.prep, which gives the tick's telemetry bit for bit (the torques
 * before the limit; here never reached), and through the readable law, within the bound. The
 * walk stays inside the envelope of the random states. */
static sim_walk_t W; /* large: static */
static void walk(fw_ctl_t law)
{
    sim_gait_t g;
    char err[300];
    if (sim_gait_load("default", &g, err, sizeof err) != 0) fail_msg("%s", err);
    sim_walk_cfg_t c;
    sim_walk_cfg_default(&c);
    c.gait = g.fx;
    c.sim.plant.rule = PLANT_RULE_CONTACT;
    c.sim.plant.theta1d_rad = g.g.theta1_minus_rad;
    if (sim_init_state(&g, &c.sim.plant.model, &c.sim.init, NULL, err, sizeof err) != 0) fail_msg("%s", err);
    c.sim.max_duration_s = 0.0;
    c.sim.max_steps = 6;
    c.fw.controller = law;
    assert_int_equal(sim_walk_start(&W, &c, err, sizeof err), 0);
    worst_t w;
    memset(&w, 0, sizeof w);
    double d1_lo = 1e9, d1_hi = -1e9, y_max = 0.0, dy_max = 0.0;
    do {
        fw_telemetry_t t;
        fw_get_telemetry(&W.fw, &t);
        assert_int_equal(t.state, FW_STATE_WALK);
        const ctl_state_t *x = &W.fw.est.x;
        assert_int_equal(x->s, ctl_phase(&W.fw.gait, x->q_rad[0]));
        ctl_trig_t tr;
        ctl_trig(x->q_rad, &tr);
        ctl_out_t f;
        assert_int_equal(ctl_law_fast(&W.fw.prep, x, &tr, &f), CTL_OK);
        assert_int_equal(f.u_nm[0], t.u_nm[0]);
        assert_int_equal(f.u_nm[1], t.u_nm[1]);
        compare(&W.fw.gait, &W.fw.prep, &W.fw.model, law == FW_CTL_HZD, x->q_rad, x->dq_rad_s, CTL_OK, &w);
        d1_lo = fmin(d1_lo, x->dq_rad_s[0] * P26);
        d1_hi = fmax(d1_hi, x->dq_rad_s[0] * P26);
        for (int k = 0; k < 2; k++) {
            y_max = fmax(y_max, fabs(f.y_rad[k] * P29));
            dy_max = fmax(dy_max, fabs(f.dy_rad_s[k] * P26));
        }
    } while (sim_walk_tick(&W) == 0);
    assert_int_equal(hal_sim_stop_reason(), HAL_SIM_STEPS_DONE);
    print_message("walk (%s): dtheta1 %.2f .. %.2f rad/s, |y| <= %.3g rad, |dy| <= %.3g rad/s\n", law == FW_CTL_HZD ? "hzd" : "ctc",
                  d1_lo, d1_hi, y_max, dy_max);
    report(law == FW_CTL_HZD ? "hzd, simulated walk" : "ctc, simulated walk", &w);
    assert_true(w.n > 4000);
    assert_true(d1_lo >= ENV_D1_LO && d1_hi <= ENV_D1_HI && y_max < ENV_Y && dy_max < ENV_DY);
}

static void test_walk_fast_law_matches_readable_law_hzd(void **state)
{
    (void)state;
    walk(FW_CTL_HZD);
}

static void test_walk_fast_law_matches_readable_law_ctc(void **state)
{
    (void)state;
    walk(FW_CTL_CTC);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fast_law_matches_readable_law_hzd),
        cmocka_unit_test(test_fast_law_matches_readable_law_ctc),
        cmocka_unit_test(test_fast_law_slow_paths_match_readable_law),
        cmocka_unit_test(test_walk_fast_law_matches_readable_law_hzd),
        cmocka_unit_test(test_walk_fast_law_matches_readable_law_ctc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
