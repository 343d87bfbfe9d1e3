/* link_none.c - hal_mcu.c's data side without a bus: the sensor snapshot an image sets and the torque latch it reads (PIL and emulated images) */
/* SPDX-License-Identifier: MIT */
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/mcu_board.h"
#include "hal/mcu/mcu_link.h"

static bool s_enabled;
static bool s_have_sensors;
static hal_sensors_t s_sensors;
static q9_22_t s_torque_nm[HAL_NLEGS];

hal_err_t mcu_link_init(uint32_t period_us)
{
    (void)period_us;
    s_enabled = false;
    s_torque_nm[HAL_LEG_A] = 0;
    s_torque_nm[HAL_LEG_B] = 0;
    return HAL_OK;
}

void mcu_link_before_wait(void) {}

void mcu_link_after_tick(uint64_t rx_us, uint64_t now_us)
{
    (void)rx_us;
    (void)now_us;
}

void mcu_link_sensors(uint64_t now_us, hal_sensors_t *out)
{
    (void)now_us;
    if (s_have_sensors) {
        *out = s_sensors;
        return;
    }
    const hal_channel_t none = {0, 0, 0u, false};
    out->hip[HAL_LEG_A] = none;
    out->hip[HAL_LEG_B] = none;
    out->imu_pitch = none;
    out->foot_contact[HAL_LEG_A] = false;
    out->foot_contact[HAL_LEG_B] = false;
    out->contact_valid = false;
    out->drive_fault[HAL_LEG_A] = 0u;
    out->drive_fault[HAL_LEG_B] = 0u;
}

hal_err_t mcu_link_write(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (!s_enabled)
        return HAL_ERR_STATE;
    s_torque_nm[HAL_LEG_A] = torque_nm[HAL_LEG_A];
    s_torque_nm[HAL_LEG_B] = torque_nm[HAL_LEG_B];
    return HAL_OK;
}

hal_err_t mcu_link_enable(bool enable, uint64_t now_us)
{
    (void)now_us;
    s_enabled = enable;
    if (!enable) {
        s_torque_nm[HAL_LEG_A] = 0;
        s_torque_nm[HAL_LEG_B] = 0;
        mcu_board_drives_off(); /* no bus link here: the board's own torque-off (link_can.c's
                                   policy sends exit motor mode itself, every tick) */
    }
    return HAL_OK;
}

void hal_mcu_set_sensors(const hal_sensors_t *sensors)
{
    if (sensors == 0)
        return;
    s_sensors = *sensors;
    s_have_sensors = true;
}

#ifdef MCU_EMULATED
void hal_mcu_stub_sensors(void)
{
    const q2_29_t th1 = -FX_Q2_29(0.39269908169872414), th2 = FX_Q2_29(0.39269908169872414);
    const q2_29_t th3 = FX_Q2_29(0.49647);
    const hal_sensors_t sn = {
        .hip = {{th3 - th1, 0, 0u, true}, {th3 - th2, 0, 0u, true}},
        .imu_pitch = {th3, 0, 0u, true},
        .foot_contact = {true, true},
        .contact_valid = true,
        .drive_fault = {0u, 0u},
    };
    hal_mcu_set_sensors(&sn);
}
#endif

void hal_mcu_get_torques(q9_22_t torque_nm[HAL_NLEGS])
{
    torque_nm[HAL_LEG_A] = s_torque_nm[HAL_LEG_A];
    torque_nm[HAL_LEG_B] = s_torque_nm[HAL_LEG_B];
}

hal_cmd_t mcu_link_take_command(void) { return HAL_CMD_NONE; }
