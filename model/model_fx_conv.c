/* model_fx_conv.c - host only: physical parameters (double) to the fixed-point model's constants, with range checks */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "model_fx.h"

/* round(x 2^f) to nearest, ties away from zero (as FX_CONST); 0 if x is outside
 * [-lim, lim) (lim in real units), with *bad set. */
static int32_t to_fx(double x, int f, double lim, int *bad)
{
    if (!isfinite(x) || x >= lim || x < -lim) {
        *bad = 1;
        return 0;
    }
    const double scaled = ldexp(x, f);
    const double r = scaled >= 0.0 ? floor(scaled + 0.5) : ceil(scaled - 0.5);
    if (r > (double)INT32_MAX || r < (double)INT32_MIN) {
        *bad = 1;
        return 0;
    }
    return (int32_t)r;
}

model_fx_err_t model_fx_params_from(const model_params_t *in, model_fx_params_t *out)
{
    if (in == NULL || out == NULL) return MODEL_FX_ENULL;
    if (model_params_validate(in) != MODEL_OK) return MODEL_FX_EPARAM;
    const double r = in->r_m, l = in->l_m, m = in->m_kg, mh = in->mh_kg, mt = in->mt_kg, g = in->g_m_s2;
    /* the same expressions, in the same order, as MODEL_FX_PARAMS_DEFAULT's */
    const double d11 = (1.25 * m + mh + mt) * r * r;
    const double d12c = 0.5 * m * r * r;
    const double d13c = mt * r * l;
    const double d22 = 0.25 * m * r * r;
    const double d33 = mt * l * l;
    int bad = 0;
    model_fx_params_t p;
    p.d11 = to_fx(d11, FX_F_Q6_25, 64.0, &bad);
    p.d12c = to_fx(d12c, FX_F_Q6_25, 64.0, &bad);
    p.d13c = to_fx(d13c, FX_F_Q6_25, 64.0, &bad);
    p.d22 = to_fx(d22, FX_F_Q6_25, 64.0, &bad);
    p.d33 = to_fx(d33, FX_F_Q6_25, 64.0, &bad);
    p.g1c = to_fx(0.5 * g * (2.0 * mh + 3.0 * m + 2.0 * mt) * r, FX_F_Q9_22, 512.0, &bad);
    p.g2c = to_fx(0.5 * g * m * r, FX_F_Q9_22, 512.0, &bad);
    p.g3c = to_fx(g * mt * l, FX_F_Q9_22, 512.0, &bad);
    /* solve coefficients: < 8 so that the numerator fits int64 (model_fx.c) */
    p.ef = to_fx(d22 * d33, FX_F_Q4_27, 8.0, &bad);
    p.cf12 = to_fx(d12c * d33, FX_F_Q4_27, 8.0, &bad);
    p.cf13 = to_fx(d13c * d22, FX_F_Q4_27, 8.0, &bad);
    p.inv_d22 = to_fx(1.0 / d22, FX_F_Q4_27, 16.0, &bad);
    p.inv_d33 = to_fx(1.0 / d33, FX_F_Q4_27, 16.0, &bad);
    p.r12 = to_fx(d12c / d22, FX_F_Q4_27, 16.0, &bad);
    p.r13 = to_fx(d13c / d33, FX_F_Q4_27, 16.0, &bad);
    p.p0 = to_fx(d11 * d22 * d33, FX_F_Q7_24, 128.0, &bad);
    p.p12 = to_fx(d12c * d12c * d33, FX_F_Q7_24, 128.0, &bad);
    p.p13 = to_fx(d13c * d13c * d22, FX_F_Q7_24, 128.0, &bad);
    /* k = d c sin (C dq) must keep w = k dq < 256 for |dq| < 32: d12c, d13c < 8 */
    if (d12c >= 8.0 || d13c >= 8.0) bad = 1;
    /* coarse-quantised small entries lose relative precision: keep D22, D33 >= 1/16 */
    if (d22 < 0.0625 || d33 < 0.0625) bad = 1;
    if (bad) return MODEL_FX_EPARAM;
    *out = p;
    return MODEL_FX_OK;
}
