/* test_gait_default.c - the committed default gait meets every design constraint; the generated headers match the files */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "firmware/gait_book.h"    /* firmware/: GAIT_BOOK_INIT */
#include "firmware/gait_default.h" /* firmware/: GAIT_DEFAULT_INIT */
#include "host_sim/gait_io.h"
#include "host_sim/gait_opt.h"
#include "host_sim/gait_zd.h"
#include "model/model.h"
#include "host_sim/ref_ctl.h"

static void load(const char *path, gait_t *g)
{
    char err[256];
    if (gait_read(path, g, err, sizeof err) != 0) fail_msg("%s", err);
}

static void check_header(const char *path, const gait_fx_t *hdr)
{
    gait_t g;
    gait_fx_t fx;
    char err[256];
    load(path, &g);
    assert_int_equal(gait_to_fx(&g, &fx, err, sizeof err), 0);
    assert_int_equal(hdr->degree, fx.degree);
    /* conversion round trip: the compiler's FX_Q2_29 of the printed value vs the runtime rounding, 1 LSB */
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= GAIT_MAX_DEGREE; i++) assert_true(abs(hdr->alpha_rad[k][i] - fx.alpha_rad[k][i]) <= 1);
    assert_true(abs(hdr->theta1_plus_rad - fx.theta1_plus_rad) <= 1);
    assert_true(abs(hdr->theta1_minus_rad - fx.theta1_minus_rad) <= 1);
    assert_true(abs(hdr->ds_dtheta1_per_rad - fx.ds_dtheta1_per_rad) <= 1);
    /* and back to rad: within 1 LSB of Q2.29 of the file's double */
    for (int i = 0; i <= g.degree; i++) assert_true(fabs(hdr->alpha_rad[1][i] * 0x1p-29 - g.alpha_rad[1][i]) <= 0x1p-29);
}

static void test_headers_match_gait_files(void **state)
{
    (void)state;
    const gait_fx_t def = GAIT_DEFAULT_INIT, book = GAIT_BOOK_INIT;
    check_header("host_sim/gaits/default.gait", &def);
    check_header("host_sim/gaits/book.gait", &book);
}

/* The zero-dynamics analysis of the committed gait meets every constraint of the design. */
static void test_default_meets_design_constraints(void **state)
{
    (void)state;
    gait_t g;
    gait_zd_t z;
    gait_opt_cfg_t cfg;
    double c[GAIT_OPT_NCON];
    load("host_sim/gaits/default.gait", &g);
    gait_opt_cfg_default(&cfg);
    assert_int_equal(gait_zd_analyse(&g, &MODEL_PARAMS_DEFAULT, 400, &z), 0);
    assert_true(z.ok);
    assert_true(z.invariance_residual < 1e-9);
    assert_true(z.delta2 > 0.0 && z.delta2 < 1.0);
    (void)gait_opt_constraints(&cfg, &z, c);
    for (int i = 0; i < GAIT_OPT_NCON; i++) /* 1e-6: grid 400 here vs 1000 in the tool */
        if (c[i] > 1e-6) fail_msg("constraint '%s' = %g", gait_opt_con_name(i), c[i]);
    assert_true(z.impulse_ns[1] > 0.0 && z.impact_friction <= 0.6);
    assert_true(fmax(z.peak_u_nm[0], z.peak_u_nm[1]) <= 65.0);
    /* the facts written in the file are those of the gait (grid 400 vs 1000: 1e-6) */
    assert_true(fabs(z.dtheta1_minus_rad_s - g.dtheta1_minus_rad_s) < 1e-6 * g.dtheta1_minus_rad_s);
    assert_true(fabs(z.delta2 - g.facts.delta2) < 1e-6);
}

/* Independent of gait_zd: integrate the full model (eq 1) in time with the reference
 * controller from the post-impact state of the file's fixed point, RK4 at 5e-4 s. */
