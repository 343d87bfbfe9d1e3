/* cmd_plot.c - biped-plot: SVG plots, a stick-figure strobe, an animated SVG and an index.html from a biped-sim log */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "csvread.h"
#include "svg.h"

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
    "Memory is bounded: time plots keep min and max per time bucket (at most 4000 points a series).\n"
    "Exit: 0 written, 2 bad arguments, unreadable or malformed log (file:line named), unwritable DIR.\n";

/* ---- options ----------------------------------------------------------------------- */

typedef struct {
    const char *log, *dir;
    double from_s, to_s, every_s, r_m, l_m, umax_nm;
} opts_t;

static int bad_arg(const char *opt, const char *val, const char *want)
{
    fprintf(stderr, "biped-plot: %s: '%s' is not %s (try --help)\n", opt, val ? val : "(missing)", want);
    return 2;
}

static int num_arg(const char *opt, const char *val, double lo, double hi, double *out)
{
    char want[96];
    snprintf(want, sizeof want, "a number in [%g, %g]", lo, hi);
    if (val == NULL) return bad_arg(opt, val, want);
    char *end = NULL;
    errno = 0;
    double v = strtod(val, &end);
    if (errno != 0 || end == val || *end != '\0' || !(v >= lo && v <= hi)) return bad_arg(opt, val, want);
    *out = v;
    return 0;
}

