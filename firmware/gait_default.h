/* gait_default.h - the gait the firmware walks by default (placeholder: the book gait) */
/* SPDX-License-Identifier: MIT */
/* Placeholder until biped-gait generates this file from a gait of our own. */
#ifndef GAIT_DEFAULT_H
#define GAIT_DEFAULT_H

#include "gait_book.h"

#define GAIT_DEFAULT_INIT GAIT_BOOK_INIT

#endif /* GAIT_DEFAULT_H */
