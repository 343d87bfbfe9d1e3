/* pil_fw.h - record a walk of the firmware in the host simulator as fw_step PIL vectors (biped-pilgen fw) */
/* SPDX-License-Identifier: MIT */
#ifndef PIL_FW_H
#define PIL_FW_H

#include <stdint.h>
#include <stdio.h>

#include "hal/sim/hal_sim.h"

typedef struct {
    uint32_t ticks;   /* control ticks to record (1 kHz) */
    long corrupt;     /* tick whose expected torque gets one bit flipped (-1 = none) */
    hal_sim_config_t sim; /* the simulator (biped-pilgen: hal_sim_config_default, contact mode) */
} pil_fw_opts_t;

#define PIL_FW_DEFAULT_TICKS 3000u
#define PIL_FW_MAX_TICKS 20000u

/* Run hal/sim (o->sim) with fw_tick in the loop, GAIT_DEFAULT, FW_CMD_WALK at
 * the first IDLE tick; write the vectors as C to f. Returns 0, or 1 with a message on stderr
 * (the simulator refused, or the recording does not reproduce the run bit for bit). */
int pil_fw_write(FILE *f, const pil_fw_opts_t *o);

#endif /* PIL_FW_H */
