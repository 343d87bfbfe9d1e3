/* plot_run.c - biped-plot: read a log into the bounded digest (decimated series, phase ring, figures, impacts) */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/lineio.h"
#include "host_sim/plot_run.h"

static const char *const SER_COL[NSER] = {"th1_rad", "th2_rad",  "th3_rad",  "dth1_rad_s", "u1_nm",  "u2_nm",
                                          "tau_a_nm", "tau_b_nm", "energy_j", "ctl_s",      "ctl_y1", "ctl_y2"};

/* ---- decimation ------------------------------------------------------------------------ */

static void cell_merge(plot_cell_t *a, const plot_cell_t *b)
{
    if (b->has) {
        if (!a->has || b->lo < a->lo) a->lo = b->lo, a->t_lo = b->t_lo;
        if (!a->has || b->hi > a->hi) a->hi = b->hi, a->t_hi = b->t_hi;
        a->has = true;
    }
    a->gap = a->gap || b->gap;
}

/* Halve the resolution: bucket i <- buckets 2i, 2i+1. */
static void buckets_halve(plot_run_t *r)
{
    for (int s = 0; s < NSER; s++) {
        for (size_t i = 0; i < NBUCKET / 2; i++) {
            plot_cell_t c = r->cell[s][2 * i];
            cell_merge(&c, &r->cell[s][2 * i + 1]);
            r->cell[s][i] = c;
        }
        memset(&r->cell[s][NBUCKET / 2], 0, sizeof(plot_cell_t) * (NBUCKET - NBUCKET / 2));
    }
    r->nb = (r->nb + 1) / 2;
    r->w *= 2.0;
}

static void buckets_add(plot_run_t *r, double t, const double *v)
{
    double k = floor((t - r->t0) / r->w);
    /* |t| <= PLOT_MAX_ABS: t - t0 <= 2e9 s is about 2^33 times the 2000 first buckets (1e-4 s): 64
     * halvings always suffice */
    for (int h = 0; h < 64 && k >= (double)NBUCKET; h++) {
        buckets_halve(r);
        k = floor((t - r->t0) / r->w);
    }
    if (!(k < (double)NBUCKET)) k = (double)NBUCKET - 1.0;
    size_t i = k > 0.0 ? (size_t)k : 0;
    if (i + 1 > r->nb) r->nb = i + 1;
    for (int s = 0; s < NSER; s++) {
        plot_cell_t *c = &r->cell[s][i];
        if (!isfinite(v[s])) {
            c->gap = true;
            continue;
        }
        r->ser_seen[s] = true;
        plot_cell_t one = {v[s], v[s], t, t, true, false};
        cell_merge(c, &one);
    }
}

