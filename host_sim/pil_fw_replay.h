/* pil_fw_replay.h - unpack one recorded fw_step tick (host_sim/pil_vectors.h) into the hal_sensors_t the firmware read, and apply its operator command */
/* SPDX-License-Identifier: MIT */
#ifndef PIL_FW_REPLAY_H
#define PIL_FW_REPLAY_H

#include "firmware/fw.h"
#include "hal/hal.h"
#include "host_sim/pil_vectors.h"

/* The inverse of biped-pilgen's packing (host_sim/pil_fw.c checks the round trip on the host). */
static inline void pil_fw_unpack(const pil_fw_vec_t *v, hal_sensors_t *sn)
{
    hal_channel_t *ch[3] = {&sn->hip[HAL_LEG_A], &sn->hip[HAL_LEG_B], &sn->imu_pitch};
    for (unsigned i = 0; i < 3u; i++) {
        ch[i]->angle_rad = v->angle_rad[i];
        ch[i]->rate_rad_s = v->rate_rad_s[i];
        ch[i]->age_us = v->age_us[i];
        ch[i]->valid = (v->flags & (PIL_FW_VALID_HIP_A << i)) != 0u;
    }
    sn->foot_contact[HAL_LEG_A] = (v->flags & PIL_FW_CONTACT_A) != 0u;
    sn->foot_contact[HAL_LEG_B] = (v->flags & PIL_FW_CONTACT_B) != 0u;
    sn->contact_valid = (v->flags & PIL_FW_CONTACT_VALID) != 0u;
    sn->drive_fault[HAL_LEG_A] = v->drive_fault[0];
    sn->drive_fault[HAL_LEG_B] = v->drive_fault[1];
}

/* A recorded tick's inputs for a replay: the operator's walk command when the trace has one
 * at this tick (FW_OK when there is none, else fw_command's answer), the sensors into *sn. */
static inline fw_err_t pil_fw_inputs(fw_t *fw, const pil_fw_vec_t *v, hal_sensors_t *sn)
{
    fw_err_t e = FW_OK;
    if ((v->flags & PIL_FW_CMD_WALK) != 0u) e = fw_command(fw, FW_CMD_WALK);
    pil_fw_unpack(v, sn);
    return e;
}

#endif /* PIL_FW_REPLAY_H */
