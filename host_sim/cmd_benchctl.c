/* cmd_benchctl.c - biped-benchctl: nanoseconds per fixed-point fw_step / ctl_hzd and per double ref_ctl step */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "firmware/ctl.h"
#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "host_sim/optval.h"
#include "host_sim/outcheck.h"
#include "host_sim/ref_ctl.h"

#define NSTATES 64
#define MAX_RUNS 101

static const char USAGE[] =
    "usage: biped-benchctl [--runs N] [--iters N] [--help]\n"
    "  Times the controller on the host: ns per fw_step (fixed point, whole firmware step in\n"
    "  WALK), per fixed-point control law alone (ctl_trig + ctl_law_fast on constants\n"
    "  prepared once, as fw_step runs it), per ctl_hzd (the stateless API: it also redoes\n"
    "  ctl_prepare_hzd, the gait's degree elevation, every call) and per ref_ctl_step (double\n"
    "  reference, host_sim/ref_ctl.c), over states on the default gait. Prints the median\n"
    "  of N runs (default 7) of M steps each (default 20000). Timing figures only: nothing\n"
    "  here passes or fails on speed.\n";

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    return (n % 2) ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* States on the gait's constraints at phases spread over [0.05, 0.7] (below the
 * swap phase), stance rate 1.5 rad/s, as doubles and as fixed point. */
static void make_states(const gait_fx_t *g, double q[NSTATES][3], double dq[NSTATES][3], q2_29_t qf[NSTATES][3],
                        q5_26_t dqf[NSTATES][3])
{
    const double P29 = 1.0 / 536870912.0, P26 = 8.0 * P29;
    double tp = g->theta1_plus_rad * P29, sp = g->ds_dtheta1_per_rad * P26;
    for (int n = 0; n < NSTATES; n++) {
        double s = 0.05 + 0.65 * n / (NSTATES - 1);
        ctl_bezier_t b0, b1;
        q1_30_t s_fx = (q1_30_t)lround(s * 1073741824.0);
        ctl_bezier_eval(g->alpha_rad[0], g->degree, s_fx, &b0);
        ctl_bezier_eval(g->alpha_rad[1], g->degree, s_fx, &b1);
        const double qq[3] = {tp + s / sp, b1.b_rad * P29, b0.b_rad * P29};
        const double dd[3] = {1.5, b1.db_ds_rad * P26 * sp * 1.5, b0.db_ds_rad * P26 * sp * 1.5};
        for (int i = 0; i < 3; i++) {
            qf[n][i] = (q2_29_t)lround(qq[i] / P29);
            dqf[n][i] = (q5_26_t)lround(dd[i] / P26);
            q[n][i] = qq[i];
            dq[n][i] = dd[i];
        }
    }
}

static hal_sensors_t sensors_of(const q2_29_t q[3], const q5_26_t dq[3])
{
    hal_sensors_t s;
    memset(&s, 0, sizeof s);
    s.hip[HAL_LEG_A].angle_rad = q[2] - q[0];
    s.hip[HAL_LEG_A].rate_rad_s = dq[2] - dq[0];
    s.hip[HAL_LEG_B].angle_rad = q[2] - q[1];
    s.hip[HAL_LEG_B].rate_rad_s = dq[2] - dq[1];
    s.imu_pitch.angle_rad = q[2];
    s.imu_pitch.rate_rad_s = dq[2];
    s.hip[0].valid = s.hip[1].valid = s.imu_pitch.valid = s.contact_valid = true;
    s.foot_contact[HAL_LEG_A] = true;
    return s;
}

static int parse_int(const char *opt, const char *arg, long lo, long hi, int *out)
{
    double v = 0.0;
    if (optval_whole("biped-benchctl", opt, arg, (double)lo, (double)hi, &v) != 0) return -1;
    *out = (int)v;
    return 0;
}