/* 0 ok, 1 help printed, 2 bad argument */
static int parse(int argc, char **argv, opts_t *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        int rc = 0;
        double ms = 0.0;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return 1;
        } else if (strcmp(a, "-o") == 0) {
            if (val == NULL || val[0] == '\0') rc = bad_arg(a, val, "a directory");
            o->dir = val;
        } else if (strcmp(a, "--from") == 0) {
            rc = num_arg(a, val, -1e9, 1e9, &o->from_s);
        } else if (strcmp(a, "--to") == 0) {
            rc = num_arg(a, val, -1e9, 1e9, &o->to_s);
        } else if (strcmp(a, "--every") == 0) {
            if ((rc = num_arg(a, val, 1.0, 1e6, &ms)) == 0) o->every_s = 1e-3 * ms;
        } else if (strcmp(a, "--r") == 0) {
            rc = num_arg(a, val, 1e-3, 100.0, &o->r_m);
        } else if (strcmp(a, "--l") == 0) {
            rc = num_arg(a, val, 0.0, 100.0, &o->l_m);
        } else if (strcmp(a, "--umax") == 0) {
            rc = num_arg(a, val, 0.0, 1e6, &o->umax_nm);
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "biped-plot: unknown option '%s' (argument %d; try --help)\n", a, i);
            return 2;
        } else if (o->log == NULL) {
            o->log = a;
            continue;
        } else {
            fprintf(stderr, "biped-plot: more than one log given ('%s' and '%s'; try --help)\n", o->log, a);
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

/* ---- what is kept of the log (all fixed size) ------------------------------------------- */

enum { S_TH1, S_TH2, S_TH3, S_DTH1, S_U1, S_U2, S_TA, S_TB, S_E, S_S, S_Y1, S_Y2, NSER };
static const char *const SER_COL[NSER] = {"th1_rad", "th2_rad",  "th3_rad",  "dth1_rad_s", "u1_nm",  "u2_nm",
                                          "tau_a_nm", "tau_b_nm", "energy_j", "ctl_s",      "ctl_y1", "ctl_y2"};

#define NBUCKET 2000   /* time buckets: min and max of each -> at most 4000 points per series */
#define NPHASE 4000    /* sampled (theta1, dtheta1) points over the whole window */
#define NRING 8192     /* the last rows at full resolution for the limit cycle */
#define NSTROBE 600    /* stick figures in the strobe */
#define NANIM 3000     /* animation frames (40 ms: 120 s) */
#define NIMPACT 4096   /* impacts marked on the plots */
#define ANIM_DT_S 0.04

typedef struct {
    double lo, hi, t_lo, t_hi;
    bool has, gap;
} cell_t;

typedef struct {
    double t, sx, th[3];
    int leg; /* physical stance leg: 0 A, 1 B, -1 not in the log */
} frame_t;

typedef struct {
    /* time buckets */
    double t0, w;
    size_t nb;
    cell_t cell[NSER][NBUCKET];
    bool ser_seen[NSER];
    /* phase portrait */
    double ph_x[NPHASE], ph_y[NPHASE];
    size_t ph_n;
    unsigned long ph_stride, ph_count;
    double ring_x[NRING], ring_y[NRING], ring_t[NRING];
    bool ring_imp[NRING];
    size_t ring_head, ring_n;
    /* figures */
    frame_t strobe[NSTROBE], anim[NANIM];
    size_t n_strobe, n_anim;
    double every_s, next_strobe_s, next_anim_s;
    bool anim_truncated;
    /* impacts and summary */
    double imp_t[NIMPACT], imp_x[NIMPACT];
    size_t n_imp;          /* impacts in the window (may exceed NIMPACT: only the first are marked) */
    double imp_t_first, imp_t_last, imp_x_first, imp_x_last;
    double prev_step;
    int prev_leg;
    unsigned long rows;
    double t_first, t_last, sx_first, sx_last, peak_u_nm;
    char summary[400], summary2[200]; /* two lines: the run, and the gait figures from the impacts */
} run_t;

static run_t RUN; /* ~1.2 MB, static: no allocation */

/* ---- decimation ------------------------------------------------------------------------ */

static void cell_merge(cell_t *a, const cell_t *b)
{
    if (b->has) {
        if (!a->has || b->lo < a->lo) a->lo = b->lo, a->t_lo = b->t_lo;
        if (!a->has || b->hi > a->hi) a->hi = b->hi, a->t_hi = b->t_hi;
        a->has = true;
    }
    a->gap = a->gap || b->gap;
}

/* Halve the resolution: bucket i <- buckets 2i, 2i+1. */
static void buckets_halve(run_t *r)
{
    for (int s = 0; s < NSER; s++) {
        for (size_t i = 0; i < NBUCKET / 2; i++) {
            cell_t c = r->cell[s][2 * i];
            cell_merge(&c, &r->cell[s][2 * i + 1]);
            r->cell[s][i] = c;
        }
        memset(&r->cell[s][NBUCKET / 2], 0, sizeof(cell_t) * (NBUCKET - NBUCKET / 2));
    }
    r->nb = (r->nb + 1) / 2;
    r->w *= 2.0;
}

static void buckets_add(run_t *r, double t, const double *v)
{
    double k = floor((t - r->t0) / r->w);
    while (k >= (double)NBUCKET) {
        buckets_halve(r);
        k = floor((t - r->t0) / r->w);
    }
    size_t i = k > 0.0 ? (size_t)k : 0;
    if (i + 1 > r->nb) r->nb = i + 1;
    for (int s = 0; s < NSER; s++) {
        cell_t *c = &r->cell[s][i];
        if (!isfinite(v[s])) {
            c->gap = true;
            continue;
        }
        r->ser_seen[s] = true;
        cell_t one = {v[s], v[s], t, t, true, false};
        cell_merge(c, &one);
    }
}

/* The decimated series s as points (t, y), NaN where the log had only empty cells. */
static size_t series_points(const run_t *r, int s, double *t, double *y)
{
    size_t n = 0;
    for (size_t i = 0; i < r->nb; i++) {
        const cell_t *c = &r->cell[s][i];
        if (!c->has) {
            if (c->gap) t[n] = y[n] = (double)NAN, n++;
            continue;
        }
        bool lo_first = c->t_lo <= c->t_hi;
        t[n] = lo_first ? c->t_lo : c->t_hi, y[n] = lo_first ? c->lo : c->hi, n++;
        if (c->t_lo != c->t_hi) t[n] = lo_first ? c->t_hi : c->t_lo, y[n] = lo_first ? c->hi : c->lo, n++;
    }
    return n;
}

static void phase_add(run_t *r, double t, double th1, double dth1, bool impact)
{
    r->ring_t[r->ring_head] = t;
    r->ring_x[r->ring_head] = th1, r->ring_y[r->ring_head] = dth1, r->ring_imp[r->ring_head] = impact;
    r->ring_head = (r->ring_head + 1) % NRING;
    if (r->ring_n < NRING) r->ring_n++;
    if (r->ph_count++ % r->ph_stride != 0) return;
    if (r->ph_n == NPHASE) { /* keep every other point, sample half as often */
        for (size_t i = 0; i < NPHASE / 2; i++) r->ph_x[i] = r->ph_x[2 * i], r->ph_y[i] = r->ph_y[2 * i];
        r->ph_n = NPHASE / 2;
        r->ph_stride *= 2;
    }
    r->ph_x[r->ph_n] = th1, r->ph_y[r->ph_n] = dth1, r->ph_n++;
}

static void frames_add(run_t *r, const frame_t *f)
{
    if (f->t >= r->next_strobe_s) {
        if (r->n_strobe == NSTROBE) { /* keep every other figure, double the spacing */
            for (size_t i = 0; i < NSTROBE / 2; i++) r->strobe[i] = r->strobe[2 * i];
            r->n_strobe = NSTROBE / 2;
            r->every_s *= 2.0;
            r->next_strobe_s = r->strobe[r->n_strobe - 1].t + r->every_s;
        }
        if (f->t >= r->next_strobe_s) {
            r->strobe[r->n_strobe++] = *f;
            while (r->next_strobe_s <= f->t) r->next_strobe_s += r->every_s;
        }
    }
    if (f->t >= r->next_anim_s) {
        if (r->n_anim == NANIM) {
            r->anim_truncated = true;
        } else {
            r->anim[r->n_anim++] = *f;
            while (r->next_anim_s <= f->t) r->next_anim_s += ANIM_DT_S;
        }
    }
}

/* ---- reading --------------------------------------------------------------------------- */

typedef struct {
    int t, sx, leg, step, ser[NSER];
} cols_t;

static int find_columns(csvr_t *c, cols_t *k)
{
    static const char *const req[] = {"t_s", "stance_x_m", "th1_rad", "th2_rad", "th3_rad"};
    for (size_t i = 0; i < sizeof req / sizeof req[0]; i++) {
        if (csvr_col(c, req[i]) < 0) {
            snprintf(c->err, sizeof c->err, "%s:1: required column '%s' is not in the header", c->path, req[i]);
            return -1;
        }
    }
    k->t = csvr_col(c, "t_s");
    k->sx = csvr_col(c, "stance_x_m");
    k->leg = csvr_col(c, "stance_leg");
    k->step = csvr_col(c, "step");
    for (int s = 0; s < NSER; s++) k->ser[s] = csvr_col(c, SER_COL[s]);
    return 0;
}

/* A required numeric cell: present and a number. */
static int need(csvr_t *c, int col, double *out)
{
    if (csvr_num(c, col, out) != 0) return -1;
    if (isnan(*out)) {
        csvr_fail(c, "column '%s' (field %d) is empty; it is required", c->name[col], col + 1);
        return -1;
    }
    return 0;
}

static int parse_leg(csvr_t *c, int col, int *leg)
{
    const char *s = csvr_text(c, col);
    *leg = -1;
    if (s[0] == '\0') return 0;
    if ((s[0] == 'A' || s[0] == 'B') && s[1] == '\0') {
        *leg = s[0] == 'A' ? 0 : 1;
        return 0;
    }
    csvr_fail(c, "column 'stance_leg' (field %d): '%.20s' is not A or B", col + 1, s);
    return -1;
}

static void note_impact(run_t *r, double t, double sx)
{
    if (r->n_imp < NIMPACT) r->imp_t[r->n_imp] = t, r->imp_x[r->n_imp] = sx;
    if (r->n_imp == 0) r->imp_t_first = t, r->imp_x_first = sx;
    r->imp_t_last = t, r->imp_x_last = sx;
    r->n_imp++;
}

/* One row inside the window. */
static int take_row(run_t *r, csvr_t *c, const cols_t *k, double t)
{
    frame_t f = {t, 0.0, {0.0, 0.0, 0.0}, -1};
    double v[NSER], step = (double)NAN;
    if (need(c, k->sx, &f.sx) != 0 || parse_leg(c, k->leg, &f.leg) != 0 || csvr_num(c, k->step, &step) != 0) return -1;
    for (int s = 0; s < NSER; s++) {
        if (s <= S_TH3 ? need(c, k->ser[s], &v[s]) != 0 : csvr_num(c, k->ser[s], &v[s]) != 0) return -1;
    }
    for (int i = 0; i < 3; i++) f.th[i] = v[S_TH1 + i];
    if (r->rows == 0) {
        r->t0 = r->t_first = t, r->sx_first = f.sx, r->next_strobe_s = r->next_anim_s = t;
        r->prev_step = step, r->prev_leg = f.leg;
    }
    bool impact = (isfinite(step) && isfinite(r->prev_step)) ? step > r->prev_step
                                                             : (f.leg >= 0 && r->prev_leg >= 0 && f.leg != r->prev_leg);
    if (impact) note_impact(r, t, f.sx);
    if (isfinite(step)) r->prev_step = step;
    if (f.leg >= 0) r->prev_leg = f.leg;
    for (int s = S_U1; s <= S_TB; s++)
        if (isfinite(v[s]) && fabs(v[s]) > r->peak_u_nm) r->peak_u_nm = fabs(v[s]);
    buckets_add(r, t, v);
    phase_add(r, t, f.th[0], v[S_DTH1], impact);
    frames_add(r, &f);
    r->t_last = t, r->sx_last = f.sx;
    r->rows++;
    return 0;
}

/* Read the whole log (window [from, to]) into RUN. 0, or -1 with the message in c->err. */
static int read_log(run_t *r, csvr_t *c, const opts_t *o)
{
    cols_t k;
    if (find_columns(c, &k) != 0) return -1;
    double t_prev = -(double)INFINITY;
    int rc;
    while ((rc = csvr_next(c)) == 1) {
        double t;
        if (need(c, k.t, &t) != 0) return -1;
        if (t < t_prev) {
            csvr_fail(c, "column 't_s': time goes backwards (%.9g after %.9g)", t, t_prev);
            return -1;
        }
        t_prev = t;
        if (t < o->from_s) continue;
        if (t > o->to_s) break;
        if (take_row(r, c, &k, t) != 0) return -1;
    }
    if (rc < 0) return -1;
    if (r->rows == 0) {
        if (c->line <= 1) snprintf(c->err, sizeof c->err, "%s: no data rows after the header", c->path);
        else snprintf(c->err, sizeof c->err, "%s: no rows in the time window [%g, %g] s", c->path, o->from_s, o->to_s);
        return -1;
    }
    return 0;
}

static void make_summary(run_t *r, const char *log)
{
    const char *base = strrchr(log, '/') != NULL ? strrchr(log, '/') + 1 : log;
    snprintf(r->summary, sizeof r->summary, "%.60s: %zu steps in %.2f s (t %.2f..%.2f s), distance %.3f m", base,
             r->n_imp, r->t_last - r->t_first, r->t_first, r->t_last, r->sx_last - r->sx_first);
    if (r->n_imp >= 2 && r->imp_t_last > r->imp_t_first) {
        double steps = (double)(r->n_imp - 1), T = (r->imp_t_last - r->imp_t_first) / steps;
        double len = (r->imp_x_last - r->imp_x_first) / steps;
        snprintf(r->summary2, sizeof r->summary2, "period %.3f s, step %.3f m, speed %.3f m/s, peak |u| %.1f N m", T,
                 len, len / T, r->peak_u_nm);
    } else {
        snprintf(r->summary2, sizeof r->summary2, "fewer than 2 impacts: no period or speed; peak |u| %.1f N m",
                 r->peak_u_nm);
    }
}

/* The two summary lines at the top of a figure. */
static void draw_summary(svg_t *s, const run_t *r)
{
    svg_text(s, 12, 18, 13, "start", NULL, "%s", r->summary);
    svg_text(s, 12, 34, 12, "start", NULL, "%s", r->summary2);
}

/* ---- time plots ---------------------------------------------------------------------------- */

static const char *const COLORS[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
#define COLOR_A "#1f77b4"
#define COLOR_B "#ff7f0e"
#define FIG_W 960.0
#define PANEL_H 230.0

typedef struct {
    const char *title, *ylabel;
    int nser, ser[4];
    const char *name[4];
    double limit; /* > 0: draw +-limit (and keep it in range) */
} tpanel_t;

static double PT_T[2 * NBUCKET + 8], PT_Y[2 * NBUCKET + 8];

static void panel_range(const run_t *r, const tpanel_t *tp, svg_panel_t *p)
{
    double lo = tp->limit > 0.0 ? -1.08 * tp->limit : (double)INFINITY, hi = -lo;
    for (int j = 0; j < tp->nser; j++) {
        size_t n = series_points(r, tp->ser[j], PT_T, PT_Y);
        for (size_t i = 0; i < n; i++)
            if (isfinite(PT_Y[i])) lo = fmin(lo, PT_Y[i]), hi = fmax(hi, PT_Y[i]);
    }
    svg_panel_range(p, r->t_first, r->t_last, lo, hi, tp->limit > 0.0 ? 0.0 : 0.06);
}

static void draw_impacts(svg_t *s, const run_t *r, const svg_panel_t *p)
{
    size_t n = r->n_imp < NIMPACT ? r->n_imp : NIMPACT;
    for (size_t i = 0; i < n; i++) svg_panel_vline(s, p, r->imp_t[i], "#999999", 0.8, "3,3");
}

static void draw_tpanel(svg_t *s, const run_t *r, const tpanel_t *tp, double y0, bool last)
{
    svg_panel_t p = {80.0, y0, FIG_W - 225.0, PANEL_H, 0, 0, 0, 0, 0}; /* legend on the right */
    panel_range(r, tp, &p);
    svg_panel_axes(s, &p, tp->title, last ? "time t (s)" : NULL, tp->ylabel);
    draw_impacts(s, r, &p);
    const char *names[6], *colors[6], *dashes[6];
    size_t nl = 0;
    if (tp->limit > 0.0) {
        svg_panel_hline(s, &p, tp->limit, "#d62728", 1.2, "8,4");
        svg_panel_hline(s, &p, -tp->limit, "#d62728", 1.2, "8,4");
    }
    for (int j = 0; j < tp->nser; j++) {
        size_t n = series_points(r, tp->ser[j], PT_T, PT_Y);
        svg_panel_series(s, &p, PT_T, PT_Y, n, COLORS[j], 1.4, NULL);
        names[nl] = tp->name[j], colors[nl] = COLORS[j], dashes[nl++] = NULL;
    }
    if (r->n_imp > 0) names[nl] = "impact", colors[nl] = "#999999", dashes[nl++] = "3,3";
    if (tp->limit > 0.0) names[nl] = "drive limit", colors[nl] = "#d62728", dashes[nl++] = "8,4";
    svg_legend(s, p.x0 + p.w + 8.0, p.y0, nl, names, colors, dashes);
}

static int time_plot(const run_t *r, const char *path, const char *what, const tpanel_t *tp, int np, char *err,
                     size_t err_len)
{
    svg_t s;
    double h = 70.0 + np * (PANEL_H + 40.0) + 30.0;
    if (svg_open(&s, path, FIG_W, h, err, err_len) != 0) return -1;
    draw_summary(&s, r);
    svg_text(&s, 12, 50, 11, "start", "fill=\"#555\"", "%s", what);
    for (int i = 0; i < np; i++) draw_tpanel(&s, r, &tp[i], 80.0 + i * (PANEL_H + 40.0), i == np - 1);
    return svg_close(&s, path, err, err_len);
}

static int plot_angles(const run_t *r, const char *dir, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/angles.svg", dir);
    tpanel_t tp = {"Joint angles (model labels: 1 stance leg, 2 swing leg, 3 torso; absolute from vertical)",
                   "angle (rad)", 3, {S_TH1, S_TH2, S_TH3, 0}, {"θ1 stance", "θ2 swing", "θ3 torso", NULL}, 0.0};
    return time_plot(r, path, "angles.svg: impacts (dashed) swap the labels 1 and 2", &tp, 1, err, n);
}

static int plot_torques(const run_t *r, const char *dir, double umax, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/torques.svg", dir);
    tpanel_t tp[2] = {
        {"Hip torques, model labels (u1 on the stance leg, u2 on the swing leg)", "torque (N m)", 2,
         {S_U1, S_U2, 0, 0}, {"u1", "u2", NULL, NULL}, umax},
        {"Hip torques per physical motor (what the drives produced)", "torque (N m)", 2, {S_TA, S_TB, 0, 0},
         {"τ A", "τ B", NULL, NULL}, umax}};
    return time_plot(r, path, "torques.svg: drive limit ±umax dashed red", tp, 2, err, n);
}

static int plot_energy(const run_t *r, const char *dir, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/energy.svg", dir);
    tpanel_t tp = {"Total energy T + V (drops at impacts; the motors put it back)", "energy (J)", 1,
                   {S_E, 0, 0, 0}, {"energy", NULL, NULL, NULL}, 0.0};
    return time_plot(r, path, "energy.svg", &tp, 1, err, n);
}

static bool has_outputs(const run_t *r) { return r->ser_seen[S_S] || r->ser_seen[S_Y1] || r->ser_seen[S_Y2]; }

static int plot_outputs(const run_t *r, const char *dir, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/outputs.svg", dir);
    tpanel_t tp[2] = {{"Controller outputs y = h(q) (zero on the gait)", "output (rad)", 2, {S_Y1, S_Y2, 0, 0},
                       {"y1", "y2", NULL, NULL}, 0.0},
                      {"Gait phase s (0 after an impact, 1 at the next)", "phase s (1)", 1, {S_S, 0, 0, 0},
                       {"s", NULL, NULL, NULL}, 0.0}};
    return time_plot(r, path, "outputs.svg: the controller's ctl_y1 ctl_y2 ctl_s columns", tp, 2, err, n);
}

/* ---- phase portrait ---------------------------------------------------------------------- */

static double RING_X[2 * NRING], RING_Y[2 * NRING];

/* The ring, oldest first, with a NaN break before each impact; returns the count. */
static size_t ring_points(const run_t *r, svg_t *s, const svg_panel_t *p)
{
    size_t n = 0, start = (r->ring_head + NRING - r->ring_n) % NRING;
    for (size_t k = 0; k < r->ring_n; k++) {
        size_t i = (start + k) % NRING;
        if (r->ring_imp[i] && n > 0) {
            if (s != NULL) /* the impact's jump, dashed */
                svg_line(s, svg_px(p, RING_X[n - 1]), svg_py(p, RING_Y[n - 1]), svg_px(p, r->ring_x[i]),
                         svg_py(p, r->ring_y[i]), "#d62728", 1.0, "4,3");
            RING_X[n] = RING_Y[n] = (double)NAN, n++;
        }
        RING_X[n] = r->ring_x[i], RING_Y[n] = r->ring_y[i], n++;
    }
    return n;
}

static int plot_phase(const run_t *r, const char *dir, char *err, size_t err_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/phase.svg", dir);
    svg_t s;
    if (svg_open(&s, path, 760, 690, err, err_len) != 0) return -1;
    draw_summary(&s, r);
    svg_panel_t p = {90.0, 80.0, 640.0, 490.0, 0, 0, 0, 0, 0};
    double xlo = (double)INFINITY, xhi = -xlo, ylo = xlo, yhi = -xlo;
    for (size_t i = 0; i < r->ph_n; i++) {
        if (!isfinite(r->ph_y[i])) continue;
        xlo = fmin(xlo, r->ph_x[i]), xhi = fmax(xhi, r->ph_x[i]), ylo = fmin(ylo, r->ph_y[i]), yhi = fmax(yhi, r->ph_y[i]);
    }
    size_t n = ring_points(r, NULL, &p);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(RING_Y[i])) continue;
        xlo = fmin(xlo, RING_X[i]), xhi = fmax(xhi, RING_X[i]), ylo = fmin(ylo, RING_Y[i]), yhi = fmax(yhi, RING_Y[i]);
    }
    double xpad = isfinite(xhi - xlo) ? 0.05 * (xhi - xlo) : 0.0;
    svg_panel_range(&p, xlo - xpad, xhi + xpad, ylo, yhi, 0.06);
    svg_panel_axes(&s, &p, "Phase portrait of the stance leg: θ1 vs dθ1/dt (the limit cycle)", "θ1 stance angle (rad)",
                   "dθ1/dt (rad/s)");
    if (!r->ser_seen[S_DTH1]) {
        svg_text(&s, p.x0 + p.w / 2, p.y0 + p.h / 2, 14, "middle", NULL, "no dth1_rad_s values in this log");
    } else {
        svg_panel_dots(&s, &p, r->ph_x, r->ph_y, r->ph_n, "#7f7f7f", 1.6, 0.35);
        n = ring_points(r, &s, &p);
        svg_panel_series(&s, &p, RING_X, RING_Y, n, COLOR_A, 1.6, NULL);
    }
    static const char *const names[] = {"whole window (sampled)", "last rows at full rate", "impact jump"};
    static const char *const colors[] = {"#7f7f7f", COLOR_A, "#d62728"};
    static const char *const dashes[] = {"1,3", NULL, "4,3"};
    svg_legend(&s, p.x0, 612.0, 3, names, colors, dashes);
    svg_text(&s, 300, 630, 11, "start", "fill=\"#555\"",
             "line: the last %zu rows (%.2f s); dots: every %lu-th row of the window", r->ring_n,
             r->t_last - r->ring_t[(r->ring_head + NRING - r->ring_n) % NRING], r->ph_stride);
    return svg_close(&s, path, err, err_len);
}

