/* gait_zd.c - hybrid zero dynamics of a Bezier gait: invariance, restricted Poincare map, constraint figures */
/* SPDX-License-Identifier: MIT */
#include "host_sim/gait_zd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/gait_io.h"

void gait_zd_ref_cfg(const model_params_t *p, ref_ctl_cfg_t *cfg)
{
    ref_ctl_cfg_default(cfg);
    cfg->p.r_m = p->r_m;
    cfg->p.l_m = p->l_m;
    cfg->p.m_kg = p->m_kg;
    cfg->p.mh_kg = p->mh_kg;
    cfg->p.mt_kg = p->mt_kg;
    cfg->p.g_m_s2 = p->g_m_s2;
    cfg->u_max_nm = 0.0;
    cfg->det_min = 0.0;
}

/* The surface point at theta1: q = (theta1, b_swing, b_torso), c = dq/dtheta1, cc = d2q/dtheta1^2. */
static void surface(const ref_gait_t *r, double th1, double q[3], double c[3], double cc[3])
{
    double sp, bt[3], bs[3];
    const double s = ref_phase(r, th1, &sp);
    ref_bezier(r->alpha_rad[REF_OUT_TORSO], r->degree, s, bt);
    ref_bezier(r->alpha_rad[REF_OUT_SWING], r->degree, s, bs);
    q[0] = th1;
    q[1] = bs[0];
    q[2] = bt[0];
    c[0] = 1.0;
    c[1] = bs[1] * sp;
    c[2] = bt[1] * sp;
    if (cc) {
        cc[0] = 0.0;
        cc[1] = bs[2] * sp * sp;
        cc[2] = bt[2] * sp * sp;
    }
}

/* I(theta1) = (1,1,1) D c and (1,1,1) G on the surface. */
static void momentum_terms(const model_params_t *p, const ref_gait_t *r, double th1, double *I, double *sumG)
{
    double q[3], c[3], D[3][3], G[3];
    surface(r, th1, q, c, NULL);
    model_D(p, q, D);
    model_G(p, q, G);
    *I = 0.0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) *I += D[i][j] * c[j];
    *sumG = G[0] + G[1] + G[2];
}

int gait_zd_make_invariant(gait_t *g, const model_params_t *p)
{
    const int M = g->degree;
    const double th_m = g->theta1_minus_rad;
    double *at = g->alpha_rad[0], *as = g->alpha_rad[1];
    g->theta1_plus_rad = -th_m;
    as[M] = -th_m;
    at[0] = at[M]; /* q+ = R q- (eq 7): torso unchanged, swing <- old stance */
    as[0] = th_m;
    const double sp = 1.0 / (th_m - g->theta1_plus_rad);
    const double qm[3] = {th_m, as[M], at[M]};
    const double cm[3] = {1.0, M * (as[M] - as[M - 1]) * sp, M * (at[M] - at[M - 1]) * sp};
    double qp[3], dqp[3], imp[2];
    if (model_impact(p, qm, cm, qp, dqp, imp) != MODEL_OK || !(dqp[0] > 1e-9)) return -1;
    /* dq+ must be c(theta1+) dtheta1+: b'(0) s' = dq+_k / dq+_1 (eq 8 direction) */
    as[1] = as[0] + dqp[1] / dqp[0] / (M * sp);
    at[1] = at[0] + dqp[2] / dqp[0] / (M * sp);
    return 0;
}

double gait_zd_invariance_residual(const gait_t *g, const model_params_t *p)
{
    ref_gait_t r;
    gait_to_ref(g, &r);
    double qm[3], cm[3], qs[3], cs[3], qp[3], dqp[3], imp[2];
    surface(&r, g->theta1_minus_rad, qm, cm, NULL);
    surface(&r, g->theta1_plus_rad, qs, cs, NULL);
    if (model_impact(p, qm, cm, qp, dqp, imp) != MODEL_OK || dqp[0] == 0.0) return (double)INFINITY;
    double res = fabs(p->r_m * (cos(qm[0]) - cos(qm[1])));
    for (int i = 0; i < 3; i++) res = fmax(res, fabs(qp[i] - qs[i]));
    for (int i = 1; i < 3; i++) res = fmax(res, fabs(dqp[i] / dqp[0] - cs[i]));
    return res;
}

