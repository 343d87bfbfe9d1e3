/* test_model_fx.c - the fixed-point model against the double model: D, det, bias, q-ddot error, saturation at extremes */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "model/model.h"
#include "model/model_fx.h"
#include "tests/testutil.h"

#define N_STATES 100000

/* splitmix64, fixed seed */
static uint64_t rng_state = 0x243f6a8885a308d3u;
static uint64_t rng_next(void) { return test_splitmix64(&rng_state); }
/* uniform in [-a, a] */
static double rng_sym(double a) { return a * (2.0 * (double)(rng_next() >> 11) * 0x1.0p-53 - 1.0); }

/* double -> Qf (host only), and the exact double value of a Qf */
static int32_t q_of(double x, int f) { return (int32_t)llround(ldexp(x, f)); }
static double d_of(int32_t x, int f) { return ldexp((double)x, -f); }

typedef struct {
    int32_t q[3], dq[3], u[2];
    double qd[3], dqd[3], ud[2]; /* the exact values of the quantised inputs */
} state_t;

static void random_state(state_t *s, double qmax, double dqmax, double umax)
{
    for (int i = 0; i < 3; i++) {
        s->q[i] = q_of(rng_sym(qmax), FX_F_Q2_29);
        s->dq[i] = q_of(rng_sym(dqmax), FX_F_Q5_26);
        s->qd[i] = d_of(s->q[i], FX_F_Q2_29);
        s->dqd[i] = d_of(s->dq[i], FX_F_Q5_26);
    }
    for (int i = 0; i < 2; i++) {
        s->u[i] = q_of(rng_sym(umax), FX_F_Q9_22);
        s->ud[i] = d_of(s->u[i], FX_F_Q9_22);
    }
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

static void test_default_table_matches_host_conversion(void **state)
{
    (void)state;
    model_fx_params_t p;
    assert_int_equal(model_fx_params_from(&MODEL_PARAMS_DEFAULT, &p), MODEL_FX_OK);
    assert_memory_equal(&p, &MODEL_FX_PARAMS_DEFAULT, sizeof p);
    /* spot values straight from eq (3): D11 = 31.25, D22 = 1.25, D33 = 2.5 exactly */
    assert_int_equal(p.d11, 31.25 * 33554432.0);
    assert_int_equal(p.d22, 1.25 * 33554432.0);
    assert_int_equal(p.d33, 2.5 * 33554432.0);
}

static void test_conversion_rejects_unrepresentable_params(void **state)
{
    (void)state;
    model_fx_params_t p = MODEL_FX_PARAMS_DEFAULT;
    assert_int_equal(model_fx_params_from(NULL, &p), MODEL_FX_ENULL);
    assert_int_equal(model_fx_params_from(&MODEL_PARAMS_DEFAULT, NULL), MODEL_FX_ENULL);
    model_params_t bad = MODEL_PARAMS_DEFAULT;
    bad.m_kg = -1.0;
    assert_int_equal(model_fx_params_from(&bad, &p), MODEL_FX_EPARAM);
    bad = MODEL_PARAMS_DEFAULT;
    bad.mh_kg = 100.0; /* D11 = 116 kg m^2 > 64 */
    assert_int_equal(model_fx_params_from(&bad, &p), MODEL_FX_EPARAM);
    bad = MODEL_PARAMS_DEFAULT;
    bad.m_kg = 0.1; /* D22 = 0.025 < 1/16 */
    assert_int_equal(model_fx_params_from(&bad, &p), MODEL_FX_EPARAM);
    bad = MODEL_PARAMS_DEFAULT;
    bad.g_m_s2 = 30.0; /* G1 coefficient 975 N m > 512 */
    assert_int_equal(model_fx_params_from(&bad, &p), MODEL_FX_EPARAM);
    assert_memory_equal(&p, &MODEL_FX_PARAMS_DEFAULT, sizeof p); /* untouched on error */
    bad = MODEL_PARAMS_DEFAULT;
    bad.mt_kg = 12.0; /* a nearby robot converts */
    assert_int_equal(model_fx_params_from(&bad, &p), MODEL_FX_OK);
}

/*
 * D12, D13 and det D. Bounds: D entries: 0.5 LSB of Q6.25 (rounding) + coefficient x
 * 2 LSB of Q1.30 (trig) -> <= 0.66 LSB, asserted <= 1 LSB. det: 0.5 LSB of Q7.24 plus
 * (p12 + p13) x (2 x 2 trig + 0.5 squaring) LSB of Q1.30 (c^2 error).
 */
static void test_inertia_matches_double_model(void **state)
{
    (void)state;
    const model_params_t *pd = &MODEL_PARAMS_DEFAULT;
    const model_fx_params_t *p = &MODEL_FX_PARAMS_DEFAULT;
    const double lsb25 = 0x1.0p-25, lsb24 = 0x1.0p-24, lsb30 = 0x1.0p-30;
    const double det_tol = 0.5 * lsb24 + (15.625 + 31.25) * 4.5 * lsb30;
    double worst_d = 0.0, worst_det = 0.0;
    for (int k = 0; k < N_STATES; k++) {
        state_t s;
        random_state(&s, k < N_STATES / 2 ? 0.8 : 3.99, 0.0, 0.0); /* half far out */
        model_fx_inertia_t in;
        assert_int_equal(model_fx_inertia(p, s.q, &in), MODEL_FX_OK);
        double D[3][3];
        model_D(pd, s.qd, D);
        const double det = D[0][0] * D[1][1] * D[2][2] - D[0][1] * D[0][1] * D[2][2] - D[0][2] * D[0][2] * D[1][1];
        const double e12 = fabs(d_of(in.d12, 25) - D[0][1]), e13 = fabs(d_of(in.d13, 25) - D[0][2]);
        const double edet = fabs(d_of(in.det, 24) - det);
        worst_d = fmax(worst_d, fmax(e12, e13));
        worst_det = fmax(worst_det, edet);
    }
    printf("D12/D13 max err %.3f LSB of Q6.25; det D max err %.3f LSB of Q7.24 (bound %.2f)\n", worst_d / lsb25,
           worst_det / lsb24, det_tol / lsb24);
    assert_true(worst_d <= lsb25);
    assert_true(worst_det <= det_tol);
    assert_int_equal(model_fx_inertia(NULL, (const int32_t[3]){0, 0, 0}, &(model_fx_inertia_t){0}), MODEL_FX_ENULL);
}

/*
 * C dq + G (eqs 4, 5). Per-row bound, from the formats in model_fx.c: 2 x 0.5 LSB of
 * Q9.22 (output and the g coefficient's rounding) + g_c x 2 LSB of Q1.30 (trig); per
 * C term k dq^2: k's rounding 2^-26 dq^2 + trig d_c 2^-29 dq^2 + w's rounding 2^-24 |dq|.
 */
static double cterm_tol(double dc, double dq) { return (0x1.0p-26 + dc * 0x1.0p-29) * dq * dq + 0x1.0p-24 * fabs(dq); }

static void test_bias_matches_double_model(void **state)
{
    (void)state;
    const model_params_t *pd = &MODEL_PARAMS_DEFAULT;
    const model_fx_params_t *p = &MODEL_FX_PARAMS_DEFAULT;
    const double gc[3] = {318.825, 24.525, 49.05}, lsb22 = 0x1.0p-22;
    double worst = 0.0; /* in units of the bound */
    double worst_abs = 0.0;
    for (int k = 0; k < N_STATES; k++) {
        state_t s;
        random_state(&s, 0.8, 5.0, 0.0);
        int32_t b[3];
        assert_int_equal(model_fx_bias(p, s.q, s.dq, b), MODEL_FX_OK);
        double c[3], g[3];
        model_Cdq(pd, s.qd, s.dqd, c);
        model_G(pd, s.qd, g);
        const double tol[3] = {lsb22 + gc[0] * 0x1.0p-29 + cterm_tol(2.5, s.dqd[1]) + cterm_tol(5.0, s.dqd[2]),
                               lsb22 + gc[1] * 0x1.0p-29 + cterm_tol(2.5, s.dqd[0]),
                               lsb22 + gc[2] * 0x1.0p-29 + cterm_tol(5.0, s.dqd[0])};
        for (int i = 0; i < 3; i++) {
            const double e = fabs(d_of(b[i], 22) - (c[i] + g[i]));
            worst = fmax(worst, e / tol[i]);
            worst_abs = fmax(worst_abs, e);
        }
    }
    printf("C dq + G max err %.3g N m (%.3f LSB of Q9.22), %.2f of its bound\n", worst_abs, worst_abs / lsb22, worst);
    assert_true(worst <= 1.0);
}

/*
 * The forward dynamics, eq (1), over N_STATES random states (angles +-0.8 rad, rates
 * +-5 rad/s, torques +-150 N m), against model_qddot at the same (quantised) inputs.
 * Relative error ||e|| / max(||ddq||, 1 rad/s^2): the floor because the output format
 * Q8.23 alone quantises each component to 6e-8 rad/s^2, i.e. its relative error is
 * unbounded as ||ddq|| -> 0; at 1 rad/s^2 that rounding is 1e-7 of the norm, so the
 * floored ratio measures the model's arithmetic, not the output LSB. Bound 1e-6.
 * A state may saturate only where the double model leaves the formats (|ddq_i| near or
 * over 256 rad/s^2, or |b_i| over 1024 N m); then ESAT and the saturated component has
 * the right sign.
 */
static void test_qddot_relative_error_within_1e6(void **state)
{
    (void)state;
    const model_params_t *pd = &MODEL_PARAMS_DEFAULT;
    const model_fx_params_t *p = &MODEL_FX_PARAMS_DEFAULT;
    double worst_rel = 0.0, worst_abs = 0.0;
    int n_sat = 0, n_cmp = 0;
    for (int k = 0; k < N_STATES; k++) {
        state_t s;
        random_state(&s, 0.8, 5.0, 150.0);
        int32_t ddq[3];
        const model_fx_err_t e = model_fx_qddot(p, s.q, s.dq, s.u, ddq);
        double ref[3];
        model_qddot(pd, s.qd, s.dqd, s.ud, ref);
        const double mx = fmax(fabs(ref[0]), fmax(fabs(ref[1]), fabs(ref[2])));
        if (e == MODEL_FX_ESAT) {
            n_sat++;
            assert_true(mx >= 255.9);
            for (int i = 0; i < 3; i++)
                if (fabs(ref[i]) >= 256.0) assert_int_equal(ddq[i], ref[i] > 0 ? INT32_MAX : INT32_MIN);
            continue;
        }
        assert_int_equal(e, MODEL_FX_OK);
        const double err[3] = {d_of(ddq[0], 23) - ref[0], d_of(ddq[1], 23) - ref[1], d_of(ddq[2], 23) - ref[2]};
        const double rel = norm3(err) / fmax(norm3(ref), 1.0);
        worst_rel = fmax(worst_rel, rel);
        worst_abs = fmax(worst_abs, norm3(err));
        n_cmp++;
    }
    printf("qddot: %d states compared, %d saturated (|ddq_i| >= 256); max ||e||/max(||ddq||,1) = %.3g, "
           "max ||e|| = %.3g rad/s^2 (bound 1e-6)\n",
           n_cmp, n_sat, worst_rel, worst_abs);
    assert_true(n_sat < N_STATES / 100); /* saturation is a corner of this box, not the norm */
    assert_true(worst_rel <= 1e-6);
}

/* model_fx_solve with a Q9.22 b against the double solve of the same D; same floor
 * and bound as the q-ddot test. */
static void test_solve_matches_double_solve(void **state)
{
    (void)state;
    const model_fx_params_t *p = &MODEL_FX_PARAMS_DEFAULT;
    double worst = 0.0;
    for (int k = 0; k < N_STATES / 10; k++) {
        state_t s;
        random_state(&s, 0.8, 0.0, 0.0);
        int32_t b[3];
        double bd[3];
        for (int i = 0; i < 3; i++) {
            b[i] = q_of(rng_sym(60.0), FX_F_Q9_22); /* |x| <= 3 x 1.05 x 60 < 256 */
            bd[i] = d_of(b[i], 22);
        }
        model_fx_inertia_t in;
        assert_int_equal(model_fx_inertia(p, s.q, &in), MODEL_FX_OK);
        int32_t x[3];
        assert_int_equal(model_fx_solve(p, &in, b, x), MODEL_FX_OK);
        double xr[3], bx[3];
        model_solve_D(&MODEL_PARAMS_DEFAULT, s.qd, bd, xr);
        for (int i = 0; i < 3; i++) bx[i] = d_of(x[i], 23) - xr[i];
        worst = fmax(worst, norm3(bx) / fmax(norm3(xr), 1.0));
    }
    printf("solve: max ||e||/max(||x||,1) = %.3g\n", worst);
    assert_true(worst <= 1e-6);
}

/* Extreme inputs: results saturate (with the right sign) and say so; never wrap. */
static void test_extremes_saturate_and_report(void **state)
{
    (void)state;
    const model_fx_params_t *p = &MODEL_FX_PARAMS_DEFAULT;
    const model_params_t *pd = &MODEL_PARAMS_DEFAULT;
    /* rates at the Q5.26 limit: C dq reaches thousands of N m */
    const int32_t q[3] = {q_of(0.5, 29), q_of(-0.6, 29), q_of(-0.3, 29)};
    const int32_t dq[3] = {INT32_MAX, INT32_MIN, INT32_MAX};
    int32_t b[3];
    assert_int_equal(model_fx_bias(p, q, dq, b), MODEL_FX_ESAT);
    double qd[3], dqd[3], c[3], g[3];
    for (int i = 0; i < 3; i++) {
        qd[i] = d_of(q[i], 29);
        dqd[i] = d_of(dq[i], 26);
    }
    model_Cdq(pd, qd, dqd, c);
    model_G(pd, qd, g);
    for (int i = 0; i < 3; i++) {
        const double r = c[i] + g[i];
        if (fabs(r) >= 512.0) assert_int_equal(b[i], r > 0 ? INT32_MAX : INT32_MIN);
    }
    int32_t ddq[3];
    const int32_t u0[2] = {0, 0};
    assert_int_equal(model_fx_qddot(p, q, dq, u0, ddq), MODEL_FX_ESAT);
    /* torque at the Q9.22 limit with b still representable: ddq2 = b2 / D22 ~ 400 */
    const int32_t dq0[3] = {0, 0, 0};
    const int32_t ubig[2] = {0, INT32_MIN};
    assert_int_equal(model_fx_qddot(p, q, dq0, ubig, ddq), MODEL_FX_ESAT);
    double ref[3];
    const double u2[2] = {0.0, d_of(INT32_MIN, 22)};
    model_qddot(pd, qd, (const double[3]){0, 0, 0}, u2, ref);
    for (int i = 0; i < 3; i++)
        if (fabs(ref[i]) >= 256.0) assert_int_equal(ddq[i], ref[i] > 0 ? INT32_MAX : INT32_MIN);
    /* angles at the Q2.29 limits (+-4 rad) are fine: the differences are formed exactly */
    const int32_t qx[3] = {INT32_MAX, INT32_MIN, INT32_MIN};
    model_fx_inertia_t in;
    assert_int_equal(model_fx_inertia(p, qx, &in), MODEL_FX_OK);
    double D[3][3];
    const double qxd[3] = {d_of(INT32_MAX, 29), d_of(INT32_MIN, 29), d_of(INT32_MIN, 29)};
    model_D(pd, qxd, D);
    assert_true(fabs(d_of(in.d12, 25) - D[0][1]) <= 0x1.0p-25);
    /* a corrupted parameter set with det <= 0 is singular, not garbage */
    model_fx_params_t bad = *p;
    bad.p0 = 0;
    assert_int_equal(model_fx_qddot(&bad, q, dq0, u0, ddq), MODEL_FX_ESINGULAR);
    assert_int_equal(model_fx_qddot(p, NULL, dq0, u0, ddq), MODEL_FX_ENULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_table_matches_host_conversion),
        cmocka_unit_test(test_conversion_rejects_unrepresentable_params),
        cmocka_unit_test(test_inertia_matches_double_model),
        cmocka_unit_test(test_bias_matches_double_model),
        cmocka_unit_test(test_qddot_relative_error_within_1e6),
        cmocka_unit_test(test_solve_matches_double_solve),
        cmocka_unit_test(test_extremes_saturate_and_report),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
