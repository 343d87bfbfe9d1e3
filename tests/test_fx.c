/* test_fx.c - fixed-point core against exact 128-bit integer and long double references: edges, rounding, trig error */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "model/fx.h"
#include "model/fx_mulh.h"
#include "tests/testutil.h"

/* The references use the host's 128-bit integers (GCC and Clang on x86-64). */
__extension__ typedef __int128 i128;

/* splitmix64: small, fixed-seed PRNG so every run tests the same values. */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;
static uint64_t rng_next(void) { return test_splitmix64(&rng_state); }
/* A random int32 that hits the edges often: 1/8 of draws are INT32_MIN/MAX/0/+-1. */
static int32_t rng_i32(void)
{
    const uint64_t r = rng_next();
    switch (r & 15u) {
    case 0: return INT32_MIN;
    case 1: return INT32_MAX;
    case 2: return (int32_t)((r >> 8) & 3u) - 1;
    default: break;
    }
    const unsigned width = (unsigned)((r >> 4) % 32u); /* spread magnitudes too */
    const int64_t v = (int64_t)(uint32_t)(r >> 32) - INT64_C(2147483648);
    return (int32_t)(width == 31u ? v : v / (INT64_C(1) << (31u - width)));
}

static int32_t sat_ref(i128 x)
{
    if (x > INT32_MAX) return INT32_MAX;
    if (x < INT32_MIN) return INT32_MIN;
    return (int32_t)x;
}
/* round(x / 2^s), ties away from zero, computed on magnitudes (independent of fx.c) */
static i128 round_ref(i128 x, unsigned s)
{
    if (s == 0) return x;
    const i128 m = x < 0 ? -x : x;
    const i128 r = (m + ((i128)1 << (s - 1))) >> s;
    return x < 0 ? -r : r;
}
/* round(n / d), ties away from zero, exact */
static i128 div_ref(i128 n, i128 d)
{
    const int neg = (n < 0) != (d < 0);
    const i128 mn = n < 0 ? -n : n;
    const i128 md = d < 0 ? -d : d;
    const i128 q = (2 * mn + md) / (2 * md);
    return neg ? -q : q;
}

static void test_add_sub_neg_abs_saturate_never_wrap(void **state)
{
    (void)state;
    assert_int_equal(fx_add(INT32_MAX, 1), INT32_MAX);
    assert_int_equal(fx_add(INT32_MIN, -1), INT32_MIN);
    assert_int_equal(fx_add(INT32_MAX, INT32_MAX), INT32_MAX);
    assert_int_equal(fx_add(INT32_MIN, INT32_MIN), INT32_MIN);
    assert_int_equal(fx_add(INT32_MAX, INT32_MIN), -1);
    assert_int_equal(fx_sub(INT32_MIN, 1), INT32_MIN);
    assert_int_equal(fx_sub(INT32_MAX, -1), INT32_MAX);
    assert_int_equal(fx_sub(0, INT32_MIN), INT32_MAX);
    assert_int_equal(fx_neg(INT32_MIN), INT32_MAX);
    assert_int_equal(fx_neg(INT32_MAX), -INT32_MAX);
    assert_int_equal(fx_abs(INT32_MIN), INT32_MAX);
    assert_int_equal(fx_abs(-5), 5);
    assert_int_equal(fx_sat32(INT64_MAX), INT32_MAX);
    assert_int_equal(fx_sat32(INT64_MIN), INT32_MIN);
    assert_int_equal(fx_sat32((int64_t)INT32_MIN), INT32_MIN);
    for (int i = 0; i < 20000; i++) {
        const int32_t a = rng_i32(), b = rng_i32();
        assert_int_equal(fx_add(a, b), sat_ref((i128)a + b));
        assert_int_equal(fx_sub(a, b), sat_ref((i128)a - b));
        assert_int_equal(fx_neg(a), sat_ref(-(i128)a));
        assert_int_equal(fx_abs(a), sat_ref(a < 0 ? -(i128)a : (i128)a));
    }
}