/* ---- stick figures --------------------------------------------------------------------------- */

typedef struct {
    double hx, hz, tx, tz; /* hip, torso mass */
    double ax, az, bx, bz; /* feet of the physical legs A and B */
} pose_t;

/* World positions (x forward, z up) from the stance foot and the absolute angles (model-notes.md). */
static void pose_of(const frame_t *f, double r_m, double l_m, pose_t *p)
{
    p->hx = f->sx + r_m * sin(f->th[0]), p->hz = r_m * cos(f->th[0]);
    p->tx = p->hx + l_m * sin(f->th[2]), p->tz = p->hz + l_m * cos(f->th[2]);
    double fx = p->hx - r_m * sin(f->th[1]), fz = p->hz - r_m * cos(f->th[1]);
    if (f->leg == 1) p->bx = f->sx, p->bz = 0.0, p->ax = fx, p->az = fz;
    else p->ax = f->sx, p->az = 0.0, p->bx = fx, p->bz = fz; /* A, or no stance_leg column */
}

static void strobe_figure(svg_t *s, const frame_t *f, const pose_t *p, double w)
{
    bool b_st = f->leg == 1;
    double fx = b_st ? p->ax : p->bx, fz = b_st ? p->az : p->bz;
    svg_raw(s, "<g class=\"frame\" data-t=\"%.6f\" data-stance=\"%c\">\n", f->t, f->leg < 0 ? '?' : "AB"[f->leg]);
    svg_raw(s, "<line x1=\"%.6f\" y1=\"0\" x2=\"%.6f\" y2=\"%.6f\" stroke=\"%s\"/>\n", f->sx, p->hx, p->hz,
            b_st ? COLOR_B : COLOR_A);
    svg_raw(s, "<line x1=\"%.6f\" y1=\"%.6f\" x2=\"%.6f\" y2=\"%.6f\" stroke=\"%s\"/>\n", p->hx, p->hz, fx, fz,
            b_st ? COLOR_A : COLOR_B);
    svg_raw(s, "<line x1=\"%.6f\" y1=\"%.6f\" x2=\"%.6f\" y2=\"%.6f\" stroke=\"black\"/>\n", p->hx, p->hz, p->tx, p->tz);
    svg_raw(s, "<circle class=\"foot-stance\" cx=\"%.6f\" cy=\"0\" r=\"%.4f\" fill=\"%s\"/>\n", f->sx, 1.2 * w,
            b_st ? COLOR_B : COLOR_A);
    svg_raw(s, "<circle class=\"foot-swing\" cx=\"%.6f\" cy=\"%.6f\" r=\"%.4f\" fill=\"%s\"/>\n", fx, fz, 1.2 * w,
            b_st ? COLOR_A : COLOR_B);
    svg_raw(s, "<circle cx=\"%.6f\" cy=\"%.6f\" r=\"%.4f\" fill=\"black\"/>\n</g>\n", p->tx, p->tz, 1.8 * w);
}