/* Stance-foot ground force (N) from the point-mass centre of mass: F = M a_com + M g z. */
static void stance_force(const model_params_t *p, const double q[3], const double dq[3], const double ddq[3], double F[2])
{
    const double w[3] = {(1.5 * p->m_kg + p->mh_kg + p->mt_kg) * p->r_m, -0.5 * p->m_kg * p->r_m, p->mt_kg * p->l_m};
    const double mtot = 2.0 * p->m_kg + p->mh_kg + p->mt_kg;
    F[0] = 0.0;
    F[1] = mtot * p->g_m_s2;
    for (int k = 0; k < 3; k++) {
        F[0] += w[k] * (cos(q[k]) * ddq[k] - sin(q[k]) * dq[k] * dq[k]);
        F[1] += w[k] * (-sin(q[k]) * ddq[k] - cos(q[k]) * dq[k] * dq[k]);
    }
}

/* Per-node figures on the orbit at theta1 with zeta (clamped >= 0). */
typedef struct {
    double u[2], det, height, F[2], dth1, ddth1;
} node_t;

static void eval_node(const model_params_t *p, const ref_ctl_cfg_t *cfg, const ref_gait_t *r, double th1, double dth1,
                      node_t *n)
{
    double q[3], c[3], dq[3], ddq[3];
    ref_ctl_out_t o;
    surface(r, th1, q, c, NULL);
    for (int i = 0; i < 3; i++) dq[i] = c[i] * dth1;
    (void)ref_ctl_step(r, cfg, q, dq, n->u, &o);
    n->det = o.det_lglfh;
    model_qddot(p, q, dq, n->u, ddq);
    stance_force(p, q, dq, ddq, n->F);
    n->height = p->r_m * (cos(q[0]) - cos(q[1]));
    n->dth1 = dth1;
    n->ddth1 = ddq[0];
}

/* Reduced dynamics d(dth1^2/2)/dtheta1 = ddtheta1 (full model, decoupling torque), RK4 in theta1. */
static double reduced_rk4(const model_params_t *p, const ref_ctl_cfg_t *cfg, const ref_gait_t *r, double th0, double th1,
                          double dth0, int n)
{
    const double h = (th1 - th0) / n;
    double w = 0.5 * dth0 * dth0;
    node_t nd;
    for (int i = 0; i < n; i++) {
        const double t = th0 + i * h;
        double k[4], ww;
        eval_node(p, cfg, r, t, sqrt(2.0 * fmax(w, 0.0)), &nd);
        k[0] = nd.ddth1;
        ww = w + 0.5 * h * k[0];
        eval_node(p, cfg, r, t + 0.5 * h, sqrt(2.0 * fmax(ww, 0.0)), &nd);
        k[1] = nd.ddth1;
        ww = w + 0.5 * h * k[1];
        eval_node(p, cfg, r, t + 0.5 * h, sqrt(2.0 * fmax(ww, 0.0)), &nd);
        k[2] = nd.ddth1;
        ww = w + h * k[2];
        eval_node(p, cfg, r, t + h, sqrt(2.0 * fmax(ww, 0.0)), &nd);
        k[3] = nd.ddth1;
        w += h / 6.0 * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
    }
    return sqrt(2.0 * fmax(w, 0.0));
}

