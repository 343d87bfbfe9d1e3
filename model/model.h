/* model.h - the three-link walker in double precision: conventions, parameters, dynamics, impact */
/* SPDX-License-Identifier: MIT */
#ifndef MODEL_H
#define MODEL_H

/*
 * Conventions (the one place in the code they are written down; docs/model.md "Conventions"):
 *  - q = (theta1, theta2, theta3): theta1 the STANCE leg, theta2 the SWING leg,
 *    theta3 the torso. (The paper's notation list swaps theta1 and theta2; its
 *    matrices need this order.)
 *  - All three are absolute angles from the UPWARD vertical, positive toward +x, the
 *    walking direction. theta2 is the direction of the vector from the swing foot to
 *    the hip.
 *  - Stance foot at the origin, z up. Leg masses m at the leg midpoints, hip mass MH,
 *    torso mass MT at distance l from the hip; all point masses.
 *  - B u = (-u1, -u2, u1 + u2) (eq 6): u1 is the stance-hip motor (acts on
 *    theta3 - theta1), u2 the swing-hip motor (acts on theta3 - theta2). Positive motor
 *    torque increases (torso angle - leg angle). Legs swap roles at every impact.
 *  - Units: rad, rad/s, rad/s^2, N m, m, kg, s, J.
 */

#define MODEL_NQ 3
#define MODEL_NU 2

/* Physical parameters. Defaults: r = 1 m, l = 0.5 m, m = 5 kg, MH = 15 kg,
 * MT = 10 kg, g = 9.81 m/s^2. */
typedef struct {
    double r_m;    /* leg length */
    double l_m;    /* hip to torso mass */
    double m_kg;   /* each leg's mass, at the leg midpoint */
    double mh_kg;  /* hip mass */
    double mt_kg;  /* torso mass */
    double g_m_s2; /* gravity */
} model_params_t;

extern const model_params_t MODEL_PARAMS_DEFAULT;

/* Error codes (0 = OK, negative = cause; -1 unused). */
typedef enum {
    MODEL_OK = 0,
    MODEL_EPARAM_R = -2,  /* r not finite or <= 0 */
    MODEL_EPARAM_L = -3,  /* l not finite or <= 0 */
    MODEL_EPARAM_M = -4,  /* m not finite or <= 0 */
    MODEL_EPARAM_MH = -5, /* MH not finite or <= 0 */
    MODEL_EPARAM_MT = -6, /* MT not finite or <= 0 */
    MODEL_EPARAM_G = -7,  /* g not finite or <= 0 */
    MODEL_ENULL = -8,     /* a NULL argument */
    MODEL_EIMPACT = -9    /* impact map singular (never for valid params) */
} model_err_t;

/* Check every field; returns MODEL_OK or the code of the first bad field. */
model_err_t model_params_validate(const model_params_t *p);
/* Human-readable text for a code ("ok", "r must be finite and > 0", ...). */
const char *model_strerror(model_err_t e);

/* The parameters by index, with the names the commands use (r l m MH MT g) and units. */
typedef enum {
    MODEL_PARAM_R, MODEL_PARAM_L, MODEL_PARAM_M, MODEL_PARAM_MH, MODEL_PARAM_MT, MODEL_PARAM_G, MODEL_NPARAMS
} model_param_t;
const char *model_param_name(model_param_t k);
const char *model_param_unit(model_param_t k);
double *model_param_ref(model_params_t *p, model_param_t k);

/*
 * The values of parameter k that accept(params, ctx) takes (nonzero), the others as in p:
 * the accepted interval that holds p's own value (when p's value is refused: the lowest
 * accepted interval), searched on a logarithmic grid of 10 points per decade over
 * [MODEL_PARAM_RANGE_LO, MODEL_PARAM_RANGE_HI] and its ends refined by bisection to 1e-12
 * relative. *lo, *hi are accepted values (the grid's end when the interval reaches it).
 * Returns 0, or -1 when no
 * grid value is accepted (or on a NULL argument). For limits that are monotone in each
 * parameter (the fixed-point formats: model_fx_params_explain) the interval is the whole
 * accepted set.
 */
