/* cmd_bench.c - biped-bench: host timings per call (double vs fixed-point forward dynamics), median of several runs */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "model/model.h"
#include "model/model_fx.h"
#include "host_sim/optval.h"
#include "host_sim/outcheck.h"

#define EXIT_BAD 2
#define N_STATES 1024 /* pre-generated states, cycled through (fits in L1/L2) */
#define MAX_RUNS 99

static const char USAGE[] =
    "usage: biped-bench [--runs N] [--calls N]\n"
    "\n"
    "Prints ns per call of each benchmarked function on this host: the median of N runs\n"
    "(default 7, odd, 1..99) of M calls each (default 1000000, 1000..100000000), cycling\n"
    "through 1024 pre-generated random states (angles +-0.8 rad, rates +-5 rad/s,\n"
    "torques +-150 N m; fixed seed). The last column is the ratio to the first row.\n"
    "Host timings only: they say nothing about an MCU's cycle counts.\n"
    "\n"
    "options:\n"
    "  --runs N    runs per row (median reported)\n"
    "  --calls N   calls per run\n"
    "  --help      this text\n";

/* The inputs every row draws from: double and fixed-point copies of the same states. */
typedef struct {
    double q_rad[N_STATES][3], dq_rad_s[N_STATES][3], u_nm[N_STATES][2];
    q2_29_t q_fx[N_STATES][3];
    q5_26_t dq_fx[N_STATES][3];
    q9_22_t u_fx[N_STATES][2];
} bench_states_t;

static bench_states_t g_states;
static volatile double g_sink_d;   /* results go here so no call is optimised away */
static volatile int32_t g_sink_fx;

/* ---- rows: one function each, running `calls` evaluations; add new rows here ---- */

static void row_model_qddot(long calls)
{
    double acc = 0.0;
    for (long i = 0; i < calls; i++) {
        const size_t k = (size_t)i & (N_STATES - 1);
        double ddq[3];
        model_qddot(&MODEL_PARAMS_DEFAULT, g_states.q_rad[k], g_states.dq_rad_s[k], g_states.u_nm[k], ddq);
        acc += ddq[0];
    }
    g_sink_d = acc;
}

static void row_model_fx_qddot(long calls)
{
    int32_t acc = 0;
    for (long i = 0; i < calls; i++) {
        const size_t k = (size_t)i & (N_STATES - 1);
        q8_23_t ddq[3];
        (void)model_fx_qddot(&MODEL_FX_PARAMS_DEFAULT, g_states.q_fx[k], g_states.dq_fx[k], g_states.u_fx[k], ddq);
        acc ^= ddq[0];
    }
    g_sink_fx = acc;
}

static void row_fx_sincos(long calls)
{
    int32_t acc = 0;
    for (long i = 0; i < calls; i++) {
        const size_t k = (size_t)i & (N_STATES - 1);
        int32_t s = 0, c = 0;
        fx_sincos_q2_29(g_states.q_fx[k][0], &s, &c);
        acc ^= s ^ c;
    }
    g_sink_fx = acc;
}

typedef struct {
    const char *name;
    void (*run)(long calls);
} bench_row_t;

static const bench_row_t ROWS[] = {
    {"model_qddot (double)", row_model_qddot},
    {"model_fx_qddot (fixed point)", row_model_fx_qddot},
    {"fx_sincos_q2_29", row_fx_sincos},
};

/* ---- harness ---- */

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}
static double sym(uint64_t *s, double a) { return a * (2.0 * (double)(splitmix(s) >> 11) * 0x1.0p-53 - 1.0); }
static int32_t to_q(double x, int f) { return (int32_t)llround(x * (double)(1LL << f)); }

static void make_states(void)
{
    uint64_t seed = 12345u;
    for (size_t k = 0; k < N_STATES; k++) {
        for (int i = 0; i < 3; i++) {
            g_states.q_fx[k][i] = to_q(sym(&seed, 0.8), FX_F_Q2_29);
            g_states.dq_fx[k][i] = to_q(sym(&seed, 5.0), FX_F_Q5_26);
            g_states.q_rad[k][i] = (double)g_states.q_fx[k][i] / (double)(1LL << FX_F_Q2_29);
            g_states.dq_rad_s[k][i] = (double)g_states.dq_fx[k][i] / (double)(1LL << FX_F_Q5_26);
        }
        for (int i = 0; i < 2; i++) {
            g_states.u_fx[k][i] = to_q(sym(&seed, 150.0), FX_F_Q9_22);
            g_states.u_nm[k][i] = (double)g_states.u_fx[k][i] / (double)(1LL << FX_F_Q9_22);
        }
    }
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median ns per call of one row over `runs` runs (one untimed warm-up run first). */
static double time_row(const bench_row_t *row, int runs, long calls)
{
    double t[MAX_RUNS] = {0};
    row->run(calls / 10 + 1);
    for (int r = 0; r < runs; r++) {
        const double t0 = now_ns();
        row->run(calls);
        t[r] = (now_ns() - t0) / (double)calls;
    }
    qsort(t, (size_t)runs, sizeof t[0], cmp_double);
    return t[runs / 2];
}

/* Parse a whole-number option value in [lo, hi]; returns 0 or prints an error. */
static int parse_long(const char *opt, const char *s, long lo, long hi, long *out)
{
    double v = 0.0;
    if (optval_whole("biped-bench", opt, s, (double)lo, (double)hi, &v) != 0) return -1;
    *out = (long)v;
    return 0;
}

int main(int argc, char **argv)
{
    long runs = 7, calls = 1000000;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            fputs(USAGE, stdout);
            return outcheck_exit("biped-bench", 0, EXIT_BAD);
        } else if (strcmp(argv[i], "--runs") == 0) {
            if (parse_long("--runs", i + 1 < argc ? argv[++i] : NULL, 1, MAX_RUNS, &runs) != 0) return EXIT_BAD;
            if (runs % 2 == 0) {
                fprintf(stderr, "biped-bench: --runs %ld: must be odd (the median is one run)\n", runs);
                return EXIT_BAD;
            }
        } else if (strcmp(argv[i], "--calls") == 0) {
            if (parse_long("--calls", i + 1 < argc ? argv[++i] : NULL, 1000, 100000000, &calls) != 0) return EXIT_BAD;
        } else {
            fprintf(stderr, "biped-bench: unknown argument \"%s\" (try --help)\n", argv[i]);
            return EXIT_BAD;
        }
    }
    make_states();
    printf("%-32s %12s %10s\n", "function", "ns/call", "ratio");
    double base = 0.0;
    for (size_t r = 0; r < sizeof ROWS / sizeof ROWS[0]; r++) {
        const double ns = time_row(&ROWS[r], (int)runs, calls);
        if (r == 0) base = ns;
        printf("%-32s %12.1f %10.2f\n", ROWS[r].name, ns, ns / base);
    }
    printf("(median of %ld runs x %ld calls; ratio to the first row; host gcc -O2)\n", runs, calls);
    return outcheck_exit("biped-bench", 0, EXIT_BAD);
}
