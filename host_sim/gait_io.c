/* gait_io.c - gait text files: parse (file:line errors), write, convert to gait_fx_t, generate firmware headers */
/* SPDX-License-Identifier: MIT */
#include "host_sim/gait_io.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/ctl.h"
#include "firmware/fw.h"
#include "model/model_fx.h"
#include "host_sim/infile.h"
#include "host_sim/lineio.h"
#include "host_sim/outcheck.h"

#define LINE_MAX_CHARS 1024
#define MAX_TOKENS 16

static int fail(char *err, size_t n, const char *fmt, ...)
{
    if (err && n > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return -1;
}

int gait_validate(const gait_t *g, char *err, size_t n)
{
    if (g->degree < 3 || g->degree > GAIT_D_MAX_DEGREE)
        return fail(err, n, "degree %d outside 3..%d", g->degree, GAIT_D_MAX_DEGREE);
    if (!isfinite(g->theta1_plus_rad) || !isfinite(g->theta1_minus_rad))
        return fail(err, n, "theta1_plus/theta1_minus must be finite");
    if (fabs(g->theta1_minus_rad - g->theta1_plus_rad) < 1e-3)
        return fail(err, n, "theta1_minus - theta1_plus = %g rad: must be at least 1e-3 apart",
                    g->theta1_minus_rad - g->theta1_plus_rad);
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree; i++)
            if (!isfinite(g->alpha_rad[k][i])) return fail(err, n, "alpha %d,%d is not finite", k, i);
    return 0;
}

/* Parse one number token (lineio_number: decimal, finite); 0 ok. */
static int parse_num(const char *tok, double *x) { return lineio_number(tok, x) == LINEIO_OK ? 0 : -1; }

#define PI_RAD 3.14159265358979323846
#define ANY 1e300 /* informative facts: any finite number */

typedef struct {
    const char *key;
    size_t off;    /* offset of the double in gait_t */
    double lo, hi; /* accepted range */
    const char *unit;
} num_key_t;

static const num_key_t NUM_KEYS[] = {
    {"theta1_plus", offsetof(gait_t, theta1_plus_rad), -PI_RAD, PI_RAD, " rad"},
    {"theta1_minus", offsetof(gait_t, theta1_minus_rad), -PI_RAD, PI_RAD, " rad"},
    /* the start of biped-sim's walk (sim_init.c), inside the firmware's rate format Q5.26 */
    {"dtheta1_minus", offsetof(gait_t, dtheta1_minus_rad_s), -GAIT_IO_MAX_RATE_RAD_S, GAIT_IO_MAX_RATE_RAD_S, " rad/s"},
    {"period", offsetof(gait_t, period_s), -ANY, ANY, ""},
    {"step_length", offsetof(gait_t, facts.step_length_m), -ANY, ANY, ""},
    {"speed", offsetof(gait_t, facts.speed_m_s), -ANY, ANY, ""},
    {"delta2", offsetof(gait_t, facts.delta2), -ANY, ANY, ""},
    {"peak_u1", offsetof(gait_t, facts.peak_u1_nm), -ANY, ANY, ""},
    {"peak_u2", offsetof(gait_t, facts.peak_u2_nm), -ANY, ANY, ""},
    {"min_clearance", offsetof(gait_t, facts.min_clearance_m), -ANY, ANY, ""},
    {"impact_fz", offsetof(gait_t, facts.impact_fz_ns), -ANY, ANY, ""},
    {"impact_friction", offsetof(gait_t, facts.impact_friction), -ANY, ANY, ""},
    /* 0: unknown; else the gravity of biped-sim's and biped-gait's --g */
    {"g", offsetof(gait_t, facts.g_m_s2), 0.0, GAIT_IO_MAX_G_M_S2, " m/s^2"},
};
#define N_NUM_KEYS (sizeof NUM_KEYS / sizeof NUM_KEYS[0])

/* "x outside [lo, hi] unit" for key; -1. */
static int out_of_range(char *err, size_t n, const char *where, const char *key, double x, const num_key_t *k)
{
    return fail(err, n, "%s%s %g outside [%.6g, %.6g]%s", where, key, x, k->lo, k->hi, k->unit);
}

static const num_key_t ALPHA_RANGE = {"alpha", 0, -PI_RAD, PI_RAD, " rad"};

