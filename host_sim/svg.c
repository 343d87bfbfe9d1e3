/* svg.c - a small SVG writer: primitives, escaped text, and x-y plot panels with ticks and legends */
/* SPDX-License-Identifier: MIT */
#include "host_sim/svg.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "host_sim/outcheck.h"

#define SVG_FONT "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\""

int svg_open(svg_t *s, const char *path, double w_px, double h_px, char *err, size_t err_len)
{
    memset(s, 0, sizeof *s);
    s->f = fopen(path, "w");
    if (s->f == NULL) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        return -1;
    }
    fprintf(s->f,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
            SVG_FONT ">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            w_px, h_px, w_px, h_px);
    return 0;
}

int svg_close(svg_t *s, const char *path, char *err, size_t err_len)
{
    if (s->f == NULL) return 0;
    fputs("</svg>\n", s->f);
    char why[120];
    const int rc = outcheck_close(s->f, why, sizeof why);
    s->f = NULL;
    if (rc != 0) snprintf(err, err_len, "%s: cannot write: %s", path, why);
    return rc;
}

void svg_raw(svg_t *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(s->f, fmt, ap);
    va_end(ap);
}

void svg_escape(FILE *f, const char *text)
{
    for (const char *c = text; *c != '\0'; c++) {
        switch (*c) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc((unsigned char)*c < 0x20 ? '?' : *c, f); break; /* no control byte in XML */
        }
    }
}

void svg_text(svg_t *s, double x, double y, double size_px, const char *anchor, const char *extra, const char *fmt,
              ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    fprintf(s->f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%.0f\" text-anchor=\"%s\"%s%s>", x, y, size_px, anchor,
            extra != NULL ? " " : "", extra != NULL ? extra : "");
    svg_escape(s->f, buf);
    fputs("</text>\n", s->f);
}

void svg_line(svg_t *s, double x1, double y1, double x2, double y2, const char *stroke, double width,
              const char *dash)
{
    fprintf(s->f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"%.2g\"", x1, y1,
            x2, y2, stroke, width);
    if (dash != NULL) fprintf(s->f, " stroke-dasharray=\"%s\"", dash);
    fputs("/>\n", s->f);
}

void svg_panel_range(svg_panel_t *p, double xmin, double xmax, double ymin, double ymax, double pad_frac)
{
    if (!isfinite(xmin) || !isfinite(xmax)) xmin = 0.0, xmax = 1.0;
    if (!isfinite(ymin) || !isfinite(ymax)) ymin = -1.0, ymax = 1.0;
    if (xmax <= xmin) xmin -= 0.5, xmax += 0.5;
    if (ymax - ymin <= 1e-12 * (fabs(ymin) + fabs(ymax)) || ymax <= ymin) {
        double c = 0.5 * (ymin + ymax), d = fabs(c) > 0.0 ? 0.1 * fabs(c) : 1.0;
        ymin = c - d, ymax = c + d;
    }
    double pad = pad_frac * (ymax - ymin);
    p->xmin = xmin, p->xmax = xmax, p->ymin = ymin - pad, p->ymax = ymax + pad;
}

double svg_px(const svg_panel_t *p, double x) { return p->x0 + (x - p->xmin) / (p->xmax - p->xmin) * p->w; }
double svg_py(const svg_panel_t *p, double y) { return p->y0 + (p->ymax - y) / (p->ymax - p->ymin) * p->h; }

void svg_nice_ticks(double lo, double hi, int target, double *first, double *step)
{
    double span = hi - lo;
    if (!(span > 0.0) || target < 1) {
        *first = lo, *step = 1.0;
        return;
    }
    double raw = span / target, mag = pow(10.0, floor(log10(raw))), f = raw / mag;
    double nice = f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0;
    *step = nice * mag;
    *first = ceil(lo / *step - 1e-9) * *step;
}

/* A tick label: %g with the precision the step needs, and no "-0". */
static void tick_label(char *buf, size_t n, double v, double step)
{
    if (fabs(v) < 1e-9 * step) v = 0.0;
    int dec = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
    snprintf(buf, n, "%.*f", dec > 9 ? 9 : dec, v);
}

static void axis_ticks(svg_t *s, const svg_panel_t *p, int vertical)
{
    double lo = vertical ? p->ymin : p->xmin, hi = vertical ? p->ymax : p->xmax, first, step;
    svg_nice_ticks(lo, hi, vertical ? (p->h > 200.0 ? 6 : 4) : (p->w > 500.0 ? 10 : 5), &first, &step);
    char lab[48];
    for (int k = 0; k < 40; k++) {
        double v = first + k * step;
        if (v > hi + 1e-9 * step) break;
        tick_label(lab, sizeof lab, v, step);
        if (vertical) {
            double y = svg_py(p, v);
            svg_line(s, p->x0, y, p->x0 + p->w, y, "#e4e4e4", 1.0, NULL);
            svg_line(s, p->x0 - 5, y, p->x0, y, "black", 1.0, NULL);
            svg_text(s, p->x0 - 8, y + 4, 11, "end", NULL, "%s", lab);
        } else {
            double x = svg_px(p, v);
            svg_line(s, x, p->y0, x, p->y0 + p->h, "#e4e4e4", 1.0, NULL);
            svg_line(s, x, p->y0 + p->h, x, p->y0 + p->h + 5, "black", 1.0, NULL);
            svg_text(s, x, p->y0 + p->h + 18, 11, "middle", NULL, "%s", lab);
        }
    }
}

