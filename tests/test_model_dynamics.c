/* test_model_dynamics.c - D, C, G, B u and eq (1) against a first-principles point-mass reference and conservation laws */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "model/model.h"
#include "tests/testutil.h"

/* ---- deterministic random states ------------------------------------------------- */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static double urand(double lo, double hi) { return test_urand_xorshift(&rng_state, lo, hi); }
static void random_state(double q[3], double dq[3])
{
    for (int i = 0; i < 3; i++) {
        q[i] = urand(-M_PI, M_PI);
        dq[i] = urand(-4.0, 4.0);
    }
}

/* ---- independent reference: the point masses straight from the geometry ------------
 * (docs/model.md): stance leg m at (r/2)(s1, c1), hip MH at r(s1, c1), torso MT at
 * hip + l(s3, c3), swing leg m at hip - (r/2)(s2, c2). Written here without model.h's
 * functions; Jacobians by central differences. */
#define NMASS 4
static void ref_positions(const model_params_t *p, const double q[3], double pos[NMASS][2], double mass[NMASS])
{
    const double hx = p->r_m * sin(q[0]), hz = p->r_m * cos(q[0]);
    pos[0][0] = 0.5 * hx;
    pos[0][1] = 0.5 * hz;
    pos[1][0] = hx;
    pos[1][1] = hz;
    pos[2][0] = hx + p->l_m * sin(q[2]);
    pos[2][1] = hz + p->l_m * cos(q[2]);
    pos[3][0] = hx - 0.5 * p->r_m * sin(q[1]);
    pos[3][1] = hz - 0.5 * p->r_m * cos(q[1]);
    mass[0] = p->m_kg;
    mass[1] = p->mh_kg;
    mass[2] = p->mt_kg;
    mass[3] = p->m_kg;
}

/* J[i][k][j] = d pos_i,k / d q_j by central differences, step h. */
static void ref_jacobians(const model_params_t *p, const double q[3], double J[NMASS][2][3])
{
    const double h = 1e-6;
    for (int j = 0; j < 3; j++) {
        double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
        qp[j] += h;
        qm[j] -= h;
        double pp[NMASS][2], pm[NMASS][2], mass[NMASS];
        ref_positions(p, qp, pp, mass);
        ref_positions(p, qm, pm, mass);
        for (int i = 0; i < NMASS; i++) {
            for (int k = 0; k < 2; k++) J[i][k][j] = (pp[i][k] - pm[i][k]) / (2.0 * h);
        }
    }
}

static void ref_D(const model_params_t *p, const double q[3], double D[3][3])
{
    double J[NMASS][2][3], pos[NMASS][2], mass[NMASS];
    ref_jacobians(p, q, J);
    ref_positions(p, q, pos, mass);
    for (int a = 0; a < 3; a++) {
        for (int b = 0; b < 3; b++) {
            double s = 0.0;
            for (int i = 0; i < NMASS; i++) {
                for (int k = 0; k < 2; k++) s += mass[i] * J[i][k][a] * J[i][k][b];
            }
            D[a][b] = s;
        }
    }
}

static double ref_V(const model_params_t *p, const double q[3])
{
    double pos[NMASS][2], mass[NMASS], v = 0.0;
    ref_positions(p, q, pos, mass);
    for (int i = 0; i < NMASS; i++) v += mass[i] * p->g_m_s2 * pos[i][1];
    return v;
}

static const model_params_t *params_set(int k)
{
    static model_params_t odd = {.r_m = 0.8, .l_m = 0.3, .m_kg = 2.0, .mh_kg = 7.0, .mt_kg = 12.0, .g_m_s2 = 9.8};
    return k == 0 ? &MODEL_PARAMS_DEFAULT : &odd;
}

/* D (eq 3) equals sum_i m_i J_i' J_i. Tolerance 1e-7 kg m^2: central differences with
 * h = 1e-6 have truncation error ~h^2 = 1e-12 and rounding ~eps/h = 2e-10 per Jacobian
 * entry (entries <= 1.5 m), times masses <= 15 kg. */
static void test_D_matches_point_mass_reference(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 200; n++) {
            double q[3], dq[3], D[3][3], Dr[3][3];
            random_state(q, dq);
            model_D(p, q, D);
            ref_D(p, q, Dr);
            for (int a = 0; a < 3; a++) {
                for (int b = 0; b < 3; b++) assert_near(D[a][b], Dr[a][b], 1e-7);
            }
            assert_true(D[1][2] == 0.0 && D[2][1] == 0.0);
        }
    }
}

