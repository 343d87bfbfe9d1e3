/* gaits.c - the compiled-in gaits, from the generated headers gait_book.h and gait_default.h */
/* SPDX-License-Identifier: MIT */
#include "gaits.h"

#include "gait_book.h"
#include "gait_default.h"

const gait_fx_t GAIT_BOOK = GAIT_BOOK_INIT;
const gait_fx_t GAIT_DEFAULT = GAIT_DEFAULT_INIT;
