/* gaits.c - the compiled-in gaits, from the generated headers gait_book.h and gait_default.h */
/* SPDX-License-Identifier: MIT */
#include "firmware/gaits.h"

#include "firmware/gait_book.h"
#include "firmware/gait_default.h"

const gait_fx_t GAIT_BOOK = GAIT_BOOK_INIT;
const gait_fx_t GAIT_DEFAULT = GAIT_DEFAULT_INIT;