static void test_mul_rounds_ties_away_and_saturates(void **state)
{
    (void)state;
    /* ties: 3/2 -> 2, -3/2 -> -2, 1/2 -> 1, -1/2 -> -1, 5/4 -> 1 */
    assert_int_equal(fx_mul(3, 1, 1), 2);
    assert_int_equal(fx_mul(-3, 1, 1), -2);
    assert_int_equal(fx_mul(1, 1, 1), 1);
    assert_int_equal(fx_mul(-1, 1, 1), -1);
    assert_int_equal(fx_mul(5, 1, 2), 1);
    assert_int_equal(fx_mul(-5, 1, 2), -1);
    /* Q1.30 0.5 * 0.5 = 0.25 */
    assert_int_equal(fx_mul(1 << 29, 1 << 29, 30), 1 << 28);
    /* the extreme product 2^62 */
    assert_int_equal(fx_mul(INT32_MIN, INT32_MIN, 0), INT32_MAX);
    assert_int_equal(fx_mul(INT32_MIN, INT32_MIN, 31), INT32_MAX); /* 2^31 */
    assert_int_equal(fx_mul(INT32_MIN, INT32_MIN, 32), 1 << 30);
    assert_int_equal(fx_mul(INT32_MIN, INT32_MIN, 62), 1);
    assert_int_equal(fx_mul(INT32_MIN, INT32_MAX, 31), INT32_MIN + 1); /* -(2^31 - 1) */
    assert_int_equal(fx_mul(INT32_MIN, 1 << 30, 30), INT32_MIN);
    for (int i = 0; i < 200000; i++) {
        const int32_t a = rng_i32(), b = rng_i32();
        const unsigned s = (unsigned)(rng_next() % 63u);
        assert_int_equal(fx_mul(a, b, s), sat_ref(round_ref((i128)a * b, s)));
    }
}

static void test_dot_is_exact_beyond_64_bits(void **state)
{
    (void)state;
    int32_t a[8], b[8];
    for (int i = 0; i < 8; i++) a[i] = b[i] = INT32_MIN; /* sum = 8 * 2^62 = 2^65 */
    assert_int_equal(fx_dot(a, b, 8, 62), 8);
    assert_int_equal(fx_dot(a, b, 8, 34), INT32_MAX);
    assert_int_equal(fx_dot(a, b, 8, 35), 1 << 30);
    b[1] = INT32_MAX; /* cancellation: 2^62 - 2^31 (2^31 - 1) ... exact */
    a[2] = INT32_MAX;
    for (unsigned s = 0; s <= 62; s++) {
        i128 ref = 0;
        for (int i = 0; i < 8; i++) ref += (i128)a[i] * b[i];
        assert_int_equal(fx_dot(a, b, 8, s), sat_ref(round_ref(ref, s)));
    }
    assert_int_equal(fx_dot(NULL, b, 3, 0), 0);
    assert_int_equal(fx_dot(a, b, 0, 0), 0);
    for (int k = 0; k < 100000; k++) {
        const unsigned n = 1u + (unsigned)(rng_next() % 8u);
        const unsigned s = (unsigned)(rng_next() % 63u);
        const int big = (rng_next() & 1u) != 0u; /* half the cases with huge sums */
        i128 ref = 0;
        for (unsigned i = 0; i < n; i++) {
            /* big: |a|, |b| within 1000 of 2^31, b's sign random so sums can cancel */
            const int64_t bb = ((int64_t)INT32_MIN + (int64_t)(rng_next() % 1000u)) * ((rng_next() & 3u) ? 1 : -1);
            a[i] = big ? (int32_t)(INT32_MIN + (int32_t)(rng_next() % 1000u)) : rng_i32();
            b[i] = big ? fx_sat32(bb) : rng_i32();
            ref += (i128)a[i] * b[i];
        }
        assert_int_equal(fx_dot(a, b, n, s), sat_ref(round_ref(ref, s)));
    }
}