static void footholds(svg_t *s, const run_t *r, double lo, double hi, double w)
{
    size_t n = r->n_imp < NIMPACT ? r->n_imp : NIMPACT;
    for (size_t i = 0; i <= n; i++) {
        double x = i == 0 ? r->sx_first : r->imp_x[i - 1];
        if (x < lo || x > hi) continue;
        svg_raw(s, "<polygon class=\"foothold\" points=\"%.6f,0 %.6f,%.6f %.6f,%.6f\" fill=\"#555\"/>\n", x, x - 3 * w,
                -6 * w, x + 3 * w, -6 * w);
    }
}

typedef struct {
    double xlo, span, scale, rowh, top;
    size_t nrows;
} strobe_layout_t;

static void strobe_layout(const run_t *r, const opts_t *o, strobe_layout_t *L)
{
    double lo = (double)INFINITY, hi = -lo;
    for (size_t i = 0; i < r->n_strobe; i++) {
        pose_t p;
        pose_of(&r->strobe[i], o->r_m, o->l_m, &p);
        lo = fmin(lo, fmin(fmin(p.ax, p.bx), fmin(p.hx, p.tx)));
        hi = fmax(hi, fmax(fmax(p.ax, p.bx), fmax(p.hx, p.tx)));
    }
    if (!(hi >= lo)) lo = 0.0, hi = 1.0;
    double len = hi - lo + 0.2;
    double rows = fmin(10.0, fmax(1.0, ceil(len / 8.0)));
    L->nrows = (size_t)rows;
    L->xlo = lo - 0.1, L->span = len / rows;
    L->scale = fmin(150.0, (FIG_W - 60.0) / (L->span + 2.0 * o->r_m));
    L->rowh = L->scale * (o->r_m + o->l_m + 0.25 * o->r_m) + 48.0;
    L->top = 90.0;
}

