/* gait_book.h - the "book" gait (model-notes.md, reference gait 1) as degree-5 Bezier constraints */
/* SPDX-License-Identifier: MIT */
/*
 * Placeholder written by hand (the ctl engineer) until biped-gait generates this file.
 * Derivation: the book constraints are polynomials in theta1,
 *   theta3_d = a01 + a11 t + a21 t^2 + a31 t^3,
 *   theta2_d = -t + (a02 + a12 t + a22 t^2 + a32 t^3) (t^2 - t1d^2),   t1d = pi/8,
 * a = (0.512, 0.073, 0.035, -0.819, -2.27, 3.26, 3.11, 1.89). Substituting
 * t = theta1_plus + s (theta1_minus - theta1_plus), theta1_plus = -pi/8, theta1_minus = pi/8,
 * gives polynomials of degree 3 and 5 in s with power coefficients c_j; the degree-5
 * Bernstein coefficients are then exactly alpha_i = sum_{j<=i} C(i,j)/C(5,j) c_j (degree
 * elevation included). tests/test_ctl_bezier.c checks b(s) against the polynomials at many s.
 */
#ifndef GAIT_BOOK_H
#define GAIT_BOOK_H

#include "gait.h"

#define GAIT_BOOK_INIT                                                             \
    {                                                                                     \
        .degree = 5,                                                                      \
        .alpha_rad = {                                                                    \
            {FX_Q2_29(0.53832833780449041), FX_Q2_29(0.48595968203063478), FX_Q2_29(0.49526751925349927), FX_Q2_29(0.52657350478376252), FX_Q2_29(0.54019929393210342), FX_Q2_29(0.4964665420092011), 0}, \
            {FX_Q2_29(0.39269908169872425), FX_Q2_29(0.62855982023549561), FX_Q2_29(0.58598736512071992), FX_Q2_29(0.31333112223993093), FX_Q2_29(-0.18679659590951364), FX_Q2_29(-0.39269908169872481), 0}, \
        },                                                                                \
        .theta1_plus_rad = FX_Q2_29(-0.39269908169872414),                                \
        .theta1_minus_rad = FX_Q2_29(0.39269908169872414),                                \
        .ds_dtheta1_per_rad = FX_Q5_26(1.2732395447351628),                               \
    }

#endif /* GAIT_BOOK_H */
