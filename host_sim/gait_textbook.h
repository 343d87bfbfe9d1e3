/* gait_textbook.h - the textbook example gait of docs/model.md, converted exactly to Bezier form */
/* SPDX-License-Identifier: MIT */
#ifndef GAIT_TEXTBOOK_H
#define GAIT_TEXTBOOK_H

#include "host_sim/gait.h"

/* Published coefficients (a01 a11 a21 a31 a02 a12 a22 a32) of docs/model.md, reference gait 1:
 * theta3 = a01 + a11 t + a21 t^2 + a31 t^3,
 * theta2 = -t + (a02 + a12 t + a22 t^2 + a32 t^3)(t^2 - t1d^2), t = theta1, t1d = pi/8. */
extern const double GAIT_BOOK_A[8];
#define GAIT_BOOK_THETA1D_RAD 0.39269908169872414 /* pi/8 */

/* Power-basis polynomial p(theta1) = sum_j c[j] theta1^j (j < n_coef) rewritten as a
 * Bezier polynomial of degree M in s = (theta1 - th_plus)/(th_minus - th_plus):
 * substitute theta1 = th_plus + (th_minus - th_plus) s, then power -> Bernstein,
 * alpha_i = sum_{j<=i} C(i,j)/C(M,j) c_s[j]. Exact (up to rounding) when n_coef - 1 <= M.
 * Returns 0, or -1 when n_coef - 1 > M or M > GAIT_D_MAX_DEGREE. */
int gait_poly_to_bezier(const double *c, int n_coef, double th_plus_rad, double th_minus_rad, int degree, double *alpha);

/* The book gait: degree 5, theta1+ = -pi/8, theta1- = pi/8, torso cubic elevated to 5. */
void gait_book(gait_t *g);

#endif /* GAIT_TEXTBOOK_H */