static void test_convert_rounds_down_and_saturates_up(void **state)
{
    (void)state;
    assert_int_equal(fx_convert(3, 1, 0), 2);   /* 1.5 -> 2 */
    assert_int_equal(fx_convert(-3, 1, 0), -2); /* -1.5 -> -2 */
    assert_int_equal(fx_convert(INT32_MAX, 30, 29), 1 << 30);
    assert_int_equal(fx_convert(1 << 28, 28, 30), 1 << 30);
    assert_int_equal(fx_convert(1 << 29, 28, 30), INT32_MAX);
    assert_int_equal(fx_convert(INT32_MIN, 0, 1), INT32_MIN);
    assert_int_equal(fx_convert(-1, 0, 31), INT32_MIN);
    assert_int_equal(fx_convert(1, 0, 40), INT32_MAX);
    assert_int_equal(fx_convert(0, 0, 40), 0);
    assert_int_equal(fx_convert(INT32_MIN, 62, 0), 0);
    for (int i = 0; i < 50000; i++) {
        const int32_t x = rng_i32();
        const unsigned f = (unsigned)(rng_next() % 32u), t = (unsigned)(rng_next() % 32u);
        const i128 ref = t >= f ? (i128)x * ((i128)1 << (t - f)) : round_ref(x, f - t);
        assert_int_equal(fx_convert(x, f, t), sat_ref(ref));
    }
}

static void test_div_matches_exact_quotient_and_reports_errors(void **state)
{
    (void)state;
    int err = FX_OK;
    assert_int_equal(fx_div(7, 2, 0, &err), 4);   /* 3.5 -> 4 */
    assert_int_equal(fx_div(-7, 2, 0, &err), -4); /* -3.5 -> -4 */
    assert_int_equal(fx_div(7, -2, 0, &err), -4);
    assert_int_equal(fx_div(1, 3, 30, &err), 357913941); /* 2^30/3 = 357913941.33 */
    assert_int_equal(err, FX_OK);
    assert_int_equal(fx_div(5, 0, 10, &err), INT32_MAX);
    assert_int_equal(err, FX_EDIV0);
    err = FX_OK;
    assert_int_equal(fx_div(-5, 0, 10, &err), INT32_MIN);
    assert_int_equal(err, FX_EDIV0);
    err = FX_OK;
    assert_int_equal(fx_div(0, 0, 10, &err), 0);
    assert_int_equal(err, FX_EDIV0);
    assert_int_equal(fx_div(0, 0, 10, NULL), 0); /* NULL err is allowed */
    err = FX_OK;
    assert_int_equal(fx_div(INT32_MIN, -1, 0, &err), INT32_MAX);
    assert_int_equal(err, FX_EOVERFLOW);
    err = FX_OK;
    assert_int_equal(fx_div(INT32_MIN, 1, 0, &err), INT32_MIN); /* fits exactly */
    assert_int_equal(err, FX_OK);
    assert_int_equal(fx_div(1 << 20, 1, 31, &err), INT32_MAX);
    assert_int_equal(err, FX_EOVERFLOW);
    err = FX_OK;
    assert_int_equal(fx_div(1, 1, 32, &err), 0);
    assert_int_equal(err, FX_EARG);
    for (int i = 0; i < 100000; i++) {
        const int32_t n = rng_i32(), d = rng_i32();
        const unsigned s = (unsigned)(rng_next() % 32u);
        err = FX_OK;
        const int32_t got = fx_div(n, d, s, &err);
        if (d == 0) {
            assert_int_equal(err, FX_EDIV0);
            continue;
        }
        const i128 q = div_ref((i128)n * ((i128)1 << s), d);
        assert_int_equal(got, sat_ref(q));
        assert_int_equal(err, (q > INT32_MAX || q < INT32_MIN) ? FX_EOVERFLOW : FX_OK);
    }
}

static void test_recip_matches_exact_and_reports_errors(void **state)
{
    (void)state;
    int err = FX_OK;
    assert_int_equal(fx_recip(1 << 25, 25, 30, &err), 1 << 30); /* 1/1 */
    assert_int_equal(fx_recip(-(1 << 26), 25, 30, &err), -(1 << 29)); /* 1/-2 */
    assert_int_equal(err, FX_OK);
    assert_int_equal(fx_recip(0, 25, 30, &err), INT32_MAX);
    assert_int_equal(err, FX_EDIV0);
    err = FX_OK;
    assert_int_equal(fx_recip(1, 25, 30, &err), INT32_MAX); /* 2^55 */
    assert_int_equal(err, FX_EOVERFLOW);
    err = FX_OK;
    assert_int_equal(fx_recip(-1, 0, 31, &err), INT32_MIN); /* -2^31 fits */
    assert_int_equal(err, FX_OK);
    assert_int_equal(fx_recip(5, 40, 30, &err), 0);
    assert_int_equal(err, FX_EARG);
    for (int i = 0; i < 50000; i++) {
        const int32_t d = rng_i32();
        const unsigned fd = (unsigned)(rng_next() % 32u), fr = (unsigned)(rng_next() % 32u);
        err = FX_OK;
        const int32_t got = fx_recip(d, fd, fr, &err);
        if (d == 0) continue;
        const i128 q = div_ref((i128)1 << (fd + fr), d);
        assert_int_equal(got, sat_ref(q));
        assert_int_equal(err, (q > INT32_MAX || q < INT32_MIN) ? FX_EOVERFLOW : FX_OK);
    }
}

