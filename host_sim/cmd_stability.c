/* cmd_stability.c - biped-stability: fixed point of the closed-loop Poincare map and its eigenvalues */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/gait_io.h"
#include "host_sim/gait_stab.h"
#include "host_sim/gait_zd.h"
#include "host_sim/lineio.h"
#include "host_sim/optval.h"
#include "host_sim/outcheck.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: biped-stability [options]\n"
            "  Fixed point of the full closed-loop Poincare map on the impact surface (plant of plant.h +\n"
            "  the reference controller ref_ctl, evaluated at every 1e-4 s plant step: continuous time in\n"
            "  effect), by Newton on the pre-impact state; eigenvalues of its Jacobian by central finite\n"
            "  differences. Exit 0 when every eigenvalue lies inside the unit circle, 1 when not, 2 on error.\n"
            "options:\n"
            "  --gait FILE     gait file (default host_sim/gaits/default.gait)\n"
            "  --rule R        impact rule: contact (default) or theta\n"
            "  --theta1d X     theta rule threshold, 0.05..1.5 rad (default: the gait's theta1_minus;\n"
            "                  with --rule theta only)\n"
            "  --fb F          feedback: pd (default, Kp 100, Kd 20) or ft (finite-time, alpha 0.9, eps 0.1)\n"
            "  --law L         hzd (default) or ctc\n"
            "  --g G           gravity, 0.1..100 m/s^2 (default 9.81)\n"
            "  --dtheta1 X     starting pre-impact stance rate, 0.05..20 rad/s (default: the gait file's,\n"
            "                  else its zero dynamics)\n"
            "  --help          this text\n");
}

static const char PROG[] = "biped-stability";

static double num(const char *opt, const char *s, double lo, double hi) { return optval_num_or_exit(PROG, opt, s, lo, hi); }

/* "biped-stability: OPT 'V': WANT" for a word that is not one of the choices; 2. */
static int bad_word(const char *opt, const char *v, const char *want)
{
    char q[80];
    fprintf(stderr, "%s: %s '%s': %s\n", PROG, opt, lineio_quote(q, sizeof q, v), want);
    return 2;
}

static const char *arg(int *i, int argc, char **argv)
{
    if (*i + 1 >= argc) {
        fprintf(stderr, "biped-stability: %s needs a value (see --help)\n", argv[*i]);
        exit(2);
    }
    return argv[++*i];
}