static void strobe_row(svg_t *s, const run_t *r, const opts_t *o, const strobe_layout_t *L, size_t k)
{
    double sc = L->scale, rx0 = L->xlo + (double)k * L->span - o->r_m, rx1 = rx0 + L->span + 2.0 * o->r_m;
    double gy = L->top + (double)k * L->rowh + sc * (o->r_m + o->l_m + 0.1 * o->r_m), px0 = 30.0 - rx0 * sc;
    double first, step, w = 2.0 / sc;
    svg_nice_ticks(rx0, rx1, 10, &first, &step);
    for (int i = 0; i < 40 && first + i * step <= rx1; i++) {
        double x = first + i * step;
        svg_line(s, px0 + x * sc, gy, px0 + x * sc, gy + 5, "black", 1.0, NULL);
        svg_text(s, px0 + x * sc, gy + 18, 11, "middle", NULL, "%.*f", step < 1.0 ? 1 : 0, x);
    }
    if (k + 1 == L->nrows) svg_text(s, FIG_W / 2, gy + 34, 12, "middle", NULL, "world x (m)");
    svg_raw(s, "<g transform=\"translate(%.3f %.3f) scale(%.4f %.4f)\" stroke-width=\"%.5f\" stroke-linecap=\"round\">\n",
            px0, gy, sc, -sc, w);
    svg_raw(s, "<line x1=\"%.4f\" y1=\"0\" x2=\"%.4f\" y2=\"0\" stroke=\"#444\"/>\n", rx0, rx1);
    footholds(s, r, rx0, rx1, w);
    svg_raw(s, "<g stroke-opacity=\"0.75\">\n");
    for (size_t i = 0; i < r->n_strobe; i++) {
        pose_t p;
        pose_of(&r->strobe[i], o->r_m, o->l_m, &p);
        double kf = floor((p.hx - L->xlo) / L->span);
        size_t row = kf < 0.0 ? 0 : kf >= (double)L->nrows ? L->nrows - 1 : (size_t)kf;
        if (row == k) strobe_figure(s, &r->strobe[i], &p, w);
    }
    svg_raw(s, "</g>\n</g>\n");
}

