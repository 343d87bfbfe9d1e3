/* model_fx.h - the three-link walker in fixed point (no floating point): D, C dq, G, forward dynamics */
/* SPDX-License-Identifier: MIT */
#ifndef MODEL_FX_H
#define MODEL_FX_H

#include "model/fx.h"

/*
 * The same definitions as model.h (same conventions, same equation numbers) in the
 * formats of fx.h: angles q2_29_t rad, rates q5_26_t rad/s, torques q9_22_t N m,
 * accelerations q8_23_t rad/s^2. Statically allocated; no floating point. Internal
 * formats, LSBs and saturation points are documented in model_fx.c and
 * docs/fixed-point.md.
 *
 * Accuracy (tests/test_model_fx.c, 10^5 random states against model_qddot):
 * ||ddq_fx - ddq|| <= 1e-6 max(||ddq||, 1 rad/s^2).
 */

/* Parameter-derived constants, precomputed once (at compile time for the defaults,
 * by model_fx_params_from() on the host for others). Formats per field. The solve
 * needs |ef|, |cf12|, |cf13| < 8 and r12, r13, inv_d22, inv_d33 < 16 (Q4.27);
 * p0 < 128 (Q7.24); model_fx_params_from() checks all of it. */
typedef struct {
    q6_25_t d11;     /* (5/4 m + MH + MT) r^2, eq (3) */
    q6_25_t d12c;    /* 1/2 m r^2 (D12 = -d12c cos(t1 - t2)) */
    q6_25_t d13c;    /* MT r l (D13 = d13c cos(t1 - t3)) */
    q6_25_t d22;     /* 1/4 m r^2 */
    q6_25_t d33;     /* MT l^2 */
    q9_22_t g1c;     /* 1/2 g (2 MH + 3 m + 2 MT) r, eq (5): G1 = -g1c sin t1 */
    q9_22_t g2c;     /* 1/2 g m r: G2 = g2c sin t2 */
    q9_22_t g3c;     /* g MT l: G3 = -g3c sin t3 */
    q4_27_t ef;      /* d22 d33: coefficient of b1 in det D * x1 */
    q4_27_t cf12;    /* d12c d33: coefficient of cos(t1 - t2) b2 in det D * x1 */
    q4_27_t cf13;    /* d13c d22: coefficient of cos(t1 - t3) b3 in det D * x1 */
    q4_27_t inv_d22; /* 1 / d22 */
    q4_27_t inv_d33; /* 1 / d33 */
    q4_27_t r12;     /* d12c / d22 (= 2 for any params) */
    q4_27_t r13;     /* d13c / d33 (= r / l) */
    q7_24_t p0;      /* d11 d22 d33: det D = p0 - p12 c12^2 - p13 c13^2 */
    q7_24_t p12;     /* d12c^2 d33 */
    q7_24_t p13;     /* d13c^2 d22 */
} model_fx_params_t;

extern const model_fx_params_t MODEL_FX_PARAMS_DEFAULT;

/* D(q) and what solving D x = b needs, eq (3). */
typedef struct {
    q6_25_t d12, d13; /* the q-dependent entries */
    q7_24_t det;      /* det D */
    q1_30_t c12, c13; /* cos(t1 - t2), cos(t1 - t3): the solve uses these directly */
} model_fx_inertia_t;

typedef enum {
    MODEL_FX_OK = 0,
    MODEL_FX_ESINGULAR = -2, /* det D out of its physical range (bad params) */
    MODEL_FX_ESAT = -3,      /* an intermediate saturated: result not to be trusted */
    MODEL_FX_EPARAM = -4,    /* parameters invalid or not representable (host conversion) */
    MODEL_FX_ENULL = -5      /* a NULL argument */
} model_fx_err_t;

/* D(q) entries and det D. Returns OK, ENULL, ESINGULAR (det <= 0) or ESAT. */
model_fx_err_t model_fx_inertia(const model_fx_params_t *p, const q2_29_t q_rad[3], model_fx_inertia_t *out);
/* C dq + G, eqs (4)-(5), in N m. Returns OK, ENULL or ESAT (an entry beyond
 * +-512 N m, saturated). */
model_fx_err_t model_fx_bias(const model_fx_params_t *p, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3],
                             q9_22_t cdq_g_nm[3]);
/* x = D^-1 b with b in N m, x in rad/s^2 (closed form, one division). Returns OK,
 * ENULL, ESINGULAR or ESAT (|x_i| >= 256 rad/s^2, saturated). */
model_fx_err_t model_fx_solve(const model_fx_params_t *p, const model_fx_inertia_t *in, const q9_22_t b_nm[3],
                              q8_23_t x_rad_s2[3]);
/* Forward dynamics, eq (1): ddq = D^-1 (B u - C dq - G). Internally B u - C dq - G
 * is kept with up to 30 fraction bits (|b| < 1024 N m), so only |ddq_i| >= 256 rad/s^2
 * or |b_i| >= 1024 N m saturate (ESAT). Returns OK, ENULL, ESINGULAR or ESAT. */
model_fx_err_t model_fx_qddot(const model_fx_params_t *p, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3],
                              const q9_22_t u_nm[2], q8_23_t ddq_rad_s2[3]);

/* ---- host only (model/model_fx_conv.c uses double; not in the firmware build) ---- */
#include <stddef.h>

#include "model/model.h"
/* Fill *out from physical parameters, rounded to nearest as FX_CONST does. Returns
 * MODEL_FX_ENULL, MODEL_FX_EPARAM (model_params_validate fails, or a field or a
 * solve coefficient does not fit its format with the limits above) or OK. */
model_fx_err_t model_fx_params_from(const model_params_t *in, model_fx_params_t *out);
/* The same conversion; on MODEL_FX_EPARAM why (NULL allowed) names the first limit hit, e.g.
 * "the gravity term g1c = g (2 MH + 3 m + 2 MT) r / 2 = 650 N m is outside Q9.22's range
 * [-512, 512)", or the model_params_validate failure. why is "" on success. */
model_fx_err_t model_fx_params_explain(const model_params_t *in, model_fx_params_t *out, char *why, size_t why_len);

#endif /* MODEL_FX_H */
