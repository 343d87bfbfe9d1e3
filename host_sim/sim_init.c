/* sim_init.c - biped-sim's gait choice (compiled-in or file) and its documented initial state: the gait's orbit just after an impact */
/* SPDX-License-Identifier: MIT */
#include "host_sim/sim_init.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/gait_io.h"
#include "host_sim/gait_stab.h"
#include "host_sim/gait_textbook.h"
#include "host_sim/gait_zd.h"
#include "firmware/gaits.h"
#include "host_sim/ref_ctl.h"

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

void sim_start_default(sim_start_t *st)
{
    memset(st, 0, sizeof *st);
    st->kind = SIM_START_ORBIT;
    st->orbit_grid = 1000;
    st->vel_scale = 1.0;
    plant_config_default(&st->plant);
    ref_ctl_cfg_t c;
    ref_ctl_cfg_default(&c);
    st->kp_per_s2 = c.kp_per_s2;
    st->kd_per_s = c.kd_per_s;
    st->u_max_nm = c.u_max_nm;
}

/* The constraint surface at s = 1 with dtheta1- = dth: q = (theta1-, b_swing(1), b_torso(1)),
 * dq = c(theta1-) dth. */
static void surface_minus(const gait_t *g, double dth, double q[3], double dq[3])
{
    ref_gait_t rg;
    gait_to_ref(g, &rg);
    double bt[3], bs[3];
    ref_bezier(rg.alpha_rad[REF_OUT_TORSO], rg.degree, 1.0, bt);
    ref_bezier(rg.alpha_rad[REF_OUT_SWING], rg.degree, 1.0, bs);
    double sdot = 1.0 / (g->theta1_minus_rad - g->theta1_plus_rad); /* ds/dtheta1 */
    q[0] = g->theta1_minus_rad, q[1] = bs[0], q[2] = bt[0];
    dq[0] = dth, dq[1] = bs[1] * sdot * dth, dq[2] = bt[1] * sdot * dth; /* dq = c(theta1-) dtheta1- */
}

/* dtheta1- of the zero-dynamics orbit on n intervals, for the orbit start: refused when the
 * analysis does not apply (not hybrid invariant), finds no orbit, or the file's fact disagrees. */
static int orbit_rate(const gait_t *g, const char *label, const model_params_t *p, int n, double *dth,
                      sim_start_info_t *info, char *err, size_t errlen)
{
    gait_zd_t z;
    if (gait_zd_analyse(g, p, n, &z) != 0) {
        snprintf(err, errlen, "gait '%s': the zero-dynamics analysis rejected it (%d intervals)", label, n);
        return -1;
    }
    info->invariance_residual = z.invariance_residual;
    if (!(z.invariance_residual <= SIM_INIT_INVARIANCE_TOL)) {
        snprintf(err, errlen,
                 "gait '%s' is not hybrid invariant (residual %.3g > %g): its zero dynamics do not survive the "
                 "impact, so the zero-dynamics analysis does not apply and gives no orbit to start on; start it "
                 "from the closed-loop fixed point (--start fixed-point) or a given pre-impact rate "
                 "(--start dtheta1=X)",
                 label, z.invariance_residual, SIM_INIT_INVARIANCE_TOL);
        return -1;
    }
    if (!z.ok) {
        snprintf(err, errlen, "gait '%s' has no periodic orbit: %s", label, z.why);
        return -1;
    }
    char why[300];
    if (gait_zd_check_fact(g, &z, p->g_m_s2, why, sizeof why) != 0) {
        snprintf(err, errlen, "gait '%s': %s", label, why);
        return -1;
    }
    *dth = z.dtheta1_minus_rad_s;
    return 0;
}

/* The closed-loop fixed point (gait_stab) of st's plant and controller: its pre-impact state. */
static int fixed_point(const gait_t *g, const char *label, const model_params_t *p, const sim_start_t *st, double q[3],
                       double dq[3], sim_start_info_t *info, char *err, size_t errlen)
{
    gait_stab_cfg_t cfg;
    gait_stab_cfg_default(&cfg);
    gait_to_ref(g, &cfg.gait);
    cfg.plant = st->plant;
    cfg.plant.model = *p;
    gait_zd_ref_cfg(p, &cfg.ctl);
    cfg.ctl.law = st->ctc ? REF_LAW_CTC : REF_LAW_HZD;
    cfg.ctl.kp_per_s2 = st->kp_per_s2;
    cfg.ctl.kd_per_s = st->kd_per_s;
    cfg.ctl.u_max_nm = st->u_max_nm;
    gait_zd_t z; /* Newton starts on the zero-dynamics orbit, when there is one */
    const int n = st->orbit_grid > 0 ? st->orbit_grid : 1000;
    const double dth0 = gait_zd_analyse(g, p, n, &z) == 0 && z.ok ? z.dtheta1_minus_rad_s : 1.5;
    double x[GAIT_STAB_N], J[GAIT_STAB_N][GAIT_STAB_N], res = 0.0;
    surface_minus(g, dth0, q, dq);
    gait_stab_to_section(&cfg, q, dq, x);
    const int it = gait_stab_fixed_point(&cfg, x, J, 12, &res);
    if (it < 0) {
        snprintf(err, errlen,
                 "gait '%s': no closed-loop fixed point found (Newton from dtheta1- = %.4g rad/s, 12 iterations: "
                 "the walker falls or the map fails; biped-stability shows the same closed loop without saturation)",
                 label, dth0);
        return -1;
    }
    gait_stab_from_section(&cfg, x, q, dq);
    info->newton_iterations = it;
    info->fixed_point_residual = res;
    return 0;
}