int gait_name_check(const char *name, char *err, size_t n)
{
    const size_t len = strlen(name);
    int ok = len >= 1 && len <= GAIT_IO_MAX_NAME;
    for (size_t i = 0; ok && i < len; i++) {
        const unsigned char c = (unsigned char)name[i];
        ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    }
    if (ok) return 0;
    char q[60];
    return fail(err, n, "'%s' is not 1 to %d letters, digits or '_'", lineio_quote(q, sizeof q, name), GAIT_IO_MAX_NAME);
}

int gait_validate_file(const gait_t *g, char *err, size_t n)
{
    if (gait_validate(g, err, n) != 0) return -1;
    char why[120];
    if (g->name[0] != '\0' && gait_name_check(g->name, why, sizeof why) != 0) return fail(err, n, "name %s", why);
    for (size_t i = 0; i < N_NUM_KEYS; i++) {
        const num_key_t *k = &NUM_KEYS[i];
        double x;
        memcpy(&x, (const char *)g + k->off, sizeof x);
        if (!(x >= k->lo && x <= k->hi)) return out_of_range(err, n, "", k->key, x, k);
    }
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree; i++)
            if (!(fabs(g->alpha_rad[k][i]) <= PI_RAD))
                return out_of_range(err, n, "", k == 0 ? "alpha_torso" : "alpha_swing", g->alpha_rad[k][i], &ALPHA_RANGE);
    return 0;
}
/* seen[] slots: numeric keys, then these */
enum { SEEN_DEGREE = N_NUM_KEYS, SEEN_NAME, SEEN_TORSO, SEEN_SWING, SEEN_N };

static int split(char *line, char *tok[MAX_TOKENS])
{
    int nt = 0;
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    for (char *p = line; *p;) {
        while (*p && isspace((unsigned char)*p)) p++;
        if (!*p) break;
        if (nt == MAX_TOKENS) return -1;
        tok[nt++] = p;
        while (*p && !isspace((unsigned char)*p)) p++;
        if (*p) *p++ = '\0';
    }
    return nt;
}

/* One `key value...` line into g; seen[] tracks duplicates. */
static int parse_line(char **tok, int nt, gait_t *g, int seen[SEEN_N], const char *fn, int ln, char *err, size_t n)
{
    const char *key = tok[0];
    int slot = -1;
    for (size_t i = 0; i < N_NUM_KEYS; i++)
        if (strcmp(key, NUM_KEYS[i].key) == 0) slot = (int)i;
    if (strcmp(key, "degree") == 0) slot = SEEN_DEGREE;
    if (strcmp(key, "name") == 0) slot = SEEN_NAME;
    if (strcmp(key, "alpha_torso") == 0) slot = SEEN_TORSO;
    if (strcmp(key, "alpha_swing") == 0) slot = SEEN_SWING;
    char q[60], where[300];
    snprintf(where, sizeof where, "%s:%d: ", fn, ln);
    if (slot < 0) return fail(err, n, "%s:%d: unknown key '%s'", fn, ln, lineio_quote(q, sizeof q, key));
    if (seen[slot]) return fail(err, n, "%s:%d: key '%s' given twice", fn, ln, key);
    seen[slot] = ln;
    if (slot == SEEN_NAME) {
        char why[120];
        if (nt != 2) return fail(err, n, "%s:%d: name: one word of 1 to %d letters, digits or '_'", fn, ln, GAIT_IO_MAX_NAME);
        if (gait_name_check(tok[1], why, sizeof why) != 0) return fail(err, n, "%s:%d: name %s", fn, ln, why);
        memcpy(g->name, tok[1], strlen(tok[1]) + 1);
        return 0;
    }
    if (slot == SEEN_TORSO || slot == SEEN_SWING) {
        if (!seen[SEEN_DEGREE]) return fail(err, n, "%s:%d: %s before 'degree'", fn, ln, key);
        if (nt != g->degree + 2)
            return fail(err, n, "%s:%d: %s needs %d numbers (degree %d), got %d", fn, ln, key, g->degree + 1, g->degree, nt - 1);
        for (int i = 0; i <= g->degree; i++) {
            double *a = &g->alpha_rad[slot - SEEN_TORSO][i];
            if (parse_num(tok[i + 1], a) != 0)
                return fail(err, n, "%s:%d: %s: '%s' is not a finite number", fn, ln, key, lineio_quote(q, sizeof q, tok[i + 1]));
            if (!(fabs(*a) <= PI_RAD)) return out_of_range(err, n, where, key, *a, &ALPHA_RANGE);
        }
        return 0;
    }
    double x;
    if (nt != 2) return fail(err, n, "%s:%d: %s takes exactly one number, got %d values", fn, ln, key, nt - 1);
    if (parse_num(tok[1], &x) != 0)
        return fail(err, n, "%s:%d: %s: '%s' is not a finite number", fn, ln, key, lineio_quote(q, sizeof q, tok[1]));
    if (slot == SEEN_DEGREE) {
        if (x != floor(x) || x < 3 || x > GAIT_D_MAX_DEGREE)
            return fail(err, n, "%s:%d: degree must be an integer in 3..%d, got '%s'", fn, ln, GAIT_D_MAX_DEGREE, tok[1]);
        g->degree = (int)x;
        return 0;
    }
    if (!(x >= NUM_KEYS[slot].lo && x <= NUM_KEYS[slot].hi)) return out_of_range(err, n, where, key, x, &NUM_KEYS[slot]);
    memcpy((char *)g + NUM_KEYS[slot].off, &x, sizeof x);
    return 0;
}