int main(int argc, char **argv)
{
    int runs = 7, iters = 20000;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(USAGE, stdout);
            return outcheck_exit("biped-benchctl", 0, 2);
        } else if (strcmp(argv[i], "--runs") == 0) {
            if (parse_int("--runs", i + 1 < argc ? argv[++i] : NULL, 1, MAX_RUNS, &runs)) return 2;
        } else if (strcmp(argv[i], "--iters") == 0) {
            if (parse_int("--iters", i + 1 < argc ? argv[++i] : NULL, 1, 100000000, &iters)) return 2;
        } else {
            fprintf(stderr, "biped-benchctl: unknown argument '%s' (try --help)\n", argv[i]);
            return 2;
        }
    }
    static double q[NSTATES][3], dq[NSTATES][3];
    static q2_29_t qf[NSTATES][3];
    static q5_26_t dqf[NSTATES][3];
    static hal_sensors_t sn[NSTATES];
    const gait_fx_t *g = &GAIT_DEFAULT;
    make_states(g, q, dq, qf, dqf);
    for (int n = 0; n < NSTATES; n++) sn[n] = sensors_of(qf[n], dqf[n]);

    ref_gait_t rg;
    memset(&rg, 0, sizeof rg);
    rg.degree = g->degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree; i++) rg.alpha_rad[k][i] = g->alpha_rad[k][i] / 536870912.0;
    rg.theta1_plus_rad = g->theta1_plus_rad / 536870912.0;
    rg.theta1_minus_rad = g->theta1_minus_rad / 536870912.0;
    ref_ctl_cfg_t rc;
    ref_ctl_cfg_default(&rc);

    static const ctl_gains_t gains = {FX_Q16_15(100.0), FX_Q16_15(20.0)};
    double t_fw[MAX_RUNS] = {0}, t_law[MAX_RUNS] = {0}, t_ctl[MAX_RUNS] = {0}, t_ref[MAX_RUNS] = {0};
    ctl_prep_t prep;
    ctl_prepare_hzd(g, &MODEL_FX_PARAMS_DEFAULT, &gains, &prep);
    q1_30_t sf[NSTATES];
    for (int n = 0; n < NSTATES; n++) sf[n] = ctl_phase(g, qf[n][0]);
    volatile int32_t sink = 0;
    volatile double dsink = 0.0;
    for (int r = 0; r < runs; r++) {
        static fw_t fw;
        fw_config_t c = fw_config_default();
        if (fw_init(&fw, &c, g) != FW_OK) {
            fprintf(stderr, "biped-benchctl: fw_init failed on the default gait\n");
            return 1;
        }
        q9_22_t tau[2];
        uint64_t t_us = 1000;
        (void)fw_step(&fw, &sn[0], t_us, tau);
        (void)fw_command(&fw, FW_CMD_WALK);
        double t0 = now_ns();
        for (int i = 0; i < iters; i++) {
            t_us += 1000;
            (void)fw_step(&fw, &sn[i % NSTATES], t_us, tau);
            sink += tau[0];
        }
        t_fw[r] = (now_ns() - t0) / iters;
        if (fw.tel.state != FW_STATE_WALK) {
            fprintf(stderr, "biped-benchctl: the firmware left WALK (fault %s): timing invalid\n",
                    fw_fault_name(fw.tel.fault_code));
            return 1;
        }
        t0 = now_ns();
        for (int i = 0; i < iters; i++) {
            ctl_trig_t tr;
            ctl_out_t out;
            ctl_trig(qf[i % NSTATES], &tr);
            const ctl_state_t x = ctl_state(qf[i % NSTATES], dqf[i % NSTATES], sf[i % NSTATES]);
            (void)ctl_law_fast(&prep, &x, &tr, &out);
            sink += out.u_nm[0];
        }
        t_law[r] = (now_ns() - t0) / iters;
        t0 = now_ns();
        for (int i = 0; i < iters; i++) {
            ctl_out_t out;
            (void)ctl_hzd(g, &MODEL_FX_PARAMS_DEFAULT, &gains, qf[i % NSTATES], dqf[i % NSTATES], &out);
            sink += out.u_nm[0];
        }
        t_ctl[r] = (now_ns() - t0) / iters;
        t0 = now_ns();
        for (int i = 0; i < iters; i++) {
            double u[2];
            (void)ref_ctl_step(&rg, &rc, q[i % NSTATES], dq[i % NSTATES], u, NULL);
            dsink += u[0];
        }
        t_ref[r] = (now_ns() - t0) / iters;
    }
    (void)sink;
    (void)dsink;
    printf("controller step time on this host (median of %d runs x %d steps)\n", runs, iters);
    printf("  fw_step  (fixed point, whole firmware step) %8.1f ns\n", median(t_fw, runs));
    printf("  law      (fixed point, trig + HZD law only) %8.1f ns\n", median(t_law, runs));
    printf("  ctl_hzd  (stateless: + ctl_prepare_hzd)     %8.1f ns\n", median(t_ctl, runs));
    printf("  ref_ctl  (double reference, HZD + PD)       %8.1f ns\n", median(t_ref, runs));
    return outcheck_exit("biped-benchctl", 0, 2);
}