static void test_wrap_pi_lands_in_range_and_preserves_angle(void **state)
{
    (void)state;
    const long double two_pi = 6.283185307179586476925286766559L;
    for (int i = 0; i < 200000; i++) {
        const int32_t x = i < 8 ? (int32_t[]){INT32_MIN, INT32_MAX, 0, -1, FX_PI_Q3_28, -FX_PI_Q3_28,
                                              FX_PI_Q3_28 - 1, -FX_PI_Q3_28 + 1}[i]
                                : (int32_t)(uint32_t)rng_next();
        const int32_t w = fx_wrap_pi_q3_28(x);
        assert_true(w >= -FX_PI_Q2_29 && w < FX_PI_Q2_29);
        /* w = x + 2 pi k exactly but for the rounding of 2 pi (0.13 LSB of Q2.29) */
        const long double xl = (long double)x / 268435456.0L, wl = (long double)w / 536870912.0L;
        const long double k = roundl((wl - xl) / two_pi);
        assert_true(fabsl(k) <= 1.0L);
        assert_true(fabsl(wl - xl - k * two_pi) * 536870912.0L <= 0.5L);
    }
}

/* max |error| in LSB of Q1.30 of fx_sincos at x, folded into *worst */
static void trig_check(int32_t x, long double *worst_s, long double *worst_c)
{
    int32_t s = 0, c = 0;
    fx_sincos(x, &s, &c);
    const long double xl = (long double)x / 268435456.0L;
    const long double es = fabsl((long double)s - sinl(xl) * 1073741824.0L);
    const long double ec = fabsl((long double)c - cosl(xl) * 1073741824.0L);
    if (es > *worst_s) *worst_s = es;
    if (ec > *worst_c) *worst_c = ec;
    assert_true(s >= -(1 << 30) && s <= (1 << 30) && c >= -(1 << 30) && c <= (1 << 30));
    assert_int_equal(fx_sin(x), s);
    assert_int_equal(fx_cos(x), c);
}

static void test_sincos_error_within_stated_bound(void **state)
{
    (void)state;
    long double ws = 0.0L, wc = 0.0L;
    /* 500,000 uniform over every representable Q3.28 angle (-8 .. 8 rad) */
    for (int i = 0; i < 500000; i++) trig_check((int32_t)(uint32_t)rng_next(), &ws, &wc);
    /* 500,000 dense: +-5000 LSB around each multiple of pi/4 in range (0, +-pi/4 ..
     * +-5 pi/2 incl. +-pi/2, +-pi; odd multiples are the octant switch points) */
    const long double quarter_pi = 0.78539816339744830961566084581988L;
    int count = 0;
    for (int m = -10; m <= 10; m++) {
        const long double centre = roundl((long double)m * quarter_pi * 268435456.0L);
        for (int d = -11905; d <= 11905 && count < 500000; d++, count++) {
            const long double v = centre + (long double)d;
            if (v < (long double)INT32_MIN || v > (long double)INT32_MAX) continue;
            trig_check((int32_t)v, &ws, &wc);
        }
    }
    trig_check(INT32_MIN, &ws, &wc);
    trig_check(INT32_MAX, &ws, &wc);
    printf("fx_sincos over %d angles: max |err| sin %.3Lf LSB, cos %.3Lf LSB of Q1.30 (bound %d)\n",
           500000 + count + 2, ws, wc, FX_TRIG_MAX_ERR_LSB);
    assert_true(ws <= (long double)FX_TRIG_MAX_ERR_LSB);
    assert_true(wc <= (long double)FX_TRIG_MAX_ERR_LSB);
}

