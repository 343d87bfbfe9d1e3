/* model_fx.h - the three-link walker in fixed point (no floating point): D, C dq, G, forward dynamics */
/* SPDX-License-Identifier: MIT */
#ifndef MODEL_FX_H
#define MODEL_FX_H

#include "fx.h"

/*
 * The same definitions as model.h (same conventions, same equation numbers) in the
 * formats of fx.h: angles q2_29_t rad, rates q5_26_t rad/s, torques q9_22_t N m,
 * accelerations q8_23_t rad/s^2. Statically allocated; no floating point.
 */

/* Parameter-derived constants, precomputed once (at compile time for the defaults,
 * by model_fx_params_from() on the host for others). Formats per field. */
typedef struct {
    q6_25_t d11;      /* (5/4 m + MH + MT) r^2, eq (3) */
    q6_25_t d12c;     /* 1/2 m r^2 (D12 = -d12c cos(t1 - t2)) */
    q6_25_t d13c;     /* MT r l (D13 = d13c cos(t1 - t3)) */
    q6_25_t d22;      /* 1/4 m r^2 */
    q6_25_t d33;      /* MT l^2 */
    q9_22_t g1c;      /* 1/2 g (2 MH + 3 m + 2 MT) r, eq (5) */
    q9_22_t g2c;      /* 1/2 g m r */
    q9_22_t g3c;      /* g MT l */
    q1_30_t inv_d22;  /* 1/d22 scaled: see model_fx.c */
    q1_30_t inv_d33;
    int32_t inv_shift_d22; /* extra exponent of inv_d22, see model_fx.c */
    int32_t inv_shift_d33;
} model_fx_params_t;

extern const model_fx_params_t MODEL_FX_PARAMS_DEFAULT;

/* D(q) and what solving D x = b needs, eq (3). */
typedef struct {
    q6_25_t d12, d13; /* the q-dependent entries */
    q7_24_t det;      /* det D */
} model_fx_inertia_t;

typedef enum {
    MODEL_FX_OK = 0,
    MODEL_FX_ESINGULAR = -2, /* det D out of its physical range (bad params) */
    MODEL_FX_ESAT = -3       /* an intermediate saturated: result not to be trusted */
} model_fx_err_t;

/* D(q) entries and det D. */
model_fx_err_t model_fx_inertia(const model_fx_params_t *p, const q2_29_t q_rad[3], model_fx_inertia_t *out);
/* C dq + G, eqs (4)-(5), in N m. */
void model_fx_bias(const model_fx_params_t *p, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3], q9_22_t cdq_g_nm[3]);
/* x = D^-1 b with b in N m, x in rad/s^2 (closed form, one division). */
model_fx_err_t model_fx_solve(const model_fx_params_t *p, const model_fx_inertia_t *in, const q9_22_t b_nm[3],
                              q8_23_t x_rad_s2[3]);
/* Forward dynamics, eq (1): ddq = D^-1 (B u - C dq - G). */
model_fx_err_t model_fx_qddot(const model_fx_params_t *p, const q2_29_t q_rad[3], const q5_26_t dq_rad_s[3],
                              const q9_22_t u_nm[2], q8_23_t ddq_rad_s2[3]);

#endif /* MODEL_FX_H */