/* V from the heights of the masses, and G (eq 5) = dV/dq by central differences.
 * V: same sums in a different order, 1e-11 J on |V| <= 400 J. G: h = 1e-5, truncation
 * ~h^2 |V'''| ~ 4e-8, rounding ~eps |V| / h ~ 1e-8: tolerance 1e-6 N m. */
static void test_V_and_G_match_point_mass_reference(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 200; n++) {
            double q[3], dq[3], G[3];
            random_state(q, dq);
            assert_near(model_potential_j(p, q), ref_V(p, q), 1e-11);
            model_G(p, q, G);
            for (int j = 0; j < 3; j++) {
                const double h = 1e-5;
                double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]};
                qp[j] += h;
                qm[j] -= h;
                assert_near(G[j], (ref_V(p, qp) - ref_V(p, qm)) / (2.0 * h), 1e-6);
            }
        }
    }
}

/* T = 1/2 sum m |v|^2 with v = J dq from the reference; 1e-6 J (Jacobian error 2e-10
 * times |dq| <= 4 and masses, squared terms ~ 1e3 J at most). */
static void test_kinetic_energy_matches_point_masses(void **state)
{
    (void)state;
    const model_params_t *p = params_set(0);
    for (int n = 0; n < 200; n++) {
        double q[3], dq[3], J[NMASS][2][3], pos[NMASS][2], mass[NMASS];
        random_state(q, dq);
        ref_jacobians(p, q, J);
        ref_positions(p, q, pos, mass);
        double t = 0.0;
        for (int i = 0; i < NMASS; i++) {
            for (int k = 0; k < 2; k++) {
                const double v = J[i][k][0] * dq[0] + J[i][k][1] * dq[1] + J[i][k][2] * dq[2];
                t += 0.5 * mass[i] * v * v;
            }
        }
        assert_near(model_kinetic_j(p, q, dq), t, 1e-6);
        assert_near(model_energy_j(p, q, dq), t + ref_V(p, q), 1e-6);
    }
}

/* C of eq (4) is the Christoffel form of D: C_kj = sum_i 1/2 (dD_kj/dq_i + dD_ki/dq_j -
 * dD_ij/dq_k) dq_i, with dD by central differences of model_D (checked above against the
 * reference). h = 1e-5: error ~1e-9 per derivative times |dq| <= 4: tolerance 1e-7.
 * And C dq (the cheap form) equals the matrix C times dq to rounding (1e-12). */
static void test_C_is_christoffel_form_of_D(void **state)
{
    (void)state;
    const double h = 1e-5;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 200; n++) {
            double q[3], dq[3], C[3][3], cdq[3], dD[3][3][3];
            random_state(q, dq);
            for (int i = 0; i < 3; i++) {
                double qp[3] = {q[0], q[1], q[2]}, qm[3] = {q[0], q[1], q[2]}, Dp[3][3], Dm[3][3];
                qp[i] += h;
                qm[i] -= h;
                model_D(p, qp, Dp);
                model_D(p, qm, Dm);
                for (int a = 0; a < 3; a++) {
                    for (int b = 0; b < 3; b++) dD[i][a][b] = (Dp[a][b] - Dm[a][b]) / (2.0 * h);
                }
            }
            model_C(p, q, dq, C);
            model_Cdq(p, q, dq, cdq);
            for (int a = 0; a < 3; a++) {
                double row = 0.0;
                for (int j = 0; j < 3; j++) {
                    double c = 0.0;
                    for (int i = 0; i < 3; i++) c += 0.5 * (dD[i][a][j] + dD[j][a][i] - dD[a][i][j]) * dq[i];
                    assert_near(C[a][j], c, 1e-7);
                    row += C[a][j] * dq[j];
                }
                assert_near(cdq[a], row, 1e-12 * (1.0 + fabs(row)));
            }
        }
    }
}

/* D symmetric positive definite on a 25^3 grid of q over [-pi, pi]^3 (leading minors
 * > 0), and det D within docs/model.md's range [50.8, 97.7] for the defaults
 * (analytically 97.65625 - 15.625 c12^2 - 31.25 c13^2 in [50.78, 97.66]). */
