/* sim_init.c - biped-sim's gait choice (compiled-in or file) and its documented initial state: the gait's orbit just after an impact */
/* SPDX-License-Identifier: MIT */
#include "sim_init.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "gait_io.h"
#include "gait_textbook.h"
#include "gait_zd.h"
#include "gaits.h"
#include "ref_ctl.h"

/* docs/model.md, reference gait 1 (g0 = 9.8, finite-time law): the published pre-impact state */
static const double BOOK_Q_MINUS_RAD[3] = {0.39269908169872414, -0.39269908169872414, 0.49647};
static const double BOOK_DQ_MINUS_RAD_S[3] = {1.5499, -2.03162, -0.43151};

void sim_gait_from_fx(const gait_fx_t *fx, gait_t *out)
{
    memset(out, 0, sizeof *out);
    out->degree = (int)fx->degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= GAIT_MAX_DEGREE && i <= GAIT_D_MAX_DEGREE; i++)
            out->alpha_rad[k][i] = ldexp((double)fx->alpha_rad[k][i], -FX_F_Q2_29);
    out->theta1_plus_rad = ldexp((double)fx->theta1_plus_rad, -FX_F_Q2_29);
    out->theta1_minus_rad = ldexp((double)fx->theta1_minus_rad, -FX_F_Q2_29);
}

int sim_gait_load(const char *name, sim_gait_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (name == NULL || name[0] == '\0') {
        snprintf(err, errlen, "no gait given");
        return -1;
    }
    snprintf(out->label, sizeof out->label, "%s", name);
    if (strcmp(name, "default") == 0) {
        out->fx = GAIT_DEFAULT;
        sim_gait_from_fx(&GAIT_DEFAULT, &out->g);
        snprintf(out->g.name, sizeof out->g.name, "default");
        return 0;
    }
    if (strcmp(name, "book") == 0) {
        out->fx = GAIT_BOOK;
        gait_book(&out->g);
        out->is_book = true;
        return 0;
    }
    if (gait_read(name, &out->g, err, errlen) != 0) return -1;
    char why[300];
    if (gait_to_fx(&out->g, &out->fx, why, sizeof why) != 0) {
        snprintf(err, errlen, "%s: %s", name, why);
        return -1;
    }
    out->is_book = strcmp(out->g.name, "book") == 0;
    return 0;
}

/* dtheta1- of the orbit: the file's fact when computed with this g, else the zero dynamics. */
static int orbit_rate(const gait_t *g, const model_params_t *p, double *dth, char *err, size_t errlen)
{
    if (g->dtheta1_minus_rad_s > 0.0 && fabs(g->facts.g_m_s2 - p->g_m_s2) < 1e-9) {
        *dth = g->dtheta1_minus_rad_s;
        return 0;
    }
    gait_zd_t z;
    if (gait_zd_analyse(g, p, 1000, &z) != 0) {
        snprintf(err, errlen, "gait '%s': the zero-dynamics analysis rejected it", g->name);
        return -1;
    }
    if (!z.ok) {
        snprintf(err, errlen, "gait '%s' has no periodic orbit: %s", g->name, z.why);
        return -1;
    }
    *dth = z.dtheta1_minus_rad_s;
    return 0;
}

int sim_init_pre_impact(const sim_gait_t *gait, const model_params_t *p, double q[3], double dq[3], char *err,
                        size_t errlen)
{
    if (gait->is_book) {
        memcpy(q, BOOK_Q_MINUS_RAD, sizeof BOOK_Q_MINUS_RAD);
        memcpy(dq, BOOK_DQ_MINUS_RAD_S, sizeof BOOK_DQ_MINUS_RAD_S);
        return 0;
    }
    const gait_t *g = &gait->g;
    double dth = 0.0;
    if (orbit_rate(g, p, &dth, err, errlen) != 0) return -1;
    ref_gait_t rg;
    gait_to_ref(g, &rg);
    double bt[3], bs[3];
    ref_bezier(rg.alpha_rad[REF_OUT_TORSO], rg.degree, 1.0, bt);
    ref_bezier(rg.alpha_rad[REF_OUT_SWING], rg.degree, 1.0, bs);
    double sdot = 1.0 / (g->theta1_minus_rad - g->theta1_plus_rad); /* ds/dtheta1 */
    q[0] = g->theta1_minus_rad, q[1] = bs[0], q[2] = bt[0];
    dq[0] = dth, dq[1] = bs[1] * sdot * dth, dq[2] = bt[1] * sdot * dth; /* dq = c(theta1-) dtheta1- */
    return 0;
}

static int init_state(const sim_gait_t *gait, const model_params_t *p, double vel_scale, plant_state_t *out,
                      double *dth1_minus_rad_s, char *err, size_t errlen)
{
    double q[3], dq[3], imp[2];
    if (sim_init_pre_impact(gait, p, q, dq, err, errlen) != 0) return -1;
    for (int i = 0; i < 3; i++) dq[i] *= vel_scale;
    memset(out, 0, sizeof *out);
    if (model_impact(p, q, dq, out->q_rad, out->dq_rad_s, imp) != MODEL_OK) {
        snprintf(err, errlen, "gait '%s': the impact map failed at its pre-impact state", gait->label);
        return -1;
    }
    out->stance_leg = PLANT_LEG_A;
    out->stance_x_m = 0.0;
    out->t_s = 0.0;
    if (dth1_minus_rad_s != NULL) *dth1_minus_rad_s = dq[0];
    return 0;
}

int sim_init_state(const sim_gait_t *gait, const model_params_t *p, plant_state_t *out, double *dth1_minus_rad_s,
                   char *err, size_t errlen)
{
    return init_state(gait, p, 1.0, out, dth1_minus_rad_s, err, errlen);
}

int sim_init_state_scaled(const sim_gait_t *gait, const model_params_t *p, double vel_scale, plant_state_t *out,
                          char *err, size_t errlen)
{
    return init_state(gait, p, vel_scale, out, NULL, err, errlen);
}