#define ZD_MAX_N GAIT_ZD_MAX_INTERVALS
static const double GL_X[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
static const double GL_W[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

/* delta from the impact on the surface, the impulse per unit dtheta1-, and the node V_zero table. */
static int restricted_map(const model_params_t *p, const ref_gait_t *r, int n, double *V, double *delta2, double imp[2],
                          double *dth_ratio)
{
    double qm[3], cm[3], qp[3], dqp[3], Im, Ip, sg;
    surface(r, r->theta1_minus_rad, qm, cm, NULL);
    if (model_impact(p, qm, cm, qp, dqp, imp) != MODEL_OK) return -1;
    momentum_terms(p, r, r->theta1_minus_rad, &Im, &sg);
    momentum_terms(p, r, r->theta1_plus_rad, &Ip, &sg);
    *dth_ratio = dqp[0];
    const double delta = Ip * dqp[0] / Im; /* sigma+ / sigma- */
    *delta2 = delta * delta;
    const double h = (r->theta1_minus_rad - r->theta1_plus_rad) / n;
    V[0] = 0.0;
    for (int i = 0; i < n; i++) {
        double acc = 0.0;
        for (int k = 0; k < 3; k++) {
            double I, sumG;
            momentum_terms(p, r, r->theta1_plus_rad + (i + 0.5 + 0.5 * GL_X[k]) * h, &I, &sumG);
            acc += GL_W[k] * I * sumG;
        }
        V[i + 1] = V[i] + 0.5 * h * acc;
    }
    return 0;
}

static void orbit_figures(const model_params_t *p, const ref_gait_t *r, int n, const double *V, double zeta_plus,
                          gait_zd_t *o)
{
    ref_ctl_cfg_t cfg;
    gait_zd_ref_cfg(p, &cfg);
    const double h = (r->theta1_minus_rad - r->theta1_plus_rad) / n;
    o->min_height_m = o->min_clearance_m = o->min_dtheta1_rad_s = o->det_min_abs = o->stance_fz_min_n = (double)INFINITY;
    o->peak_u_nm[0] = o->peak_u_nm[1] = o->u2_int_nm2_s = o->stance_friction_max = o->period_s = 0.0;
    o->zeta_min = (double)INFINITY;
    double prev_f = 0.0;
    for (int i = 0; i <= n; i++) {
        const double th = r->theta1_plus_rad + i * h, s = (double)i / n;
        double I, sg;
        node_t nd;
        momentum_terms(p, r, th, &I, &sg);
        const double zeta = zeta_plus - V[i];
        o->zeta_min = fmin(o->zeta_min, zeta);
        const double dth = sqrt(2.0 * fmax(zeta, 0.0)) / fabs(I);
        eval_node(p, &cfg, r, th, dth, &nd);
        o->min_dtheta1_rad_s = fmin(o->min_dtheta1_rad_s, dth);
        for (int k = 0; k < 2; k++) o->peak_u_nm[k] = fmax(o->peak_u_nm[k], fabs(nd.u[k]));
        o->det_min_abs = fmin(o->det_min_abs, fabs(nd.det));
        o->min_height_m = fmin(o->min_height_m, nd.height);
        if ((s >= 0.1 && s <= 0.4) || (s >= 0.6 && s <= 0.9)) o->min_clearance_m = fmin(o->min_clearance_m, nd.height);
        o->stance_fz_min_n = fmin(o->stance_fz_min_n, nd.F[1]);
        o->stance_friction_max = fmax(o->stance_friction_max, nd.F[1] > 0 ? fabs(nd.F[0] / nd.F[1]) : (double)INFINITY);
        const double f = (nd.u[0] * nd.u[0] + nd.u[1] * nd.u[1]) / fmax(dth, 1e-3); /* u^2 dt/dtheta1 */
        if (i > 0) o->u2_int_nm2_s += 0.5 * h * (f + prev_f);
        prev_f = f;
        if (i < n) { /* period: int I / sqrt(2 zeta) dtheta, Gauss with zeta linear-interpolated... use exact V */
            for (int k = 0; k < 3; k++) {
                const double tk = th + (0.5 + 0.5 * GL_X[k]) * h;
                double Ik, sgk;
                momentum_terms(p, r, tk, &Ik, &sgk);
                /* V at the Gauss point: V[i] + 3-point Gauss of the sub-interval */
                double vk = 0.0;
                const double hk = (tk - th);
                for (int j = 0; j < 3; j++) {
                    double Ij, sgj;
                    momentum_terms(p, r, th + (0.5 + 0.5 * GL_X[j]) * hk, &Ij, &sgj);
                    vk += GL_W[j] * Ij * sgj;
                }
                const double z = zeta_plus - (V[i] + 0.5 * hk * vk);
                o->period_s += 0.5 * h * GL_W[k] * fabs(Ik) / sqrt(2.0 * fmax(z, 1e-12));
            }
        }
    }
}

/* Swing-foot figures that do not depend on speed. */
static void swing_figures(const ref_gait_t *r, gait_zd_t *o)
{
    double sp, bs[3];
    const double s0 = -r->theta1_plus_rad / (r->theta1_minus_rad - r->theta1_plus_rad);
    (void)ref_phase(r, 0.0, &sp);
    ref_bezier(r->alpha_rad[REF_OUT_SWING], r->degree, s0, bs);
    o->mid_theta2_rad = bs[0];
    o->mid_slope = bs[1] * sp;
    ref_bezier(r->alpha_rad[REF_OUT_SWING], r->degree, 0.0, bs);
    o->liftoff_rate = 1.0 + bs[1] * sp;
    ref_bezier(r->alpha_rad[REF_OUT_SWING], r->degree, 1.0, bs);
    o->landing_rate = 1.0 + bs[1] * sp;
}

int gait_zd_analyse(const gait_t *g, const model_params_t *p, int n, gait_zd_t *o)
{
    static double V[ZD_MAX_N + 1];
    ref_gait_t r;
    double imp[2], ratio;
    memset(o, 0, sizeof *o);
    if (n < GAIT_ZD_MIN_INTERVALS || n > ZD_MAX_N || n % 2 != 0 || gait_validate(g, NULL, 0) != 0) return -1;
    gait_to_ref(g, &r);
    if (restricted_map(p, &r, n, V, &o->delta2, imp, &ratio) != 0) return -1;
    o->vzero_minus_j = V[n];
    o->invariance_residual = gait_zd_invariance_residual(g, p);
    swing_figures(&r, o);
    o->step_length_m = p->r_m * (sin(g->theta1_minus_rad) - sin(-g->theta1_minus_rad));
    if (!(o->delta2 > 0.0 && o->delta2 < 1.0)) {
        snprintf(o->why, sizeof o->why, "delta^2 = %.4g outside (0, 1)", o->delta2);
        o->zeta_star = 1.0; /* figures below at a nominal energy so the optimiser sees a gradient */
    } else {
        o->zeta_star = -V[n] / (1.0 - o->delta2);
    }
    if (o->zeta_star <= 0.0) {
        snprintf(o->why, sizeof o->why, "V_zero(theta1-) = %.4g >= 0: no fixed point", V[n]);
        o->zeta_star = 1.0;
    }
    orbit_figures(p, &r, n, V, o->delta2 * o->zeta_star, o);
    double Im, Ip, sg;
    momentum_terms(p, &r, g->theta1_minus_rad, &Im, &sg);
    momentum_terms(p, &r, g->theta1_plus_rad, &Ip, &sg);
    o->dtheta1_minus_rad_s = sqrt(2.0 * o->zeta_star) / fabs(Im);
    o->dtheta1_plus_rad_s = ratio * o->dtheta1_minus_rad_s;
    o->impulse_ns[0] = imp[0] * o->dtheta1_minus_rad_s;
    o->impulse_ns[1] = imp[1] * o->dtheta1_minus_rad_s;
    o->impact_friction = o->impulse_ns[1] > 0 ? fabs(o->impulse_ns[0] / o->impulse_ns[1]) : (double)INFINITY;
    o->speed_m_s = o->period_s > 0 ? o->step_length_m / o->period_s : 0.0;
    if (o->why[0] == '\0' && o->zeta_min <= 0.0)
        snprintf(o->why, sizeof o->why, "zeta reaches %.4g <= 0: the walker stops and falls back", o->zeta_min);
    o->ok = o->why[0] == '\0';
    if (o->ok) {
        ref_ctl_cfg_t cfg;
        gait_zd_ref_cfg(p, &cfg);
        const double end = reduced_rk4(p, &cfg, &r, g->theta1_plus_rad, g->theta1_minus_rad, o->dtheta1_plus_rad_s, n);
        o->closure_rel = fabs(end - o->dtheta1_minus_rad_s) / o->dtheta1_minus_rad_s;
    }
    return 0;
}

int gait_zd_check_fact(const gait_t *g, const gait_zd_t *z, double g_m_s2, char *why, size_t why_len)
{
    const double fact = g->dtheta1_minus_rad_s;
    if (why != NULL && why_len > 0) why[0] = '\0';
    if (fact == 0.0 || !(fabs(g->facts.g_m_s2 - g_m_s2) < 1e-9)) return 0;
    if (!z->ok) {
        snprintf(why, why_len, "the file's fact dtheta1_minus %.6g rad/s belongs to no orbit: the gait has none (%s)",
                 fact, z->why);
        return -1;
    }
    const double orbit = z->dtheta1_minus_rad_s;
    if (fabs(fact - orbit) <= GAIT_ZD_FACT_REL_TOL * orbit) return 0;
    snprintf(why, why_len,
             "the file's fact dtheta1_minus %.6g rad/s is not the rate of its periodic orbit, %.6g rad/s at g = %g "
             "(they must agree within %g %%): the facts do not belong to these coefficients",
             fact, orbit, g_m_s2, 100.0 * GAIT_ZD_FACT_REL_TOL);
    return -1;
}
