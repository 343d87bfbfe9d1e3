/* cmd_model.c - biped-model: evaluate the walker's model (qddot, impact, energy) on states read from stdin */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/lineio.h"
#include "model/model.h"
#include "model/model_fx.h"
#include "host_sim/outcheck.h"

#define EXIT_BAD 2

typedef enum { MODE_NONE, MODE_QDDOT, MODE_IMPACT, MODE_ENERGY } cmd_mode_t;

typedef struct {
    cmd_mode_t mode;
    int fixed;
    model_params_t params;
    model_fx_params_t fx_params; /* from params, for --fixed */
} options_t;

static const char USAGE[] =
    "usage: biped-model MODE [--fixed] [--params LIST]\n"
    "\n"
    "Evaluates the three-link walker's model (model/model.h, docs/model.md) on states read\n"
    "from stdin, one per line, and prints one line per state with %.17g.\n"
    "\n"
    "modes:\n"
    "  qddot     input  q1 q2 q3 dq1 dq2 dq3 u1 u2   (rad, rad/s, N m)\n"
    "            output ddq1 ddq2 ddq3               (rad/s^2), eq (1)\n"
    "  impact    input  q1 q2 q3 dq1 dq2 dq3         just before impact\n"
    "            output q1+ q2+ q3+ dq1+ dq2+ dq3+ Fx Fz  (relabelled; impulse in N s)\n"
    "  energy    input  q1 q2 q3 dq1 dq2 dq3\n"
    "            output T V E                        (J, stance foot at height 0)\n"
    "\n"
    "options:\n"
    "  --fixed         qddot only: use the fixed-point model (model_fx_qddot), print decimals\n"
    "  --params LIST   override parameters, e.g. r=1,l=0.5,m=5,MH=15,MT=10,g=9.81\n"
    "                  (any subset; names r l m MH MT g; values finite and > 0)\n"
    "  --help          this text\n"
    "\n"
    "Conventions: theta1 stance leg, theta2 swing leg, theta3 torso, absolute from the\n"
    "upward vertical, positive toward +x; u1 stance-hip motor, u2 swing-hip motor.\n"
    "Numbers are decimal (no hex, inf or nan). Input ranges: angles within +-1000 rad, rates\n"
    "within +-1000 rad/s, torques within +-1e6 N m.\n"
    "Blank lines and lines starting with # are ignored. A malformed line is reported on\n"
    "stderr with its line number and skipped; the exit status is then 2 (also when the output\n"
    "cannot be written).\n";

/* The accepted inputs: wide enough for any state of the walker, narrow enough that every
 * result is a finite double (an input of 1e308 is out of range, not a singular impact map). */
#define IN_MAX_RAD 1000.0
#define IN_MAX_RAD_S 1000.0
#define IN_MAX_NM 1e6

/* x to the nearest Q(31-f).f integer; -1 if it does not fit (no silent saturation). */
static int to_fx(double x, int frac_bits, int32_t *out)
{
    const double v = nearbyint(ldexp(x, frac_bits));
    if (!(v >= (double)INT32_MIN && v <= (double)INT32_MAX)) return -1;
    *out = (int32_t)v;
    return 0;
}

static const char *fx_strerror(model_fx_err_t e)
{
    switch (e) {
    case MODEL_FX_OK: return "ok";
    case MODEL_FX_ESINGULAR: return "det D out of its physical range";
    case MODEL_FX_ESAT: return "an intermediate saturated (result not to be trusted)";
    case MODEL_FX_EPARAM: return "parameters not representable in the fixed-point formats";
    case MODEL_FX_ENULL: return "a NULL argument";
    }
    return "unknown fixed-point error";
}

