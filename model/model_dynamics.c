/* model_dynamics.c - the walker's single-support dynamics in double: D, C, C dq, G, B u, D^-1 b, eq (1) */
/* SPDX-License-Identifier: MIT */
#include <math.h>

#include "model/model.h"

/* Inertia matrix D(q), eq (3). D23 = D32 = 0. */
void model_D(const model_params_t *p, const double q_rad[3], double D[3][3])
{
    const double r = p->r_m, l = p->l_m, m = p->m_kg;
    const double d12 = -0.5 * m * r * r * cos(q_rad[0] - q_rad[1]);
    const double d13 = p->mt_kg * r * l * cos(q_rad[0] - q_rad[2]);
    D[0][0] = (1.25 * m + p->mh_kg + p->mt_kg) * r * r;
    D[0][1] = d12;
    D[0][2] = d13;
    D[1][0] = d12;
    D[1][1] = 0.25 * m * r * r;
    D[1][2] = 0.0;
    D[2][0] = d13;
    D[2][1] = 0.0;
    D[2][2] = p->mt_kg * l * l;
}

/* The Coriolis/centrifugal matrix C(q, dq), eq (4): four non-zero entries. */
void model_C(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double C[3][3])
{
    const double k12 = 0.5 * p->m_kg * p->r_m * p->r_m * sin(q_rad[0] - q_rad[1]);
    const double k13 = p->mt_kg * p->r_m * p->l_m * sin(q_rad[0] - q_rad[2]);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) C[i][j] = 0.0;
    }
    C[0][1] = -k12 * dq_rad_s[1];
    C[0][2] = k13 * dq_rad_s[2];
    C[1][0] = k12 * dq_rad_s[0];
    C[2][0] = -k13 * dq_rad_s[0];
}

/* C(q, dq) dq, eq (4), without forming C:
 * (-1/2 m r^2 s12 dq2^2 + MT r l s13 dq3^2, 1/2 m r^2 s12 dq1^2, -MT r l s13 dq1^2). */
void model_Cdq(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double cdq[3])
{
    const double k12 = 0.5 * p->m_kg * p->r_m * p->r_m * sin(q_rad[0] - q_rad[1]);
    const double k13 = p->mt_kg * p->r_m * p->l_m * sin(q_rad[0] - q_rad[2]);
    const double w1 = dq_rad_s[0] * dq_rad_s[0];
    cdq[0] = -k12 * dq_rad_s[1] * dq_rad_s[1] + k13 * dq_rad_s[2] * dq_rad_s[2];
    cdq[1] = k12 * w1;
    cdq[2] = -k13 * w1;
}

/* Gravity vector G(q) = dV/dq, eq (5). */
void model_G(const model_params_t *p, const double q_rad[3], double G[3])
{
    const double g = p->g_m_s2, r = p->r_m;
    G[0] = -0.5 * g * (2.0 * p->mh_kg + 3.0 * p->m_kg + 2.0 * p->mt_kg) * r * sin(q_rad[0]);
    G[1] = 0.5 * g * p->m_kg * r * sin(q_rad[1]);
    G[2] = -g * p->mt_kg * p->l_m * sin(q_rad[2]);
}

/* B u with B = [-1 0; 0 -1; 1 1], eq (6). */
void model_Bu(const double u_nm[2], double bu[3])
{
    bu[0] = -u_nm[0];
    bu[1] = -u_nm[1];
    bu[2] = u_nm[0] + u_nm[1];
}

/*
 * D x = b in closed form. With D = [a e f; e d2 0; f 0 d3] (eq 3, D23 = 0):
 * det D = a d2 d3 - e^2 d3 - f^2 d2 and D^-1 = adj(D) / det D with
 * adj = [d2 d3, -e d3, -f d2; -e d3, a d3 - f^2, e f; -f d2, e f, a d2 - e^2].
 * One division. det D > 0 for valid parameters (D is positive definite).
 */
void model_solve_D(const model_params_t *p, const double q_rad[3], const double b[3], double x[3])
{
    double D[3][3];
    model_D(p, q_rad, D);
    const double a = D[0][0], e = D[0][1], f = D[0][2], d2 = D[1][1], d3 = D[2][2];
    const double det = a * d2 * d3 - e * e * d3 - f * f * d2;
    const double inv_det = 1.0 / det;
    const double c11 = d2 * d3, c12 = -e * d3, c13 = -f * d2;
    const double c22 = a * d3 - f * f, c23 = e * f, c33 = a * d2 - e * e;
    x[0] = (c11 * b[0] + c12 * b[1] + c13 * b[2]) * inv_det;
    x[1] = (c12 * b[0] + c22 * b[1] + c23 * b[2]) * inv_det;
    x[2] = (c13 * b[0] + c23 * b[1] + c33 * b[2]) * inv_det;
}

/* Forward dynamics, eq (1): ddq = D^-1 (B u - C dq - G). */
void model_qddot(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3],
                 const double u_nm[2], double ddq_rad_s2[3])
{
    double bu[3], cdq[3], G[3], rhs[3];
    model_Bu(u_nm, bu);
    model_Cdq(p, q_rad, dq_rad_s, cdq);
    model_G(p, q_rad, G);
    for (int i = 0; i < 3; i++) rhs[i] = bu[i] - cdq[i] - G[i];
    model_solve_D(p, q_rad, rhs, ddq_rad_s2);
}