int gait_parse(const char *text, const char *fn, gait_t *out, char *err, size_t n)
{
    gait_t g;
    int seen[SEEN_N] = {0};
    char line[LINE_MAX_CHARS];
    memset(&g, 0, sizeof g);
    int ln = 0;
    for (const char *p = text; *p;) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        ln++;
        if (len >= sizeof line) return fail(err, n, "%s:%d: line longer than %d characters", fn, ln, LINE_MAX_CHARS - 1);
        memcpy(line, p, len);
        line[len] = '\0';
        p += len + (e ? 1 : 0);
        char *tok[MAX_TOKENS];
        int nt = split(line, tok);
        if (nt < 0) return fail(err, n, "%s:%d: more than %d values on one line", fn, ln, MAX_TOKENS - 1);
        if (nt == 0) continue;
        if (parse_line(tok, nt, &g, seen, fn, ln, err, n) != 0) return -1;
    }
    static const char *const req[] = {"degree", "theta1_plus", "theta1_minus", "alpha_torso", "alpha_swing"};
    const int req_slot[] = {SEEN_DEGREE, 0, 1, SEEN_TORSO, SEEN_SWING};
    for (int i = 0; i < 5; i++)
        if (!seen[req_slot[i]]) return fail(err, n, "%s: missing required key '%s'", fn, req[i]);
    char verr[160];
    if (gait_validate(&g, verr, sizeof verr) != 0) return fail(err, n, "%s:%d: %s", fn, seen[1], verr);
    *out = g;
    return 0;
}

int gait_read(const char *path, gait_t *out, char *err, size_t n)
{
    char why[120];
    FILE *f = infile_open(path, why, sizeof why);
    if (!f) return fail(err, n, "%s: %s", path, why);
    static char buf[GAIT_IO_MAX_BYTES + 1];
    size_t len = fread(buf, 1, sizeof buf, f);
    int rerr = ferror(f);
    fclose(f);
    if (rerr) return fail(err, n, "%s: read error: %s", path, strerror(errno));
    if (len > GAIT_IO_MAX_BYTES) return fail(err, n, "%s: larger than %d bytes", path, GAIT_IO_MAX_BYTES);
    if (memchr(buf, '\0', len)) return fail(err, n, "%s: contains a NUL byte (not a text file)", path);
    buf[len] = '\0';
    return gait_parse(buf, path, out, err, n);
}

static void write_fact(FILE *f, const char *key, double x, const char *what)
{
    if (x != 0.0) fprintf(f, "%-15s %.17g  # %s\n", key, x, what);
}

