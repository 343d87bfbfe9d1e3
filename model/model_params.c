/* model_params.c - the walker's default parameters, their validation and names, the range one parameter may take */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stddef.h>

#include "model/model.h"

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

static const char *const PARAM_NAMES[MODEL_NPARAMS] = {"r", "l", "m", "MH", "MT", "g"};
static const char *const PARAM_UNITS[MODEL_NPARAMS] = {"m", "m", "kg", "kg", "kg", "m/s^2"};

const char *model_param_name(model_param_t k) { return (unsigned)k < MODEL_NPARAMS ? PARAM_NAMES[k] : "?"; }
const char *model_param_unit(model_param_t k) { return (unsigned)k < MODEL_NPARAMS ? PARAM_UNITS[k] : ""; }

double *model_param_ref(model_params_t *p, model_param_t k)
{
    switch (k) {
    case MODEL_PARAM_R: return &p->r_m;
    case MODEL_PARAM_L: return &p->l_m;
    case MODEL_PARAM_M: return &p->m_kg;
    case MODEL_PARAM_MH: return &p->mh_kg;
    case MODEL_PARAM_MT: return &p->mt_kg;
    case MODEL_PARAM_G: return &p->g_m_s2;
    case MODEL_NPARAMS: break;
    }
    return NULL;
}

#define RANGE_LO MODEL_PARAM_RANGE_LO
#define RANGE_HI MODEL_PARAM_RANGE_HI
#define RANGE_PER_DECADE 10

typedef struct {
    model_params_t p;
    double *x;
    int (*accept)(const model_params_t *, void *);
    void *ctx;
} range_t;

static int takes(range_t *r, double v)
{
    *r->x = v;
    return r->accept(&r->p, r->ctx) != 0;
}

/* The boundary between a (accepted) and b (refused): the accepted end, to 1e-12 relative. */
static double edge(range_t *r, double a, double b)
{
    for (int i = 0; i < 200 && fabs(b - a) > 1e-12 * fabs(a); i++) {
        const double mid = 0.5 * (a + b);
        if (takes(r, mid)) a = mid;
        else b = mid;
    }
    return a;
}

/* From the accepted start, step by the grid factor f (< 1 down, > 1 up) to the first refused
 * value (or the grid's end, end): the accepted end of the interval. */
static double walk_to_edge(range_t *r, double start, double f, double end)
{
    double a = start;
    for (int i = 0; i <= 18 * RANGE_PER_DECADE + 1; i++) {
        double v = a * f;
        if ((f < 1.0 && v <= end) || (f > 1.0 && v >= end)) v = end;
        if (!takes(r, v)) return edge(r, a, v);
        if (v == end) return end;
        a = v;
    }
    return a;
}

int model_param_range(const model_params_t *p, model_param_t k, int (*accept)(const model_params_t *, void *), void *ctx,
                      double *lo, double *hi)
{
    if (p == NULL || accept == NULL || lo == NULL || hi == NULL || (unsigned)k >= MODEL_NPARAMS) return -1;
    range_t r = {*p, NULL, accept, ctx};
    r.x = model_param_ref(&r.p, k);
    const double x0 = *r.x;
    double start = x0;
    if (!(isfinite(x0) && x0 >= RANGE_LO && x0 <= RANGE_HI && takes(&r, x0))) { /* the lowest accepted grid value */
        start = (double)NAN;
        for (int i = 0; i <= 18 * RANGE_PER_DECADE && isnan(start); i++) {
            const double v = RANGE_LO * pow(10.0, (double)i / RANGE_PER_DECADE);
            if (takes(&r, v)) start = v;
        }
        if (isnan(start)) return -1;
    }
    const double f = pow(10.0, 1.0 / RANGE_PER_DECADE);
    *lo = walk_to_edge(&r, start, 1.0 / f, RANGE_LO);
    *hi = walk_to_edge(&r, start, f, RANGE_HI);
    return 0;
}
