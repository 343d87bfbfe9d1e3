/* gait_default.h - the default gait as firmware constants (GENERATED, do not edit) */
/* SPDX-License-Identifier: MIT */
/* Generated from host_sim/gaits/default.gait by: build/host/biped-gait
 * (host_sim/gait_io.c gait_write_header). Values in rad; FX_Q2_29 rounds to nearest. */
#ifndef FIRMWARE_GAIT_DEFAULT_H
#define FIRMWARE_GAIT_DEFAULT_H

#include "firmware/gait.h"

#define GAIT_DEFAULT_INIT { \
    .degree = 5, \
    .alpha_rad = { \
        { /* torso theta3 */ \
            FX_Q2_29(0.44209356710028441), \
            FX_Q2_29(0.51776316672586187), \
            FX_Q2_29(-0.056863000812864613), \
            FX_Q2_29(0.7166351281203045), \
            FX_Q2_29(0.54913586221391197), \
            FX_Q2_29(0.44209356710028441), \
            FX_Q2_29(0) \
        }, \
        { /* swing theta2 */ \
            FX_Q2_29(0.32057875633102423), \
            FX_Q2_29(0.29917160120335146), \
            FX_Q2_29(1.090733440076421), \
            FX_Q2_29(-0.97886675937803524), \
            FX_Q2_29(-0.52290496260012298), \
            FX_Q2_29(-0.32057875633102423), \
            FX_Q2_29(0) \
        } \
    }, \
    .theta1_plus_rad = FX_Q2_29(-0.32057875633102423), \
    .theta1_minus_rad = FX_Q2_29(0.32057875633102423), \
    .ds_dtheta1_per_rad = FX_Q5_26(1.5596791431922221), \
}

#endif /* FIRMWARE_GAIT_DEFAULT_H */
