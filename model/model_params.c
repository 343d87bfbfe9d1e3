/* model_params.c - default parameters of the three-link walker and their validation */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>

#include "model.h"

const model_params_t MODEL_PARAMS_DEFAULT = {
    .r_m = 1.0, .l_m = 0.5, .m_kg = 5.0, .mh_kg = 15.0, .mt_kg = 10.0, .g_m_s2 = 9.81,
};

static int positive_finite(double x) { return isfinite(x) && x > 0.0; }

model_err_t model_params_validate(const model_params_t *p)
{
    if (p == NULL) return MODEL_ENULL;
    if (!positive_finite(p->r_m)) return MODEL_EPARAM_R;
    if (!positive_finite(p->l_m)) return MODEL_EPARAM_L;
    if (!positive_finite(p->m_kg)) return MODEL_EPARAM_M;
    if (!positive_finite(p->mh_kg)) return MODEL_EPARAM_MH;
    if (!positive_finite(p->mt_kg)) return MODEL_EPARAM_MT;
    if (!positive_finite(p->g_m_s2)) return MODEL_EPARAM_G;
    return MODEL_OK;
}

const char *model_strerror(model_err_t e)
{
    switch (e) {
    case MODEL_OK: return "ok";
    case MODEL_EPARAM_R: return "r (leg length) must be finite and > 0";
    case MODEL_EPARAM_L: return "l (torso length) must be finite and > 0";
    case MODEL_EPARAM_M: return "m (leg mass) must be finite and > 0";
    case MODEL_EPARAM_MH: return "MH (hip mass) must be finite and > 0";
    case MODEL_EPARAM_MT: return "MT (torso mass) must be finite and > 0";
    case MODEL_EPARAM_G: return "g must be finite and > 0";
    case MODEL_ENULL: return "a required argument is NULL";
    case MODEL_EIMPACT: return "impact map is singular";
    }
    return "unknown model error";
}
