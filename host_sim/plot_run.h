/* plot_run.h - biped-plot's modules: its options, the bounded digest of a biped-sim log, and the figure writers */
/* SPDX-License-Identifier: MIT */
#ifndef PLOT_RUN_H
#define PLOT_RUN_H

#include <stdbool.h>
#include <stddef.h>

#include "host_sim/csvread.h"
#include "host_sim/svg.h"

/* biped-plot's command line (host_sim/cmd_plot.c) */
typedef struct {
    const char *log, *dir;
    double from_s, to_s, every_s, r_m, l_m, umax_nm;
} plot_opts_t;

/* ---- what is kept of the log (all fixed size) ------------------------------------------- */

enum { S_TH1, S_TH2, S_TH3, S_DTH1, S_U1, S_U2, S_TA, S_TB, S_E, S_S, S_Y1, S_Y2, NSER };

#define NBUCKET 2000   /* time buckets: min and max of each -> at most 4000 points per series */
#define NPHASE 4000    /* sampled (theta1, dtheta1) points over the whole window */
#define NRING 8192     /* the last rows at full resolution for the limit cycle */
#define NSTROBE 600    /* stick figures in the strobe */
#define NANIM 3000     /* animation frames (40 ms: 120 s) */
#define NIMPACT 4096   /* impacts marked on the plots */
#define ANIM_DT_S 0.04
#define PLOT_MAX_ABS 1e9 /* every number in the log (t_s, angles, x, torques, ...) within +-1e9 */

typedef struct {
    double lo, hi, t_lo, t_hi;
    bool has, gap;
} plot_cell_t;

typedef struct {
    double t, sx, th[3];
    int leg; /* physical stance leg: 0 A, 1 B, -1 not in the log */
} plot_frame_t;

typedef struct {
    /* time buckets */
    double t0, w;
    size_t nb;
    plot_cell_t cell[NSER][NBUCKET];
    bool ser_seen[NSER];
    /* phase portrait */
    double ph_x[NPHASE], ph_y[NPHASE];
    size_t ph_n;
    unsigned long ph_stride, ph_count;
    double ring_x[NRING], ring_y[NRING], ring_t[NRING];
    bool ring_imp[NRING];
    size_t ring_head, ring_n;
    /* figures */
    plot_frame_t strobe[NSTROBE], anim[NANIM];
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
} plot_run_t;

typedef struct {
    double hx, hz, tx, tz; /* hip, torso mass */
    double ax, az, bx, bz; /* feet of the physical legs A and B */
} plot_pose_t;

#define COLOR_A "#1f77b4"
#define COLOR_B "#ff7f0e"
#define FIG_W 960.0

/* ---- plot_run.c: reading and the summary ---------------------------------------------------- */

/* Read the whole log (window [from, to]) into r. 0, or -1 with the message in c->err. */
int plot_read_log(plot_run_t *r, csvr_t *c, const plot_opts_t *o);
/* The two summary lines (r->summary, r->summary2) from what plot_read_log kept. */
void plot_make_summary(plot_run_t *r, const char *log);
/* The two summary lines at the top of a figure. */
void plot_draw_summary(svg_t *s, const plot_run_t *r);
/* The decimated series s as points (t, y), NaN where the log had only empty cells; returns the count. */
size_t plot_series_points(const plot_run_t *r, int s, double *t, double *y);
/* World positions (x forward, z up) of a frame's joints and feet. */
void plot_pose(const plot_frame_t *f, double r_m, double l_m, plot_pose_t *p);
/* Whether the log had any controller output (ctl_s, ctl_y1, ctl_y2) values. */
bool plot_has_outputs(const plot_run_t *r);

/* ---- the figures: DIR/NAME.svg; 0, or -1 with err set -------------------------------------- */

int plot_angles(const plot_run_t *r, const char *dir, char *err, size_t n);                /* plot_time.c */
int plot_torques(const plot_run_t *r, const char *dir, double umax, char *err, size_t n);  /* plot_time.c */
int plot_energy(const plot_run_t *r, const char *dir, char *err, size_t n);                /* plot_time.c */
int plot_outputs(const plot_run_t *r, const char *dir, char *err, size_t n);               /* plot_time.c */
int plot_phase(const plot_run_t *r, const char *dir, char *err, size_t err_len);           /* plot_time.c */
int plot_strobe(const plot_run_t *r, const plot_opts_t *o, char *err, size_t err_len);     /* plot_strobe.c */
int plot_anim(const plot_run_t *r, const plot_opts_t *o, char *err, size_t err_len);       /* plot_anim.c */

#endif