/* The decimated series s as points (t, y), NaN where the log had only empty cells. */
size_t plot_series_points(const plot_run_t *r, int s, double *t, double *y)
{
    size_t n = 0;
    for (size_t i = 0; i < r->nb; i++) {
        const plot_cell_t *c = &r->cell[s][i];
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

static void phase_add(plot_run_t *r, double t, double th1, double dth1, bool impact)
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

/* The first time on the grid next + k step (k = 0, 1, ...) after t, in one step (no loop: a
 * long gap in the log, 1e9 s at 1 ms, is 1e12 grid points). */
static double grid_after(double next, double t, double step)
{
    if (next > t) return next;
    const double n = next + (floor((t - next) / step) + 1.0) * step;
    return n > t ? n : t + step; /* rounding; t + step > t for |t| <= PLOT_MAX_ABS, step >= 1 ms */
}

static void frames_add(plot_run_t *r, const plot_frame_t *f)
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
            r->next_strobe_s = grid_after(r->next_strobe_s, f->t, r->every_s);
        }
    }
    if (f->t >= r->next_anim_s) {
        if (r->n_anim == NANIM) {
            r->anim_truncated = true;
        } else {
            r->anim[r->n_anim++] = *f;
            r->next_anim_s = grid_after(r->next_anim_s, f->t, ANIM_DT_S);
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

/* A numeric cell: a finite number within +-PLOT_MAX_ABS, or empty (NaN) when not required. */
static int cell(csvr_t *c, int col, double *out, bool required)
{
    if (csvr_num(c, col, out) != 0) return -1;
    if (isnan(*out)) {
        if (!required) return 0;
        csvr_fail(c, "column '%s' (field %d) is empty; it is required", c->name[col], col + 1);
        return -1;
    }
    if (!(fabs(*out) <= PLOT_MAX_ABS)) {
        csvr_fail(c, "column '%s' (field %d): %g is outside [-%g, %g]", c->name[col], col + 1, *out, PLOT_MAX_ABS,
                  PLOT_MAX_ABS);
        return -1;
    }
    return 0;
}

static int need(csvr_t *c, int col, double *out) { return cell(c, col, out, true); }

static int parse_leg(csvr_t *c, int col, int *leg)
{
    const char *s = csvr_text(c, col);
    *leg = -1;
    if (s[0] == '\0') return 0;
    if ((s[0] == 'A' || s[0] == 'B') && s[1] == '\0') {
        *leg = s[0] == 'A' ? 0 : 1;
        return 0;
    }
    char q[32];
    csvr_fail(c, "column 'stance_leg' (field %d): '%s' is not A or B", col + 1, lineio_quote(q, sizeof q, s));
    return -1;
}

static void note_impact(plot_run_t *r, double t, double sx)
{
    if (r->n_imp < NIMPACT) r->imp_t[r->n_imp] = t, r->imp_x[r->n_imp] = sx;
    if (r->n_imp == 0) r->imp_t_first = t, r->imp_x_first = sx;
    r->imp_t_last = t, r->imp_x_last = sx;
    r->n_imp++;
}

/* One row inside the window. */
static int take_row(plot_run_t *r, csvr_t *c, const cols_t *k, double t)
{
    plot_frame_t f = {t, 0.0, {0.0, 0.0, 0.0}, -1};
    double v[NSER], step = (double)NAN;
    if (need(c, k->sx, &f.sx) != 0 || parse_leg(c, k->leg, &f.leg) != 0 || cell(c, k->step, &step, false) != 0) return -1;
    for (int s = 0; s < NSER; s++)
        if (cell(c, k->ser[s], &v[s], s <= S_TH3) != 0) return -1;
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

int plot_read_log(plot_run_t *r, csvr_t *c, const plot_opts_t *o)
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

/* ---- the summary, the poses ------------------------------------------------------------ */

void plot_make_summary(plot_run_t *r, const char *log)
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
void plot_draw_summary(svg_t *s, const plot_run_t *r)
{
    svg_text(s, 12, 18, 13, "start", NULL, "%s", r->summary);
    svg_text(s, 12, 34, 12, "start", NULL, "%s", r->summary2);
}

/* World positions (x forward, z up) from the stance foot and the absolute angles (docs/model.md). */
void plot_pose(const plot_frame_t *f, double r_m, double l_m, plot_pose_t *p)
{
    p->hx = f->sx + r_m * sin(f->th[0]), p->hz = r_m * cos(f->th[0]);
    p->tx = p->hx + l_m * sin(f->th[2]), p->tz = p->hz + l_m * cos(f->th[2]);
    double fx = p->hx - r_m * sin(f->th[1]), fz = p->hz - r_m * cos(f->th[1]);
    if (f->leg == 1) p->bx = f->sx, p->bz = 0.0, p->ax = fx, p->az = fz;
    else p->ax = f->sx, p->az = 0.0, p->bx = fx, p->bz = fz; /* A, or no stance_leg column */
}

bool plot_has_outputs(const plot_run_t *r) { return r->ser_seen[S_S] || r->ser_seen[S_Y1] || r->ser_seen[S_Y2]; }
