/* cmd_gait.c - biped-gait: design a gait by optimisation, write the book gait, analyse gait files, generate headers */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/gait_textbook.h"
#include "host_sim/gait_io.h"
#include "host_sim/gait_opt.h"
#include "host_sim/gait_zd.h"
#include "host_sim/lineio.h"
#include "host_sim/optval.h"
#include "host_sim/outcheck.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: biped-gait [options]\n"
            "  Design a hybrid-invariant, periodic, stable gait (docs/gait.md) by NLopt COBYLA from a fixed\n"
            "  start (the book gait): deterministic. Or write the book gait, or analyse a gait file.\n"
            "modes:\n"
            "  (default)          optimise; writes --out and --header\n"
            "  --book             write the book gait of docs/model.md (exact Bezier form)\n"
            "  --check FILE       analyse FILE (zero dynamics, constraints); with --header also generate;\n"
            "                     the check fails (exit 1) when the gait has no periodic orbit or does\n"
            "                     not fit the firmware's formats (biped-sim would refuse it)\n"
            "options:\n"
            "  --degree M         Bezier degree, a whole number 4..6 (default 5; optimise only)\n"
            "  --evals N          evaluation budget, a whole number 10..1000000 (default 4000)\n"
            "  --g G              gravity m/s^2, 0.1..100 (default 9.81)\n"
            "  --out FILE         gait file to write (default host_sim/gaits/default.gait; not with --check)\n"
            "  --header FILE      firmware header to write (default firmware/gait_default.h; '-' for none)\n"
            "  --name NAME        gait / macro name (GAIT_<NAME>_INIT): 1 to 31 letters, digits or '_'\n"
            "                     (default 'default', 'book' with --book, the file's name with --check)\n"
            "  --help             this text\n"
            "exit: 0 done; 1 the gait file is unreadable, the checked gait fails, the optimisation failed\n"
            "  or an output could not be written; 2 bad arguments\n"
            "examples:\n"
            "  build/host/biped-gait                       # takes a minute or two\n"
            "  build/host/biped-gait --book --out host_sim/gaits/book.gait --header firmware/gait_book.h\n"
            "  build/host/biped-gait --check host_sim/gaits/default.gait --header -\n");
}

static void summary(const gait_t *g, const gait_zd_t *z, const gait_opt_cfg_t *cfg)
{
    double c[GAIT_OPT_NCON];
    printf("gait '%s': degree %d, theta1+ = %.5f, theta1- = %.5f rad, g = %.4g\n", g->name, g->degree, g->theta1_plus_rad,
           g->theta1_minus_rad, cfg->p.g_m_s2);
    printf("  hybrid invariance residual %.3g; zero-dynamics closure %.2g\n", z->invariance_residual, z->closure_rel);
    printf("  periodic orbit: %s%s\n", z->ok ? "yes" : "NO: ", z->ok ? "" : z->why);
    printf("  delta^2 %.4f (stable iff in (0,1)); V_zero(theta1-) %.4g; zeta* %.4g\n", z->delta2, z->vzero_minus_j, z->zeta_star);
    printf("  step length %.4f m, period %.4f s, speed %.4f m/s\n", z->step_length_m, z->period_s, z->speed_m_s);
    printf("  dtheta1- %.4f, dtheta1+ %.4f, min dtheta1 %.4f rad/s\n", z->dtheta1_minus_rad_s, z->dtheta1_plus_rad_s,
           z->min_dtheta1_rad_s);
    printf("  peak |u1| %.2f, |u2| %.2f N m; int u^2 dt %.1f N^2 m^2 s; min |det LgLfh| %.3f\n", z->peak_u_nm[0],
           z->peak_u_nm[1], z->u2_int_nm2_s, z->det_min_abs);
    printf("  swing foot: min height %.3g m (whole step), min clearance %.4f m (s in [.1,.4],[.6,.9]),\n"
           "    mid-stance theta2 %.2g, slope dtheta2/dtheta1 %.3f, liftoff rate %.3f, landing rate %.3f\n",
           z->min_height_m, z->min_clearance_m, z->mid_theta2_rad, z->mid_slope, z->liftoff_rate, z->landing_rate);
    printf("  impact impulse Fx %.3f, Fz %.3f N s, |Fx/Fz| %.3f; stance Fz min %.1f N, |Fx/Fz| max %.3f\n", z->impulse_ns[0],
           z->impulse_ns[1], z->impact_friction, z->stance_fz_min_n, z->stance_friction_max);
    gait_opt_constraints(cfg, z, c);
    int bad = 0;
    for (int i = 0; i < GAIT_OPT_NCON; i++)
        if (c[i] > 0) {
            printf("  constraint violated: %s (%.4g)\n", gait_opt_con_name(i), c[i]);
            bad = 1;
        }
    if (!bad) printf("  every design constraint holds\n");
}

static void fill_facts(gait_t *g, const gait_zd_t *z, double gval)
{
    g->dtheta1_minus_rad_s = z->dtheta1_minus_rad_s;
    g->period_s = z->period_s;
    g->facts.step_length_m = z->step_length_m;
    g->facts.speed_m_s = z->speed_m_s;
    g->facts.delta2 = z->delta2;
    g->facts.peak_u1_nm = z->peak_u_nm[0];
    g->facts.peak_u2_nm = z->peak_u_nm[1];
    g->facts.min_clearance_m = z->min_clearance_m;
    g->facts.impact_fz_ns = z->impulse_ns[1];
    g->facts.impact_friction = z->impact_friction;
    g->facts.g_m_s2 = gval;
}

static int need(int i, int argc, char **argv)
{
    if (i + 1 >= argc) {
        fprintf(stderr, "biped-gait: %s needs a value (see --help)\n", argv[i]);
        exit(2);
    }
    return i + 1;
}