static void test_default_walks_one_periodic_step(void **state)
{
    (void)state;
    gait_t gt;
    ref_gait_t g;
    ref_ctl_cfg_t c;
    load("host_sim/gaits/default.gait", &gt);
    gait_to_ref(&gt, &g);
    gait_zd_ref_cfg(&MODEL_PARAMS_DEFAULT, &c);
    const model_params_t *p = &MODEL_PARAMS_DEFAULT;
    double sp, bt[3], bs[3];
    (void)ref_phase(&g, 0.0, &sp);
    ref_bezier(g.alpha_rad[0], g.degree, 1.0, bt);
    ref_bezier(g.alpha_rad[1], g.degree, 1.0, bs);
    const double w = gt.dtheta1_minus_rad_s;
    double qm[3] = {g.theta1_minus_rad, bs[0], bt[0]}, dqm[3] = {w, bs[1] * sp * w, bt[1] * sp * w};
    double y[6], imp[2], v[2];
    model_swing_foot_vel(p, qm, dqm, v);
    assert_true(v[1] < 0.0); /* lands moving down */
    assert_int_equal(model_impact_extended(p, qm, dqm, y + 3, imp), MODEL_OK);
    y[0] = qm[1], y[1] = qm[0], y[2] = qm[2]; /* q+ = R q- (eq 7) */
    assert_true(imp[1] > 0.0 && fabs(imp[0] / imp[1]) <= 0.6);
    model_swing_foot_vel(p, y, y + 3, v);
    assert_true(v[1] > 0.0); /* the new swing foot lifts off */
    const double h = 5e-4;
    double t = 0.0, peak = 0.0, min_clear = (double)INFINITY, min_height = (double)INFINITY;
    for (int n = 0; n < 4000 && y[0] < g.theta1_minus_rad; n++) {
        double k[4][6], tmp[6], u[2];
        for (int st = 0; st < 4; st++) {
            const double a = st == 0 ? 0.0 : (st == 3 ? h : 0.5 * h);
            for (int i = 0; i < 6; i++) tmp[i] = y[i] + (st == 0 ? 0.0 : a * k[st - 1][i]);
            (void)ref_ctl_step(&g, &c, tmp, tmp + 3, u, NULL);
            if (st == 0) peak = fmax(peak, fmax(fabs(u[0]), fabs(u[1])));
            for (int i = 0; i < 3; i++) k[st][i] = tmp[3 + i];
            model_qddot(p, tmp, tmp + 3, u, k[st] + 3);
        }
        double prev[6];
        for (int i = 0; i < 6; i++) {
            prev[i] = y[i];
            y[i] += h / 6.0 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
        }
        t += h;
        const double s = ref_phase(&g, y[0], &sp), height = p->r_m * (cos(y[0]) - cos(y[1]));
        if (y[0] < g.theta1_minus_rad) min_height = fmin(min_height, height); /* not past the landing */
        if ((s >= 0.1 && s <= 0.4) || (s >= 0.6 && s <= 0.9)) min_clear = fmin(min_clear, height);
        if (y[0] >= g.theta1_minus_rad) { /* linear interpolation to theta1- */
            const double f = (g.theta1_minus_rad - prev[0]) / (y[0] - prev[0]);
            t -= h * (1.0 - f);
            y[3] = prev[3] + f * (y[3] - prev[3]);
        }
    }
    /* periodic: back at the same pre-impact rate (RK4 + interpolation error ~1e-6) */
    if (!(fabs(y[3] - w) < 1e-4 * w)) fail_msg("dtheta1 %.9g vs %.9g, t %.6g vs %.6g", y[3], w, t, gt.period_s);
    assert_true(fabs(t - gt.period_s) < 2e-3);
    assert_true(peak <= 65.0);
    assert_true(min_clear >= 0.019);     /* designed >= 0.02 m */
    assert_true(min_height >= -1e-6);    /* on the surface to the integration error */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_headers_match_gait_files),
        cmocka_unit_test(test_default_meets_design_constraints),
        cmocka_unit_test(test_default_walks_one_periodic_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
