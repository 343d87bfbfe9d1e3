/* gait_opt.c - design of a hybrid-invariant, periodic, stable Bezier gait by constrained optimisation (NLopt COBYLA) */
/* SPDX-License-Identifier: MIT */
#include "host_sim/gait_opt.h"

#include <math.h>
#include <nlopt.h>
#include <string.h>

#include "host_sim/gait_textbook.h"

#define NX_MAX (2 * GAIT_D_MAX_DEGREE - 3)
#define GAIT_OPT_MARGIN 1e-3

void gait_opt_cfg_default(gait_opt_cfg_t *c)
{
    c->degree = 5;
    c->p = MODEL_PARAMS_DEFAULT;
    c->n_intervals = 200;
    c->max_evals = 4000;
    c->u_peak_nm = 55.0;
    c->delta2_max = 0.8;
    c->delta2_min = 0.05;
    c->dtheta1_min_rad_s = 0.6;
    c->clearance_m = 0.02;
    c->mid_slope_max = -1.15;
    c->foot_rate_min = 0.15;
    c->friction_max = 0.5;
    c->stance_fz_min_n = 50.0;
    c->det_min = 0.2;
    c->speed_min_m_s = 0.5;
}

static const char *const CON_NAMES[GAIT_OPT_NCON] = {
    "delta2 <= max", "delta2 >= min", "stance rate >= min", "clearance", "foot never below ground",
    "mid-stance slope", "new swing foot lifts", "foot lands moving down", "impact friction / Fz > 0",
    "stance friction", "stance Fz", "peak torque", "det LgLfh", "speed",
};
const char *gait_opt_con_name(int i) { return (i >= 0 && i < GAIT_OPT_NCON) ? CON_NAMES[i] : "?"; }

double gait_opt_constraints(const gait_opt_cfg_t *k, const gait_zd_t *z, double c[GAIT_OPT_NCON])
{
    const double imp_fr = z->impulse_ns[1] > 0 ? z->impact_friction : 10.0 - z->impulse_ns[1];
    c[0] = z->delta2 - k->delta2_max;
    c[1] = k->delta2_min - z->delta2;
    c[2] = k->dtheta1_min_rad_s - (z->zeta_min > 0 ? z->min_dtheta1_rad_s : -sqrt(-2.0 * z->zeta_min) / 30.0);
    c[3] = (k->clearance_m - z->min_clearance_m) / 0.01;
    c[4] = -(z->min_height_m + 1e-9) / 0.01;
    c[5] = z->mid_slope - k->mid_slope_max;
    c[6] = k->foot_rate_min - z->liftoff_rate;
    c[7] = k->foot_rate_min - z->landing_rate;
    c[8] = fmin(imp_fr, 20.0) - k->friction_max;
    c[9] = fmin(z->stance_friction_max, 20.0) - k->friction_max;
    c[10] = (k->stance_fz_min_n - z->stance_fz_min_n) / 100.0;
    c[11] = (fmax(z->peak_u_nm[0], z->peak_u_nm[1]) - k->u_peak_nm) / 10.0;
    c[12] = (k->det_min - z->det_min_abs) / 0.1;
    c[13] = (k->speed_min_m_s - z->speed_m_s) / 0.1;
    double worst = -(double)INFINITY;
    for (int i = 0; i < GAIT_OPT_NCON; i++) {
        if (!isfinite(c[i])) c[i] = 100.0;
        worst = fmax(worst, c[i]);
    }
    return worst;
}

static int nx_of(int M) { return 2 * M - 3; }
static int solved_swing_index(int M) { return M / 2; }

