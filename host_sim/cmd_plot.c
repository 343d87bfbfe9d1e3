/* cmd_plot.c - biped-plot: SVG plots, a stick-figure strobe, an animated SVG and an index.html from a biped-sim log */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "host_sim/csvread.h"
#include "host_sim/lineio.h"
#include "host_sim/optval.h"
#include "host_sim/outcheck.h"
#include "host_sim/plot_run.h"
#include "host_sim/svg.h"

static const char USAGE[] =
    "usage: biped-plot LOG.csv -o DIR [options]\n"
    "Read a biped-sim --log CSV (columns found by name in the header; unknown columns ignored, empty\n"
    "cells are gaps) and write into DIR (created if missing):\n"
    "  angles.svg   theta1 theta2 theta3 vs time, impacts marked\n"
    "  torques.svg  u1 u2 (model labels) and tau_a tau_b (physical motors) vs time, drive limit drawn\n"
    "  phase.svg    theta1 vs dtheta1/dt: whole run (dots) and the last steps (line): the limit cycle\n"
    "  outputs.svg  controller outputs y1 y2 and phase s vs time (only if the log has them)\n"
    "  energy.svg   total energy vs time\n"
    "  strobe.svg   stick figures every --every ms in world coordinates (leg A blue, leg B orange)\n"
    "  walk.svg     animated stick figure (SMIL), real-time, looping (at most the first 120 s)\n"
    "  index.html   all of the above on one page, with the run's summary\n"
    "\n"
    "  -o DIR        output directory (required)\n"
    "  --from T      start of the time window, s (default: the first row)\n"
    "  --to T        end of the time window, s (default: the last row)\n"
    "  --every MS    strobe spacing in ms (default 150; doubled if more than 600 figures)\n"
    "  --r M         leg length r, m (default 1)\n"
    "  --l M         hip-to-torso-mass length l, m (default 0.5)\n"
    "  --umax NM     drive limit drawn on the torque plot, N m (default 65)\n"
    "  --help        this text\n"
    "\n"
    "Required columns: t_s th1_rad th2_rad th3_rad stance_x_m. Used when present: stance_leg step\n"
    "  dth1_rad_s u1_nm u2_nm tau_a_nm tau_b_nm energy_j ctl_s ctl_y1 ctl_y2. Impacts: where step\n"
    "  increases (or stance_leg changes). Geometry: stance foot (stance_x, 0), hip = foot +\n"
    "  r(sin th1, cos th1), torso mass = hip + l(sin th3, cos th3), swing foot = hip - r(sin th2, cos th2).\n"
    "  Every number is decimal, finite and within +-1e9; an empty cell of a used column is a gap.\n"
    "  The log must be a regular file (not a FIFO or a device).\n"
    "Memory is bounded: time plots keep min and max per time bucket (at most 4000 points a series).\n"
    "Exit: 0 written, 2 bad arguments, unreadable or malformed log (file:line named), unwritable DIR\n"
    "  or standard output.\n";

/* ---- options ----------------------------------------------------------------------- */

static const char PROG[] = "biped-plot"; /* for the messages */

/* 0 ok, 1 help printed, 2 bad argument */
static int parse(int argc, char **argv, plot_opts_t *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        int rc = 0;
        double ms = 0.0;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return outcheck_report(PROG, stdout, "standard output") == 0 ? 1 : 2;
        } else if (strcmp(a, "-o") == 0) {
            if (val == NULL || val[0] == '\0') rc = optval_bad(PROG, a, val, "a directory");
            o->dir = val;
        } else if (strcmp(a, "--from") == 0) {
            rc = optval_num(PROG, a, val, -1e9, 1e9, &o->from_s);
        } else if (strcmp(a, "--to") == 0) {
            rc = optval_num(PROG, a, val, -1e9, 1e9, &o->to_s);
        } else if (strcmp(a, "--every") == 0) {
            if ((rc = optval_num(PROG, a, val, 1.0, 1e6, &ms)) == 0) o->every_s = 1e-3 * ms;
        } else if (strcmp(a, "--r") == 0) {
            rc = optval_num(PROG, a, val, 1e-3, 100.0, &o->r_m);
        } else if (strcmp(a, "--l") == 0) {
            rc = optval_num(PROG, a, val, 0.0, 100.0, &o->l_m);
        } else if (strcmp(a, "--umax") == 0) {
            rc = optval_num(PROG, a, val, 0.0, 1e6, &o->umax_nm);
        } else if (a[0] == '-' && a[1] != '\0') {
            return optval_unknown(PROG, a, i);
        } else if (o->log == NULL) {
            o->log = a;
            continue;
        } else {
            char q1[80], q2[80];
            fprintf(stderr, "biped-plot: more than one log given ('%s' and '%s'; try --help)\n",
                    lineio_quote(q1, sizeof q1, o->log), lineio_quote(q2, sizeof q2, a));
            return 2;
        }
        if (rc != 0) return rc;
        i++; /* the option's value */
    }
    if (o->log == NULL || o->dir == NULL) {
        fprintf(stderr, "biped-plot: %s (usage: biped-plot LOG.csv -o DIR; try --help)\n",
                o->log == NULL ? "no log file given" : "no output directory given (-o DIR)");
        return 2;
    }
    if (!(o->to_s > o->from_s)) {
        fprintf(stderr, "biped-plot: --to %g is not after --from %g\n", o->to_s, o->from_s);
        return 2;
    }
    return 0;
}

