/* ref_ctl.c - reference HZD / CTC controller (docs/controller.md) over ref_real_t, with its own model copy */
/* SPDX-License-Identifier: MIT */
#include "host_sim/ref_ctl.h"

#include <math.h>

#ifdef REF_CTL_FLOAT
#define REF_SIN sinf
#define REF_COS cosf
#define REF_POW powf
#else
#define REF_SIN sin
#define REF_COS cos
#define REF_POW pow
#endif
#define R(x) ((ref_real_t)(x))

static ref_real_t ref_abs(ref_real_t x) { return x < R(0) ? -x : x; }
#ifndef REF_CTL_NO_FINITE_TIME
static ref_real_t ref_sgn(ref_real_t x) { return x > R(0) ? R(1) : (x < R(0) ? R(-1) : R(0)); }
#endif

void ref_ctl_cfg_default(ref_ctl_cfg_t *cfg)
{
    cfg->p.r_m = R(1.0);
    cfg->p.l_m = R(0.5);
    cfg->p.m_kg = R(5.0);
    cfg->p.mh_kg = R(15.0);
    cfg->p.mt_kg = R(10.0);
    cfg->p.g_m_s2 = R(9.81);
    cfg->law = REF_LAW_HZD;
    cfg->fb = REF_FB_PD;
    cfg->kp_per_s2 = R(100.0);
    cfg->kd_per_s = R(20.0);
    cfg->ft_alpha = R(0.9);
    cfg->ft_eps_s = R(0.1);
    cfg->u_max_nm = R(65.0);
    cfg->det_min = R(0.1);
}

/* D(q), eq (3): symmetric, D23 = 0. */
void ref_dyn_D(const ref_params_t *p, const ref_real_t q[3], ref_real_t D[3][3])
{
    const ref_real_t r = p->r_m, l = p->l_m, m = p->m_kg;
    const ref_real_t d12 = -R(0.5) * m * r * r * REF_COS(q[0] - q[1]);
    const ref_real_t d13 = p->mt_kg * r * l * REF_COS(q[0] - q[2]);
    D[0][0] = (R(1.25) * m + p->mh_kg + p->mt_kg) * r * r;
    D[0][1] = d12;
    D[0][2] = d13;
    D[1][0] = d12;
    D[1][1] = R(0.25) * m * r * r;
    D[1][2] = R(0);
    D[2][0] = d13;
    D[2][1] = R(0);
    D[2][2] = p->mt_kg * l * l;
}

/* C(q, dq) dq, eq (4), without forming C. */
void ref_dyn_Cdq(const ref_params_t *p, const ref_real_t q[3], const ref_real_t dq[3], ref_real_t cdq[3])
{
    const ref_real_t c12 = R(0.5) * p->m_kg * p->r_m * p->r_m * REF_SIN(q[0] - q[1]);
    const ref_real_t c13 = p->mt_kg * p->r_m * p->l_m * REF_SIN(q[0] - q[2]);
    cdq[0] = -c12 * dq[1] * dq[1] + c13 * dq[2] * dq[2];
    cdq[1] = c12 * dq[0] * dq[0];
    cdq[2] = -c13 * dq[0] * dq[0];
}

/* G(q), eq (5). */
void ref_dyn_G(const ref_params_t *p, const ref_real_t q[3], ref_real_t G[3])
{
    const ref_real_t g = p->g_m_s2;
    G[0] = -R(0.5) * g * (R(2) * p->mh_kg + R(3) * p->m_kg + R(2) * p->mt_kg) * p->r_m * REF_SIN(q[0]);
    G[1] = R(0.5) * g * p->m_kg * p->r_m * REF_SIN(q[1]);
    G[2] = -g * p->mt_kg * p->l_m * REF_SIN(q[2]);
}

/* D x = b in closed form: D23 = 0, so one division by det D. */
void ref_dyn_solve(ref_real_t D[3][3], const ref_real_t b[3], ref_real_t x[3])
{
    const ref_real_t d11 = D[0][0], d12 = D[0][1], d13 = D[0][2], d22 = D[1][1], d33 = D[2][2];
    const ref_real_t det = d11 * d22 * d33 - d12 * d12 * d33 - d13 * d13 * d22;
    x[0] = (b[0] * d22 * d33 - d12 * b[1] * d33 - d13 * b[2] * d22) / det;
    x[1] = (b[1] - d12 * x[0]) / d22;
    x[2] = (b[2] - d13 * x[0]) / d33;
}

