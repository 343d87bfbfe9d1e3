/* test_ctl_hzd.c - fixed-point HZD and CTC laws vs the double reference, decoupling check through the double model */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "firmware/ctl.h"
#include "firmware/ctl_fast_ops.h"
#include "firmware/gaits.h"
#include "model/model.h"
#include "model/model_fx.h"
#include "host_sim/ref_ctl.h"
#include "tests/testutil.h"
#include "tests/ctl_states.h"

static const ctl_gains_t GAINS = {FX_Q16_15(100.0), FX_Q16_15(20.0)};

static double urand(double lo, double hi) { return test_urand_libc(lo, hi); }

static ref_ctl_cfg_t ref_cfg(ref_law_t law)
{
    ref_ctl_cfg_t c;
    ref_ctl_cfg_default(&c);
    c.law = law;
    c.fb = REF_FB_PD;
    c.kp_per_s2 = 100.0;
    c.kd_per_s = 20.0;
    c.u_max_nm = 0.0; /* compare before saturation */
    return c;
}

/*
 * Tolerances. The double reference and the fixed-point laws (the fast one fw_step runs and
 * the readable one, ctl_hzd_ref / ctl_ctc_ref) differ by (1) the fixed-point model (D, C dq + G: a few LSB of Q6.25 / Q9.22, about 1e-6 N m; the
 * solve to Q8.23 adds 1.2e-7 rad/s^2), (2) the Bezier rounding (a few LSB, measured in
 * test_ctl_bezier) and (3) the ds/dtheta1 constant, rounded to Q5.26 (relative 1e-8).
 * Propagated through (Lg Lf h)^-1 (entries <= 5 near the gait) and
 * |v - Lf^2 h| <= ~60, each contributes a few 1e-6 to 1e-5 N m; we allow 2e-4 N m
 * (840 LSB of Q9.22, 3e-6 of u_max; the test prints the measured worst). y: 16 LSB of Q2.29;
 * dy: 1e-6 rad/s.
 */
#define TOL_U_NM 2e-4
#define TOL_Y_RAD (16 * P29)
#define TOL_DY_RAD_S 1e-6
#define TOL_DET 1e-6

static void compare_with_reference(ref_law_t law)
{
    srand(law == REF_LAW_HZD ? 4242 : 4343);
    const gait_fx_t *g = &GAIT_BOOK;
    ref_gait_t rg = ref_gait_of(g);
    ref_ctl_cfg_t rc = ref_cfg(law);
    double worst_u[2] = {0.0, 0.0};
    for (int n = 0; n < 500; n++) {
        q2_29_t qf[3];
        q5_26_t dqf[3];
        double q[3], dq[3];
        random_state(&rg, qf, dqf, q, dq);
        double u_ref[2];
        ref_ctl_out_t ro;
        assert_int_equal(ref_ctl_step(&rg, &rc, q, dq, u_ref, &ro), 0);
        for (int impl = 0; impl < 2; impl++) { /* the fast law, the readable law */
            ctl_out_t out;
            const ctl_err_t e = (law == REF_LAW_HZD)
                                    /* cppcheck-suppress uninitvar ; out is written by the law the pointer selects */
                                    ? (impl == 0 ? ctl_hzd : ctl_hzd_ref)(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out)
                                    : (impl == 0 ? ctl_ctc : ctl_ctc_ref)(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out);
            assert_int_equal(e, CTL_OK);
            assert_true(fabs(out.s * P30 - ro.s) <= 1e-8);
            for (int k = 0; k < 2; k++) {
                assert_true(fabs(out.y_rad[k] * P29 - ro.y_rad[k]) <= TOL_Y_RAD);
                assert_true(fabs(out.dy_rad_s[k] * P26 - ro.dy_rad_s[k]) <= TOL_DY_RAD_S);
                const double eu = fabs(out.u_nm[k] * P22 - ro.u_unsat_nm[k]);
                worst_u[impl] = fmax(worst_u[impl], eu);
                assert_true(eu <= TOL_U_NM);
            }
            assert_true(fabs(out.det_lglfh * P26 - ro.det_lglfh) <= TOL_DET);
        }
    }
    print_message("%s: worst |u_fx - u_ref| over 500 states: fast law %.3g N m, readable law %.3g N m\n",
                  law == REF_LAW_HZD ? "hzd" : "ctc", worst_u[0], worst_u[1]);
}

