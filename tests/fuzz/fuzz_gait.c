/* fuzz_gait.c - libFuzzer: the gait-file parser (gait_parse, gait_read), its writer's round trip and gait_to_fx */
/* SPDX-License-Identifier: MIT */
#include "tests/fuzz/fuzz_util.h"

#include <ctype.h>
#include <math.h>

#include "host_sim/gait_io.h"

/*
 * Input: the bytes of a gait file. Invariants:
 *  - gait_parse returns 0 or -1; on -1 the output is untouched and the message starts with
 *    "FILE:"; on 0 the gait passes gait_validate (degree 3..6, finite values, theta1_minus and
 *    theta1_plus at least 1e-3 apart), unused coefficients are 0 and the name is one word.
 *  - gait_read of the same bytes as a file: a NUL byte or more than GAIT_IO_MAX_BYTES is
 *    refused, otherwise it gives exactly what gait_parse gives (status, gait, message).
 *  - a parsed gait written with gait_write_stream (headed by a comment taken from the input)
 *    parses back to the same gait, bit for bit.
 *  - gait_to_fx refuses (output untouched) or gives the values rounded to nearest.
 */

#define FNAME_MAX 64
static const double PI = 3.14159265358979323846;

static void check_gait(const gait_t *g)
{
    char err[200];
    FUZZ_CHECK(gait_validate(g, err, sizeof err) == 0);
    FUZZ_CHECK(g->degree >= 3 && g->degree <= GAIT_D_MAX_DEGREE);
    FUZZ_CHECK(isfinite(g->theta1_plus_rad) && isfinite(g->theta1_minus_rad));
    FUZZ_CHECK(fabs(g->theta1_minus_rad - g->theta1_plus_rad) >= 1e-3);
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= GAIT_D_MAX_DEGREE; i++)
            FUZZ_CHECK(i <= g->degree ? isfinite(g->alpha_rad[k][i]) : g->alpha_rad[k][i] == 0.0);
    const double facts[] = {g->dtheta1_minus_rad_s,      g->period_s,
                            g->facts.step_length_m,      g->facts.speed_m_s,
                            g->facts.delta2,             g->facts.peak_u1_nm,
                            g->facts.peak_u2_nm,         g->facts.min_clearance_m,
                            g->facts.impact_fz_ns,       g->facts.impact_friction,
                            g->facts.g_m_s2};
    for (size_t i = 0; i < sizeof facts / sizeof facts[0]; i++) FUZZ_CHECK(isfinite(facts[i]));
    const size_t nl = strnlen(g->name, sizeof g->name);
    FUZZ_CHECK(nl < sizeof g->name);
    for (size_t i = 0; i < nl; i++) FUZZ_CHECK(!isspace((unsigned char)g->name[i]) && g->name[i] != '#');
}

/* Same gait: coefficients and angles bit for bit; facts by value (the writer omits a fact of 0, so -0 reads back as +0). */
static int same_gait(const gait_t *a, const gait_t *b)
{
    if (a->degree != b->degree || strcmp(a->name, b->name) != 0) return 0;
    if (memcmp(a->alpha_rad, b->alpha_rad, sizeof a->alpha_rad) != 0) return 0;
    if (memcmp(&a->theta1_plus_rad, &b->theta1_plus_rad, sizeof(double)) != 0) return 0;
    if (memcmp(&a->theta1_minus_rad, &b->theta1_minus_rad, sizeof(double)) != 0) return 0;
    return a->dtheta1_minus_rad_s == b->dtheta1_minus_rad_s && a->period_s == b->period_s &&
           a->facts.step_length_m == b->facts.step_length_m && a->facts.speed_m_s == b->facts.speed_m_s &&
           a->facts.delta2 == b->facts.delta2 && a->facts.peak_u1_nm == b->facts.peak_u1_nm &&
           a->facts.peak_u2_nm == b->facts.peak_u2_nm && a->facts.min_clearance_m == b->facts.min_clearance_m &&
           a->facts.impact_fz_ns == b->facts.impact_fz_ns && a->facts.impact_friction == b->facts.impact_friction &&
           a->facts.g_m_s2 == b->facts.g_m_s2;
}

/* x in fixed point with frac_bits fraction bits, rounded to nearest (within half an LSB). */
static int fx_near(int32_t v, double x, int frac_bits)
{
    return fabs(ldexp((double)v, -frac_bits) - x) <= ldexp(1.0, -frac_bits - 1) * (1.0 + 1e-9);
}