static int pre_impact(const sim_gait_t *gait, const model_params_t *p, const sim_start_t *st, double q[3], double dq[3],
                      sim_start_info_t *info, char *err, size_t errlen)
{
    const gait_t *g = &gait->g;
    switch (st->kind) {
    case SIM_START_ORBIT: {
        if (gait->is_book) {
            memcpy(q, BOOK_Q_MINUS_RAD, sizeof BOOK_Q_MINUS_RAD);
            memcpy(dq, BOOK_DQ_MINUS_RAD_S, sizeof BOOK_DQ_MINUS_RAD_S);
            break;
        }
        double dth = 0.0;
        const int n = st->orbit_grid > 0 ? st->orbit_grid : 1000;
        if (orbit_rate(g, gait->label, p, n, &dth, info, err, errlen) != 0) return -1;
        surface_minus(g, dth, q, dq);
        break;
    }
    case SIM_START_FIXED_POINT:
        if (fixed_point(g, gait->label, p, st, q, dq, info, err, errlen) != 0) return -1;
        break;
    case SIM_START_DTHETA1:
        if (!(st->dtheta1_rad_s > 0.0 && isfinite(st->dtheta1_rad_s))) {
            snprintf(err, errlen, "the start's dtheta1- must be a finite rate > 0 rad/s");
            return -1;
        }
        surface_minus(g, st->dtheta1_rad_s, q, dq);
        break;
    }
    info->dtheta1_minus_rad_s = dq[0];
    return 0;
}

int sim_init_start(const sim_gait_t *gait, const model_params_t *p, const sim_start_t *st, plant_state_t *out,
                   double q_minus[3], double dq_minus[3], sim_start_info_t *info, char *err, size_t errlen)
{
    sim_start_info_t tmp;
    if (info == NULL) info = &tmp;
    memset(info, 0, sizeof *info);
    double q[3], dq[3], imp[2];
    if (pre_impact(gait, p, st, q, dq, info, err, errlen) != 0) return -1;
    const double k = st->vel_scale != 0.0 ? st->vel_scale : 1.0;
    for (int i = 0; i < 3; i++) dq[i] *= k;
    if (q_minus != NULL) memcpy(q_minus, q, sizeof q);
    if (dq_minus != NULL) memcpy(dq_minus, dq, sizeof dq);
    memset(out, 0, sizeof *out);
    if (model_impact(p, q, dq, out->q_rad, out->dq_rad_s, imp) != MODEL_OK) {
        snprintf(err, errlen, "gait '%s': the impact map failed at its pre-impact state", gait->label);
        return -1;
    }
    out->stance_leg = PLANT_LEG_A;
    out->stance_x_m = 0.0;
    out->t_s = 0.0;
    return 0;
}

int sim_init_pre_impact(const sim_gait_t *gait, const model_params_t *p, double q[3], double dq[3], char *err,
                        size_t errlen)
{
    sim_start_t st;
    sim_start_default(&st);
    plant_state_t s;
    return sim_init_start(gait, p, &st, &s, q, dq, NULL, err, errlen);
}

int sim_init_state(const sim_gait_t *gait, const model_params_t *p, plant_state_t *out, double *dth1_minus_rad_s,
                   char *err, size_t errlen)
{
    sim_start_t st;
    sim_start_default(&st);
    sim_start_info_t info;
    if (sim_init_start(gait, p, &st, out, NULL, NULL, &info, err, errlen) != 0) return -1;
    if (dth1_minus_rad_s != NULL) *dth1_minus_rad_s = info.dtheta1_minus_rad_s;
    return 0;
}

int sim_init_state_scaled(const sim_gait_t *gait, const model_params_t *p, double vel_scale, plant_state_t *out,
                          char *err, size_t errlen)
{
    sim_start_t st;
    sim_start_default(&st);
    st.vel_scale = vel_scale;
    return sim_init_start(gait, p, &st, out, NULL, NULL, NULL, err, errlen);
}