static double num(const char *opt, const char *s, double lo, double hi)
{
    return optval_num_or_exit("biped-gait", opt, s, lo, hi);
}

static int whole(const char *opt, const char *s, double lo, double hi)
{
    return (int)optval_whole_or_exit("biped-gait", opt, s, lo, hi);
}

/* The command's exit: rc, or 1 when stdout could not be written. */
static int done(int rc) { return outcheck_exit("biped-gait", rc, 1); }

int main(int argc, char **argv)
{
    gait_opt_cfg_t cfg;
    gait_opt_cfg_default(&cfg);
    const char *out = NULL, *header = NULL, *name = NULL, *check = NULL;
    int book = 0;
    char cmdline[512] = "build/host/biped-gait";
    for (int i = 1; i < argc; i++) {
        if (strlen(cmdline) + strlen(argv[i]) + 2 < sizeof cmdline) {
            strcat(cmdline, " ");
            strcat(cmdline, argv[i]);
        }
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return done(0);
        } else if (!strcmp(argv[i], "--book")) book = 1;
        else if (!strcmp(argv[i], "--check")) check = argv[i = need(i, argc, argv)];
        else if (!strcmp(argv[i], "--degree")) cfg.degree = whole("--degree", argv[i = need(i, argc, argv)], 4, 6);
        else if (!strcmp(argv[i], "--evals")) cfg.max_evals = whole("--evals", argv[i = need(i, argc, argv)], 10, 1e6);
        else if (!strcmp(argv[i], "--g")) cfg.p.g_m_s2 = num("--g", argv[i = need(i, argc, argv)], 0.1, 100);
        else if (!strcmp(argv[i], "--out")) out = argv[i = need(i, argc, argv)];
        else if (!strcmp(argv[i], "--header")) header = argv[i = need(i, argc, argv)];
        else if (!strcmp(argv[i], "--name")) name = argv[i = need(i, argc, argv)];
        else {
            char q[80];
            fprintf(stderr, "biped-gait: unknown argument '%s' (see --help)\n", lineio_quote(q, sizeof q, argv[i]));
            return 2;
        }
    }
    gait_t g;
    gait_zd_t z;
    char err[300];
    if (name && gait_name_check(name, err, sizeof err) != 0) {
        fprintf(stderr, "biped-gait: --name %s\n", err);
        return 2;
    }
    if (check && (book || out)) {
        fprintf(stderr, "biped-gait: --check writes no gait file: not with %s\n", book ? "--book" : "--out");
        return 2;
    }
    const char *source = "?";
    if (check) {
        if (gait_read(check, &g, err, sizeof err) != 0) {
            fprintf(stderr, "biped-gait: %s\n", err);
            return 1;
        }
        source = check;
        if (!name) name = g.name[0] ? g.name : "gait";
    } else if (book) {
        gait_book(&g);
        if (!name) name = "book";
        if (!out) out = "host_sim/gaits/book.gait";
        if (!header) header = "firmware/gait_book.h";
    } else {
        if (!name) name = "default";
        if (!out) out = "host_sim/gaits/default.gait";
        if (!header) header = "firmware/gait_default.h";
        printf("biped-gait: optimising degree %d, %d evaluations at most, g = %.4g\n", cfg.degree, cfg.max_evals, cfg.p.g_m_s2);
        fflush(stdout);
        int rc = gait_opt_run(&cfg, &g, &z, stdout);
        if (rc < 0) {
            fprintf(stderr, "biped-gait: the optimisation failed\n");
            return done(1);
        }
        if (rc > 0) printf("biped-gait: WARNING: the best gait found violates a constraint (below)\n");
    }
    if (name != g.name) snprintf(g.name, sizeof g.name, "%s", name); /* checked above: it fits */
    if (gait_zd_analyse(&g, &cfg.p, 1000, &z) != 0) {
        fprintf(stderr, "biped-gait: cannot analyse the gait\n");
        return done(1);
    }
    summary(&g, &z, &cfg);
    if (check) { /* what biped-sim refuses fails the check (sim_init.c: the orbit, gait_to_fx) */
        gait_fx_t fx;
        if (!z.ok) {
            fprintf(stderr, "biped-gait: %s: no periodic orbit: %s\n", check, z.why);
            return done(1);
        }
        if (gait_to_fx(&g, &fx, err, sizeof err) != 0) {
            fprintf(stderr, "biped-gait: %s: %s\n", check, err);
            return done(1);
        }
        if (gait_zd_check_fact(&g, &z, cfg.p.g_m_s2, err, sizeof err) != 0) {
            fprintf(stderr, "biped-gait: %s: %s\n", check, err);
            return done(1);
        }
    }
    if (book || !check) {
        if (!book) fill_facts(&g, &z, cfg.p.g_m_s2);
        char comment[700];
        snprintf(comment, sizeof comment, "%s gait, written by: %s\n%s", name, cmdline,
                 book ? "docs/model.md gait 1 (polynomials in theta1) converted exactly to Bezier; not hybrid invariant"
                      : "designed by the optimiser of host_sim/gait_opt.c (docs/gait.md)");
        if (gait_write(out, &g, comment, err, sizeof err) != 0) {
            fprintf(stderr, "biped-gait: %s\n", err);
            return done(1);
        }
        printf("wrote %s\n", out);
        source = out;
    }
    if (header && strcmp(header, "-") != 0) {
        if (gait_write_header(header, &g, name, source, cmdline, err, sizeof err) != 0) {
            fprintf(stderr, "biped-gait: %s\n", err);
            return done(1);
        }
        printf("wrote %s\n", header);
    }
    return done(0);
}