static void check_fx(const gait_t *g)
{
    gait_fx_t fx, untouched;
    char err[256];
    memset(&fx, 0x5A, sizeof fx);
    untouched = fx;
    err[0] = '\0';
    const int rc = gait_to_fx(g, &fx, err, sizeof err);
    int in_range = fabs(g->theta1_plus_rad) <= PI && fabs(g->theta1_minus_rad) <= PI &&
                   fabs(1.0 / (g->theta1_minus_rad - g->theta1_plus_rad)) < 31.9;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= g->degree; i++) in_range = in_range && fabs(g->alpha_rad[k][i]) <= PI;
    if (rc != 0) {
        FUZZ_CHECK(rc == -1 && memcmp(&fx, &untouched, sizeof fx) == 0 && err[0] != '\0');
        return;
    }
    FUZZ_CHECK(in_range);
    FUZZ_CHECK(fx.degree == g->degree);
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= GAIT_MAX_DEGREE; i++)
            FUZZ_CHECK(i <= g->degree ? fx_near(fx.alpha_rad[k][i], g->alpha_rad[k][i], FX_F_Q2_29)
                                      : fx.alpha_rad[k][i] == 0);
    FUZZ_CHECK(fx_near(fx.theta1_plus_rad, g->theta1_plus_rad, FX_F_Q2_29));
    FUZZ_CHECK(fx_near(fx.theta1_minus_rad, g->theta1_minus_rad, FX_F_Q2_29));
    FUZZ_CHECK(fx_near(fx.ds_dtheta1_per_rad, 1.0 / (g->theta1_minus_rad - g->theta1_plus_rad), FX_F_Q5_26));
}

/* Write g (headed by a comment from the input), parse it back: the same gait. */
static void check_round_trip(const gait_t *g, const char *text)
{
    static char file[16384];
    char comment[201], err[256];
    size_t n = strnlen(text, sizeof comment - 1);
    memcpy(comment, text, n);
    comment[n] = '\0';
    static FILE *f; /* kept open: no allocation per call */
    if (f == NULL) f = fmemopen(file, sizeof file, "w");
    FUZZ_CHECK(f != NULL);
    rewind(f);
    FUZZ_CHECK(gait_write_stream(f, g, comment) == 0);
    FUZZ_CHECK(fflush(f) == 0 && !ferror(f));
    const long len = ftell(f);
    FUZZ_CHECK(len > 0 && (size_t)len < sizeof file);
    file[len] = '\0';
    gait_t back;
    memset(&back, 0x33, sizeof back);
    const int rc = gait_parse(file, "written.gait", &back, err, sizeof err);
    if (rc != 0) fprintf(stderr, "round trip: %s\n--- written:\n%s---\n", err, file);
    FUZZ_CHECK(rc == 0);
    FUZZ_CHECK(same_gait(g, &back));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = fuzz_text(data, size);
    const char *path = fuzz_file(data, size);
    char fname[FNAME_MAX + 2];
    snprintf(fname, sizeof fname, "%s:", path);

    gait_t g, untouched;
    char err[256];
    memset(&g, 0xA5, sizeof g);
    untouched = g;
    err[0] = '\0';
    const int rc = gait_parse(text, path, &g, err, sizeof err);
    FUZZ_CHECK(rc == 0 || rc == -1);
    if (rc != 0) {
        FUZZ_CHECK(memcmp(&g, &untouched, sizeof g) == 0);
        FUZZ_CHECK(fuzz_starts(err, fname) && strlen(err) > strlen(fname) + 1);
    } else {
        check_gait(&g);
    }

    /* the same bytes through the file reader */
    gait_t gr;
    char err_r[256];
    memset(&gr, 0xA5, sizeof gr);
    err_r[0] = '\0';
    const int rc_r = gait_read(path, &gr, err_r, sizeof err_r);
    if (memchr(data, '\0', size) != NULL || size > GAIT_IO_MAX_BYTES) {
        FUZZ_CHECK(rc_r == -1 && memcmp(&gr, &untouched, sizeof gr) == 0 && fuzz_starts(err_r, fname));
        FUZZ_CHECK(strstr(err_r, size > GAIT_IO_MAX_BYTES ? "larger than" : "NUL byte") != NULL);
    } else {
        FUZZ_CHECK(rc_r == rc && memcmp(&gr, &g, sizeof gr) == 0);
        FUZZ_CHECK(rc == 0 || strcmp(err_r, err) == 0);
    }

    if (rc == 0) {
        check_round_trip(&g, text);
        check_fx(&g);
        ref_gait_t ref;
        gait_to_ref(&g, &ref);
        FUZZ_CHECK(ref.degree == g.degree);
    }
    return 0;
}
