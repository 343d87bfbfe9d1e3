/* math.h - the four <math.h> functions the float/double twin (host_sim/ref_ctl.c) uses on the MCU; tests/mcu/twin_libm.c */
/* SPDX-License-Identifier: MIT */
#ifndef MCU_TWIN_MATH_H
#define MCU_TWIN_MATH_H

/* Only for the benchmark twin images: no C library is linked, so these come from twin_libm.c.
 * pow/powf are declared for completeness; the twin is built with -DREF_CTL_NO_FINITE_TIME. */
double sin(double x);
double cos(double x);
float sinf(float x);
float cosf(float x);
double pow(double x, double y);
float powf(float x, float y);

#endif /* MCU_TWIN_MATH_H */