#define MODEL_PARAM_RANGE_LO 1e-9
#define MODEL_PARAM_RANGE_HI 1e9
int model_param_range(const model_params_t *p, model_param_t k, int (*accept)(const model_params_t *, void *), void *ctx,
                      double *lo, double *hi);

/* Inertia matrix D(q), eq (3). Symmetric, positive definite, D23 = 0. */
void model_D(const model_params_t *p, const double q_rad[3], double D[3][3]);
/* C(q, dq) dq, eq (4), without forming C. */
void model_Cdq(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double cdq[3]);
/* The full matrix C(q, dq) of eq (4) (for tests of D-dot - 2C skew symmetry). */
void model_C(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double C[3][3]);
/* Gravity vector G(q), eq (5). */
void model_G(const model_params_t *p, const double q_rad[3], double G[3]);
/* B u, eq (6). */
void model_Bu(const double u_nm[2], double bu[3]);
/* Forward dynamics ddq = D^-1 (B u - C dq - G), eq (1), closed form with one division
 * by det D (D23 = 0). */
void model_qddot(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3],
                 const double u_nm[2], double ddq_rad_s2[3]);
/* Solve D(q) x = b in closed form. */
void model_solve_D(const model_params_t *p, const double q_rad[3], const double b[3], double x[3]);

/* Kinematics, stance foot at the origin: positions (x, z) in m, velocities in m/s. */
void model_hip_pos(const model_params_t *p, const double q_rad[3], double xz_m[2]);
void model_hip_vel(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double v_m_s[2]);
void model_swing_foot_pos(const model_params_t *p, const double q_rad[3], double xz_m[2]);
void model_swing_foot_vel(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3], double v_m_s[2]);
void model_torso_pos(const model_params_t *p, const double q_rad[3], double xz_m[2]);

/* Energy (J): T = 1/2 dq' D dq; V with the stance foot at height 0. */
double model_kinetic_j(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3]);
double model_potential_j(const model_params_t *p, const double q_rad[3]);
double model_energy_j(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3]);
/* Angular momentum about the stance foot (kg m^2/s) from the point masses:
 * H = sum_i m_i [(z_i - z_P) vx_i - (x_i - x_P) vz_i], positive in the sense of
 * increasing theta (from +z toward +x: clockwise drawn with x right, z up). With this
 * sign H about the stance foot equals sum_j (D dq)_j. See model_kinematics.c. */
double model_ang_mom_stance(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3]);
/* Angular momentum about the fixed point where the swing foot is (the new stance
 * foot after an impact), same sign. Conserved across an impact. */
double model_ang_mom_swing_foot(const model_params_t *p, const double q_rad[3], const double dq_rad_s[3]);

/*
 * The impact map, eqs (7)-(8). Input: the state just before impact (pre-impact
 * labels: theta1 the old stance leg). Output: the state just after, relabelled
 * (theta1 now the new stance leg = old swing leg): q+ = R q- (eq 7), dq+ = Delta(q-) dq-
 * (eq 8, evaluated at the pre-impact angles). impulse_ns: the ground impulse at the
 * landing foot (Fx, Fz) in N s from the extended-coordinate formulation; callers check
 * Fz > 0 and |Fx/Fz| <= mu. Returns MODEL_OK, MODEL_ENULL, a MODEL_EPARAM_* code
 * (invalid parameters) or MODEL_EIMPACT (singular or non-finite result).
 */
model_err_t model_impact(const model_params_t *p, const double q_minus_rad[3], const double dq_minus_rad_s[3],
                         double q_plus_rad[3], double dq_plus_rad_s[3], double impulse_ns[2]);
/* The 3x3 matrix of eq (8) at the pre-impact angles (rows in post-impact labels,
 * relabelling included). Parameters must be valid. */
void model_impact_matrix(const model_params_t *p, const double q_minus_rad[3], double delta[3][3]);
/* The same map solved in extended coordinates (q, x_st, z_st): a 5x5 linear solve.
 * Independent of eq (8); used to compute the impulse and to check eq (8). dq_plus is
 * relabelled (R applied). Same return codes as model_impact. */
model_err_t model_impact_extended(const model_params_t *p, const double q_minus_rad[3],
                                  const double dq_minus_rad_s[3], double dq_plus_rad_s[3],
                                  double impulse_ns[2]);

#endif /* MODEL_H */