void svg_panel_axes(svg_t *s, svg_panel_t *p, const char *title, const char *xlabel, const char *ylabel)
{
    p->clip_id = ++s->next_id;
    fprintf(s->f, "<clipPath id=\"clip%d\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/></clipPath>\n",
            p->clip_id, p->x0, p->y0, p->w, p->h);
    axis_ticks(s, p, 0);
    axis_ticks(s, p, 1);
    fprintf(s->f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n",
            p->x0, p->y0, p->w, p->h);
    if (title != NULL) svg_text(s, p->x0, p->y0 - 8, 13, "start", "font-weight=\"bold\"", "%s", title);
    if (xlabel != NULL) svg_text(s, p->x0 + 0.5 * p->w, p->y0 + p->h + 36, 12, "middle", NULL, "%s", xlabel);
    if (ylabel != NULL) {
        double x = p->x0 - 52, y = p->y0 + 0.5 * p->h;
        char rot[64];
        snprintf(rot, sizeof rot, "transform=\"rotate(-90 %.1f %.1f)\"", x, y);
        svg_text(s, x, y, 12, "middle", rot, "%s", ylabel);
    }
}

static void poly_begin(svg_t *s, const svg_panel_t *p, const char *color, double width, const char *dash)
{
    fprintf(s->f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.2g\" stroke-linejoin=\"round\"", color,
            width);
    if (dash != NULL) fprintf(s->f, " stroke-dasharray=\"%s\"", dash);
    fprintf(s->f, " clip-path=\"url(#clip%d)\" points=\"", p->clip_id);
}

void svg_panel_series(svg_t *s, const svg_panel_t *p, const double *x, const double *y, size_t n, const char *color,
                      double width, const char *dash)
{
    int open = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i])) {
            if (open) fputs("\"/>\n", s->f);
            open = 0;
            continue;
        }
        if (!open) poly_begin(s, p, color, width, dash);
        open = 1;
        /* clamp far-outside points so the numbers stay small; the clip path hides them */
        double px = fmax(p->x0 - 1e4, fmin(p->x0 + 1e4, svg_px(p, x[i])));
        double py = fmax(p->y0 - 1e4, fmin(p->y0 + 1e4, svg_py(p, y[i])));
        fprintf(s->f, "%.1f,%.1f ", px, py);
    }
    if (open) fputs("\"/>\n", s->f);
}

void svg_panel_dots(svg_t *s, const svg_panel_t *p, const double *x, const double *y, size_t n, const char *color,
                    double radius, double opacity)
{
    fprintf(s->f, "<g fill=\"%s\" fill-opacity=\"%.2g\" clip-path=\"url(#clip%d)\">\n", color, opacity, p->clip_id);
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(y[i])) continue;
        fprintf(s->f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.2g\"/>\n", svg_px(p, x[i]), svg_py(p, y[i]), radius);
    }
    fputs("</g>\n", s->f);
}

void svg_panel_hline(svg_t *s, const svg_panel_t *p, double y, const char *color, double width, const char *dash)
{
    if (y < p->ymin || y > p->ymax) return;
    svg_line(s, p->x0, svg_py(p, y), p->x0 + p->w, svg_py(p, y), color, width, dash);
}

void svg_panel_vline(svg_t *s, const svg_panel_t *p, double x, const char *color, double width, const char *dash)
{
    if (x < p->xmin || x > p->xmax) return;
    svg_line(s, svg_px(p, x), p->y0, svg_px(p, x), p->y0 + p->h, color, width, dash);
}

static double legend_width(size_t n, const char *const *names)
{
    double w = 0.0;
    for (size_t i = 0; i < n; i++) w = fmax(w, 6.5 * (double)strlen(names[i]));
    return w + 40.0;
}

void svg_legend(svg_t *s, double x, double y, size_t n, const char *const *names, const char *const *colors,
                const char *const *dashes)
{
    double w = legend_width(n, names);
    fprintf(s->f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"white\" fill-opacity=\"0.85\" "
            "stroke=\"#999\"/>\n", x, y, w, 16.0 * (double)n + 6.0);
    for (size_t i = 0; i < n; i++) {
        double yy = y + 14 + 16.0 * (double)i;
        svg_line(s, x + 6, yy - 4, x + 28, yy - 4, colors[i], 2.0, dashes != NULL ? dashes[i] : NULL);
        svg_text(s, x + 33, yy, 11, "start", NULL, "%s", names[i]);
    }
}

void svg_panel_legend(svg_t *s, const svg_panel_t *p, size_t n, const char *const *names, const char *const *colors,
                      const char *const *dashes)
{
    svg_legend(s, p->x0 + p->w - legend_width(n, names) - 6, p->y0 + 6, n, names, colors, dashes);
}
