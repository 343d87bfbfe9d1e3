/* main_fwcan.c - biped-fwcan: the firmware (or a test controller) on the SocketCAN backend hal/socketcan */
/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fw.h"
#include "can_config.h"
#include "gaits.h"
#include "hal.h"
#include "hal_socketcan.h"
#include "outcheck.h"

static const char USAGE[] =
    "usage: biped-fwcan [options]\n"
    "  The controller side of the CAN bus: the firmware (firmware/fw.h, GAIT_DEFAULT) on the\n"
    "  hal/socketcan backend (docs/can.md); or, with --test, a test controller that enables the\n"
    "  drives and commands constant torques. The firmware walks (FW_CMD_WALK) from --walk-at's\n"
    "  tick once it is IDLE; without --walk-at: at once with --lockstep (against biped-drives), and\n"
    "  never on a wall-clock run (real drives: it holds IDLE, zero torque, until told). Operator\n"
    "  frames on the bus (ID 0x100: cansend can0 100#01FE walk, 100#02FD stop, 100#03FC re-enable;\n"
    "  docs/can.md) command it at any time.\n"
    "  --walk-at T            walk from tick T (0: as soon as IDLE)\n"
    "  --test                 the test controller instead of the firmware\n"
    "  --if NAME              interface (default vcan0)\n"
    "  --lockstep             time advances one tick per exchange (for emulated guests)\n"
    "  --lockstep-timeout-ms N  wall time to wait for a tick's frames (default 200)\n"
    "  --ticks N              run N ticks (default 100; 0 = until SIGINT/SIGTERM)\n"
    "  --torque A,B           torques in N m (default 1.5,-1.5)\n"
    "  --reenable-at T        at tick T: the explicit re-enable (firmware: and FW_CMD_REENABLE)\n"
    "  --print                one line per tick on stdout\n"
    "  --verbose              policy transitions on stderr\n"
    "  Prints a summary line 'fwcan: key=value ...' on stdout at the end (with the firmware's\n"
    "  state, latched fault and the tick it latched: fw_state= fw_fault= fw_fault_tick=).\n";

static volatile sig_atomic_t g_stop;
static void on_signal(int s) { (void)s; g_stop = 1; }

static int bad(const char *opt, const char *val)
{
    fprintf(stderr, "biped-fwcan: bad value '%s' for %s (see --help)\n", val ? val : "(missing)", opt);
    return 2;
}