ref_real_t ref_phase(const ref_gait_t *g, ref_real_t theta1_rad, ref_real_t *ds_dtheta1)
{
    const ref_real_t sp = R(1) / (g->theta1_minus_rad - g->theta1_plus_rad);
    ref_real_t s = (theta1_rad - g->theta1_plus_rad) * sp;
    if (s < R(0)) s = R(0);
    if (s > R(1)) s = R(1);
    if (ds_dtheta1) *ds_dtheta1 = sp;
    return s;
}

/* Bernstein sum of degree n of the coefficients c[0..n] at s. */
static ref_real_t bernstein_sum(const ref_real_t *c, int n, ref_real_t s)
{
    static const ref_real_t binom[REF_MAX_DEGREE + 1][REF_MAX_DEGREE + 1] = {
        {1}, {1, 1}, {1, 2, 1}, {1, 3, 3, 1}, {1, 4, 6, 4, 1}, {1, 5, 10, 10, 5, 1}, {1, 6, 15, 20, 15, 6, 1},
    };
    ref_real_t sp[REF_MAX_DEGREE + 1], tp[REF_MAX_DEGREE + 1];
    sp[0] = R(1);
    tp[0] = R(1);
    for (int i = 1; i <= n; i++) {
        sp[i] = sp[i - 1] * s;
        tp[i] = tp[i - 1] * (R(1) - s);
    }
    ref_real_t acc = R(0);
    for (int i = 0; i <= n; i++) acc += c[i] * binom[n][i] * sp[i] * tp[n - i];
    return acc;
}

void ref_bezier(const ref_real_t *a, int degree, ref_real_t s, ref_real_t b[3])
{
    ref_real_t d1[REF_MAX_DEGREE], d2[REF_MAX_DEGREE];
    const int n = degree;
    b[0] = bernstein_sum(a, n, s);
    for (int i = 0; i < n; i++) d1[i] = a[i + 1] - a[i];
    b[1] = n >= 1 ? R(n) * bernstein_sum(d1, n - 1, s) : R(0);
    for (int i = 0; i + 1 < n; i++) d2[i] = d1[i + 1] - d1[i];
    b[2] = n >= 2 ? R(n * (n - 1)) * bernstein_sum(d2, n - 2, s) : R(0);
}

/* H = dh/dq rows (docs/controller.md): torso (-b0' s', 0, 1), swing (-b1' s', 1, 0). */
static void output_jacobian(const ref_real_t bt[3], const ref_real_t bs[3], ref_real_t sp, ref_real_t H[2][3])
{
    H[0][0] = -bt[1] * sp;
    H[0][1] = R(0);
    H[0][2] = R(1);
    H[1][0] = -bs[1] * sp;
    H[1][1] = R(1);
    H[1][2] = R(0);
}

