/* pil_link.h - record a walk's CAN bus (hal/sim's in-process wire) for the MCU drive-link PIL (biped-pilgen link) */
/* SPDX-License-Identifier: MIT */
#ifndef PIL_LINK_H
#define PIL_LINK_H

#include <stdint.h>
#include <stdio.h>

#define PIL_LINK_DEFAULT_TICKS 3000u
#define PIL_LINK_MAX_TICKS 20000u

/* Run hal/sim with the CAN wire (free-running tick, defaults otherwise), fw_tick per tick,
 * GAIT_DEFAULT, FW_CMD_WALK once IDLE (as biped-sim --wire can and biped-fwcan); write the
 * recorded bus as C to f (host_sim/pil_link_vec.h). corrupt >= 0 flips one bit of the
 * corrupt-th frame the host sent (a negative test). 0, or 1 with a message on stderr. */
int pil_link_write(FILE *f, uint32_t ticks, long corrupt);

#endif /* PIL_LINK_H */