static void test_hzd_matches_reference_near_the_gait(void **state)
{
    (void)state;
    compare_with_reference(REF_LAW_HZD);
}

static void test_ctc_matches_reference_near_the_gait(void **state)
{
    (void)state;
    compare_with_reference(REF_LAW_CTC);
}

/* y_ddot from the double model (model/, independent of both controllers): with
 * q_a = (theta3, theta2), y_k = q_a,k - b_k(s(theta1)):
 * y_ddot_k = ddq_{a_k} - b_k' s' ddtheta1 - b_k'' (s' dtheta1)^2. */
static void ydd_from_model(const ref_gait_t *rg, const double q[3], const double dq[3], const double u[2],
                           double ydd[2], double hdinv_cdq[2])
{
    double ddq[3], cdq[3], x[3], b[2][3];
    model_qddot(&MODEL_PARAMS_DEFAULT, q, dq, u, ddq);
    model_Cdq(&MODEL_PARAMS_DEFAULT, q, dq, cdq);
    model_solve_D(&MODEL_PARAMS_DEFAULT, q, cdq, x);
    double sp = 1.0 / (rg->theta1_minus_rad - rg->theta1_plus_rad);
    double s = fmin(1.0, fmax(0.0, (q[0] - rg->theta1_plus_rad) * sp));
    for (int k = 0; k < 2; k++) ref_bezier(rg->alpha_rad[k], rg->degree, s, b[k]);
    const int a[2] = {2, 1};
    for (int k = 0; k < 2; k++) {
        ydd[k] = ddq[a[k]] - b[k][1] * sp * ddq[0] - b[k][2] * sp * sp * dq[0] * dq[0];
        hdinv_cdq[k] = x[a[k]] - b[k][1] * sp * x[0]; /* H D^-1 C dq */
    }
}

/*
 * The decoupling itself: applying the fixed-point u to the double model gives
 * y_ddot = v exactly in exact arithmetic (hzd), and y_ddot = v - H D^-1 C dq for ctc
 * (its documented neglected term). Tolerance: u is within 2e-4 N m of exact (above),
 * |D^-1 B| <= 2.1 and |H| <= ~4, so y_ddot is within 2e-3 rad/s^2 (the test prints the measured worst).
 */
static void test_closed_loop_gives_ydd_equal_v(void **state)
{
    (void)state;
    srand(99);
    const gait_fx_t *g = &GAIT_BOOK;
    ref_gait_t rg = ref_gait_of(g);
    double worst[2] = {0, 0};
    for (int n = 0; n < 300; n++) {
        q2_29_t qf[3];
        q5_26_t dqf[3];
        double q[3], dq[3], ydd[2], hcdq[2];
        random_state(&rg, qf, dqf, q, dq);
        ctl_out_t oh, oc;
        assert_int_equal(ctl_hzd(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &oh), CTL_OK);
        assert_int_equal(ctl_ctc(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &oc), CTL_OK);
        for (int law = 0; law < 2; law++) {
            const ctl_out_t *o = law == 0 ? &oh : &oc;
            double u[2] = {o->u_nm[0] * P22, o->u_nm[1] * P22};
            ydd_from_model(&rg, q, dq, u, ydd, hcdq);
            for (int k = 0; k < 2; k++) {
                /* v in double from the fixed-point y, dy (checked against the reference above) */
                double v = -100.0 * o->y_rad[k] * P29 - 20.0 * o->dy_rad_s[k] * P26;
                double expect = (law == 0) ? v : v - hcdq[k];
                double e = fabs(ydd[k] - expect);
                worst[law] = fmax(worst[law], e);
                assert_true(e <= 2e-3);
            }
        }
    }
    print_message("worst |ydd - v|: hzd %.3g, ctc (minus H D^-1 C dq) %.3g rad/s^2\n", worst[0], worst[1]);
}