static ref_real_t dot3(const ref_real_t a[3], const ref_real_t b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Lg Lf h = H D^-1 B (B of eq 6) and Lf^2 h = (-b'' s'^2 dth1^2) - H D^-1 (C dq + G). */
static void decoupling(const ref_ctl_cfg_t *cfg, const ref_real_t q[3], const ref_real_t dq[3], const ref_real_t bt[3],
                       const ref_real_t bs[3], ref_real_t sp, ref_real_t A[2][2], ref_real_t lf2h[2])
{
    ref_real_t D[3][3], H[2][3], G[3], cdq[3] = {0, 0, 0}, rhs[3], w[3], x1[3], x2[3];
    static const ref_real_t bcol1[3] = {-1, 0, 1}, bcol2[3] = {0, -1, 1};
    ref_dyn_D(&cfg->p, q, D);
    ref_dyn_G(&cfg->p, q, G);
    if (cfg->law == REF_LAW_HZD) ref_dyn_Cdq(&cfg->p, q, dq, cdq);
    output_jacobian(bt, bs, sp, H);
    ref_dyn_solve(D, bcol1, x1);
    ref_dyn_solve(D, bcol2, x2);
    for (int i = 0; i < 3; i++) rhs[i] = cdq[i] + G[i];
    ref_dyn_solve(D, rhs, w);
    const ref_real_t w1sq = sp * sp * dq[0] * dq[0];
    for (int k = 0; k < 2; k++) {
        A[k][0] = dot3(H[k], x1);
        A[k][1] = dot3(H[k], x2);
    }
    lf2h[0] = -bt[2] * w1sq - dot3(H[0], w);
    lf2h[1] = -bs[2] * w1sq - dot3(H[1], w);
}

void ref_ctl_decoupling(const ref_gait_t *g, const ref_ctl_cfg_t *cfg, const ref_real_t q[3], const ref_real_t dq[3],
                        ref_real_t lglfh[2][2], ref_real_t lf2h[2])
{
    ref_real_t sp, bt[3], bs[3];
    const ref_real_t s = ref_phase(g, q[0], &sp);
    ref_bezier(g->alpha_rad[REF_OUT_TORSO], g->degree, s, bt);
    ref_bezier(g->alpha_rad[REF_OUT_SWING], g->degree, s, bs);
    decoupling(cfg, q, dq, bt, bs, sp, lglfh, lf2h);
}

/* One output's feedback v from (y, dy): PD or the finite-time law of docs/model.md's reference gait 1. */
static ref_real_t feedback(const ref_ctl_cfg_t *cfg, ref_real_t y, ref_real_t dy)
{
#ifndef REF_CTL_NO_FINITE_TIME
    if (cfg->fb == REF_FB_FINITE_TIME) {
        const ref_real_t a = cfg->ft_alpha, eps = cfg->ft_eps_s;
        const ref_real_t x2 = eps * dy;
        const ref_real_t phi = y + ref_sgn(x2) * REF_POW(ref_abs(x2), R(2) - a) / (R(2) - a);
        const ref_real_t psi =
            -ref_sgn(x2) * REF_POW(ref_abs(x2), a) - ref_sgn(phi) * REF_POW(ref_abs(phi), a / (R(2) - a));
        return psi / (eps * eps);
    }
#endif
    return -cfg->kp_per_s2 * y - cfg->kd_per_s * dy;
}

static ref_real_t clip(ref_real_t u, ref_real_t umax, int *sat)
{
    if (umax <= R(0)) return u;
    if (u > umax) {
        *sat = 1;
        return umax;
    }
    if (u < -umax) {
        *sat = 1;
        return -umax;
    }
    return u;
}

int ref_ctl_step(const ref_gait_t *g, const ref_ctl_cfg_t *cfg, const ref_real_t q[3], const ref_real_t dq[3],
                 ref_real_t u[2], ref_ctl_out_t *out)
{
    ref_ctl_out_t o;
    ref_real_t sp, bt[3], bs[3], A[2][2], lf2h[2];
    o.s = ref_phase(g, q[0], &sp);
    ref_bezier(g->alpha_rad[REF_OUT_TORSO], g->degree, o.s, bt);
    ref_bezier(g->alpha_rad[REF_OUT_SWING], g->degree, o.s, bs);
    o.y_rad[0] = q[2] - bt[0];
    o.y_rad[1] = q[1] - bs[0];
    o.dy_rad_s[0] = dq[2] - bt[1] * sp * dq[0];
    o.dy_rad_s[1] = dq[1] - bs[1] * sp * dq[0];
    decoupling(cfg, q, dq, bt, bs, sp, A, lf2h);
    o.det_lglfh = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    o.singular = ref_abs(o.det_lglfh) < cfg->det_min;
    o.saturated = 0;
    for (int k = 0; k < 2; k++) o.v[k] = feedback(cfg, o.y_rad[k], o.dy_rad_s[k]);
    if (o.singular) {
        o.u_unsat_nm[0] = o.u_unsat_nm[1] = u[0] = u[1] = R(0);
    } else {
        const ref_real_t r0 = o.v[0] - lf2h[0], r1 = o.v[1] - lf2h[1];
        o.u_unsat_nm[0] = (A[1][1] * r0 - A[0][1] * r1) / o.det_lglfh;
        o.u_unsat_nm[1] = (A[0][0] * r1 - A[1][0] * r0) / o.det_lglfh;
        u[0] = clip(o.u_unsat_nm[0], cfg->u_max_nm, &o.saturated);
        u[1] = clip(o.u_unsat_nm[1], cfg->u_max_nm, &o.saturated);
    }
    if (out) *out = o;
    return o.singular;
}