static plot_run_t RUN; /* ~1.2 MB, static: no allocation */

/* ---- index.html and main -------------------------------------------------------------------------- */

static void html_escape(FILE *f, const char *t) { svg_escape(f, t); }

static int write_index(const plot_run_t *r, const plot_opts_t *o, char *err, size_t err_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/index.html", o->dir);
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>biped-plot: ", f);
    html_escape(f, o->log);
    fputs("</title>\n<style>body{font-family:sans-serif;margin:1em 2em;max-width:1000px}img{max-width:100%;"
          "border:1px solid #ddd;margin:.3em 0 1.2em}h2{font-size:1.05em;margin-bottom:.2em}</style></head>\n<body>\n"
          "<h1>biped-plot</h1>\n<p>", f);
    html_escape(f, r->summary);
    fputs("<br>", f);
    html_escape(f, r->summary2);
    fputs("</p>\n<p>Log: <code>", f);
    html_escape(f, o->log);
    fprintf(f, "</code>, %lu rows in the window. Period, step and speed: mean over the impacts in the window "
            "(first to last).</p>\n", r->rows);
    static const char *const items[][2] = {
        {"walk.svg", "Animation (real time, looping)"}, {"strobe.svg", "Stick-figure strobe"},
        {"angles.svg", "Joint angles"}, {"torques.svg", "Hip torques"}, {"phase.svg", "Phase portrait (limit cycle)"},
        {"outputs.svg", "Controller outputs and phase"}, {"energy.svg", "Energy"}};
    for (size_t i = 0; i < sizeof items / sizeof items[0]; i++) {
        if (strcmp(items[i][0], "outputs.svg") == 0 && !plot_has_outputs(r)) {
            fputs("<h2>Controller outputs and phase</h2>\n<p>(no ctl_s, ctl_y1, ctl_y2 values in this log)</p>\n", f);
            continue;
        }
        fprintf(f, "<h2>%s</h2>\n<a href=\"%s\"><img src=\"%s\" alt=\"%s\"></a>\n", items[i][1], items[i][0],
                items[i][0], items[i][1]);
    }
    fputs("</body></html>\n", f);
    char why[120];
    if (outcheck_close(f, why, sizeof why) == 0) return 0;
    snprintf(err, err_len, "%s: cannot write: %s", path, why);
    return -1;
}

static int make_dir(const char *dir, char *err, size_t err_len)
{
    struct stat st;
    /* NOLINTNEXTLINE(clang-analyzer-core.NonNullParamChecker): parse() refuses a run without -o DIR */
    if (stat(dir, &st) == 0) {
        if (S_ISDIR(st.st_mode)) return 0;
        snprintf(err, err_len, "%s: exists and is not a directory", dir);
        return -1;
    }
    if (mkdir(dir, 0777) != 0) {
        snprintf(err, err_len, "%s: cannot create the output directory: %s", dir, strerror(errno));
        return -1;
    }
    return 0;
}

static int write_all(plot_run_t *r, const plot_opts_t *o, char *err, size_t n)
{
    if (make_dir(o->dir, err, n) != 0 || plot_angles(r, o->dir, err, n) != 0 ||
        plot_torques(r, o->dir, o->umax_nm, err, n) != 0 || plot_phase(r, o->dir, err, n) != 0 ||
        plot_energy(r, o->dir, err, n) != 0 || plot_strobe(r, o, err, n) != 0 || plot_anim(r, o, err, n) != 0)
        return -1;
    if (plot_has_outputs(r) && plot_outputs(r, o->dir, err, n) != 0) return -1;
    if (!plot_has_outputs(r)) {
        char path[4096];
        snprintf(path, sizeof path, "%s/outputs.svg", o->dir);
        (void)remove(path); /* a stale one from an earlier run would mislead */
    }
    return write_index(r, o, err, n);
}

static csvr_t CSV;

int main(int argc, char **argv)
{
    plot_opts_t o = {NULL, NULL, -(double)INFINITY, (double)INFINITY, 0.15, 1.0, 0.5, 65.0};
    int rc = parse(argc, argv, &o);
    if (rc != 0) return rc == 1 ? 0 : 2; /* 1: --help written */
    plot_run_t *r = &RUN;
    r->w = 1e-4, r->ph_stride = 1, r->every_s = o.every_s;
    if (csvr_open(&CSV, o.log) != 0 || plot_read_log(r, &CSV, &o) != 0) {
        fprintf(stderr, "biped-plot: %s\n", CSV.err);
        csvr_close(&CSV);
        return 2;
    }
    csvr_close(&CSV);
    plot_make_summary(r, o.log);
    char err[4400]; /* a path of up to 4095 bytes and the reason */
    if (write_all(r, &o, err, sizeof err) != 0) {
        fprintf(stderr, "biped-plot: %s\n", err);
        return 2;
    }
    printf("%s\n%s\n", r->summary, r->summary2);
    if (r->every_s > o.every_s) printf("strobe: spacing raised to %.0f ms (at most %d figures)\n", 1e3 * r->every_s, NSTROBE);
    if (r->anim_truncated) printf("animation: the first %.0f s of the window only\n", NANIM * ANIM_DT_S);
    printf("%s/index.html\n", o.dir);
    return outcheck_exit(PROG, 0, 2);
}