/* Set one named parameter from text; returns 0 or prints an error and returns -1. */
static int set_param(model_params_t *p, const char *item)
{
    static const struct {
        const char *name;
        size_t off;
    } names[] = {
        {"r", offsetof(model_params_t, r_m)},     {"l", offsetof(model_params_t, l_m)},
        {"m", offsetof(model_params_t, m_kg)},    {"MH", offsetof(model_params_t, mh_kg)},
        {"MT", offsetof(model_params_t, mt_kg)},  {"g", offsetof(model_params_t, g_m_s2)},
    };
    const char *eq = strchr(item, '=');
    if (eq == NULL) {
        char qi[80];
        fprintf(stderr, "biped-model: --params: \"%s\" is not NAME=VALUE\n", lineio_quote(qi, sizeof qi, item));
        return -1;
    }
    const size_t nlen = (size_t)(eq - item);
    char q[80];
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (strlen(names[i].name) != nlen || strncmp(item, names[i].name, nlen) != 0) continue;
        double v = 0.0;
        if (lineio_number(eq + 1, &v) != LINEIO_OK) {
            fprintf(stderr, "biped-model: --params: value of %s \"%s\" is not a finite number\n", names[i].name,
                    lineio_quote(q, sizeof q, eq + 1));
            return -1;
        }
        double *field = (double *)(void *)((char *)p + names[i].off);
        *field = v;
        return 0;
    }
    char name[40];
    snprintf(name, sizeof name, "%.*s", (int)(nlen < 39 ? nlen : 39), item);
    fprintf(stderr, "biped-model: --params: unknown parameter \"%s\" (known: r l m MH MT g)\n",
            lineio_quote(q, sizeof q, name));
    return -1;
}

/* Parse "r=1,l=0.5,..." into p, then validate. Returns 0 or -1 (message printed). */
static int parse_params(model_params_t *p, const char *list)
{
    char buf[512];
    if (strlen(list) >= sizeof buf) {
        fprintf(stderr, "biped-model: --params: list too long\n");
        return -1;
    }
    strcpy(buf, list);
    if (buf[0] == '\0') {
        fprintf(stderr, "biped-model: --params: empty list\n");
        return -1;
    }
    char *item = buf;
    for (;;) {
        char *comma = strchr(item, ',');
        if (comma != NULL) *comma = '\0';
        if (item[0] == '\0') {
            char q[80];
            fprintf(stderr, "biped-model: --params: empty item in \"%s\"\n", lineio_quote(q, sizeof q, list));
            return -1;
        }
        if (set_param(p, item) != 0) return -1;
        if (comma == NULL) break;
        item = comma + 1;
    }
    const model_err_t e = model_params_validate(p);
    if (e != MODEL_OK) {
        fprintf(stderr, "biped-model: --params: %s\n", model_strerror(e));
        return -1;
    }
    return 0;
}

static int fx_accepts(const model_params_t *p, void *ctx)
{
    model_fx_params_t fx;
    (void)ctx;
    return model_fx_params_from(p, &fx) == MODEL_FX_OK;
}

/* The values each parameter may take in the fixed-point formats, the others as given. */
static void fixed_ranges(const model_params_t *p)
{
    fprintf(stderr, "biped-model: --fixed: the fixed-point model takes, one parameter at a time (the others as given):");
    for (int k = 0; k < MODEL_NPARAMS; k++) {
        double lo, hi;
        const model_param_t pk = (model_param_t)k;
        const char *sep = k ? "," : "", *name = model_param_name(pk), *unit = model_param_unit(pk);
        if (model_param_range(p, pk, fx_accepts, NULL, &lo, &hi) != 0) fprintf(stderr, "%s no %s", sep, name);
        else if (lo <= MODEL_PARAM_RANGE_LO) fprintf(stderr, "%s %s up to %.6g %s", sep, name, hi, unit);
        else if (hi >= MODEL_PARAM_RANGE_HI) fprintf(stderr, "%s %s from %.6g %s", sep, name, lo, unit);
        else fprintf(stderr, "%s %s in [%.6g, %.6g] %s", sep, name, lo, hi, unit);
    }
    fputc('\n', stderr);
}

