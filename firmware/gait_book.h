/* gait_book.h - the book gait as firmware constants (GENERATED, do not edit) */
/* SPDX-License-Identifier: MIT */
/* Generated from host_sim/gaits/book.gait by: build/host/biped-gait --book
 * (host_sim/gait_io.c gait_write_header). Values in rad; FX_Q2_29 rounds to nearest. */
#ifndef FIRMWARE_GAIT_BOOK_H
#define FIRMWARE_GAIT_BOOK_H

#include "firmware/gait.h"

#define GAIT_BOOK_INIT { \
    .degree = 5, \
    .alpha_rad = { \
        { /* torso theta3 */ \
            FX_Q2_29(0.53832833780449041), \
            FX_Q2_29(0.48595968203063478), \
            FX_Q2_29(0.49526751925349927), \
            FX_Q2_29(0.52657350478376252), \
            FX_Q2_29(0.54019929393210353), \
            FX_Q2_29(0.49646654200920115), \
            FX_Q2_29(0) \
        }, \
        { /* swing theta2 */ \
            FX_Q2_29(0.39269908169872414), \
            FX_Q2_29(0.6285598202354955), \
            FX_Q2_29(0.58598736512071992), \
            FX_Q2_29(0.31333112223993109), \
            FX_Q2_29(-0.18679659590951314), \
            FX_Q2_29(-0.39269908169872403), \
            FX_Q2_29(0) \
        } \
    }, \
    .theta1_plus_rad = FX_Q2_29(-0.39269908169872414), \
    .theta1_minus_rad = FX_Q2_29(0.39269908169872414), \
    .ds_dtheta1_per_rad = FX_Q5_26(1.2732395447351628), \
}

#endif /* FIRMWARE_GAIT_BOOK_H */
