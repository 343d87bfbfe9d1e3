/* plot_anim.c - biped-plot: walk.svg, the stick figure walking (SMIL animation, real time, the camera on the hip) */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>

#include "host_sim/plot_run.h"

/* ---- animation (SMIL) -------------------------------------------------------------------------- */

#define ANIM_W 800.0
#define ANIM_H 380.0

enum { A_HX, A_HZ, A_TX, A_TZ, A_AX, A_AZ, A_BX, A_BZ, A_CAM, NA };

/* Pixel coordinate q of frame i, relative to the camera group (x right, y down, ground at 0). */
static double anim_coord(const plot_run_t *r, const plot_opts_t *o, size_t i, int q, double sc)
{
    plot_pose_t p;
    plot_pose(&r->anim[i], o->r_m, o->l_m, &p);
    const double v[NA] = {p.hx, -p.hz, p.tx, -p.tz, p.ax, -p.az, p.bx, -p.bz, -p.hx};
    return v[q] * sc;
}

/* <animate> of attribute attr through coordinate q of every frame; dur: the loop, s. */
static void anim_attr(svg_t *s, const plot_run_t *r, const plot_opts_t *o, const char *attr, int q, double sc,
                      double dur)
{
    svg_raw(s, "<animate attributeName=\"%s\" dur=\"%.3fs\" repeatCount=\"indefinite\" values=\"", attr, dur);
    for (size_t i = 0; i < r->n_anim; i++) svg_raw(s, "%s%.1f", i > 0 ? ";" : "", anim_coord(r, o, i, q, sc));
    svg_raw(s, "\"/>\n");
}

static void anim_line(svg_t *s, const plot_run_t *r, const plot_opts_t *o, const int q[4], const char *color,
                      double sc, double dur)
{
    static const char *const at[4] = {"x1", "y1", "x2", "y2"};
    svg_raw(s, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"5\" "
            "stroke-linecap=\"round\">\n", anim_coord(r, o, 0, q[0], sc), anim_coord(r, o, 0, q[1], sc),
            anim_coord(r, o, 0, q[2], sc), anim_coord(r, o, 0, q[3], sc), color);
    for (int k = 0; k < 4; k++) anim_attr(s, r, o, at[k], q[k], sc, dur);
    svg_raw(s, "</line>\n");
}

static void anim_dot(svg_t *s, const plot_run_t *r, const plot_opts_t *o, int qx, int qy, double rad, double sc,
                     double dur)
{
    svg_raw(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" fill=\"black\">\n", anim_coord(r, o, 0, qx, sc),
            anim_coord(r, o, 0, qy, sc), rad);
    anim_attr(s, r, o, "cx", qx, sc, dur);
    anim_attr(s, r, o, "cy", qy, sc, dur);
    svg_raw(s, "</circle>\n");
}

/* Ground, metre marks and footholds, in camera pixels. */
static void anim_ground(svg_t *s, const plot_run_t *r, double sc, double x0, double x1)
{
    svg_line(s, x0 * sc, 0, x1 * sc, 0, "#444", 2.0, NULL);
    double step = 0.5;
    for (int k = 0; k < 40 && (x1 - x0) / step > 4000.0; k++) step *= 10.0; /* a huge stride: |x| <= 1e9 m */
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

int plot_anim(const plot_run_t *r, const plot_opts_t *o, char *err, size_t err_len)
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
    plot_draw_summary(&s, r);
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
