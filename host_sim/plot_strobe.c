/* plot_strobe.c - biped-plot: strobe.svg, stick figures at a fixed spacing in world coordinates, in rows */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>

#include "host_sim/plot_run.h"

/* ---- stick figures --------------------------------------------------------------------------- */

static void strobe_figure(svg_t *s, const plot_frame_t *f, const plot_pose_t *p, double w)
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

static void footholds(svg_t *s, const plot_run_t *r, double lo, double hi, double w)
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

static void strobe_layout(const plot_run_t *r, const plot_opts_t *o, strobe_layout_t *L)
{
    double lo = (double)INFINITY, hi = -lo;
    for (size_t i = 0; i < r->n_strobe; i++) {
        plot_pose_t p;
        plot_pose(&r->strobe[i], o->r_m, o->l_m, &p);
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

static void strobe_row(svg_t *s, const plot_run_t *r, const plot_opts_t *o, const strobe_layout_t *L, size_t k)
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
        plot_pose_t p;
        plot_pose(&r->strobe[i], o->r_m, o->l_m, &p);
        double kf = floor((p.hx - L->xlo) / L->span);
        size_t row = kf < 0.0 ? 0 : kf >= (double)L->nrows ? L->nrows - 1 : (size_t)kf;
        if (row == k) strobe_figure(s, &r->strobe[i], &p, w);
    }
    svg_raw(s, "</g>\n</g>\n");
}

int plot_strobe(const plot_run_t *r, const plot_opts_t *o, char *err, size_t err_len)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/strobe.svg", o->dir);
    strobe_layout_t L;
    strobe_layout(r, o, &L);
    svg_t s;
    if (svg_open(&s, path, FIG_W, L.top + (double)L.nrows * L.rowh + 20.0, err, err_len) != 0) return -1;
    plot_draw_summary(&s, r);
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
