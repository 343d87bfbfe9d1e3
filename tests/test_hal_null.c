/* test_hal_null.c - the firmware linked against hal/null alone (no other backend in the link): hal.h is all it needs, and the loop ends cleanly on a backend that can do nothing */
/* SPDX-License-Identifier: MIT */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/hal.h"

/* hal/null.mk links this program with hal/null/hal_null.o and libcore.a only: a hal.h function
 * the firmware calls and hal_null.c lacks is an undefined symbol, the build fails. */

static void test_null_backend_does_nothing(void **st)
{
    (void)st;
    assert_int_equal(hal_init(1000), HAL_ERR_UNSUPPORTED);
    assert_int_equal(hal_wait_next_tick(), HAL_ERR_UNSUPPORTED);
    hal_sensors_t s;
    assert_int_equal(hal_read_sensors(&s), HAL_ERR_UNSUPPORTED);
    const q9_22_t tq[HAL_NLEGS] = {0, 0};
    assert_int_equal(hal_write_torques(tq), HAL_ERR_UNSUPPORTED);
    assert_int_equal(hal_drives_enable(true), HAL_ERR_UNSUPPORTED);
    assert_int_equal(hal_take_command(), HAL_CMD_NONE);
    assert_int_equal(hal_time_now_us(), 0);
}

/* The one loop on it: the wait fails, so fw_loop_once runs no tick and returns the error, and
 * fw_run ends with FW_EHAL; the firmware stays in INIT, no command taken. */
static void test_loop_ends_on_the_null_backend(void **st)
{
    (void)st;
    static fw_t fw;
    const fw_config_t fc = fw_config_default();
    assert_int_equal(fw_init(&fw, &fc, &GAIT_DEFAULT), FW_OK);
    assert_int_equal(fw_loop_once(&fw), HAL_ERR_UNSUPPORTED);
    assert_int_equal(fw_run(&fw), FW_EHAL);
    fw_telemetry_t t;
    fw_get_telemetry(&fw, &t);
    assert_int_equal(t.state, FW_STATE_INIT);
    assert_int_equal(t.ticks, 0);
    uint32_t applied = 1, refused = 1;
    fw_command_counts(&fw, &applied, &refused);
    assert_int_equal(applied, 0);
    assert_int_equal(refused, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_null_backend_does_nothing),
        cmocka_unit_test(test_loop_ends_on_the_null_backend),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