/* A gait whose decoupling matrix is singular at the phase-0.5 state q (ctl_states.h). */
static gait_fx_t singular_gait(double q[3]) { return singular_gait_scaled(q, 1.0); }

static void test_singular_decoupling_is_reported_and_gives_zero_torque(void **state)
{
    (void)state;
    double q[3];
    gait_fx_t g = singular_gait(q);
    q2_29_t qf[3];
    q5_26_t dqf[3] = {FX_Q5_26(1.5), 0, 0};
    for (int i = 0; i < 3; i++) qf[i] = (q2_29_t)lround(q[i] / P29);
    ctl_out_t out;
    assert_int_equal(ctl_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_ESINGULAR);
    assert_true(fabs(out.det_lglfh * P26) < 1e-3);
    assert_int_equal(out.u_nm[0], 0);
    assert_int_equal(out.u_nm[1], 0);
    assert_int_equal(ctl_ctc(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_ESINGULAR);
    /* on the book gait the same state is far from singular: det in the gait's range */
    assert_int_equal(ctl_hzd(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_OK);
    assert_true(out.det_lglfh * P26 > -0.7 && out.det_lglfh * P26 < -0.3);
}

static void test_saturation_clips_at_u_max_and_reports_it(void **state)
{
    (void)state;
    const q9_22_t umax = FX_Q9_22(65.0);
    q9_22_t u[2] = {FX_Q9_22(100.0), FX_Q9_22(-300.0)};
    assert_true(ctl_saturate(u, umax));
    assert_int_equal(u[0], umax);
    assert_int_equal(u[1], -umax);
    q9_22_t w[2] = {umax, FX_Q9_22(-64.9)};
    assert_false(ctl_saturate(w, umax)); /* exactly u_max is not clipped */
    assert_int_equal(w[0], umax);
    assert_int_equal(w[1], FX_Q9_22(-64.9));
    q9_22_t x[2] = {FX_Q9_22(3.0), FX_Q9_22(65.5)};
    assert_true(ctl_saturate(x, umax));
    assert_int_equal(x[0], FX_Q9_22(3.0));
    assert_int_equal(x[1], umax);
}

/* A command past Q8.23 (here Kd * dy = 20 * 15 = 300 rad/s^2 > 256, as one stale encoder
 * sample at an impact gives) saturates v quietly: the law still answers, with the sign
 * of the reference, and the torque limit clips u; it is not a numeric fault. */
static void test_out_of_range_command_saturates_instead_of_faulting(void **state)
{
    (void)state;
    const gait_fx_t *g = &GAIT_DEFAULT;
    const ref_gait_t rg = ref_gait_of(g);
    q2_29_t qf[3];
    q5_26_t dqf[3];
    double q[3], dq[3];
    srand(7);
    random_state(&rg, qf, dqf, q, dq);
    dqf[2] = FX_Q5_26(15.0); /* torso rate: dy1 ~ 15 rad/s */
    dq[2] = 15.0;
    ctl_out_t out;
    assert_int_equal(ctl_hzd(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_OK);
    assert_int_equal(out.v_rad_s2[0], INT32_MIN); /* -Kd dy1 saturated at -256 */
    const ref_ctl_cfg_t cfg = ref_cfg(REF_LAW_HZD);
    ref_real_t u_ref[2];
    ref_ctl_out_t ro;
    ref_ctl_step(&rg, &cfg, q, dq, u_ref, &ro);
    /* the reference is unsaturated: both must push the same way, far past u_max */
    for (int i = 0; i < 2; i++) {
        if (fabs((double)u_ref[i]) > 200.0) assert_true(((double)out.u_nm[i] > 0.0) == ((double)u_ref[i] > 0.0));
    }
    q9_22_t u[2] = {out.u_nm[0], out.u_nm[1]};
    assert_true(ctl_saturate(u, FX_Q9_22(65.0)));
    /* a stance rate of 14 rad/s (a stale encoder rate of the new stance leg): the curvature
     * term b'' s'^2 dtheta1^2 passes Q8.23; still an answer, not a numeric fault */
    random_state(&rg, qf, dqf, q, dq);
    dqf[0] = FX_Q5_26(14.0);
    assert_int_equal(ctl_hzd(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_OK);
    assert_int_equal(ctl_ctc(g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_OK);
}

/* ctl_trig: sin and cos of theta1..3 through fx_sincos3_q2_29 (the trig core inlined
 * three times) are bit for bit fx_sincos_q2_29's, over angles spanning all of Q2.29. */
static void test_trig_matches_single_angle_trig(void **state)
{
    (void)state;
    srand(99);
    for (int n = 0; n < 20000; n++) {
        q2_29_t q[3];
        for (int i = 0; i < 3; i++) q[i] = (q2_29_t)lround(urand(-4.0, 4.0 - P29) / P29);
        if (n < 8) q[n % 3] = (n < 3) ? INT32_MIN : INT32_MAX; /* the ends of the format */
        ctl_trig_t t;
        ctl_trig(q, &t);
        for (int i = 0; i < 3; i++) {
            q1_30_t sv, cv;
            fx_sincos_q2_29(q[i], &sv, &cv);
            assert_int_equal(t.sin_q[i], sv);
            assert_int_equal(t.cos_q[i], cv);
        }
    }
}

/* A model intermediate beyond its format is a numeric fault: CTL_ENUMERIC with u = 0 and
 * every output 0 (s kept), never a wrapped or half-filled ctl_out_t. (1) rates of 30 rad/s
 * with theta1 - theta2 = 1 rad make C dq about 0.5 m r^2 sin(1) 900 = 1900 N m, beyond
 * +-512 (hzd), while ctc (no C dq) still answers; (2) a preparation marked bad (a gait of
 * degree 2) fails before any arithmetic; (3) see below. */
static void test_numeric_fault_returns_zero_outputs(void **state)
{
    (void)state;
    const q2_29_t q[3] = {FX_Q2_29(0.5), FX_Q2_29(-0.5), FX_Q2_29(0.1)};
    const q5_26_t dq[3] = {FX_Q5_26(30.0), FX_Q5_26(30.0), FX_Q5_26(30.0)};
    ctl_out_t out;
    memset(&out, 0x5A, sizeof out);
    assert_int_equal(ctl_hzd(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, q, dq, &out), CTL_ENUMERIC);
    const q1_30_t s = ctl_phase(&GAIT_BOOK, q[0]);
    assert_int_equal(out.s, s);
    ctl_out_t zero;
    memset(&zero, 0, sizeof zero);
    zero.s = s;
    assert_memory_equal(&out, &zero, sizeof out);
    assert_int_not_equal(ctl_ctc(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, q, dq, &out), CTL_ENUMERIC);
    gait_fx_t g = GAIT_BOOK;
    g.degree = 2;
    ctl_prep_t prep;
    ctl_prepare_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    assert_true(prep.bad);
    ctl_trig_t t;
    ctl_trig(q, &t);
    const q5_26_t dq_slow[3] = {FX_Q5_26(1.0), 0, 0};
    memset(&out, 0x5A, sizeof out);
    const ctl_state_t x = ctl_state(q, dq_slow, s);
    assert_int_equal(ctl_law_fast(&prep, &x, &t, &out), CTL_ENUMERIC);
    assert_memory_equal(&out, &zero, sizeof out);
    /* (3) weights within 2^10 LSB of int32's end (beyond the margin the dot kernel's 64-bit
     * sums need: |c| + R <= 2^31 - 2^10) are refused at prepare time: a constant output at 4 rad minus
     * 100 LSB; at 3.9 rad it is accepted */
    g = GAIT_BOOK;
    for (int i = 0; i <= GAIT_MAX_DEGREE; i++) g.alpha_rad[0][i] = INT32_MAX - 100;
    ctl_prepare_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    assert_true(prep.bad);
    for (int i = 0; i <= GAIT_MAX_DEGREE; i++) g.alpha_rad[0][i] = FX_Q2_29(3.9);
    ctl_prepare_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
    assert_false(prep.bad);
    /* (4) a weight set with a point 2 rad (CTL_MID_SPAN = 2^30 LSB of Q2.29) or more from its
     * middle one (w_3) is refused (the doubled weights would not fit int32); one LSB less is
     * accepted. A torso curve of degree 6 (no elevation: the points are the weights) constant
     * at -1 rad but for its first point; its derivative sets stay inside their spans (b' s'
     * within 15.3 rad/s, b'' s'^2 within 97 rad/s^2 of their middle points) */
    for (int32_t span = CTL_MID_SPAN - 1; span <= CTL_MID_SPAN; span++) {
        g = GAIT_BOOK;
        g.degree = GAIT_MAX_DEGREE;
        for (int k = 0; k < 2; k++)
            for (int i = 0; i <= GAIT_MAX_DEGREE; i++) g.alpha_rad[k][i] = FX_Q2_29(-1.0);
        g.alpha_rad[0][0] = FX_Q2_29(-1.0) + span;
        ctl_prepare_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, &prep);
        assert_int_equal(prep.bad, span >= CTL_MID_SPAN);
    }
}

/* ctl_recip (ctl_fast_ops.h) against its stated bound: R 2^-e = 1/x with R in
 * [2^61 / xh - 7.5, 2^61 / xh - 0.5] (xh = x normalised to [2^30, 2^31), e = 62 - clz(x)),
 * so R < 2^31 always and the relative error is below 7e-9; checked in long double at both
 * ends of every binade, around every power of two and at 10^6 random x. */
static void check_recip(uint32_t x)
{
    unsigned e = 0;
    const int32_t r = ctl_recip(x, &e);
    const unsigned n = (unsigned)__builtin_clz(x);
    assert_int_equal(e, 62u - n);
    const long double xh = (long double)(x << (n - 1u)), want = ldexpl(1.0L, 61) / xh;
    assert_true(r > 0);
    assert_true((long double)r >= want - 7.5L && (long double)r <= want - 0.5L);
}
static void test_recip_within_its_bound(void **state)
{
    (void)state;
    for (unsigned b = 0; b < 31; b++) {
        const uint32_t p = 1u << b;
        for (uint32_t d = 0; d < 64; d++) {
            check_recip(p + d);
            if (p > d + 1) check_recip(p - 1 - d);
        }
    }
    check_recip(0x7FFFFFFFu);
    srand(777);
    for (int k = 0; k < 1000000; k++) check_recip(1u + ((((uint32_t)rand() << 16) ^ (uint32_t)rand()) & 0x7FFFFFFEu));
}

/* n states near the book gait with output errors of lo .. hi rad (both signs) through the
 * law and the double reference: u within TOL_U_NM scaled by |w| / 60 (at least 1), or, with
 * sat_ok, saturated with its sign where the reference's |u| reaches 512 N m (*n_sat counts
 * those); *n_big counts the states whose Cramer numerators (from the law's own Lg Lf h and
 * w = v - Lf^2 h) reach 64. */
static void large_errors(const ref_gait_t *rg, const ref_ctl_cfg_t *rc, double lo, double hi, int n_states, bool sat_ok,
                         int *n_big, int *n_sat)
{
    for (int n = 0; n < n_states; n++) {
        q2_29_t qf[3];
        q5_26_t dqf[3];
        double qd[3], dq[3], u_ref[2];
        random_state(rg, qf, dqf, qd, dq);
        qf[2] += (q2_29_t)lround(urand(lo, hi) / P29) * (n % 2 ? 1 : -1);
        qf[1] += (q2_29_t)lround(urand(lo, hi) / P29) * (n % 4 < 2 ? 1 : -1);
        qd[2] = qf[2] * P29;
        qd[1] = qf[1] * P29;
        ctl_out_t out;
        ref_ctl_out_t ro;
        assert_int_equal(ctl_hzd(&GAIT_BOOK, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_OK);
        assert_int_equal(ref_ctl_step(rg, rc, qd, dq, u_ref, &ro), 0);
        const double w0 = (out.v_rad_s2[0] - out.lf2h_rad_s2[0]) * P23;
        const double w1 = (out.v_rad_s2[1] - out.lf2h_rad_s2[1]) * P23;
        const double n0 = out.lglfh[1][1] * P29 * 32.0 * w0 - out.lglfh[0][1] * P29 * 32.0 * w1;
        const double n1 = out.lglfh[0][0] * P29 * 32.0 * w1 - out.lglfh[1][0] * P29 * 32.0 * w0;
        if (fabs(n0) >= 64.0 || fabs(n1) >= 64.0) (*n_big)++;
        const double scale = fmax(1.0, fmax(fabs(w0), fabs(w1)) / 60.0);
        for (int k = 0; k < 2; k++) {
            if (sat_ok && fabs(ro.u_unsat_nm[k]) >= 512.0) {
                assert_int_equal(out.u_nm[k], ro.u_unsat_nm[k] < 0 ? INT32_MIN : INT32_MAX);
                (*n_sat)++;
            } else {
                assert_true(fabs(out.u_nm[k] * P22 - ro.u_unsat_nm[k]) <= TOL_U_NM * scale);
            }
        }
    }
}

/* The law's slow paths against the double reference: (1) |det Lg Lf h| in [0.1, 0.25), where
 * 1 / det scales by less than 2^32 (scale_recip_wide); (2) Cramer numerators of 64 or more
 * (|u| >= 64 / |det|: the numerators normalised, div_wide), (2b) with |u| beyond 512 N m
 * (saturated with its sign); (3) a model with det D < 32 (the masses
 * halved: det D scales with them squared, [12.7, 24.4]), the wide scaling of x1. The
 * tolerance is TOL_U_NM scaled by what these states amplify: the entries of (Lg Lf h)^-1
 * grow as 1 / |det| (0.5 / |det| against the gait's |det| >= 0.37, squared for the det's own
 * error) and the model and Bezier errors grow with |w| (|w| / 60 against the gait's). */
static void test_fast_law_slow_paths_match_reference(void **state)
{
    (void)state;
    ref_ctl_cfg_t rc = ref_cfg(REF_LAW_HZD);
    /* (1) */
    double q[3];
    const gait_fx_t g0 = singular_gait_scaled(q, 0.0);
    ref_gait_t rg = ref_gait_of(&g0);
    q2_29_t qf[3];
    q5_26_t dqf[3] = {FX_Q5_26(0.5), 0, 0};
    double qd[3], dqd[3] = {0.5, 0, 0};
    for (int i = 0; i < 3; i++) {
        qf[i] = (q2_29_t)lround(q[i] / P29);
        qd[i] = qf[i] * P29;
    }
    double u_ref[2];
    ref_ctl_out_t ro;
    assert_int_equal(ref_ctl_step(&rg, &rc, qd, dqd, u_ref, &ro), 0);
    const double c = ro.det_lglfh; /* det(r3, r2): lambda = 0 */
    int n_wide = 0;
    for (int n = 0; n < 12; n++) {
        const double want = (0.11 + 0.012 * n) * (c < 0 ? -1.0 : 1.0); /* 0.11 .. 0.242 */
        const gait_fx_t g = singular_gait_scaled(q, 1.0 - want / c);
        rg = ref_gait_of(&g);
        /* on the gait's constraints (y = 0 by construction, dy = 0: dq_a = -h dtheta1) */
        ctl_out_t out;
        dqf[1] = dqf[2] = 0;
        (void)ctl_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out);
        dqf[2] = (q5_26_t)lround(-out.h1_rad[0] * P26 * dqd[0] / P26);
        dqf[1] = (q5_26_t)lround(-out.h1_rad[1] * P26 * dqd[0] / P26);
        dqd[2] = dqf[2] * P26;
        dqd[1] = dqf[1] * P26;
        assert_int_equal(ref_ctl_step(&rg, &rc, qd, dqd, u_ref, &ro), 0);
        assert_true(fabs(ro.det_lglfh) >= 0.1 && fabs(ro.det_lglfh) < 0.25);
        assert_int_equal(ctl_hzd(&g, &MODEL_FX_PARAMS_DEFAULT, &GAINS, qf, dqf, &out), CTL_OK);
        const double amp = 0.5 / fabs(ro.det_lglfh);
        for (int k = 0; k < 2; k++) {
            if (fabs(ro.u_unsat_nm[k]) >= 512.0) /* beyond Q9.22: saturated with its sign */
                assert_int_equal(out.u_nm[k], ro.u_unsat_nm[k] < 0 ? INT32_MIN : INT32_MAX);
            else
                assert_true(fabs(out.u_nm[k] * P22 - ro.u_unsat_nm[k]) <= TOL_U_NM * amp * amp);
        }
        if (fabs(ro.u_unsat_nm[0] * ro.det_lglfh) < 63.0 && fabs(ro.u_unsat_nm[1] * ro.det_lglfh) < 63.0) n_wide++;
    }
    assert_true(n_wide >= 6); /* numerators below 64: the wide scaling, not div_wide */
    /* (2) the book gait with output errors of 0.3 .. 0.6 rad (|v| up to 60 rad/s^2) */
    srand(777);
    rg = ref_gait_of(&GAIT_BOOK);
    int n_big = 0, n_sat = 0;
    large_errors(&rg, &rc, 0.3, 0.6, 200, false, &n_big, &n_sat);
    assert_true(n_big >= 20); /* div_wide taken, not only the products */
    /* (2b) output errors of 1.0 .. 1.5 rad: |u| beyond 512 N m on some states, where the
     * quotient saturates with its sign (every numerator here is >= 64: div_wide) */
    large_errors(&rg, &rc, 1.0, 1.5, 100, true, &n_big, &n_sat);
    assert_true(n_sat >= 5);
    /* (3) */
    model_params_t light = MODEL_PARAMS_DEFAULT;
    light.m_kg /= 2.0;
    light.mh_kg /= 2.0;
    light.mt_kg /= 2.0;
    model_fx_params_t mfx;
    assert_int_equal(model_fx_params_from(&light, &mfx), MODEL_FX_OK);
    assert_true(mfx.p0 < (32 << 24)); /* det D <= p0 < 32 (Q7.24) */
    rc.p.m_kg = light.m_kg;
    rc.p.mh_kg = light.mh_kg;
    rc.p.mt_kg = light.mt_kg;
    for (int n = 0; n < 200; n++) {
        double dq[3];
        random_state(&rg, qf, dqf, qd, dq);
        ctl_out_t out;
        assert_int_equal(ctl_hzd(&GAIT_BOOK, &mfx, &GAINS, qf, dqf, &out), CTL_OK);
        assert_int_equal(ref_ctl_step(&rg, &rc, qd, dq, u_ref, &ro), 0);
        for (int k = 0; k < 2; k++) assert_true(fabs(out.u_nm[k] * P22 - ro.u_unsat_nm[k]) <= TOL_U_NM);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hzd_matches_reference_near_the_gait),
        cmocka_unit_test(test_ctc_matches_reference_near_the_gait),
        cmocka_unit_test(test_closed_loop_gives_ydd_equal_v),
        cmocka_unit_test(test_singular_decoupling_is_reported_and_gives_zero_torque),
        cmocka_unit_test(test_saturation_clips_at_u_max_and_reports_it),
        cmocka_unit_test(test_out_of_range_command_saturates_instead_of_faulting),
        cmocka_unit_test(test_trig_matches_single_angle_trig),
        cmocka_unit_test(test_numeric_fault_returns_zero_outputs),
        cmocka_unit_test(test_recip_within_its_bound),
        cmocka_unit_test(test_fast_law_slow_paths_match_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
