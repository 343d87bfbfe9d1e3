/* model_fx_conv.c - host only: physical parameters (double) to the fixed-point model's constants, with range checks */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "model/model_fx.h"

/* The conversion's state: bad once a limit is hit; the first one hit, as text. */
typedef struct {
    int bad;
    char *why;
    size_t why_len;
} conv_t;

static void refuse(conv_t *c, const char *what, double x, const char *unit, const char *limit)
{
    if (c->bad) return;
    c->bad = 1;
    if (c->why != NULL && c->why_len > 0)
        snprintf(c->why, c->why_len, "%s = %.6g%s%s %s", what, x, unit[0] != '\0' ? " " : "", unit, limit);
}

/* round(x 2^f) to nearest, ties away from zero (as FX_CONST); 0 if x is outside
 * [-lim, lim) (lim in real units): refused, naming what, x and the format fmt. */
static int32_t to_fx(conv_t *c, const char *what, const char *unit, const char *fmt, double x, int f, double lim)
{
    const double scaled = ldexp(x, f);
    const double r = scaled >= 0.0 ? floor(scaled + 0.5) : ceil(scaled - 0.5);
    if (!isfinite(x) || x >= lim || x < -lim || r > (double)INT32_MAX || r < (double)INT32_MIN) {
        char limit[80];
        snprintf(limit, sizeof limit, "is outside %s's range [-%g, %g)", fmt, lim, lim);
        refuse(c, what, x, unit, limit);
        return 0;
    }
    return (int32_t)r;
}

model_fx_err_t model_fx_params_explain(const model_params_t *in, model_fx_params_t *out, char *why, size_t why_len)
{
    if (why != NULL && why_len > 0) why[0] = '\0';
    if (in == NULL || out == NULL) return MODEL_FX_ENULL;
    const model_err_t pe = model_params_validate(in);
    if (pe != MODEL_OK) {
        if (why != NULL && why_len > 0) snprintf(why, why_len, "%s", model_strerror(pe));
        return MODEL_FX_EPARAM;
    }
    const double r = in->r_m, l = in->l_m, m = in->m_kg, mh = in->mh_kg, mt = in->mt_kg, g = in->g_m_s2;
    /* the same expressions, in the same order, as MODEL_FX_PARAMS_DEFAULT's */
    const double d11 = (1.25 * m + mh + mt) * r * r;
    const double d12c = 0.5 * m * r * r;
    const double d13c = mt * r * l;
    const double d22 = 0.25 * m * r * r;
    const double d33 = mt * l * l;
    conv_t c = {0, why, why_len};
    static const char KGM2[] = "kg m^2", NM[] = "N m", K2[] = "kg^2 m^4", K3[] = "kg^3 m^6";
    model_fx_params_t p;
    p.d11 = to_fx(&c, "d11 = (5/4 m + MH + MT) r^2", KGM2, "Q6.25", d11, FX_F_Q6_25, 64.0);
    p.d12c = to_fx(&c, "d12c = m r^2 / 2", KGM2, "Q6.25", d12c, FX_F_Q6_25, 64.0);
    p.d13c = to_fx(&c, "d13c = MT r l", KGM2, "Q6.25", d13c, FX_F_Q6_25, 64.0);
    p.d22 = to_fx(&c, "d22 = m r^2 / 4", KGM2, "Q6.25", d22, FX_F_Q6_25, 64.0);
    p.d33 = to_fx(&c, "d33 = MT l^2", KGM2, "Q6.25", d33, FX_F_Q6_25, 64.0);
    p.g1c = to_fx(&c, "the gravity term g1c = g (2 MH + 3 m + 2 MT) r / 2", NM, "Q9.22",
                  0.5 * g * (2.0 * mh + 3.0 * m + 2.0 * mt) * r, FX_F_Q9_22, 512.0);
    p.g2c = to_fx(&c, "the gravity term g2c = g m r / 2", NM, "Q9.22", 0.5 * g * m * r, FX_F_Q9_22, 512.0);
    p.g3c = to_fx(&c, "the gravity term g3c = g MT l", NM, "Q9.22", g * mt * l, FX_F_Q9_22, 512.0);
    /* solve coefficients: < 8 so that the numerator fits int64 (model_fx.c) */
    p.ef = to_fx(&c, "the solve coefficient ef = d22 d33", K2, "the solve's Q4.27 (< 8)", d22 * d33, FX_F_Q4_27, 8.0);
    p.cf12 = to_fx(&c, "the solve coefficient cf12 = d12c d33", K2, "the solve's Q4.27 (< 8)", d12c * d33, FX_F_Q4_27,
                   8.0);
    p.cf13 = to_fx(&c, "the solve coefficient cf13 = d13c d22", K2, "the solve's Q4.27 (< 8)", d13c * d22, FX_F_Q4_27,
                   8.0);
    p.inv_d22 = to_fx(&c, "1 / d22 = 4 / (m r^2)", "1/(kg m^2)", "Q4.27", 1.0 / d22, FX_F_Q4_27, 16.0);
    p.inv_d33 = to_fx(&c, "1 / d33 = 1 / (MT l^2)", "1/(kg m^2)", "Q4.27", 1.0 / d33, FX_F_Q4_27, 16.0);
    p.r12 = to_fx(&c, "r12 = d12c / d22", "", "Q4.27", d12c / d22, FX_F_Q4_27, 16.0);
    p.r13 = to_fx(&c, "r13 = d13c / d33 = r / l", "", "Q4.27", d13c / d33, FX_F_Q4_27, 16.0);
    p.p0 = to_fx(&c, "the determinant term p0 = d11 d22 d33", K3, "Q7.24", d11 * d22 * d33, FX_F_Q7_24, 128.0);
    p.p12 = to_fx(&c, "the determinant term p12 = d12c^2 d33", K3, "Q7.24", d12c * d12c * d33, FX_F_Q7_24, 128.0);
    p.p13 = to_fx(&c, "the determinant term p13 = d13c^2 d22", K3, "Q7.24", d13c * d13c * d22, FX_F_Q7_24, 128.0);
    /* k = d c sin (C dq) must keep w = k dq < 256 for |dq| < 32: d12c, d13c < 8 */
    static const char CORIOLIS[] = "is not below 8 (the Coriolis term for |dq| < 32 rad/s)";
    if (d12c >= 8.0) refuse(&c, "d12c = m r^2 / 2", d12c, KGM2, CORIOLIS);
    if (d13c >= 8.0) refuse(&c, "d13c = MT r l", d13c, KGM2, CORIOLIS);
    /* coarse-quantised small entries lose relative precision: keep D22, D33 >= 1/16 */
    if (d22 < 0.0625) refuse(&c, "d22 = m r^2 / 4", d22, KGM2, "is below 1/16 (too coarse in Q6.25)");
    if (d33 < 0.0625) refuse(&c, "d33 = MT l^2", d33, KGM2, "is below 1/16 (too coarse in Q6.25)");
    if (c.bad) return MODEL_FX_EPARAM;
    *out = p;
    return MODEL_FX_OK;
}

model_fx_err_t model_fx_params_from(const model_params_t *in, model_fx_params_t *out)
{
    return model_fx_params_explain(in, out, NULL, 0);
}
