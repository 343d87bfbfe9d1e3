/* cmd_fwcan.c - biped-fwcan: the firmware's loop (or a test controller) on the SocketCAN backend hal/socketcan */
/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <net/if.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/fw.h"
#include "firmware/fw_supervisor.h"
#include "firmware/gaits.h"
#include "hal/hal.h"
#include "hal/socketcan/hal_socketcan.h"
#include "host_sim/lineio.h"
#include "host_sim/outcheck.h"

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
    "  --reenable-at T        at tick T: the explicit re-enable (firmware: the operator's re-enable,\n"
    "                         as a frame 100#03FC taken after that tick)\n"
    "  --print                one line per tick on stdout\n"
    "  --verbose              policy transitions on stderr\n"
    "  Prints summary lines 'fwcan: key=value ...' on stdout at the end: the firmware's state,\n"
    "  latched fault and the tick it latched (fw_state= fw_fault= fw_fault_tick=), the bus\n"
    "  policy's counts, and 'fwcan: timing:' (late= ticks whose due time had passed before the\n"
    "  wait, wake_max_us= wake_mean_us= the wake-up after the due time, lockstep_timeouts=,\n"
    "  overruns= fw_tick computes longer than the tick, max_compute_us=, init_late= ticks INIT\n"
    "  did not count because they were late). A run in which the firmware never walked says why\n"
    "  on stderr ('biped-fwcan: did not walk: ...').\n"
    "  Exit: 0, 1 when the run ended with the firmware in FAULT or the bus policy SAFE, 2 bad\n"
    "  arguments.\n";

static volatile sig_atomic_t g_stop;
static void on_signal(int s) { (void)s; g_stop = 1; }

static int bad(const char *opt, const char *val, const char *want)
{
    fprintf(stderr, "biped-fwcan: %s: bad value '%s' (want %s)\n", opt, val ? val : "(missing)", want);
    return 2;
}

/* v is a whole number of decimal digits in [lo, hi] (no sign, no blanks, not empty). */
static int whole(const char *v, long lo, long hi, long *out)
{
    if (v[0] < '0' || v[0] > '9') return -1;
    char *end = NULL;
    errno = 0;
    const long x = strtol(v, &end, 10);
    if (errno != 0 || *end != '\0' || x < lo || x > hi) return -1;
    *out = x;
    return 0;
}

/* "A,B": two numbers in the commands' shared syntax (lineio_number) with |x| < 500 N m and
 * nothing else. */
static int torques(const char *v, double tq[2])
{
    char buf[64];
    const char *comma = strchr(v, ',');
    if (comma == NULL || strchr(comma + 1, ',') != NULL || (size_t)(comma - v) >= sizeof buf) return -1;
    memcpy(buf, v, (size_t)(comma - v));
    buf[comma - v] = '\0';
    double a = 0.0, b = 0.0;
    if (lineio_number(buf, &a) != LINEIO_OK || lineio_number(comma + 1, &b) != LINEIO_OK || !(fabs(a) < 500) ||
        !(fabs(b) < 500))
        return -1;
    tq[0] = a, tq[1] = b;
    return 0;
}

/* What kept the firmware from walking: its ticks in INIT by the check that held it there, and
 * the first tick in WALK. */
typedef struct {
    long init_ticks, init_late, init_invalid, init_stale, init_drive;
    long walk_tick; /* the first tick in WALK (-1: never) */
} walk_why_t;

/* Count why INIT did not move on this tick: INIT leaves at the first tick with every sensor
 * valid and fresh, no drive fault code and the tick on time (fw_step: a late tick or a bad
 * reading is no fault in INIT, the tick just does not count). */
static void note_init(walk_why_t *w, const fw_t *fw)
{
    hal_sensors_t s;
    (void)hal_read_sensors(&s);
    w->init_ticks++;
    const uint32_t f = fw_sup_check_sensors(fw, &s);
    if (f == FW_FAULT_SENSOR_INVALID) w->init_invalid++;
    else if (f == FW_FAULT_SENSOR_STALE) w->init_stale++;
    else if (f == FW_FAULT_DRIVE) w->init_drive++;
    else w->init_late++; /* what else keeps INIT: the deadline check (wait late, or a time stamp jump) */
}

/* The end of a run: the timing line, why the firmware did not walk (when it did not), and the
 * exit status (1 when the firmware ended in FAULT or the policy SAFE). */