static int plot_strobe(const run_t *r, const opts_t *o, char *err, size_t err_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/strobe.svg", o->dir);
    strobe_layout_t L;
    strobe_layout(r, o, &L);
    svg_t s;
    if (svg_open(&s, path, FIG_W, L.top + (double)L.nrows * L.rowh + 20.0, err, err_len) != 0) return -1;
    draw_summary(&s, r);
    svg_text(&s, 12, 54, 13, "start", "font-weight=\"bold\"", "Stick-figure strobe: every %.0f ms, %zu figures, t %.2f..%.2f s",
             1e3 * r->every_s, r->n_strobe, r->strobe[0].t, r->strobe[r->n_strobe - 1].t);
    static const char *const names[] = {"leg A", "leg B", "torso (dot: its mass)", "foothold"};
    static const char *const colors[] = {COLOR_A, COLOR_B, "black", "#555"};
    for (int i = 0; i < 4; i++) {
        double x = 330.0 + 150.0 * i + (i > 2 ? 70.0 : 0.0);
        svg_line(&s, x, 68, x + 22, 68, colors[i], 3.0, NULL);
        svg_text(&s, x + 27, 72, 11, "start", NULL, "%s", names[i]);
    }
    for (size_t k = 0; k < L.nrows; k++) strobe_row(&s, r, o, &L, k);
    return svg_close(&s, path, err, err_len);
}

