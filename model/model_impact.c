/* model_impact.c - the rigid impact map: relabelling (7), closed form (8), extended-coordinate solve with impulse */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>

#include "model/model.h"

#define NE 5 /* extended coordinates (t1, t2, t3, x_st, z_st) */

/*
 * The 3x3 matrix of eq (8), evaluated at the PRE-impact angles; it includes the
 * relabelling (its rows are the post-impact labels). "lden" is l * den.
 * den = -3m - 4MH - 2MT + 2m cos(2t1 - 2t2) + 2MT cos(2t3 - 2t2) lies in
 * [-(5m + 4MH + 4MT), -(m + 4MH)]: never zero for valid parameters.
 */
void model_impact_matrix(const model_params_t *p, const double q_minus_rad[3], double delta[3][3])
{
    const double m = p->m_kg, mh = p->mh_kg, mt = p->mt_kg, r = p->r_m;
    const double t1 = q_minus_rad[0], t2 = q_minus_rad[1], t3 = q_minus_rad[2];
    const double den = -3.0 * m - 4.0 * mh - 2.0 * mt + 2.0 * m * cos(2.0 * t1 - 2.0 * t2) +
                       2.0 * mt * cos(-2.0 * t2 + 2.0 * t3);
    const double lden = p->l_m * den;
    const double k = 2.0 * m + 2.0 * mh + 2.0 * mt;
    delta[0][0] = (2.0 * mt * cos(-t1 + 2.0 * t3 - t2) - (2.0 * m + 4.0 * mh + 2.0 * mt) * cos(t1 - t2)) / den;
    delta[0][1] = m / den;
    delta[0][2] = 0.0;
    delta[1][0] = (m - (4.0 * m + 4.0 * mh + 2.0 * mt) * cos(2.0 * t1 - 2.0 * t2) + 2.0 * mt * cos(2.0 * t1 - 2.0 * t3)) / den;
    delta[1][1] = 2.0 * m * cos(t1 - t2) / den;
    delta[1][2] = 0.0;
    delta[2][0] = r * (k * cos(t3 + t1 - 2.0 * t2) - k * cos(-t1 + t3) + m * cos(-3.0 * t1 + 2.0 * t2 + t3)) / lden;
    delta[2][1] = -r * m * cos(-t2 + t3) / lden;
    delta[2][2] = 1.0;
}

/* Gaussian elimination with partial pivoting on a fixed 5x5 system A x = b (A, b destroyed).
 * Returns 0, or -1 when a pivot is zero or not finite. */
static int solve5(double A[NE][NE], double b[NE], double x[NE])
{
    for (int k = 0; k < NE; k++) {
        int piv = k;
        for (int i = k + 1; i < NE; i++) {
            if (fabs(A[i][k]) > fabs(A[piv][k])) piv = i;
        }
        if (!(fabs(A[piv][k]) > 1e-300) || !isfinite(A[piv][k])) return -1;
        if (piv != k) {
            for (int j = 0; j < NE; j++) {
                const double t = A[k][j];
                A[k][j] = A[piv][j];
                A[piv][j] = t;
            }
            const double t = b[k];
            b[k] = b[piv];
            b[piv] = t;
        }
        for (int i = k + 1; i < NE; i++) {
            const double f = A[i][k] / A[k][k];
            for (int j = k; j < NE; j++) A[i][j] -= f * A[k][j];
            b[i] -= f * b[k];
        }
    }
    for (int i = NE - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < NE; j++) s -= A[i][j] * x[j];
        x[i] = s / A[i][i];
    }
    return 0;
}

/* Extended inertia matrix De(q) of (t1, t2, t3, x_st, z_st) = sum_i m_i Je_i' Je_i, where
 * each mass's position is (x_st, z_st) + p_i(q). Its q block is D (eq 3). */
static void extended_inertia(const model_params_t *p, const double q[3], double De[NE][NE])
{
    const double r = p->r_m, m = p->m_kg;
    double D[3][3];
    model_D(p, q, D);
    for (int i = 0; i < NE; i++) {
        for (int j = 0; j < NE; j++) De[i][j] = 0.0;
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) De[i][j] = D[i][j];
    }
    /* sum_i m_i d p_i / d q_j (the coupling of each angle with a translation of the foot) */
    const double k1 = (1.5 * m + p->mh_kg + p->mt_kg) * r;
    const double cpl[3][2] = {
        {k1 * cos(q[0]), -k1 * sin(q[0])},
        {-0.5 * m * r * cos(q[1]), 0.5 * m * r * sin(q[1])},
        {p->mt_kg * p->l_m * cos(q[2]), -p->mt_kg * p->l_m * sin(q[2])},
    };
    for (int j = 0; j < 3; j++) {
        for (int k = 0; k < 2; k++) {
            De[j][3 + k] = cpl[j][k];
            De[3 + k][j] = cpl[j][k];
        }
    }
    De[3][3] = De[4][4] = 2.0 * m + p->mh_kg + p->mt_kg;
}

