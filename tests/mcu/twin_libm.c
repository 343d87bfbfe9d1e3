/* twin_libm.c - sin/cos in double and float for the benchmark twin images (no C library on the MCU) */
/* SPDX-License-Identifier: MIT */
#include <math.h>

/*
 * Cody-Waite reduction x = k pi/2 + r (|r| <= pi/4, pi/2 split in two parts so k pi/2 is
 * exact for |k| < 2^20), then Taylor polynomials in r^2 (Horner). Error bounds on |r| <= pi/4:
 * double: next terms r^15/15! = 2.6e-14, r^16/16! = 1.0e-15; float: r^9/9! = 3.1e-7,
 * r^10/10! = 2.5e-8, around float's 6e-8. Good enough for a cost twin, not a libm.
 * Arguments beyond |x| ~ 1e6 lose accuracy (the controller's are a few rad).
 */
#define TWIN_PIO2_HI 1.57079632673412561417e+00 /* first 33 bits of pi/2 */
#define TWIN_PIO2_LO 6.07710050650619224932e-11 /* pi/2 - TWIN_PIO2_HI */
#define TWIN_2OPI 6.36619772367581382433e-01

static double twin_sin_poly(double r)
{
    const double z = r * r;
    return r + r * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 +
               z * (-1.0 / 39916800 + z * (1.0 / 6227020800.0))))));
}
static double twin_cos_poly(double r)
{
    const double z = r * r;
    return 1.0 + z * (-0.5 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 +
                 z * (1.0 / 479001600.0 + z * (-1.0 / 87178291200.0)))))));
}

/* quadrant q of x and the reduced r */
static int twin_reduce(double x, double *r)
{
    const double kd = x * TWIN_2OPI;
    const int k = (int)(kd >= 0.0 ? kd + 0.5 : kd - 0.5);
    *r = (x - (double)k * TWIN_PIO2_HI) - (double)k * TWIN_PIO2_LO;
    return k & 3;
}

double sin(double x)
{
    double r;
    switch (twin_reduce(x, &r)) {
    case 0: return twin_sin_poly(r);
    case 1: return twin_cos_poly(r);
    case 2: return -twin_sin_poly(r);
    default: return -twin_cos_poly(r);
    }
}

double cos(double x)
{
    double r;
    switch (twin_reduce(x, &r)) {
    case 0: return twin_cos_poly(r);
    case 1: return -twin_sin_poly(r);
    case 2: return -twin_cos_poly(r);
    default: return twin_sin_poly(r);
    }
}

static float twin_sinf_poly(float r)
{
    const float z = r * r;
    return r + r * z * (-1.0f / 6 + z * (1.0f / 120 + z * (-1.0f / 5040 + z * (1.0f / 362880))));
}
static float twin_cosf_poly(float r)
{
    const float z = r * r;
    return 1.0f + z * (-0.5f + z * (1.0f / 24 + z * (-1.0f / 720 + z * (1.0f / 40320))));
}
static int twin_reducef(float x, float *r)
{
    const float kf = x * (float)TWIN_2OPI;
    const int k = (int)(kf >= 0.0f ? kf + 0.5f : kf - 0.5f);
    *r = (x - (float)k * 1.5703125f) - (float)k * 4.83826794897e-4f; /* pi/2 = 1.5703125 + ... */
    return k & 3;
}

float sinf(float x)
{
    float r;
    switch (twin_reducef(x, &r)) {
    case 0: return twin_sinf_poly(r);
    case 1: return twin_cosf_poly(r);
    case 2: return -twin_sinf_poly(r);
    default: return -twin_cosf_poly(r);
    }
}

float cosf(float x)
{
    float r;
    switch (twin_reducef(x, &r)) {
    case 0: return twin_cosf_poly(r);
    case 1: return -twin_sinf_poly(r);
    case 2: return -twin_cosf_poly(r);
    default: return twin_sinf_poly(r);
    }
}