int main(int argc, char **argv)
{
    hal_socketcan_config_t cfg = {.ifname = "vcan0", .lockstep = false, .lockstep_timeout_ms = 200};
    long ticks = 100, reenable_at = -1, walk_at = -1;
    double tq[2] = {1.5, -1.5};
    int print = 0, test = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { fputs(USAGE, stdout); return 0; }
        else if (!strcmp(a, "--lockstep")) cfg.lockstep = true;
        else if (!strcmp(a, "--print")) print = 1;
        else if (!strcmp(a, "--test")) test = 1;
        else if (!strcmp(a, "--verbose")) cfg.verbose = true;
        else if (!v) return bad(a, v);
        else if (!strcmp(a, "--if")) { cfg.ifname = v; i++; }
        else if (!strcmp(a, "--ticks")) { ticks = strtol(v, &end, 10); if (*end || ticks < 0) return bad(a, v); i++; }
        else if (!strcmp(a, "--reenable-at")) { reenable_at = strtol(v, &end, 10); if (*end || reenable_at < 0) return bad(a, v); i++; }
        else if (!strcmp(a, "--walk-at")) { walk_at = strtol(v, &end, 10); if (*end || walk_at < 0) return bad(a, v); i++; }
        else if (!strcmp(a, "--lockstep-timeout-ms")) {
            long ms = strtol(v, &end, 10);
            if (*end || ms < 1 || ms > 60000) return bad(a, v);
            cfg.lockstep_timeout_ms = (uint32_t)ms;
            i++;
        } else if (!strcmp(a, "--torque")) {
            if (sscanf(v, "%lf,%lf", &tq[0], &tq[1]) != 2 || !(fabs(tq[0]) < 500) || !(fabs(tq[1]) < 500)) return bad(a, v);
            i++;
        } else {
            fprintf(stderr, "biped-fwcan: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
    if (walk_at < 0 && cfg.lockstep) walk_at = 0; /* against biped-drives: walk at once */
    if (walk_at < 0 && !test)
        fprintf(stderr, "biped-fwcan: %s: the firmware will hold IDLE (drives on, zero torque) and not walk; "
                        "pass --walk-at T to walk from tick T\n", cfg.ifname);
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    hal_socketcan_configure(&cfg);
    if (hal_init(1000) != HAL_OK) return 1; /* the backend said why */
    fw_t *fw = NULL;
    if (test) {
        (void)hal_drives_enable(true);
    } else {
        static fw_t fw_inst;
        fw_config_t fc = fw_config_default();
        fw_err_t e = fw_init(&fw_inst, &fc, &GAIT_DEFAULT);
        if (e != FW_OK) {
            fprintf(stderr, "biped-fwcan: fw_init: %s\n", fw_strerror(e));
            return 1;
        }
        fw = &fw_inst;
    }
    const q9_22_t t_nm[2] = {(q9_22_t)lrint(ldexp(tq[0], 22)), (q9_22_t)lrint(ldexp(tq[1], 22))};
    long safe_tick = -1, fault_tick = -1;
    bool walked = false;
    uint32_t op_applied = 0, op_refused = 0;
    for (long k = 0; (ticks == 0 || k < ticks) && !g_stop; k++) {
        hal_err_t we = hal_wait_next_tick();
        if (k == reenable_at) {
            hal_socketcan_reenable();
            if (fw) (void)fw_command(fw, FW_CMD_REENABLE), walked = false;
            else (void)hal_drives_enable(true);
        }
        hal_sensors_t s;
        hal_err_t w = HAL_OK;
        if (fw) {
            if (we == HAL_ERR_TIMEOUT) fw_notify_missed_tick(fw);
            (void)fw_tick(fw);
            fw_telemetry_t tel;
            fw_get_telemetry(fw, &tel);
            if (tel.state == FW_STATE_IDLE && !walked && walk_at >= 0 && k >= walk_at)
                walked = fw_command(fw, FW_CMD_WALK) == FW_OK;
            uint8_t op;
            if (hal_socketcan_take_command(&op)) { /* the operator's command, as the MCU image's app_loop */
                fw_err_t oe = FW_ECMD;
                if (op == CAN_CFG_OP_WALK) oe = fw_command(fw, FW_CMD_WALK);
                else if (op == CAN_CFG_OP_STOP) oe = fw_command(fw, FW_CMD_STOP);
                else if (op == CAN_CFG_OP_REENABLE) hal_socketcan_reenable(), oe = fw_command(fw, FW_CMD_REENABLE);
                if (oe == FW_OK) op_applied++;
                else op_refused++;
                fw_get_telemetry(fw, &tel);
            }
            if (tel.state == FW_STATE_FAULT && fault_tick < 0) fault_tick = k;
            if (tel.state != FW_STATE_FAULT) fault_tick = -1;
        } else {
            w = hal_write_torques(t_nm);
        }
        hal_read_sensors(&s);
        const can_policy_t *p = hal_socketcan_policy();
        if (p->mode == CAN_POLICY_SAFE && safe_tick < 0) safe_tick = k;
        if (p->mode != CAN_POLICY_SAFE) safe_tick = -1;
        if (print) {
            printf("tick %ld t_us %llu mode %s phiA %.6f phiB %.6f validA %d validB %d ageA %u ageB %u pitch %.6f "
                   "faultA %u faultB %u write %d",
                   k, (unsigned long long)hal_time_now_us(), can_policy_mode_name(p->mode),
                   ldexp(s.hip[0].angle_rad, -29), ldexp(s.hip[1].angle_rad, -29), s.hip[0].valid, s.hip[1].valid,
                   s.hip[0].age_us, s.hip[1].age_us, ldexp(s.imu_pitch.angle_rad, -29), (unsigned)s.drive_fault[0],
                   (unsigned)s.drive_fault[1], (int)w);
            if (fw) {
                fw_telemetry_t tel;
                fw_get_telemetry(fw, &tel);
                printf(" fw %s fwfault %s uA %.4f uB %.4f", fw_state_name(tel.state), fw_fault_name(tel.fault_code),
                       ldexp(tel.u_nm[tel.stance_leg == HAL_LEG_A ? 0 : 1], -22),
                       ldexp(tel.u_nm[tel.stance_leg == HAL_LEG_A ? 1 : 0], -22));
            }
            putchar('\n');
        }
    }
    if (fw) {
        fw_telemetry_t tel;
        fw_get_telemetry(fw, &tel);
        uint32_t opf = 0, opb = 0;
        hal_socketcan_operator_counts(&opf, &opb);
        printf("fwcan: fw_state=%s fw_fault=%s fw_fault_tick=%ld steps=%u op_frames=%u op_bad=%u op_applied=%u "
               "op_refused=%u\n",
               fw_state_name(tel.state), fw_fault_name(tel.last_fault_code), fault_tick, (unsigned)tel.stance_swaps,
               (unsigned)opf, (unsigned)opb, (unsigned)op_applied, (unsigned)op_refused);
    }
    const can_policy_t *p = hal_socketcan_policy();
    printf("fwcan: mode=%s cause=%s safe_tick=%ld rx=%u replies=%u imu=%u bad_dlc=%u bad_id=%u bad_drive=%u "
           "bad_crc=%u spoofed=%u err_frames=%u missedA=%u missedB=%u imu_missed=%u tx=%u tx_dropped=%u degrade_events=%u "
           "safe_events=%u\n",
           can_policy_mode_name(p->mode), can_policy_cause_name(p->cause), safe_tick, p->st.rx_frames,
           p->st.rx_replies, p->st.rx_imu, p->st.bad_dlc, p->st.bad_id, p->st.bad_drive, p->st.bad_crc,
           p->st.spoofed_cmd, p->st.err_frames, p->st.missed[0], p->st.missed[1], p->st.imu_missed, p->st.tx_frames, p->st.tx_dropped,
           p->st.degrade_events, p->st.safe_events);
    hal_socketcan_shutdown();
    return outcheck_exit("biped-fwcan", 0, 1);
}