/* Returns 0 to run, 1 for --help printed, -1 for a usage error (message printed). */
static int parse_args(int argc, char **argv, options_t *o)
{
    o->mode = MODE_NONE;
    o->fixed = 0;
    o->params = MODEL_PARAMS_DEFAULT;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        char q[80];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(USAGE, stdout);
            return outcheck_report("biped-model", stdout, "standard output") == 0 ? 1 : -1;
        } else if (strcmp(a, "--fixed") == 0) {
            o->fixed = 1;
        } else if (strcmp(a, "--params") == 0 || strncmp(a, "--params=", 9) == 0) {
            const char *list = a[8] == '=' ? a + 9 : (i + 1 < argc ? argv[++i] : NULL);
            if (list == NULL) {
                fprintf(stderr, "biped-model: --params needs a list, e.g. --params r=1,m=5\n");
                return -1;
            }
            if (parse_params(&o->params, list) != 0) return -1;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "biped-model: unknown option \"%s\" (try --help)\n", lineio_quote(q, sizeof q, a));
            return -1;
        } else if (o->mode != MODE_NONE) {
            fprintf(stderr, "biped-model: unexpected argument \"%s\" (one mode only)\n", lineio_quote(q, sizeof q, a));
            return -1;
        } else if (strcmp(a, "qddot") == 0) {
            o->mode = MODE_QDDOT;
        } else if (strcmp(a, "impact") == 0) {
            o->mode = MODE_IMPACT;
        } else if (strcmp(a, "energy") == 0) {
            o->mode = MODE_ENERGY;
        } else {
            fprintf(stderr, "biped-model: unknown mode \"%s\" (qddot, impact, energy; try --help)\n",
                    lineio_quote(q, sizeof q, a));
            return -1;
        }
    }
    if (o->mode == MODE_NONE) {
        fprintf(stderr, "biped-model: no mode given (qddot, impact, energy; try --help)\n");
        return -1;
    }
    if (o->fixed && o->mode != MODE_QDDOT) {
        fprintf(stderr, "biped-model: --fixed applies to qddot only\n");
        return -1;
    }
    if (o->fixed) {
        char why[200];
        const model_fx_err_t e = model_fx_params_explain(&o->params, &o->fx_params, why, sizeof why);
        if (e != MODEL_FX_OK) {
            fprintf(stderr, "biped-model: --fixed: %s: %s\n", fx_strerror(e), why);
            fixed_ranges(&o->params);
            return -1;
        }
    }
    return 0;
}

/* Fixed-point qddot: angles wrapped to [-pi, pi] (the model depends on them only through
 * sin and cos), then rounded to Q2.29, rates to Q5.26, torques to Q9.22; ddq from
 * model_fx_qddot in Q8.23, printed as decimals. Returns 0 or -1 with why. */
static int fixed_qddot(const model_fx_params_t *p, const double in[8], double ddq[3], char *why, size_t why_len)
{
    static const char *const names[8] = {"q1", "q2", "q3", "dq1", "dq2", "dq3", "u1", "u2"};
    int32_t fx[8];
    for (int i = 0; i < 8; i++) {
        const int f = i < 3 ? FX_F_Q2_29 : (i < 6 ? FX_F_Q5_26 : FX_F_Q9_22);
        const double x = i < 3 ? remainder(in[i], 2.0 * M_PI) : in[i];
        if (to_fx(x, f, &fx[i]) != 0) {
            snprintf(why, why_len, "%s = %g outside the fixed-point range of Q%d.%d (+-%g)", names[i], in[i],
                     31 - f, f, ldexp(1.0, 31 - f));
            return -1;
        }
    }
    q8_23_t out[3];
    const model_fx_err_t e = model_fx_qddot(p, fx, fx + 3, fx + 6, out);
    if (e != MODEL_FX_OK) {
        snprintf(why, why_len, "fixed-point model: %s", fx_strerror(e));
        return -1;
    }
    for (int i = 0; i < 3; i++) ddq[i] = ldexp((double)out[i], -FX_F_Q8_23);
    return 0;
}