static void test_D_symmetric_positive_definite_on_grid(void **state)
{
    (void)state;
    const model_params_t *p = params_set(0);
    double det_min = 1e300, det_max = -1e300;
    for (int a = 0; a < 25; a++) {
        for (int b = 0; b < 25; b++) {
            for (int c = 0; c < 25; c++) {
                const double q[3] = {-M_PI + a * (2 * M_PI / 24), -M_PI + b * (2 * M_PI / 24), -M_PI + c * (2 * M_PI / 24)};
                double D[3][3];
                model_D(p, q, D);
                for (int i = 0; i < 3; i++) {
                    for (int j = 0; j < 3; j++) assert_true(D[i][j] == D[j][i]);
                }
                const double m1 = D[0][0], m2 = D[0][0] * D[1][1] - D[0][1] * D[1][0];
                const double det = D[0][0] * (D[1][1] * D[2][2] - D[1][2] * D[2][1]) -
                                   D[0][1] * (D[1][0] * D[2][2] - D[1][2] * D[2][0]) +
                                   D[0][2] * (D[1][0] * D[2][1] - D[1][1] * D[2][0]);
                assert_true(m1 > 0.0 && m2 > 0.0 && det > 0.0);
                det_min = fmin(det_min, det);
                det_max = fmax(det_max, det);
            }
        }
    }
    printf("det D over the grid: [%.4f, %.4f]\n", det_min, det_max);
    assert_true(det_min >= 50.78 - 1e-9 && det_max <= 97.66 + 1e-9);
    assert_true(det_min < 50.8 + 0.1 && det_max > 97.7 - 0.1); /* the grid reaches both ends */
}

/* Ddot - 2C is skew-symmetric (passivity). Ddot by central differences along the
 * trajectory direction dq: error ~h^2 |D'''| |dq|^3 ~ 1e-8 with h = 1e-5; tolerance 1e-7. */
static void test_Ddot_minus_2C_is_skew(void **state)
{
    (void)state;
    const double h = 1e-5;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 200; n++) {
            double q[3], dq[3], Dp[3][3], Dm[3][3], C[3][3], N[3][3];
            random_state(q, dq);
            const double qp[3] = {q[0] + h * dq[0], q[1] + h * dq[1], q[2] + h * dq[2]};
            const double qm[3] = {q[0] - h * dq[0], q[1] - h * dq[1], q[2] - h * dq[2]};
            model_D(p, qp, Dp);
            model_D(p, qm, Dm);
            model_C(p, q, dq, C);
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) N[i][j] = (Dp[i][j] - Dm[i][j]) / (2.0 * h) - 2.0 * C[i][j];
            }
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) assert_near(N[i][j] + N[j][i], 0.0, 1e-7);
            }
        }
    }
}

/* model_solve_D and model_qddot: residuals of D x = b and of eq (1) itself,
 * D ddq + C dq + G = B u, with the matrix C; relative 1e-12 (cond D <= 38). */
static void test_qddot_satisfies_eq1(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        const model_params_t *p = params_set(k);
        for (int n = 0; n < 500; n++) {
            double q[3], dq[3], D[3][3], C[3][3], G[3], bu[3], ddq[3];
            random_state(q, dq);
            const double u[2] = {urand(-80, 80), urand(-80, 80)};
            model_qddot(p, q, dq, u, ddq);
            model_D(p, q, D);
            model_C(p, q, dq, C);
            model_G(p, q, G);
            model_Bu(u, bu);
            assert_true(bu[0] == -u[0] && bu[1] == -u[1] && bu[2] == u[0] + u[1]);
            for (int i = 0; i < 3; i++) {
                double lhs = G[i], scale = fabs(G[i]) + fabs(bu[i]);
                for (int j = 0; j < 3; j++) {
                    lhs += D[i][j] * ddq[j] + C[i][j] * dq[j];
                    scale += fabs(D[i][j] * ddq[j]) + fabs(C[i][j] * dq[j]);
                }
                assert_near(lhs, bu[i], 1e-12 * (1.0 + scale));
            }
        }
    }
}

