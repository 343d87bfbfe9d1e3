/* plot_time.c - biped-plot: the time plots (angles, torques, energy, controller outputs) and the phase portrait */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>

#include "host_sim/plot_run.h"

/* ---- time plots ---------------------------------------------------------------------------- */

static const char *const COLORS[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
#define PANEL_H 230.0

typedef struct {
    const char *title, *ylabel;
    int nser, ser[4];
    const char *name[4];
    double limit; /* > 0: draw +-limit (and keep it in range) */
} tpanel_t;

static double PT_T[2 * NBUCKET + 8], PT_Y[2 * NBUCKET + 8];

static void panel_range(const plot_run_t *r, const tpanel_t *tp, svg_panel_t *p)
{
    double lo = tp->limit > 0.0 ? -1.08 * tp->limit : (double)INFINITY, hi = -lo;
    for (int j = 0; j < tp->nser; j++) {
        size_t n = plot_series_points(r, tp->ser[j], PT_T, PT_Y);
        for (size_t i = 0; i < n; i++)
            if (isfinite(PT_Y[i])) lo = fmin(lo, PT_Y[i]), hi = fmax(hi, PT_Y[i]);
    }
    svg_panel_range(p, r->t_first, r->t_last, lo, hi, tp->limit > 0.0 ? 0.0 : 0.06);
}

static void draw_impacts(svg_t *s, const plot_run_t *r, const svg_panel_t *p)
{
    size_t n = r->n_imp < NIMPACT ? r->n_imp : NIMPACT;
    for (size_t i = 0; i < n; i++) svg_panel_vline(s, p, r->imp_t[i], "#999999", 0.8, "3,3");
}

static void draw_tpanel(svg_t *s, const plot_run_t *r, const tpanel_t *tp, double y0, bool last)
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
        size_t n = plot_series_points(r, tp->ser[j], PT_T, PT_Y);
        svg_panel_series(s, &p, PT_T, PT_Y, n, COLORS[j], 1.4, NULL);
        names[nl] = tp->name[j], colors[nl] = COLORS[j], dashes[nl++] = NULL;
    }
    if (r->n_imp > 0) names[nl] = "impact", colors[nl] = "#999999", dashes[nl++] = "3,3";
    if (tp->limit > 0.0) names[nl] = "drive limit", colors[nl] = "#d62728", dashes[nl++] = "8,4";
    svg_legend(s, p.x0 + p.w + 8.0, p.y0, nl, names, colors, dashes);
}

static int time_plot(const plot_run_t *r, const char *path, const char *what, const tpanel_t *tp, int np, char *err,
                     size_t err_len)
{
    svg_t s;
    double h = 70.0 + np * (PANEL_H + 40.0) + 30.0;
    if (svg_open(&s, path, FIG_W, h, err, err_len) != 0) return -1;
    plot_draw_summary(&s, r);
    svg_text(&s, 12, 50, 11, "start", "fill=\"#555\"", "%s", what);
    for (int i = 0; i < np; i++) draw_tpanel(&s, r, &tp[i], 80.0 + i * (PANEL_H + 40.0), i == np - 1);
    return svg_close(&s, path, err, err_len);
}

int plot_angles(const plot_run_t *r, const char *dir, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/angles.svg", dir);
    tpanel_t tp = {"Joint angles (model labels: 1 stance leg, 2 swing leg, 3 torso; absolute from vertical)",
                   "angle (rad)", 3, {S_TH1, S_TH2, S_TH3, 0}, {"θ1 stance", "θ2 swing", "θ3 torso", NULL}, 0.0};
    return time_plot(r, path, "angles.svg: impacts (dashed) swap the labels 1 and 2", &tp, 1, err, n);
}

int plot_torques(const plot_run_t *r, const char *dir, double umax, char *err, size_t n)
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

int plot_energy(const plot_run_t *r, const char *dir, char *err, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/energy.svg", dir);
    tpanel_t tp = {"Total energy T + V (drops at impacts; the motors put it back)", "energy (J)", 1,
                   {S_E, 0, 0, 0}, {"energy", NULL, NULL, NULL}, 0.0};
    return time_plot(r, path, "energy.svg", &tp, 1, err, n);
}


int plot_outputs(const plot_run_t *r, const char *dir, char *err, size_t n)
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
static size_t ring_points(const plot_run_t *r, svg_t *s, const svg_panel_t *p)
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

int plot_phase(const plot_run_t *r, const char *dir, char *err, size_t err_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/phase.svg", dir);
    svg_t s;
    if (svg_open(&s, path, 760, 690, err, err_len) != 0) return -1;
    plot_draw_summary(&s, r);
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