/* The n inputs of a record within their ranges (q1 q2 q3 dq1 dq2 dq3 [u1 u2]); 0 or -1 with why. */
static int check_ranges(const double *in, size_t n, char *why, size_t why_len)
{
    static const char *const names[8] = {"q1", "q2", "q3", "dq1", "dq2", "dq3", "u1", "u2"};
    for (size_t i = 0; i < n && i < 8; i++) {
        const double lim = i < 3 ? IN_MAX_RAD : i < 6 ? IN_MAX_RAD_S : IN_MAX_NM;
        if (!(fabs(in[i]) <= lim)) {
            snprintf(why, why_len, "%s = %g outside [-%g, %g] %s", names[i], in[i], lim, lim,
                     i < 3 ? "rad" : i < 6 ? "rad/s" : "N m");
            return -1;
        }
    }
    return 0;
}

/* Evaluate one record; out/n_out receive the results. Returns 0 or -1 with why. */
static int eval_record(const options_t *o, const double *in, double *out, size_t *n_out, char *why, size_t why_len)
{
    const model_params_t *p = &o->params;
    if (check_ranges(in, o->mode == MODE_QDDOT ? 8 : 6, why, why_len) != 0) return -1;
    switch (o->mode) {
    case MODE_QDDOT:
        *n_out = 3;
        if (o->fixed) return fixed_qddot(&o->fx_params, in, out, why, why_len);
        model_qddot(p, in, in + 3, in + 6, out);
        return 0;
    case MODE_IMPACT: {
        *n_out = 8;
        const model_err_t e = model_impact(p, in, in + 3, out, out + 3, out + 6);
        if (e != MODEL_OK) {
            snprintf(why, why_len, "impact map: %s", model_strerror(e));
            return -1;
        }
        return 0;
    }
    case MODE_ENERGY:
        *n_out = 3;
        out[0] = model_kinetic_j(p, in, in + 3);
        out[1] = model_potential_j(p, in);
        out[2] = out[0] + out[1];
        return 0;
    case MODE_NONE:
        break;
    }
    snprintf(why, why_len, "no mode");
    return -1;
}

int main(int argc, char **argv)
{
    options_t o;
    const int a = parse_args(argc, argv, &o);
    if (a != 0) return a > 0 ? 0 : EXIT_BAD;
    const size_t n_in = o.mode == MODE_QDDOT ? 8 : 6;
    lineio_reader_t rd;
    lineio_init(&rd, stdin);
    int bad = 0;
    for (;;) {
        double in[LINEIO_MAX_FIELDS], out[8];
        size_t n_got = 0, n_out = 0;
        char why[LINEIO_WHY_LEN];
        const lineio_status_t st = lineio_next(&rd, in, n_in, n_in, &n_got, why, sizeof why);
        if (st == LINEIO_EOF) break;
        if (st == LINEIO_EIO) {
            fprintf(stderr, "biped-model: stdin: line %ld: %s\n", rd.line_no, why);
            return outcheck_exit("biped-model", EXIT_BAD, EXIT_BAD);
        }
        int ok = st == LINEIO_OK && eval_record(&o, in, out, &n_out, why, sizeof why) == 0;
        for (size_t i = 0; ok && i < n_out; i++) {
            if (!isfinite(out[i])) {
                snprintf(why, sizeof why, "result %zu is not finite", i + 1);
                ok = 0;
            }
        }
        if (!ok) {
            fprintf(stderr, "biped-model: line %ld: %s\n", rd.line_no, why);
            bad = 1;
            continue;
        }
        lineio_print(stdout, out, n_out);
    }
    return outcheck_exit("biped-model", bad ? EXIT_BAD : 0, EXIT_BAD);
}