/*
 * De (dqe+ - dqe-) = E' F, E dqe+ = 0, E = d(swing-foot position)/d qe, dqe- = (dq-, 0, 0).
 * E dqe+ = 0 fixes the old stance foot's post-impact velocity as a function of dq+:
 * dqe+ = T dq+ with rows (I3; -(r c1, -r c2, 0); -(-r s1, r s2, 0)). Unknowns (dq+, Fx, Fz):
 * [De T, -E'] (dq+, F) = De dqe-, a 5x5 system. The result is relabelled with R (eq 7).
 */
model_err_t model_impact_extended(const model_params_t *p, const double q_minus_rad[3],
                                  const double dq_minus_rad_s[3], double dq_plus_rad_s[3],
                                  double impulse_ns[2])
{
    if (p == NULL || q_minus_rad == NULL || dq_minus_rad_s == NULL || dq_plus_rad_s == NULL || impulse_ns == NULL)
        return MODEL_ENULL;
    const model_err_t pe = model_params_validate(p);
    if (pe != MODEL_OK) return pe;
    const double r = p->r_m, c1 = cos(q_minus_rad[0]), s1 = sin(q_minus_rad[0]);
    const double c2 = cos(q_minus_rad[1]), s2 = sin(q_minus_rad[1]);
    double De[NE][NE], A[NE][NE], b[NE], x[NE];
    extended_inertia(p, q_minus_rad, De);
    const double Tm[NE][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-r * c1, r * c2, 0}, {r * s1, -r * s2, 0}};
    const double E[2][NE] = {{r * c1, -r * c2, 0, 1, 0}, {-r * s1, r * s2, 0, 0, 1}};
    for (int i = 0; i < NE; i++) {
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < NE; k++) s += De[i][k] * Tm[k][j];
            A[i][j] = s;
        }
        A[i][3] = -E[0][i];
        A[i][4] = -E[1][i];
        b[i] = De[i][0] * dq_minus_rad_s[0] + De[i][1] * dq_minus_rad_s[1] + De[i][2] * dq_minus_rad_s[2];
    }
    if (solve5(A, b, x) != 0) return MODEL_EIMPACT;
    for (int i = 0; i < NE; i++) {
        if (!isfinite(x[i])) return MODEL_EIMPACT;
    }
    dq_plus_rad_s[0] = x[1]; /* R (eq 7): the old swing leg is the new stance leg */
    dq_plus_rad_s[1] = x[0];
    dq_plus_rad_s[2] = x[2];
    impulse_ns[0] = x[3];
    impulse_ns[1] = x[4];
    return MODEL_OK;
}

/* q+ = R q- (eq 7), dq+ = Delta(q-) dq- (eq 8), impulse from the extended solve. */
model_err_t model_impact(const model_params_t *p, const double q_minus_rad[3], const double dq_minus_rad_s[3],
                         double q_plus_rad[3], double dq_plus_rad_s[3], double impulse_ns[2])
{
    if (q_plus_rad == NULL || dq_plus_rad_s == NULL) return MODEL_ENULL;
    double dq_ext[3];
    const model_err_t e = model_impact_extended(p, q_minus_rad, dq_minus_rad_s, dq_ext, impulse_ns);
    if (e != MODEL_OK) return e;
    double delta[3][3];
    model_impact_matrix(p, q_minus_rad, delta);
    for (int i = 0; i < 3; i++) {
        dq_plus_rad_s[i] = delta[i][0] * dq_minus_rad_s[0] + delta[i][1] * dq_minus_rad_s[1] +
                           delta[i][2] * dq_minus_rad_s[2];
        if (!isfinite(dq_plus_rad_s[i])) return MODEL_EIMPACT;
    }
    q_plus_rad[0] = q_minus_rad[1];
    q_plus_rad[1] = q_minus_rad[0];
    q_plus_rad[2] = q_minus_rad[2];
    return MODEL_OK;
}
