/* model_kinematics.c - positions, velocities, energy and angular momentum of the walker's point masses */
/* SPDX-License-Identifier: MIT */
#include <math.h>

#include "model/model.h"

/*
 * Geometry (model.h, docs/model.md "Conventions"), stance foot at the origin, x forward, z up:
 *   stance-leg mass m  at (r/2)(sin t1, cos t1)
 *   hip mass MH        at r (sin t1, cos t1)
 *   torso mass MT      at hip + l (sin t3, cos t3)
 *   swing-leg mass m   at hip - (r/2)(sin t2, cos t2)
 *   swing foot         at r (sin t1 - sin t2, cos t1 - cos t2)
 *
 * Angular momentum sign: H_P = sum_i m_i [ (z_i - z_P) vx_i - (x_i - x_P) vz_i ],
 * i.e. positive in the sense of increasing theta (a rotation from +z toward +x:
 * clockwise when drawn with x to the right and z up, "pitching forward"). With this
 * sign a lone point mass at distance d from P turning at dtheta has H = m d^2 dtheta,
 * and about the stance foot H = sum_j (D dq)_j (rotation of the whole robot).
 */

#define NMASS 4

typedef struct {
    double m_kg[NMASS];
    double pos_m[NMASS][2];
    double vel_m_s[NMASS][2];
} masses_t;

static void masses(const model_params_t *p, const double q[3], const double dq[3], masses_t *out)
{
    const double r = p->r_m, l = p->l_m;
    const double s1 = sin(q[0]), c1 = cos(q[0]), s2 = sin(q[1]), c2 = cos(q[1]);
    const double s3 = sin(q[2]), c3 = cos(q[2]);
    const double hx = r * s1, hz = r * c1, hvx = r * c1 * dq[0], hvz = -r * s1 * dq[0];
    out->m_kg[0] = p->m_kg;
    out->pos_m[0][0] = 0.5 * hx;
    out->pos_m[0][1] = 0.5 * hz;
    out->vel_m_s[0][0] = 0.5 * hvx;
    out->vel_m_s[0][1] = 0.5 * hvz;
    out->m_kg[1] = p->mh_kg;
    out->pos_m[1][0] = hx;
    out->pos_m[1][1] = hz;
    out->vel_m_s[1][0] = hvx;
    out->vel_m_s[1][1] = hvz;
    out->m_kg[2] = p->mt_kg;
    out->pos_m[2][0] = hx + l * s3;
    out->pos_m[2][1] = hz + l * c3;
    out->vel_m_s[2][0] = hvx + l * c3 * dq[2];
    out->vel_m_s[2][1] = hvz - l * s3 * dq[2];
    out->m_kg[3] = p->m_kg;
    out->pos_m[3][0] = hx - 0.5 * r * s2;
    out->pos_m[3][1] = hz - 0.5 * r * c2;
    out->vel_m_s[3][0] = hvx - 0.5 * r * c2 * dq[1];
    out->vel_m_s[3][1] = hvz + 0.5 * r * s2 * dq[1];
}

void model_hip_pos(const model_params_t *p, const double q_rad[3], double xz_m[2])
{
    xz_m[0] = p->r_m * sin(q_rad[0]);
    xz_m[1] = p->r_m * cos(q_rad[0]);
}

void model_hip_vel(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double v_m_s[2])
{
    v_m_s[0] = p->r_m * cos(q_rad[0]) * dq_rad_s[0];
    v_m_s[1] = -p->r_m * sin(q_rad[0]) * dq_rad_s[0];
}

void model_swing_foot_pos(const model_params_t *p, const double q_rad[3], double xz_m[2])
{
    xz_m[0] = p->r_m * (sin(q_rad[0]) - sin(q_rad[1]));
    xz_m[1] = p->r_m * (cos(q_rad[0]) - cos(q_rad[1]));
}

void model_swing_foot_vel(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double v_m_s[2])
{
    v_m_s[0] = p->r_m * (cos(q_rad[0]) * dq_rad_s[0] - cos(q_rad[1]) * dq_rad_s[1]);
    v_m_s[1] = p->r_m * (-sin(q_rad[0]) * dq_rad_s[0] + sin(q_rad[1]) * dq_rad_s[1]);
}

void model_torso_pos(const model_params_t *p, const double q_rad[3], double xz_m[2])
{
    xz_m[0] = p->r_m * sin(q_rad[0]) + p->l_m * sin(q_rad[2]);
    xz_m[1] = p->r_m * cos(q_rad[0]) + p->l_m * cos(q_rad[2]);
}

/* T = 1/2 dq' D(q) dq, with D of eq (3). */
double model_kinetic_j(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3])
{
    double D[3][3];
    model_D(p, q_rad, D);
    double t = 0.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) t += dq_rad_s[i] * D[i][j] * dq_rad_s[j];
    }
    return 0.5 * t;
}

/* V = g [(3/2 m + MH + MT) r cos t1 - 1/2 m r cos t2 + MT l cos t3] (G = dV/dq, eq 5). */
double model_potential_j(const model_params_t *p, const double q_rad[3])
{
    const double r = p->r_m;
    return p->g_m_s2 * ((1.5 * p->m_kg + p->mh_kg + p->mt_kg) * r * cos(q_rad[0]) -
                        0.5 * p->m_kg * r * cos(q_rad[1]) + p->mt_kg * p->l_m * cos(q_rad[2]));
}

double model_energy_j(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3])
{
    return model_kinetic_j(p, q_rad, dq_rad_s) + model_potential_j(p, q_rad);
}

static double ang_mom_about(const model_params_t *p, const double q[3], const double dq[3], const double at_m[2])
{
    masses_t ms;
    masses(p, q, dq, &ms);
    double h = 0.0;
    for (int i = 0; i < NMASS; i++) {
        const double dx = ms.pos_m[i][0] - at_m[0], dz = ms.pos_m[i][1] - at_m[1];
        h += ms.m_kg[i] * (dz * ms.vel_m_s[i][0] - dx * ms.vel_m_s[i][1]);
    }
    return h;
}

double model_ang_mom_stance(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3])
{
    const double origin[2] = {0.0, 0.0};
    return ang_mom_about(p, q_rad, dq_rad_s, origin);
}

/* About the fixed point where the swing foot is now (the new pivot at an impact). */
double model_ang_mom_swing_foot(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3])
{
    double foot[2];
    model_swing_foot_pos(p, q_rad, foot);
    return ang_mom_about(p, q_rad, dq_rad_s, foot);
}
