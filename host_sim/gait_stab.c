/* gait_stab.c - closed-loop Poincare map (plant + reference controller): fixed point by Newton, eigenvalues */
/* SPDX-License-Identifier: MIT */
#include "host_sim/gait_stab.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define N GAIT_STAB_N

void gait_stab_cfg_default(gait_stab_cfg_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    ref_ctl_cfg_default(&cfg->ctl);
    plant_config_default(&cfg->plant);
    cfg->max_step_s = 5.0;
}

void gait_stab_to_section(const gait_stab_cfg_t *cfg, const double q[3], const double dq[3], double x[N])
{
    x[0] = cfg->plant.rule == PLANT_RULE_THETA ? q[1] : q[0];
    x[1] = q[2];
    x[2] = dq[0];
    x[3] = dq[1];
    x[4] = dq[2];
}

void gait_stab_from_section(const gait_stab_cfg_t *cfg, const double x[N], double q[3], double dq[3])
{
    if (cfg->plant.rule == PLANT_RULE_THETA) {
        q[0] = cfg->plant.theta1d_rad;
        q[1] = x[0];
    } else {
        q[0] = x[0];
        q[1] = -x[0];
    }
    q[2] = x[1];
    dq[0] = x[2];
    dq[1] = x[3];
    dq[2] = x[4];
}

int gait_stab_map(const gait_stab_cfg_t *cfg, const double x[N], double xnext[N], gait_stab_step_t *info)
{
    static plant_t plant; /* large (impact and event logs): one instance, not thread-safe */
    plant_state_t s0;
    double qm[3], dqm[3], imp[2];
    memset(info, 0, sizeof *info);
    gait_stab_from_section(cfg, x, qm, dqm);
    memset(&s0, 0, sizeof s0);
    if (model_impact(&cfg->plant.model, qm, dqm, s0.q_rad, s0.dq_rad_s, imp) != MODEL_OK) {
        snprintf(info->why, sizeof info->why, "impact map failed");
        return -1;
    }
    s0.stance_leg = PLANT_LEG_A;
    if (plant_init(&plant, &cfg->plant, &s0) != PLANT_OK) {
        snprintf(info->why, sizeof info->why, "%s", plant_fall_message(&plant));
        return -1;
    }
    const double dt = cfg->plant.h_s;
    const long max_ticks = (long)(cfg->max_step_s / dt) + 1;
    for (long k = 0; k < max_ticks && plant_impact_count(&plant) == 0; k++) {
        ref_real_t u[2], tau[2];
        (void)ref_ctl_step(&cfg->gait, &cfg->ctl, plant.s.q_rad, plant.s.dq_rad_s, u, NULL);
        tau[plant.s.stance_leg] = u[0];
        tau[1 - plant.s.stance_leg] = u[1];
        if (plant_step(&plant, dt, tau) != PLANT_OK && plant_impact_count(&plant) == 0) {
            snprintf(info->why, sizeof info->why, "fell: %s", plant_fall_message(&plant));
            return -1;
        }
    }
    if (plant_impact_count(&plant) == 0) {
        snprintf(info->why, sizeof info->why, "no impact within %.3g s", cfg->max_step_s);
        return -1;
    }
    const plant_impact_t *im = plant_impact_get(&plant, 0);
    info->period_s = im->t_s;
    info->step_length_m = im->step_length_m;
    info->peak_u_nm[0] = im->peak_u_nm[0];
    info->peak_u_nm[1] = im->peak_u_nm[1];
    info->invalid = im->invalid;
    gait_stab_to_section(cfg, im->q_minus_rad, im->dq_minus_rad_s, xnext);
    return 0;
}

/* Solve A d = b (N x N) by Gaussian elimination with partial pivoting; -1 if singular. */
static int solve(double A[N][N], const double b[N], double d[N])
{
    double M[N][N + 1];
    for (int i = 0; i < N; i++) {
        memcpy(M[i], A[i], sizeof A[i]);
        M[i][N] = b[i];
    }
    for (int c = 0; c < N; c++) {
        int piv = c;
        for (int r = c + 1; r < N; r++)
            if (fabs(M[r][c]) > fabs(M[piv][c])) piv = r;
        if (fabs(M[piv][c]) < 1e-14) return -1;
        for (int j = 0; j <= N; j++) {
            const double t = M[c][j];
            M[c][j] = M[piv][j];
            M[piv][j] = t;
        }
        for (int r = 0; r < N; r++) {
            if (r == c) continue;
            const double f = M[r][c] / M[c][c];
            for (int j = c; j <= N; j++) M[r][j] -= f * M[c][j];
        }
    }
    for (int i = 0; i < N; i++) d[i] = M[i][N] / M[i][i];
    return 0;
}

