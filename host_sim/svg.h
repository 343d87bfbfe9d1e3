/* svg.h - a small SVG writer: primitives, escaped text, and x-y plot panels with ticks and legends */
/* SPDX-License-Identifier: MIT */
#ifndef SVG_H
#define SVG_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    int next_id;   /* for clip paths */
} svg_t;

/* Create path and write the <svg> root (w x h px, white background). 0, or -1 with err set. */
int svg_open(svg_t *s, const char *path, double w_px, double h_px, char *err, size_t err_len);
/* Close the root and the file; 0, or -1 (write error) with err set. */
int svg_close(svg_t *s, const char *path, char *err, size_t err_len);

/* Raw markup (the caller escapes). */
void svg_raw(svg_t *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Text, XML-escaped; anchor "start" | "middle" | "end"; extra: more attributes or NULL. */
void svg_text(svg_t *s, double x, double y, double size_px, const char *anchor, const char *extra, const char *fmt,
              ...) __attribute__((format(printf, 7, 8)));
/* text with &lt; &gt; &amp; &quot; escaped and control bytes (not allowed in XML) as '?'. */
void svg_escape(FILE *f, const char *text);
void svg_line(svg_t *s, double x1, double y1, double x2, double y2, const char *stroke, double width,
              const char *dash);

/* A plot panel: pixel box (x0, y0 top-left, w, h) and the data range it shows. */
typedef struct {
    double x0, y0, w, h;
    double xmin, xmax, ymin, ymax;
    int clip_id;
} svg_panel_t;

/* Set the data range; an empty or non-finite range is widened to something drawable.
 * pad_frac: fraction of the y span added above and below. */
void svg_panel_range(svg_panel_t *p, double xmin, double xmax, double ymin, double ymax, double pad_frac);
double svg_px(const svg_panel_t *p, double x);
double svg_py(const svg_panel_t *p, double y);

/* "Nice" ticks (1, 2, 5 x 10^k) covering [lo, hi] with about target intervals: first tick, step. */
void svg_nice_ticks(double lo, double hi, int target, double *first, double *step);

/* Frame, grid, tick labels, axis labels, title (any may be NULL); defines the panel's clip path. */
void svg_panel_axes(svg_t *s, svg_panel_t *p, const char *title, const char *xlabel, const char *ylabel);

/* A polyline through (x[i], y[i]) clipped to the panel; a NaN in x or y breaks the line. */
void svg_panel_series(svg_t *s, const svg_panel_t *p, const double *x, const double *y, size_t n, const char *color,
                      double width, const char *dash);
/* Dots at (x[i], y[i]) (NaN skipped). */
void svg_panel_dots(svg_t *s, const svg_panel_t *p, const double *x, const double *y, size_t n, const char *color,
                    double radius, double opacity);
/* A horizontal / vertical line across the panel at data y / x (skipped when outside the range). */
void svg_panel_hline(svg_t *s, const svg_panel_t *p, double y, const char *color, double width, const char *dash);
void svg_panel_vline(svg_t *s, const svg_panel_t *p, double x, const char *color, double width, const char *dash);

/* A legend box with its top-left corner at (x, y) px: n entries, a line sample in colors[i], dashes[i] (may be NULL). */
void svg_legend(svg_t *s, double x, double y, size_t n, const char *const *names, const char *const *colors,
                const char *const *dashes);
/* A legend in the panel's top-right corner: n entries, a line sample in colors[i], dashes[i] (may be NULL). */
void svg_panel_legend(svg_t *s, const svg_panel_t *p, size_t n, const char *const *names, const char *const *colors,
                      const char *const *dashes);

#endif /* SVG_H */