int main(int argc, char **argv)
{
    const char *path = "host_sim/gaits/default.gait";
    gait_stab_cfg_t cfg;
    gait_stab_cfg_default(&cfg);
    double theta1d = (double)NAN, dth = (double)NAN;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return outcheck_exit(PROG, 0, 2);
        } else if (!strcmp(a, "--gait")) path = arg(&i, argc, argv);
        else if (!strcmp(a, "--rule")) {
            const char *v = arg(&i, argc, argv);
            if (!strcmp(v, "contact")) cfg.plant.rule = PLANT_RULE_CONTACT;
            else if (!strcmp(v, "theta")) cfg.plant.rule = PLANT_RULE_THETA;
            else return bad_word("--rule", v, "contact or theta");
        } else if (!strcmp(a, "--fb")) {
            const char *v = arg(&i, argc, argv);
            if (!strcmp(v, "pd")) cfg.ctl.fb = REF_FB_PD;
            else if (!strcmp(v, "ft")) cfg.ctl.fb = REF_FB_FINITE_TIME;
            else return bad_word("--fb", v, "pd or ft");
        } else if (!strcmp(a, "--law")) {
            const char *v = arg(&i, argc, argv);
            if (!strcmp(v, "hzd")) cfg.ctl.law = REF_LAW_HZD;
            else if (!strcmp(v, "ctc")) cfg.ctl.law = REF_LAW_CTC;
            else return bad_word("--law", v, "hzd or ctc");
        } else if (!strcmp(a, "--theta1d")) theta1d = num(a, arg(&i, argc, argv), 0.05, 1.5);
        else if (!strcmp(a, "--g")) cfg.plant.model.g_m_s2 = num(a, arg(&i, argc, argv), 0.1, 100);
        else if (!strcmp(a, "--dtheta1")) dth = num(a, arg(&i, argc, argv), 0.05, 20);
        else {
            char q[80];
            fprintf(stderr, "biped-stability: unknown argument '%s' (see --help)\n", lineio_quote(q, sizeof q, a));
            return 2;
        }
    }
    if (!isnan(theta1d) && cfg.plant.rule != PLANT_RULE_THETA) {
        fprintf(stderr, "biped-stability: --theta1d applies to --rule theta only\n");
        return 2;
    }
    cfg.ctl.p.g_m_s2 = cfg.plant.model.g_m_s2;
    cfg.ctl.u_max_nm = 0.0; /* the analysis is of the unsaturated law; peaks are printed */
    gait_t g;
    char err[300];
    if (gait_read(path, &g, err, sizeof err) != 0) {
        fprintf(stderr, "biped-stability: %s\n", err);
        return 2;
    }
    gait_to_ref(&g, &cfg.gait);
    cfg.plant.theta1d_rad = isnan(theta1d) ? g.theta1_minus_rad : theta1d;
    if (isnan(dth)) {
        gait_zd_t z;
        dth = g.dtheta1_minus_rad_s;
        if (!(dth > 0) && gait_zd_analyse(&g, &cfg.plant.model, 400, &z) == 0 && z.ok) dth = z.dtheta1_minus_rad_s;
        if (!(dth > 0)) dth = 1.5;
    }
    /* start on the zero dynamics at s = 1 */
    double q[3], dq[3], sp, bt[3], bs[3], x[GAIT_STAB_N], J[GAIT_STAB_N][GAIT_STAB_N], res;
    (void)ref_phase(&cfg.gait, g.theta1_minus_rad, &sp);
    ref_bezier(cfg.gait.alpha_rad[0], g.degree, 1.0, bt);
    ref_bezier(cfg.gait.alpha_rad[1], g.degree, 1.0, bs);
    q[0] = g.theta1_minus_rad, q[1] = bs[0], q[2] = bt[0];
    dq[0] = dth, dq[1] = bs[1] * sp * dth, dq[2] = bt[1] * sp * dth;
    gait_stab_to_section(&cfg, q, dq, x);
    printf("biped-stability: gait %s, %s rule, %s %s, g = %.4g, plant RK4 h = %.0e s with control every step\n", path,
           cfg.plant.rule == PLANT_RULE_THETA ? "theta" : "contact", cfg.ctl.law == REF_LAW_HZD ? "hzd" : "ctc",
           cfg.ctl.fb == REF_FB_PD ? "PD" : "finite-time", cfg.plant.model.g_m_s2, cfg.plant.h_s);
    int it = gait_stab_fixed_point(&cfg, x, J, 12, &res);
    if (it < 0) {
        fprintf(stderr, "biped-stability: Newton did not converge (the walker falls or the map failed)\n");
        return outcheck_exit(PROG, 2, 2);
    }
    gait_stab_step_t info;
    double xn[GAIT_STAB_N], re[GAIT_STAB_N], im[GAIT_STAB_N];
    (void)gait_stab_map(&cfg, x, xn, &info);
    printf("fixed point after %d Newton iterations (|P(x) - x| = %.2g):\n", it, res);
    printf("  %s %.6f, theta3 %.6f, dtheta1 %.6f, dtheta2 %.6f, dtheta3 %.6f\n",
           cfg.plant.rule == PLANT_RULE_THETA ? "theta2" : "theta1", x[0], x[1], x[2], x[3], x[4]);
    printf("  period %.5f s, step %.4f m, speed %.4f m/s, peak |u1| %.2f |u2| %.2f N m, impact %s\n", info.period_s,
           info.step_length_m, info.step_length_m / info.period_s, info.peak_u_nm[0], info.peak_u_nm[1],
           info.invalid ? "INVALID" : "valid");
    if (gait_stab_eigenvalues(J, re, im) != 0) {
        fprintf(stderr, "biped-stability: eigenvalue computation failed\n");
        return outcheck_exit(PROG, 2, 2);
    }
    double rho = 0.0;
    printf("eigenvalues of dP/dx:\n");
    for (int i = 0; i < GAIT_STAB_N; i++) {
        printf("  %+.6f %+.6fi   |l| = %.6f\n", re[i], im[i], hypot(re[i], im[i]));
        rho = fmax(rho, hypot(re[i], im[i]));
    }
    printf("spectral radius %.6f: %s\n", rho, rho < 1.0 ? "STABLE (all inside the unit circle)" : "UNSTABLE");
    return outcheck_exit(PROG, rho < 1.0 && !info.invalid ? 0 : 1, 2);
}
