/* ref_ctl.h - reference HZD / computed-torque controller of docs/controller.md in floating point */
/* SPDX-License-Identifier: MIT */
#ifndef REF_CTL_H
#define REF_CTL_H

/*
 * The floating-point reference of the controller math in docs/controller.md (the
 * firmware implements the same math in fixed point). Written over ref_real_t:
 * double by default, float with -DREF_CTL_FLOAT. Self-contained so that it also
 * compiles freestanding for a Cortex-M benchmark: it uses only sin/cos of <math.h>
 * (sinf/cosf in float), no stdio, no allocation, and carries its own small copy of
 * the model's D (eq 3), C dq (eq 4), G (eq 5), B (eq 6) and solve of D x = b. A test
 * checks that copy against model/.
 *
 * The finite-time feedback (docs/model.md, reference gait 1) needs pow(); it is compiled unless
 * -DREF_CTL_NO_FINITE_TIME (then only sin/cos are used, and REF_FB_FINITE_TIME
 * falls back to PD).
 *
 * Conventions: model/model.h. q = (theta1 stance, theta2 swing, theta3 torso), rad.
 */

#ifdef REF_CTL_FLOAT
typedef float ref_real_t;
#else
typedef double ref_real_t;
#endif

#define REF_MAX_DEGREE 6
#define REF_OUT_TORSO 0
#define REF_OUT_SWING 1

/* A gait: Bezier virtual constraints h_d(s) = (b_torso(s), b_swing(s)), degree M. */
typedef struct {
    int degree;                                   /* M, 3..REF_MAX_DEGREE */
    ref_real_t alpha_rad[2][REF_MAX_DEGREE + 1];  /* [0] torso theta3, [1] swing theta2 */
    ref_real_t theta1_plus_rad;                   /* theta1 at s = 0 */
    ref_real_t theta1_minus_rad;                  /* theta1 at s = 1 */
} ref_gait_t;

/* Physical parameters (same meaning as model_params_t). */
typedef struct {
    ref_real_t r_m, l_m, m_kg, mh_kg, mt_kg, g_m_s2;
} ref_params_t;

typedef enum {
    REF_LAW_HZD = 0, /* input-output linearisation with the full C dq */
    REF_LAW_CTC = 1  /* the same with C dq := 0 (docs/controller.md "ctc") */
} ref_law_t;

typedef enum {
    REF_FB_PD = 0,         /* v = -Kp y - Kd dy */
    REF_FB_FINITE_TIME = 1 /* v = eps^-2 psi(y, eps dy), docs/model.md */
} ref_fb_t;

typedef struct {
    ref_params_t p;
    ref_law_t law;
    ref_fb_t fb;
    ref_real_t kp_per_s2;   /* PD gains, defaults 100 s^-2, 20 s^-1 */
    ref_real_t kd_per_s;
    ref_real_t ft_alpha;    /* finite-time exponent (0.9) */
    ref_real_t ft_eps_s;    /* finite-time time scale epsilon (0.1) */
    ref_real_t u_max_nm;    /* saturation per motor; <= 0: none (default 65) */
    ref_real_t det_min;     /* singular when |det Lg Lf h| < det_min (0.1) */
} ref_ctl_cfg_t;

typedef struct {
    ref_real_t y_rad[2];      /* y = q_a - h_d(s) */
    ref_real_t dy_rad_s[2];   /* dy = H dq */
    ref_real_t s;             /* phase, clamped to [0, 1] */
    ref_real_t det_lglfh;     /* det Lg Lf h */
    ref_real_t v[2];          /* the feedback (rad/s^2) */
    ref_real_t u_unsat_nm[2]; /* torque before saturation */
    int singular;             /* 1: |det| < det_min, u set to 0 */
    int saturated;            /* 1: at least one |u_i| was clipped to u_max */
} ref_ctl_out_t;

/* Defaults: model parameters (g = 9.81), HZD, PD 100/20, finite-time 0.9/0.1,
 * u_max 65 N m, det_min 0.1. */
void ref_ctl_cfg_default(ref_ctl_cfg_t *cfg);

/* Phase s of docs/controller.md, clamped to [0, 1]; *ds_dtheta1 = 1/(theta1- - theta1+). */
ref_real_t ref_phase(const ref_gait_t *g, ref_real_t theta1_rad, ref_real_t *ds_dtheta1);

/* Bezier b(s) = sum_i a_i C(M,i) s^i (1-s)^(M-i) and its first two s-derivatives:
 * b[0] = b, b[1] = db/ds, b[2] = d2b/ds2. Degree M in 1..REF_MAX_DEGREE. */
void ref_bezier(const ref_real_t *a, int degree, ref_real_t s, ref_real_t b[3]);

/* The controller: u (N m, saturated per cfg) from the state; fills *out when not NULL.
 * Returns 0, or 1 when singular (then u = 0). */
int ref_ctl_step(const ref_gait_t *g, const ref_ctl_cfg_t *cfg, const ref_real_t q_rad[3],
                 const ref_real_t dq_rad_s[3], ref_real_t u_nm[2], ref_ctl_out_t *out);

/* Lg Lf h (2x2) and Lf^2 h (2) at a state, as used by ref_ctl_step (no feedback). */
void ref_ctl_decoupling(const ref_gait_t *g, const ref_ctl_cfg_t *cfg, const ref_real_t q_rad[3],
                        const ref_real_t dq_rad_s[3], ref_real_t lglfh[2][2], ref_real_t lf2h[2]);

/* The model copy: D (eq 3), C dq (eq 4), G (eq 5), and D x = b closed form (D23 = 0;
 * D is only read, not const for C11 array-qualifier rules). */
void ref_dyn_D(const ref_params_t *p, const ref_real_t q_rad[3], ref_real_t D[3][3]);
void ref_dyn_Cdq(const ref_params_t *p, const ref_real_t q_rad[3], const ref_real_t dq_rad_s[3],
                 ref_real_t cdq[3]);
void ref_dyn_G(const ref_params_t *p, const ref_real_t q_rad[3], ref_real_t G[3]);
void ref_dyn_solve(ref_real_t D[3][3], const ref_real_t b[3], ref_real_t x[3]);

#endif /* REF_CTL_H */
