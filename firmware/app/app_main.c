/* app_main.c - the control image: fw_init, hal_init at the control rate, fw_run on the SysTick tick (emulated: stub sensors, bounded run, report) */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/mcu/hal_mcu.h"
#include "hal/mcu/semihost.h"

/*
 * On the chip (m4f-hw) this is the whole firmware: the loop runs forever, one fw_tick per
 * SysTick interrupt (1 kHz), through the CAN drive link (link_can.c over bxCAN: commands to
 * the drives, their replies and the IMU frame as the sensors, the fault policy), and the
 * operator's commands over CAN (WALK, STOP, REENABLE: hal_take_command, which fw_loop_once
 * dispatches; docs/mcu.md). It walks only
 * when told to: INIT until the sensors are valid, then IDLE (zero torque) until WALK. The
 * IWDG watchdog (HAL_MCU_WDT_TIMEOUT_US, 10 ms) resets the chip if the loop stops coming round;
 * it then starts again in INIT, and the drives' own 25 ms timeout is the backstop behind it.
 *
 * Emulated (MCU_EMULATED): the stub sensor source (hal_mcu_stub_sensors), fw_run for
 * APP_IDLE_TICKS ticks (INIT -> IDLE), FW_CMD_WALK, fw_run up to APP_TOTAL_TICKS, then the
 * telemetry over semihosting and exit 0 when the loop ran every tick without error.
 */
#define APP_IDLE_TICKS 10u
#define APP_TOTAL_TICKS 200u

static fw_t g_fw;

#ifdef MCU_EMULATED
static void put_kv(const char *k, uint32_t v)
{
    semihost_puts(k);
    semihost_put_u32(v);
}

static int report(fw_err_t e1, fw_err_t e2)
{
    fw_telemetry_t t;
    fw_get_telemetry(&g_fw, &t);
    semihost_puts("control: state ");
    semihost_puts(fw_state_name(t.state));
    semihost_puts(" fault ");
    semihost_puts(fw_fault_name(t.fault_code));
    put_kv(" fw_ticks=", t.ticks);
    put_kv(" systicks=", hal_mcu_ticks());
    put_kv(" missed=", hal_mcu_missed_ticks());
    put_kv(" overruns=", t.overruns);
    put_kv(" hal_errors=", t.hal_errors);
    put_kv(" max_compute_us=", t.max_compute_us);
    put_kv(" faults_reported=", hal_mcu_fault_count());
    semihost_puts(" u_nm_q9_22=");
    semihost_put_i32(t.u_nm[0]);
    semihost_puts(",");
    semihost_put_i32(t.u_nm[1]);
    semihost_puts("\n");
#if defined(__riscv)
    put_kv("control: stack peak ", hal_mcu_stack_peak_bytes());
    semihost_puts(" B\n");
#endif
    return e1 == FW_OK && e2 == FW_OK && t.ticks == APP_TOTAL_TICKS && t.hal_errors == 0u ? 0 : 1;
}
#endif

int main(void)
{
    const fw_config_t cfg = fw_config_default();
    if (fw_init(&g_fw, &cfg, &GAIT_DEFAULT) != FW_OK || hal_init(cfg.tick_us) != HAL_OK) {
        semihost_puts("control: init failed\n");
        return 2;
    }
#ifdef MCU_EMULATED
    hal_mcu_stub_sensors();
    hal_mcu_set_tick_limit(APP_IDLE_TICKS);
    const fw_err_t e1 = fw_run(&g_fw);
    const fw_err_t ec = fw_command(&g_fw, FW_CMD_WALK);
    hal_mcu_set_tick_limit(APP_TOTAL_TICKS);
    const fw_err_t e2 = fw_run(&g_fw);
    return report(e1, ec == FW_OK ? e2 : ec);
#else
    hal_mcu_watchdog_start(HAL_MCU_WDT_TIMEOUT_US);
    return fw_run(&g_fw) == FW_OK ? 0 : 1; /* ends only on a HAL error; the drives are off by then */
#endif
}