/* ---- animation (SMIL) -------------------------------------------------------------------------- */

#define ANIM_W 800.0
#define ANIM_H 380.0

enum { A_HX, A_HZ, A_TX, A_TZ, A_AX, A_AZ, A_BX, A_BZ, A_CAM, NA };

/* Pixel coordinate q of frame i, relative to the camera group (x right, y down, ground at 0). */
static double anim_coord(const run_t *r, const opts_t *o, size_t i, int q, double sc)
{
    pose_t p;
    pose_of(&r->anim[i], o->r_m, o->l_m, &p);
    const double v[NA] = {p.hx, -p.hz, p.tx, -p.tz, p.ax, -p.az, p.bx, -p.bz, -p.hx};
    return v[q] * sc;
}

/* <animate> of attribute attr through coordinate q of every frame; dur: the loop, s. */
static void anim_attr(svg_t *s, const run_t *r, const opts_t *o, const char *attr, int q, double sc, double dur)
{
    svg_raw(s, "<animate attributeName=\"%s\" dur=\"%.3fs\" repeatCount=\"indefinite\" values=\"", attr, dur);
    for (size_t i = 0; i < r->n_anim; i++) svg_raw(s, "%s%.1f", i > 0 ? ";" : "", anim_coord(r, o, i, q, sc));
    svg_raw(s, "\"/>\n");
}

static void anim_line(svg_t *s, const run_t *r, const opts_t *o, const int q[4], const char *color, double sc,
                      double dur)
{
    static const char *const at[4] = {"x1", "y1", "x2", "y2"};
    svg_raw(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"5\" "
            "stroke-linecap=\"round\">\n", anim_coord(r, o, 0, q[0], sc), anim_coord(r, o, 0, q[1], sc),
            anim_coord(r, o, 0, q[2], sc), anim_coord(r, o, 0, q[3], sc), color);
    for (int k = 0; k < 4; k++) anim_attr(s, r, o, at[k], q[k], sc, dur);
    svg_raw(s, "</line>\n");
}

static void anim_dot(svg_t *s, const run_t *r, const opts_t *o, int qx, int qy, double rad, double sc, double dur)
{
    svg_raw(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"black\">\n", anim_coord(r, o, 0, qx, sc),
            anim_coord(r, o, 0, qy, sc), rad);
    anim_attr(s, r, o, "cx", qx, sc, dur);
    anim_attr(s, r, o, "cy", qy, sc, dur);
    svg_raw(s, "</circle>\n");
}

/* Ground, metre marks and footholds, in camera pixels. */
static void anim_ground(svg_t *s, const run_t *r, double sc, double x0, double x1)
{
    svg_line(s, x0 * sc, 0, x1 * sc, 0, "#444", 2.0, NULL);
    double step = 0.5;
    while ((x1 - x0) / step > 4000.0) step *= 10.0; /* a crafted log with a huge stride */
    double first = floor(x0 / step) * step;
    for (int i = 0; i <= 4002 && first + i * step <= x1; i++) {
        double x = first + i * step;
        bool label = fabs(x / (2.0 * step) - round(x / (2.0 * step))) < 1e-6;
        svg_line(s, x * sc, 0, x * sc, label ? 10 : 5, "#444", 1.0, NULL);
        if (label) svg_text(s, x * sc, 24, 11, "middle", NULL, "%g m", x);
    }
    size_t n = r->n_imp < NIMPACT ? r->n_imp : NIMPACT;
    for (size_t i = 0; i <= n; i++) {
        double x = i == 0 ? r->sx_first : r->imp_x[i - 1];
        if (x >= x0 && x <= x1) svg_raw(s, "<polygon points=\"%.1f,0 %.1f,6 %.1f,6\" fill=\"#555\"/>\n", x * sc,
                                        x * sc - 4, x * sc + 4);
    }
}