int gait_write_stream(FILE *f, const gait_t *g, const char *comment)
{
    if (comment) {
        for (const char *p = comment; *p;) {
            const char *e = strchr(p, '\n');
            int len = e ? (int)(e - p) : (int)strlen(p);
            fprintf(f, "# %.*s\n", len, p);
            p += len + (e ? 1 : 0);
        }
    }
    fprintf(f, "# format: docs/gait.md. Angles in rad from the upward vertical; s = (theta1 - theta1_plus)/(theta1_minus - theta1_plus)\n");
    if (g->name[0]) fprintf(f, "name %s\n", g->name);
    fprintf(f, "degree %d\n", g->degree);
    fprintf(f, "theta1_plus  %.17g\n", g->theta1_plus_rad);
    fprintf(f, "theta1_minus %.17g\n", g->theta1_minus_rad);
    static const char *const keys[2] = {"alpha_torso", "alpha_swing"};
    for (int k = 0; k < 2; k++) {
        fprintf(f, "%s", keys[k]);
        for (int i = 0; i <= g->degree; i++) fprintf(f, " %.17g", g->alpha_rad[k][i]);
        fprintf(f, "\n");
    }
    fprintf(f, "# informative facts (not read by the controller)\n");
    write_fact(f, "dtheta1_minus", g->dtheta1_minus_rad_s, "rad/s, fixed-point pre-impact stance rate");
    write_fact(f, "period", g->period_s, "s, step period");
    write_fact(f, "step_length", g->facts.step_length_m, "m");
    write_fact(f, "speed", g->facts.speed_m_s, "m/s");
    write_fact(f, "delta2", g->facts.delta2, "restricted Poincare map slope");
    write_fact(f, "peak_u1", g->facts.peak_u1_nm, "N m, peak |u1| on the zero dynamics");
    write_fact(f, "peak_u2", g->facts.peak_u2_nm, "N m, peak |u2| on the zero dynamics");
    write_fact(f, "min_clearance", g->facts.min_clearance_m, "m, swing foot, away from the touches");
    write_fact(f, "impact_fz", g->facts.impact_fz_ns, "N s, vertical impact impulse");
    write_fact(f, "impact_friction", g->facts.impact_friction, "|Fx/Fz| of the impact impulse");
    write_fact(f, "g", g->facts.g_m_s2, "m/s^2 the facts were computed with");
    return ferror(f) ? -1 : 0;
}

int gait_write(const char *path, const gait_t *g, const char *comment, char *err, size_t n)
{
    char why[160];
    if (gait_validate_file(g, why, sizeof why) != 0) return fail(err, n, "%s: not written: %s", path, why);
    FILE *f = fopen(path, "w");
    if (!f) return fail(err, n, "%s: cannot create: %s", path, strerror(errno));
    (void)gait_write_stream(f, g, comment);
    if (outcheck_close(f, why, sizeof why) != 0) return fail(err, n, "%s: cannot write: %s", path, why);
    return 0;
}

/* Round to nearest, ties away from zero, as FX_CONST does; -1 when out of int32. */
static int to_fixed(double x, int frac_bits, int32_t *out)
{
    const double v = x * ldexp(1.0, frac_bits) + (x >= 0 ? 0.5 : -0.5);
    if (!(v > (double)INT32_MIN - 1.0 && v < (double)INT32_MAX + 1.0)) return -1;
    *out = (int32_t)v;
    return 0;
}

int gait_to_fx(const gait_t *g, gait_fx_t *out, char *err, size_t n)
{
    gait_fx_t fx;
    const double pi = 3.14159265358979323846;
    if (gait_validate(g, err, n) != 0) return -1;
    memset(&fx, 0, sizeof fx);
    fx.degree = g->degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree; i++) {
            if (fabs(g->alpha_rad[k][i]) > pi) return fail(err, n, "alpha %d,%d = %g rad outside +-pi", k, i, g->alpha_rad[k][i]);
            (void)to_fixed(g->alpha_rad[k][i], FX_F_Q2_29, &fx.alpha_rad[k][i]);
        }
    if (fabs(g->theta1_plus_rad) > pi || fabs(g->theta1_minus_rad) > pi) return fail(err, n, "theta1_plus/minus outside +-pi");
    (void)to_fixed(g->theta1_plus_rad, FX_F_Q2_29, &fx.theta1_plus_rad);
    (void)to_fixed(g->theta1_minus_rad, FX_F_Q2_29, &fx.theta1_minus_rad);
    const double sp = 1.0 / (g->theta1_minus_rad - g->theta1_plus_rad);
    if (fabs(sp) >= 31.9 || to_fixed(sp, FX_F_Q5_26, &fx.ds_dtheta1_per_rad) != 0)
        return fail(err, n, "ds/dtheta1 = %g per rad does not fit Q5.26 (|x| < 32)", sp);
    /* the firmware's law takes it (fw_init would refuse it with FW_EGAITRANGE): its
     * preparation with the default model and gains (neither can make it bad) */
    ctl_prep_t prep;
    const fw_config_t c = fw_config_default();
    const ctl_gains_t gains = {c.kp_per_s2, c.kd_per_s};
    ctl_prepare_hzd(&fx, &MODEL_FX_PARAMS_DEFAULT, &gains, &prep);
    if (prep.bad) return fail(err, n, "%s (firmware/ctl.h CTL_MID_SPAN)", fw_strerror(FW_EGAITRANGE));
    *out = fx;
    return 0;
}