/* Q2.29 entry points: same bound; the difference a - b must be formed exactly even
 * when it exceeds the Q2.29 range (|a - b| up to 8 rad). */
static void test_sincos_q2_29_and_difference_within_bound(void **state)
{
    (void)state;
    long double worst = 0.0L;
    for (int i = 0; i < 200000; i++) {
        const int32_t a = (int32_t)(uint32_t)rng_next();
        const int32_t b = (i & 1) ? (int32_t)(uint32_t)rng_next() : a - (int32_t)(rng_next() % 20001u) + 10000;
        int32_t s = 0, c = 0, sd = 0, cd = 0;
        fx_sincos_q2_29(a, &s, &c);
        fx_sincos_diff_q2_29(a, b, &sd, &cd);
        const long double al = (long double)a / 536870912.0L, dl = ((long double)a - (long double)b) / 536870912.0L;
        const long double e[4] = {fabsl((long double)s - sinl(al) * 1073741824.0L),
                                  fabsl((long double)c - cosl(al) * 1073741824.0L),
                                  fabsl((long double)sd - sinl(dl) * 1073741824.0L),
                                  fabsl((long double)cd - cosl(dl) * 1073741824.0L)};
        for (int j = 0; j < 4; j++)
            if (e[j] > worst) worst = e[j];
    }
    printf("fx_sincos_q2_29 / _diff over 200000 angles: max |err| %.3Lf LSB of Q1.30\n", worst);
    assert_true(worst <= (long double)FX_TRIG_MAX_ERR_LSB);
}

/* Q2.29 entry points where the method is tightest: dense around every multiple of pi/4
 * (the quadrant edges and the outputs' +-1, which must not pass 2^30) and around the
 * half-steps (k + 1/2) pi/256 at both ends of Q2.29, where j = round(a 652 / 2^32) strays
 * farthest from x/h (|d| up to 0.55 pi/256); fx_sincos3_q2_29 gives the same values. */
static void test_sincos_q2_29_dense_within_bound_and_three_agree(void **state)
{
    (void)state;
    const long double quarter_pi = 0.78539816339744830961566084581988L, step = quarter_pi / 64.0L;
    long double worst = 0.0L;
    long double centres[16 + 8];
    int n = 0;
    for (int m = -5; m <= 5; m++) centres[n++] = (long double)m * quarter_pi;
    for (int k = 0; k < 4; k++) { /* half-steps near +-4 rad */
        centres[n++] = ((long double)(325 - k) + 0.5L) * step;
        centres[n++] = -((long double)(325 - k) + 0.5L) * step;
    }
    for (int c = 0; c < n; c++) {
        const long double centre = roundl(centres[c] * 536870912.0L);
        for (int d = -6000; d <= 6000; d += 3) {
            const long double v = centre + (long double)d;
            if (v < (long double)INT32_MIN || v > (long double)INT32_MAX) continue;
            const int32_t a[3] = {(int32_t)v, (int32_t)v + 1, (int32_t)v + 2};
            int32_t s3[3], c3[3];
            fx_sincos3_q2_29(a, s3, c3);
            for (int i = 0; i < 3; i++) {
                int32_t s = 0, co = 0;
                fx_sincos_q2_29(a[i], &s, &co);
                assert_int_equal(s3[i], s);
                assert_int_equal(c3[i], co);
                assert_true(s >= -(1 << 30) && s <= (1 << 30) && co >= -(1 << 30) && co <= (1 << 30));
                const long double al = (long double)a[i] / 536870912.0L;
                const long double es = fabsl((long double)s - sinl(al) * 1073741824.0L);
                const long double ec = fabsl((long double)co - cosl(al) * 1073741824.0L);
                if (es > worst) worst = es;
                if (ec > worst) worst = ec;
            }
        }
    }
    printf("fx_sincos_q2_29 dense (quadrant edges, half-steps at +-4 rad): max |err| %.3Lf LSB of Q1.30\n", worst);
    assert_true(worst <= (long double)FX_TRIG_MAX_ERR_LSB);
}