static int report_end(const fw_t *fw, const walk_why_t *ww, long ticks_run, long walk_at, bool lockstep)
{
    hal_socketcan_timing_t tm;
    hal_socketcan_timing(&tm);
    fw_telemetry_t tel = {0};
    if (fw) fw_get_telemetry(fw, &tel);
    printf("fwcan: timing: clock=%s ticks=%llu late=%u wake_max_us=%u wake_mean_us=%.1f lockstep_timeouts=%u "
           "overruns=%u max_compute_us=%u init_late=%ld\n",
           lockstep ? "lockstep" : "wall", (unsigned long long)tm.ticks, (unsigned)tm.late, (unsigned)tm.wake_max_us,
           tm.ticks ? (double)tm.wake_sum_us / (double)tm.ticks : 0.0, (unsigned)tm.lockstep_timeouts,
           (unsigned)tel.overruns, (unsigned)tel.max_compute_us, ww->init_late);
    if (fw && ww->walk_tick < 0) {
        if (tel.state == FW_STATE_INIT)
            fprintf(stderr,
                    "biped-fwcan: did not walk: the firmware never left INIT in %ld ticks: INIT moves on at the first "
                    "tick with every sensor valid and fresh, no drive fault code and the tick on time (there a late "
                    "tick or a bad reading is no fault, the tick just does not count): %ld ticks late, %ld with a "
                    "sensor invalid, %ld stale, %ld with a drive fault code\n",
                    ww->init_ticks, ww->init_late, ww->init_invalid, ww->init_stale, ww->init_drive);
        else if (tel.state == FW_STATE_FAULT)
            fprintf(stderr, "biped-fwcan: did not walk: the firmware latched fault %s before walking\n",
                    fw_fault_name(tel.fault_code));
        else if (walk_at < 0)
            fprintf(stderr, "biped-fwcan: did not walk: no --walk-at and no operator walk frame: the firmware held "
                            "IDLE as told\n");
        else if (walk_at >= ticks_run)
            fprintf(stderr, "biped-fwcan: did not walk: the run ended after %ld ticks, before --walk-at %ld\n",
                    ticks_run, walk_at);
        else
            fprintf(stderr, "biped-fwcan: did not walk: the firmware ended in %s\n", fw_state_name(tel.state));
    }
    const can_policy_t *p = hal_socketcan_policy();
    return (fw && tel.state == FW_STATE_FAULT) || p->mode == CAN_POLICY_SAFE ? 1 : 0;
}

int main(int argc, char **argv)
{
    hal_socketcan_config_t cfg = {.ifname = "vcan0", .lockstep = false, .lockstep_timeout_ms = 200};
    long ticks = 100, reenable_at = -1, walk_at = -1;
    double tq[2] = {1.5, -1.5};
    int print = 0, test = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { fputs(USAGE, stdout); return outcheck_exit("biped-fwcan", 0, 1); }
        else if (!strcmp(a, "--lockstep")) cfg.lockstep = true;
        else if (!strcmp(a, "--print")) print = 1;
        else if (!strcmp(a, "--test")) test = 1;
        else if (!strcmp(a, "--verbose")) cfg.verbose = true;
        else if (!v) return bad(a, v, "a value");
        else if (!strcmp(a, "--if")) {
            if (v[0] == '\0' || strlen(v) >= IFNAMSIZ) return bad(a, v, "an interface name of 1..15 characters");
            cfg.ifname = v;
            i++;
        } else if (!strcmp(a, "--ticks")) {
            if (whole(v, 0, LONG_MAX, &ticks)) return bad(a, v, "a whole number >= 0 (0: until SIGINT/SIGTERM)");
            i++;
        } else if (!strcmp(a, "--reenable-at")) {
            if (whole(v, 0, LONG_MAX, &reenable_at)) return bad(a, v, "a tick, a whole number >= 0");
            i++;
        } else if (!strcmp(a, "--walk-at")) {
            if (whole(v, 0, LONG_MAX, &walk_at)) return bad(a, v, "a tick, a whole number >= 0");
            i++;
        } else if (!strcmp(a, "--lockstep-timeout-ms")) {
            long ms = 0;
            if (whole(v, 1, 60000, &ms)) return bad(a, v, "a whole number of ms in [1, 60000]");
            cfg.lockstep_timeout_ms = (uint32_t)ms;
            i++;
        } else if (!strcmp(a, "--torque")) {
            if (torques(v, tq)) return bad(a, v, "A,B: two torques in N m, each |x| < 500");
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
    long safe_tick = -1, fault_tick = -1, k_run = 0;
    bool walked = false;
    walk_why_t ww = {.walk_tick = -1};
    for (long k = 0; (ticks == 0 || k < ticks) && !g_stop; k++, k_run = k) {
        hal_sensors_t s;
        hal_err_t w = HAL_OK;
        if (fw) {
            if (k == reenable_at) hal_socketcan_queue_command(HAL_CMD_REENABLE), walked = false;
            uint32_t a0 = 0, r0 = 0, a1 = 0, r1 = 0;
            fw_command_counts(fw, &a0, &r0);
            (void)fw_loop_once(fw); /* the wait, fw_tick, the operator's command (hal_take_command) */
            fw_command_counts(fw, &a1, &r1);
            fw_telemetry_t tel;
            fw_get_telemetry(fw, &tel);
            if (tel.state == FW_STATE_INIT) note_init(&ww, fw);
            if (tel.state == FW_STATE_IDLE && !walked && walk_at >= 0 && k >= walk_at)
                walked = fw_command(fw, FW_CMD_WALK) == FW_OK;
            if (a1 + r1 != a0 + r0) fw_get_telemetry(fw, &tel); /* an operator command came: its state */
            if (tel.state == FW_STATE_WALK && ww.walk_tick < 0) ww.walk_tick = k;
            if (tel.state == FW_STATE_FAULT && fault_tick < 0) fault_tick = k;
            if (tel.state != FW_STATE_FAULT) fault_tick = -1;
        } else {
            (void)hal_wait_next_tick();
            if (k == reenable_at) hal_socketcan_reenable(), (void)hal_drives_enable(true);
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
        uint32_t opf = 0, opb = 0, op_applied = 0, op_refused = 0;
        hal_socketcan_operator_counts(&opf, &opb);
        fw_command_counts(fw, &op_applied, &op_refused);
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
    const int rc = report_end(fw, &ww, k_run, walk_at, cfg.lockstep);
    hal_socketcan_shutdown();
    return outcheck_exit("biped-fwcan", rc, 1);
}