/* x -> gait: free coefficients, then invariance (alpha_0, alpha_1), then the mid-stance touch. */
static int x_to_gait(int M, const model_params_t *p, const double *x, gait_t *g)
{
    memset(g, 0, sizeof *g);
    g->degree = M;
    g->theta1_minus_rad = x[0];
    g->theta1_plus_rad = -x[0];
    int j = 1;
    for (int i = 2; i <= M; i++) g->alpha_rad[0][i] = x[j++];
    const int ks = solved_swing_index(M);
    for (int i = 2; i <= M - 1; i++)
        if (i != ks) g->alpha_rad[1][i] = x[j++];
    if (gait_zd_make_invariant(g, p) != 0) return -1;
    /* b_swing(1/2) = 0 (theta1 = 0 at s = 1/2): every Bernstein basis is C(M,i)/2^M there */
    double acc = 0.0, bin[GAIT_D_MAX_DEGREE + 1];
    bin[0] = 1.0;
    for (int i = 1; i <= M; i++) bin[i] = bin[i - 1] * (M - i + 1) / i;
    for (int i = 0; i <= M; i++)
        if (i != ks) acc += bin[i] * g->alpha_rad[1][i];
    g->alpha_rad[1][ks] = -acc / bin[ks];
    memcpy(g->name, "default", 8);
    return 0;
}

static void gait_to_x(const gait_t *g, double *x)
{
    const int M = g->degree, ks = solved_swing_index(M);
    int j = 1;
    x[0] = g->theta1_minus_rad;
    for (int i = 2; i <= M; i++) x[j++] = g->alpha_rad[0][i];
    for (int i = 2; i <= M - 1; i++)
        if (i != ks) x[j++] = g->alpha_rad[1][i];
}

/* Least-squares Bezier fit of degree M to a degree-5 Bezier (exact when M >= 5). */
static void refit(const double *a5, int M, double *a)
{
    double A[7][8] = {{0}};
    for (int n = 0; n <= 60; n++) {
        const double s = n / 60.0;
        double b5[3], basis[7];
        ref_bezier(a5, 5, s, b5);
        for (int i = 0; i <= M; i++) {
            double e[7] = {0};
            e[i] = 1.0;
            double bb[3];
            ref_bezier(e, M, s, bb);
            basis[i] = bb[0];
        }
        for (int i = 0; i <= M; i++) {
            for (int j = 0; j <= M; j++) A[i][j] += basis[i] * basis[j];
            A[i][M + 1] += basis[i] * b5[0];
        }
    }
    for (int c = 0; c <= M; c++) /* Gauss-Jordan; the Bernstein Gram matrix is SPD */
        for (int r = 0; r <= M; r++) {
            if (r == c) continue;
            const double f = A[r][c] / A[c][c];
            for (int j = c; j <= M + 1; j++) A[r][j] -= f * A[c][j];
        }
    for (int i = 0; i <= M; i++) a[i] = A[i][M + 1] / A[i][i];
}

int gait_opt_start(const gait_opt_cfg_t *cfg, gait_t *g)
{
    gait_t book;
    double x[NX_MAX] = {0};
    if (cfg->degree < 4 || cfg->degree > GAIT_D_MAX_DEGREE) return -1;
    gait_book(&book);
    *g = book;
    g->degree = cfg->degree;
    for (int k = 0; k < 2; k++) refit(book.alpha_rad[k], cfg->degree, g->alpha_rad[k]);
    gait_to_x(g, x);
    return x_to_gait(cfg->degree, &cfg->p, x, g);
}

typedef struct {
    const gait_opt_cfg_t *cfg;
    double x[NX_MAX], c[GAIT_OPT_NCON], obj;
    int have, evals;
    double best_x[NX_MAX], best_obj, best_viol;
    FILE *progress;
} ctx_t;