/* ---- RK4 in the test, with the work of the motors as a 7th state ----------------- */
typedef double (*torque_fn)(double t, int i);
static double no_torque(double t, int i)
{
    (void)t;
    (void)i;
    return 0.0;
}
static double forced_torque(double t, int i)
{
    return i == 0 ? 20.0 * sin(3.0 * t) - 5.0 : 15.0 * cos(2.0 * t + 0.3);
}
static void deriv(const model_params_t *p, double t, const double x[7], torque_fn u_of, double dx[7])
{
    const double u[2] = {u_of(t, 0), u_of(t, 1)};
    double bu[3], ddq[3];
    model_qddot(p, x, x + 3, u, ddq);
    model_Bu(u, bu);
    for (int i = 0; i < 3; i++) {
        dx[i] = x[3 + i];
        dx[3 + i] = ddq[i];
    }
    dx[6] = x[3] * bu[0] + x[4] * bu[1] + x[5] * bu[2]; /* power dq' B u */
}
static void rk4_step(const model_params_t *p, double t, double dt, double x[7], torque_fn u_of)
{
    double k1[7], k2[7], k3[7], k4[7], y[7];
    deriv(p, t, x, u_of, k1);
    for (int i = 0; i < 7; i++) y[i] = x[i] + 0.5 * dt * k1[i];
    deriv(p, t + 0.5 * dt, y, u_of, k2);
    for (int i = 0; i < 7; i++) y[i] = x[i] + 0.5 * dt * k2[i];
    deriv(p, t + 0.5 * dt, y, u_of, k3);
    for (int i = 0; i < 7; i++) y[i] = x[i] + dt * k3[i];
    deriv(p, t + dt, y, u_of, k4);
    for (int i = 0; i < 7; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

static const double start_states[3][6] = {
    {0.3927, -0.3927, 0.4965, 1.55, -2.03, -0.43}, /* near the book gait's impact */
    {0.1, 0.2, -0.3, 0.0, 0.0, 0.0},               /* from rest: falls freely */
    {-0.5, 1.0, 2.0, 2.0, -3.0, 1.0},
};

/* With u = 0 the total energy is conserved: RK4, dt = 1e-4, 2 s. RK4's global error is
 * O(dt^4) ~ 1e-16 times the solution's derivatives; relative drift <= 1e-10. */
static void test_energy_conserved_without_torque(void **state)
{
    (void)state;
    const model_params_t *p = params_set(0);
    for (int s = 0; s < 3; s++) {
        double x[7] = {0};
        for (int i = 0; i < 6; i++) x[i] = start_states[s][i];
        const double e0 = model_energy_j(p, x, x + 3);
        double worst = 0.0;
        for (int n = 0; n < 20000; n++) {
            rk4_step(p, n * 1e-4, 1e-4, x, no_torque);
            worst = fmax(worst, fabs(model_energy_j(p, x, x + 3) - e0) / fabs(e0));
        }
        printf("state %d: E0 = %.6f J, max relative drift %.3e over 2 s\n", s, e0, worst);
        assert_true(worst <= 1e-10);
    }
}

/* Power balance with torque: E(t) - E(0) = integral of dq' B u dt (integrated alongside).
 * Both sides come from the same RK4 trajectory, so they differ by the integration error
 * only; the motors inject ~1e2 J over 2 s; tolerance 1e-8 J (RK4 at dt = 1e-4). */
static void test_power_balance_with_torque(void **state)
{
    (void)state;
    const model_params_t *p = params_set(0);
    for (int s = 0; s < 3; s++) {
        double x[7] = {0};
        for (int i = 0; i < 6; i++) x[i] = start_states[s][i];
        const double e0 = model_energy_j(p, x, x + 3);
        double worst = 0.0, max_work = 0.0;
        for (int n = 0; n < 20000; n++) {
            rk4_step(p, n * 1e-4, 1e-4, x, forced_torque);
            worst = fmax(worst, fabs(model_energy_j(p, x, x + 3) - e0 - x[6]));
            max_work = fmax(max_work, fabs(x[6]));
        }
        printf("state %d: max |motor work| %.3f J, max |dE - W| %.3e J\n", s, max_work, worst);
        assert_true(max_work > 1.0); /* the torque really did work */
        assert_true(worst <= 1e-8);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_D_matches_point_mass_reference),
        cmocka_unit_test(test_V_and_G_match_point_mass_reference),
        cmocka_unit_test(test_kinetic_energy_matches_point_masses),
        cmocka_unit_test(test_C_is_christoffel_form_of_D),
        cmocka_unit_test(test_D_symmetric_positive_definite_on_grid),
        cmocka_unit_test(test_Ddot_minus_2C_is_skew),
        cmocka_unit_test(test_qddot_satisfies_eq1),
        cmocka_unit_test(test_energy_conserved_without_torque),
        cmocka_unit_test(test_power_balance_with_torque),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