static void test_sincos_exact_points_and_null_outputs(void **state)
{
    (void)state;
    assert_int_equal(fx_sin(0), 0);
    assert_int_equal(fx_cos(0), FX_ONE_Q1_30);
    /* pi/2 rounded to Q3.28 is off by <= 2^-29 rad; cos there is that offset, < 1 LSB */
    assert_int_equal(fx_sin(FX_Q3_28(1.5707963267948966)), FX_ONE_Q1_30);
    assert_int_equal(fx_sin(-FX_Q3_28(1.5707963267948966)), -FX_ONE_Q1_30);
    fx_sincos(123, NULL, NULL); /* must not crash */
}

/* fx_mulhr / fx_mlahr / fx_mlshr against 128-bit references of their definitions
 * (fx_mulh.h: floor((p + 2^31) / 2^32), acc + that, acc + floor((2^31 - p) / 2^32), the
 * sums modulo 2^32 as SMMULR / SMMLAR / SMMLSR compute them): the ends of int32, exact
 * ties (p = k 2^32 + 2^31) and random operands. */
__extension__ typedef __int128 i128_t;
__extension__ typedef unsigned __int128 u128_t;
static int32_t ref_floor_div32(i128_t x)
{
    i128_t q = x / ((i128_t)1 << 32);
    if (q * ((i128_t)1 << 32) > x) q--; /* floor for negative x */
    return (int32_t)(uint32_t)(u128_t)q;
}
static void check_mulh(int32_t acc, int32_t a, int32_t b)
{
    const i128_t p = (i128_t)a * b, half = (i128_t)1 << 31;
    assert_int_equal(fx_mulhr(a, b), ref_floor_div32(p + half));
    assert_int_equal(fx_mlahr(acc, a, b), (int32_t)((uint32_t)acc + (uint32_t)ref_floor_div32(p + half)));
    assert_int_equal(fx_mlshr(acc, a, b), (int32_t)((uint32_t)acc + (uint32_t)ref_floor_div32(half - p)));
}
static void test_mulh_matches_its_definition(void **state)
{
    (void)state;
    const int32_t ends[] = {INT32_MIN, INT32_MIN + 1, -65536, -3, -1, 0, 1, 3, 65536, INT32_MAX - 1, INT32_MAX};
    const size_t n = sizeof ends / sizeof ends[0];
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) check_mulh(ends[(i + j) % n], ends[i], ends[j]);
    /* exact ties: a b = k 2^32 + 2^31 (2^31 = 2^15 2^16) */
    check_mulh(5, 32768, 65536);         /* p = 2^31: up gives 1, down gives 0 */
    check_mulh(5, -32768, 65536);        /* p = -2^31: up gives 0, down gives -1 */
    check_mulh(-7, 3 * 32768, 65536);    /* p = 3 2^31 */
    check_mulh(-7, -3 * 32768, 65536);
    assert_int_equal(fx_mulhr(32768, 65536), 1);
    assert_int_equal(fx_mulhr(-32768, 65536), 0);
    assert_int_equal(fx_mlshr(0, 32768, 65536), 0);
    assert_int_equal(fx_mlshr(0, -32768, 65536), 1);
    srand(4711);
    for (int k = 0; k < 200000; k++) {
        const int32_t a = (int32_t)(((uint32_t)rand() << 16) ^ (uint32_t)rand()) >> (k % 17);
        const int32_t b = (int32_t)(((uint32_t)rand() << 16) ^ (uint32_t)rand());
        const int32_t c = (int32_t)(((uint32_t)rand() << 16) ^ (uint32_t)rand()) >> (k % 5);
        check_mulh(c, a, b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_add_sub_neg_abs_saturate_never_wrap),
        cmocka_unit_test(test_mul_rounds_ties_away_and_saturates),
        cmocka_unit_test(test_dot_is_exact_beyond_64_bits),
        cmocka_unit_test(test_convert_rounds_down_and_saturates_up),
        cmocka_unit_test(test_div_matches_exact_quotient_and_reports_errors),
        cmocka_unit_test(test_recip_matches_exact_and_reports_errors),
        cmocka_unit_test(test_wrap_pi_lands_in_range_and_preserves_angle),
        cmocka_unit_test(test_sincos_error_within_stated_bound),
        cmocka_unit_test(test_sincos_q2_29_and_difference_within_bound),
        cmocka_unit_test(test_sincos_q2_29_dense_within_bound_and_three_agree),
        cmocka_unit_test(test_sincos_exact_points_and_null_outputs),
        cmocka_unit_test(test_mulh_matches_its_definition),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