static int jacobian(const gait_stab_cfg_t *cfg, const double x[N], double J[N][N])
{
    gait_stab_step_t info;
    for (int j = 0; j < N; j++) {
        double xp[N], xm[N], fp[N], fm[N];
        const double h = 1e-6;
        memcpy(xp, x, sizeof xp);
        memcpy(xm, x, sizeof xm);
        xp[j] += h;
        xm[j] -= h;
        if (gait_stab_map(cfg, xp, fp, &info) != 0 || gait_stab_map(cfg, xm, fm, &info) != 0) return -1;
        for (int i = 0; i < N; i++) J[i][j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    return 0;
}

int gait_stab_fixed_point(const gait_stab_cfg_t *cfg, double x[N], double J[N][N], int max_iter, double *residual)
{
    gait_stab_step_t info;
    for (int it = 1; it <= max_iter; it++) {
        double fx[N], r[N], A[N][N], d[N], res = 0.0;
        if (gait_stab_map(cfg, x, fx, &info) != 0) return -1;
        for (int i = 0; i < N; i++) {
            r[i] = fx[i] - x[i];
            res = fmax(res, fabs(r[i]));
        }
        if (jacobian(cfg, x, J) != 0) return -1;
        *residual = res;
        if (res < 1e-10) return it;
        for (int i = 0; i < N; i++)
            for (int j = 0; j < N; j++) A[i][j] = J[i][j] - (i == j ? 1.0 : 0.0);
        if (solve(A, r, d) != 0) return -1;
        for (int i = 0; i < N; i++) x[i] -= d[i];
    }
    return -1;
}

/* Eigenvalues: characteristic polynomial by Faddeev-LeVerrier, roots by Durand-Kerner,
 * iterated to a step below 1e-15. Adequate for the 5x5 maps here (test: known spectra). */
int gait_stab_eigenvalues(double A[N][N], double re[N], double im[N])
{
    double Mk[N][N], AM[N][N], c[N + 1];
    memset(Mk, 0, sizeof Mk);
    c[N] = 1.0; /* p(l) = l^N + c[N-1] l^(N-1) + ... + c[0] */
    for (int k = 1; k <= N; k++) {
        for (int i = 0; i < N; i++) /* M_k = A M_{k-1} + c_{N-k+1} I */
            for (int j = 0; j < N; j++) {
                double s = 0.0;
                for (int l = 0; l < N; l++) s += A[i][l] * Mk[l][j];
                AM[i][j] = s + (i == j ? c[N - k + 1] : 0.0);
            }
        memcpy(Mk, AM, sizeof Mk);
        double tr = 0.0;
        for (int i = 0; i < N; i++)
            for (int l = 0; l < N; l++) tr += A[i][l] * Mk[l][i];
        c[N - k] = -tr / k;
    }
    double complex z[N];
    for (int i = 0; i < N; i++) z[i] = cpow(0.4 + 0.9 * (double complex)I, (double)i);
    for (int it = 0; it < 2000; it++) {
        double moved = 0.0;
        for (int i = 0; i < N; i++) {
            double complex p = 1.0, den = 1.0;
            for (int k = N - 1; k >= 0; k--) p = p * z[i] + c[k];
            for (int j = 0; j < N; j++)
                if (j != i) den *= z[i] - z[j];
            if (cabs(den) == 0.0) den = 1e-12;
            const double complex step = p / den;
            z[i] -= step;
            moved = fmax(moved, cabs(step));
        }
        if (moved < 1e-15) break;
    }
    for (int i = 0; i < N; i++) {
        if (!isfinite(creal(z[i])) || !isfinite(cimag(z[i]))) return -1;
        re[i] = creal(z[i]);
        im[i] = fabs(cimag(z[i])) < 1e-12 ? 0.0 : cimag(z[i]);
    }
    return 0;
}
