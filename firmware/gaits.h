/* gaits.h - the gaits compiled into the firmware */
/* SPDX-License-Identifier: MIT */
#ifndef GAITS_H
#define GAITS_H

#include "firmware/gait.h"

/* The book gait (docs/model.md, reference gait 1, degree 5) and the default gait. */
extern const gait_fx_t GAIT_BOOK, GAIT_DEFAULT;

#endif /* GAITS_H */