/* Evaluate (cached on x): objective int u^2 dt per metre, and the constraints. */
static void evaluate(ctx_t *k, const double *x)
{
    const int n = nx_of(k->cfg->degree);
    if (k->have && memcmp(x, k->x, sizeof(double) * (size_t)n) == 0) return;
    memcpy(k->x, x, sizeof(double) * (size_t)n);
    k->have = 1;
    k->evals++;
    gait_t g;
    gait_zd_t z;
    if (x_to_gait(k->cfg->degree, &k->cfg->p, x, &g) != 0 || gait_zd_analyse(&g, &k->cfg->p, k->cfg->n_intervals, &z) != 0) {
        for (int i = 0; i < GAIT_OPT_NCON; i++) k->c[i] = 100.0;
        k->obj = 1e3;
        return;
    }
    (void)gait_opt_constraints(k->cfg, &z, k->c); /* fills k->c; the worst is taken below, with the margin */
    /* search with a small margin so that the fine-grid re-analysis still meets every limit */
    /* (not on "foot never below ground": it is exactly 0 at the touches by construction) */
    double viol = -(double)INFINITY;
    for (int i = 0; i < GAIT_OPT_NCON; i++) {
        if (i != 4) k->c[i] += GAIT_OPT_MARGIN;
        viol = fmax(viol, k->c[i]);
    }
    k->obj = z.u2_int_nm2_s / z.step_length_m / 1000.0;
    if (!isfinite(k->obj)) k->obj = 1e3;
    /* best: feasible with the lowest objective, else the least violation */
    const int better = (viol <= 0 && (k->best_viol > 0 || k->obj < k->best_obj)) || (k->best_viol > 0 && viol < k->best_viol);
    if (better) {
        memcpy(k->best_x, x, sizeof(double) * (size_t)n);
        k->best_obj = k->obj;
        k->best_viol = fmax(viol, 0.0);
    }
    if (k->progress && k->evals % 250 == 0)
        fprintf(k->progress, "  eval %5d: cost %.4f (kN^2 m s / m), worst constraint %+.4f; best %.4f (%s)\n", k->evals,
                k->obj, viol, k->best_obj, k->best_viol <= 0 ? "feasible" : "infeasible");
}

static double objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    ctx_t *k = data;
    evaluate(k, x);
    return k->obj;
}

static void constraints(unsigned m, double *res, unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad;
    ctx_t *k = data;
    evaluate(k, x);
    memcpy(res, k->c, sizeof(double) * m);
}

static nlopt_result run_cobyla(ctx_t *k, double *x, double step)
{
    const int n = nx_of(k->cfg->degree);
    double lb[NX_MAX], ub[NX_MAX], dx[NX_MAX], tol[GAIT_OPT_NCON], f;
    lb[0] = 0.2;
    ub[0] = 0.45;
    dx[0] = step * 0.5;
    for (int i = 1; i < n; i++) {
        lb[i] = -1.5;
        ub[i] = 1.5;
        dx[i] = step;
    }
    for (int i = 0; i < GAIT_OPT_NCON; i++) tol[i] = 1e-8;
    nlopt_opt o = nlopt_create(NLOPT_LN_COBYLA, (unsigned)n);
    if (!o) return NLOPT_FAILURE;
    nlopt_set_lower_bounds(o, lb);
    nlopt_set_upper_bounds(o, ub);
    nlopt_set_min_objective(o, objective, k);
    nlopt_add_inequality_mconstraint(o, GAIT_OPT_NCON, constraints, k, tol);
    nlopt_set_initial_step(o, dx);
    nlopt_set_xtol_abs1(o, 1e-7);
    nlopt_set_maxeval(o, k->cfg->max_evals / 2);
    nlopt_result r = nlopt_optimize(o, x, &f);
    nlopt_destroy(o);
    return r;
}

int gait_opt_run(const gait_opt_cfg_t *cfg, gait_t *out, gait_zd_t *zd, FILE *progress)
{
    ctx_t k;
    gait_t g;
    double x[NX_MAX], c[GAIT_OPT_NCON];
    memset(&k, 0, sizeof k);
    k.cfg = cfg;
    k.best_obj = (double)INFINITY;
    k.best_viol = (double)INFINITY;
    k.progress = progress;
    if (gait_opt_start(cfg, &g) != 0) return -1;
    gait_to_x(&g, x);
    nlopt_result r1 = run_cobyla(&k, x, 0.05);
    if (progress) fprintf(progress, "  pass 1: %s after %d evaluations\n", nlopt_result_to_string(r1), k.evals);
    memcpy(x, k.best_x, sizeof x);
    nlopt_result r2 = run_cobyla(&k, x, 0.005);
    if (progress) fprintf(progress, "  pass 2: %s after %d evaluations\n", nlopt_result_to_string(r2), k.evals);
    if (r1 < 0 && r2 < 0) return -1;
    if (x_to_gait(cfg->degree, &cfg->p, k.best_x, out) != 0) return -1;
    if (gait_zd_analyse(out, &cfg->p, 1000, zd) != 0) return -1;
    return gait_opt_constraints(cfg, zd, c) <= 0 && zd->ok ? 0 : 1;
}