static int plot_anim(const run_t *r, const opts_t *o, char *err, size_t err_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/walk.svg", o->dir);
    svg_t s;
    if (svg_open(&s, path, ANIM_W, ANIM_H, err, err_len) != 0) return -1;
    size_t n = r->n_anim;
    double sc = 200.0 / (o->r_m + o->l_m), dur = n > 1 ? (double)(n - 1) * ANIM_DT_S : ANIM_DT_S;
    double t1 = r->anim[n - 1].t, lo = (double)INFINITY, hi = -lo;
    for (size_t i = 0; i < n; i++) {
        double hx = -anim_coord(r, o, i, A_CAM, 1.0);
        lo = fmin(lo, hx), hi = fmax(hi, hx);
    }
    draw_summary(&s, r);
    svg_text(&s, 12, 50, 11, "start", "fill=\"#555\"",
             "Animation t %.2f..%.2f s at real-time speed, looping (%zu frames, %.0f ms)%s; leg A blue, leg B orange",
             r->anim[0].t, t1, n, 1e3 * ANIM_DT_S, r->anim_truncated ? ", first 120 s only" : "");
    svg_raw(&s, "<rect x=\"12\" y=\"58\" width=\"0\" height=\"4\" fill=\"#999\">\n<animate attributeName=\"width\" "
            "dur=\"%.3fs\" repeatCount=\"indefinite\" values=\"0;%.0f\"/>\n</rect>\n", dur, ANIM_W - 24.0);
    svg_raw(&s, "<g transform=\"translate(%.1f %.1f)\">\n<g transform=\"translate(%.1f 0)\">\n", ANIM_W / 2,
            ANIM_H - 50.0, anim_coord(r, o, 0, A_CAM, sc));
    svg_raw(&s, "<animateTransform attributeName=\"transform\" type=\"translate\" dur=\"%.3fs\" "
            "repeatCount=\"indefinite\" values=\"", dur);
    for (size_t i = 0; i < n; i++) svg_raw(&s, "%s%.1f 0", i > 0 ? ";" : "", anim_coord(r, o, i, A_CAM, sc));
    svg_raw(&s, "\"/>\n");
    double halfw = ANIM_W / 2 / sc + 0.5;
    anim_ground(&s, r, sc, lo - halfw, hi + halfw);
    static const int leg_a[4] = {A_HX, A_HZ, A_AX, A_AZ}, leg_b[4] = {A_HX, A_HZ, A_BX, A_BZ};
    static const int torso[4] = {A_HX, A_HZ, A_TX, A_TZ};
    anim_line(&s, r, o, leg_a, COLOR_A, sc, dur);
    anim_line(&s, r, o, leg_b, COLOR_B, sc, dur);
    anim_line(&s, r, o, torso, "black", sc, dur);
    anim_dot(&s, r, o, A_HX, A_HZ, 6.0, sc, dur);
    anim_dot(&s, r, o, A_TX, A_TZ, 8.0, sc, dur);
    svg_raw(&s, "</g>\n</g>\n");
    return svg_close(&s, path, err, err_len);
}

/* ---- index.html and main -------------------------------------------------------------------------- */

static void html_escape(FILE *f, const char *t) { svg_escape(f, t); }

static int write_index(const run_t *r, const opts_t *o, char *err, size_t err_len)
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
        if (strcmp(items[i][0], "outputs.svg") == 0 && !has_outputs(r)) {
            fputs("<h2>Controller outputs and phase</h2>\n<p>(no ctl_s, ctl_y1, ctl_y2 values in this log)</p>\n", f);
            continue;
        }
        fprintf(f, "<h2>%s</h2>\n<a href=\"%s\"><img src=\"%s\" alt=\"%s\"></a>\n", items[i][1], items[i][0],
                items[i][0], items[i][1]);
    }
    fputs("</body></html>\n", f);
    int bad = ferror(f);
    if (fclose(f) != 0) bad = 1;
    if (bad) snprintf(err, err_len, "%s: write error: %s", path, strerror(errno));
    return bad ? -1 : 0;
}

static int make_dir(const char *dir, char *err, size_t err_len)
{
    struct stat st;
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

static int write_all(run_t *r, const opts_t *o, char *err, size_t n)
{
    if (make_dir(o->dir, err, n) != 0 || plot_angles(r, o->dir, err, n) != 0 ||
        plot_torques(r, o->dir, o->umax_nm, err, n) != 0 || plot_phase(r, o->dir, err, n) != 0 ||
        plot_energy(r, o->dir, err, n) != 0 || plot_strobe(r, o, err, n) != 0 || plot_anim(r, o, err, n) != 0)
        return -1;
    if (has_outputs(r) && plot_outputs(r, o->dir, err, n) != 0) return -1;
    if (!has_outputs(r)) {
        char path[4096];
        snprintf(path, sizeof path, "%s/outputs.svg", o->dir);
        (void)remove(path); /* a stale one from an earlier run would mislead */
    }
    return write_index(r, o, err, n);
}

static csvr_t CSV;

int main(int argc, char **argv)
{
    opts_t o = {NULL, NULL, -(double)INFINITY, (double)INFINITY, 0.15, 1.0, 0.5, 65.0};
    int rc = parse(argc, argv, &o);
    if (rc != 0) return rc == 1 ? 0 : 2;
    run_t *r = &RUN;
    r->w = 1e-4, r->ph_stride = 1, r->every_s = o.every_s;
    if (csvr_open(&CSV, o.log) != 0 || read_log(r, &CSV, &o) != 0) {
        fprintf(stderr, "biped-plot: %s\n", CSV.err);
        csvr_close(&CSV);
        return 2;
    }
    csvr_close(&CSV);
    make_summary(r, o.log);
    char err[4200];
    if (write_all(r, &o, err, sizeof err) != 0) {
        fprintf(stderr, "biped-plot: %s\n", err);
        return 2;
    }
    printf("%s\n%s\n", r->summary, r->summary2);
    if (r->every_s > o.every_s) printf("strobe: spacing raised to %.0f ms (at most %d figures)\n", 1e3 * r->every_s, NSTROBE);
    if (r->anim_truncated) printf("animation: the first %.0f s of the window only\n", NANIM * ANIM_DT_S);
    printf("%s/index.html\n", o.dir);
    return 0;
}
