/* fw_names.c - text for the firmware's states, fault codes and error codes */
/* SPDX-License-Identifier: MIT */
#include "firmware/fw.h"

const char *fw_state_name(fw_state_t s)
{
    switch (s) {
    case FW_STATE_INIT: return "init";
    case FW_STATE_IDLE: return "idle";
    case FW_STATE_WALK: return "walk";
    case FW_STATE_FAULT: return "fault";
    }
    return "unknown state";
}

const char *fw_fault_name(uint32_t code)
{
    static const char *const names[FW_FAULT_COUNT] = {
        "none", "sensor_invalid", "sensor_stale", "drive", "deadline",
        "fall_pitch", "fall_height", "singular", "torque_limit", "numeric",
    };
    return (code < FW_FAULT_COUNT) ? names[code] : "unknown fault";
}

const char *fw_strerror(fw_err_t e)
{
    switch (e) {
    case FW_OK: return "ok";
    case FW_ENULL: return "a required pointer is NULL";
    case FW_ETICK: return "tick_us must be in [100, 100000]";
    case FW_ECTL: return "controller must be hzd or ctc";
    case FW_EGAIN: return "kp must be in [0, 10000] 1/s^2 and kd in [0, 1000] 1/s";
    case FW_EUMAX: return "u_max must be in (0, 500] N m";
    case FW_EDEBOUNCE: return "contact debounce must be in [1, 100] ticks";
    case FW_ELIMIT: return "a supervisor limit is out of range";
    case FW_EGAIT: return "gait: degree not in [3, 6], or theta1 range empty, or ds/dtheta1 inconsistent";
    case FW_EGAITRANGE:
        return "gait: a Bezier point lies 2 rad or more from its curve's middle point (or b' s', b'' s'^2 points 16 rad/s, "
               "256 rad/s^2 from theirs; after elevation to degree 6): beyond the firmware's law";
    case FW_ESTATE: return "command not valid in the current state";
    case FW_ECMD: return "unknown command";
    case FW_EHAL: return "a HAL call failed";
    case FW_EMODEL: return "model parameters inconsistent, not physical, or beyond the firmware's law";
    }
    return "unknown firmware error";
}