/* Text inside a C comment: a star followed by a slash would end it and a control byte (a
 * newline) would break the line, so they are written as star, space, slash and '?'. */
static void comment_text(FILE *f, const char *t)
{
    for (const char *p = t; *p; p++) {
        const unsigned char c = (unsigned char)*p;
        if (c == '*' && p[1] == '/') fputs("* ", f);
        else fputc(c < 0x20 || c == 0x7f ? '?' : c, f);
    }
}

int gait_write_header(const char *path, const gait_t *g, const char *name, const char *source, const char *command,
                      char *err, size_t n)
{
    gait_fx_t fx;
    char up[40];
    char why[120];
    if (gait_name_check(name, why, sizeof why) != 0) return fail(err, n, "header name %s", why);
    const size_t nl = strlen(name);
    for (size_t i = 0; i <= nl; i++) up[i] = (char)toupper((unsigned char)name[i]);
    if (gait_to_fx(g, &fx, err, n) != 0) return -1;
    FILE *f = fopen(path, "w");
    if (!f) return fail(err, n, "%s: cannot create: %s", path, strerror(errno));
    fprintf(f, "/* gait_%s.h - the %s gait as firmware constants (GENERATED, do not edit) */\n", name, name);
    fprintf(f, "/* SPDX-License-Identifier: MIT */\n");
    fputs("/* Generated from ", f);
    comment_text(f, source);
    fputs(" by: ", f);
    comment_text(f, command);
    fputs("\n * (host_sim/gait_io.c gait_write_header). Values in rad; FX_Q2_29 rounds to nearest. */\n", f);
    fprintf(f, "#ifndef FIRMWARE_GAIT_%s_H\n#define FIRMWARE_GAIT_%s_H\n\n#include \"gait.h\"\n\n", up, up);
    fprintf(f, "#define GAIT_%s_INIT { \\\n    .degree = %d, \\\n    .alpha_rad = { \\\n", up, g->degree);
    for (int k = 0; k < 2; k++) {
        fprintf(f, "        { /* %s */ \\\n", k == 0 ? "torso theta3" : "swing theta2");
        for (int i = 0; i <= GAIT_MAX_DEGREE; i++)
            fprintf(f, "            FX_Q2_29(%.17g)%s \\\n", i <= g->degree ? g->alpha_rad[k][i] : 0.0,
                    i < GAIT_MAX_DEGREE ? "," : "");
        fprintf(f, "        }%s \\\n", k == 0 ? "," : "");
    }
    fprintf(f, "    }, \\\n    .theta1_plus_rad = FX_Q2_29(%.17g), \\\n", g->theta1_plus_rad);
    fprintf(f, "    .theta1_minus_rad = FX_Q2_29(%.17g), \\\n", g->theta1_minus_rad);
    fprintf(f, "    .ds_dtheta1_per_rad = FX_Q5_26(%.17g), \\\n}\n\n", 1.0 / (g->theta1_minus_rad - g->theta1_plus_rad));
    fprintf(f, "#endif /* FIRMWARE_GAIT_%s_H */\n", up);
    if (outcheck_close(f, why, sizeof why) != 0) return fail(err, n, "%s: cannot write: %s", path, why);
    return 0;
}

void gait_to_ref(const gait_t *g, ref_gait_t *out)
{
    memset(out, 0, sizeof *out);
    out->degree = g->degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree && i <= REF_MAX_DEGREE; i++) out->alpha_rad[k][i] = (ref_real_t)g->alpha_rad[k][i];
    out->theta1_plus_rad = (ref_real_t)g->theta1_plus_rad;
    out->theta1_minus_rad = (ref_real_t)g->theta1_minus_rad;
}
