/* cmd_drives.c - biped-drives: the walker's plant with both drive stand-ins and the torso IMU node on a CAN interface */
/* SPDX-License-Identifier: MIT */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#include "hal/can/can_config.h"
#include "host_sim/world/can_mem.h"
#include "firmware/fw.h"
#include "host_sim/gait_zd.h"
#include "firmware/gaits.h"
#include "host_sim/lineio.h"
#include "host_sim/outcheck.h"
#include "hal/sim/hal_sim_wire.h"
#include "host_sim/sim_report.h"

static const char USAGE[] =
    "usage: biped-drives [options]\n"
    "  The robot's side of the CAN bus: the plant (host_sim/world/plant.h, the one biped-sim uses),\n"
    "  the two hip drive stand-ins (host_sim/world/drive.h, IDs 0x001, 0x002, replies to 0x000) and\n"
    "  the torso node (IMU pitch, rate and both foot switches, ID 0x080) (docs/can.md).\n"
    "  Prints biped-sim's per-step table (host_sim/sim_report.h) on stdout.\n"
    "  --if NAME            interface (default vcan0)\n"
    "  --lockstep           the plant advances one 1 ms tick when both drives got their frame\n"
    "                       of the tick (default; deterministic)\n"
    "  --wall               the plant advances every 1 ms of wall-clock time\n"
    "  --in-process         no CAN interface: run the firmware (GAIT_DEFAULT, walk) here through\n"
    "                       the in-memory transport hal/sim/hal_sim_wire.h (the reference run);\n"
    "                       --drop, --seed, --drop-burst and --fault act on it as on a bus;\n"
    "                       --timeout-mode, --wall and --if are refused (the firmware's side\n"
    "                       sends every drive a frame every tick: no drive can time out)\n"
    "  --steps N            stop after N impacts (default 0: no limit)\n"
    "  --ticks N            stop after N plant ticks (default 0: no limit)\n"
    "  --log FILE           one CSV row per tick (biped-sim's columns)\n"
    "  --timeout-mode M     limp | damp | disarm (drive command timeout, 25 ms)\n"
    "  --drop F             drop each reply with probability F (0..1, seeded)\n"
    "  --seed N             seed of --drop, a whole number 0..2^64-1 (default 1)\n"
    "  --drop-burst T:L     drop every reply in plant ticks T .. T+L-1\n"
    "  --fault T:D:C        at tick T drive D (1 or 2) raises fault code C (1..255)\n"
    "  --quiet              no table; no summary on stderr\n"
    "  Initial state: GAIT_DEFAULT's periodic orbit just after an impact (fixed point of the\n"
    "  restricted Poincare map, gait_zd_analyse), leg A in stance at x = 0.\n"
    "  The run ends at SIGINT/SIGTERM, --steps or --ticks (on a bus the drives keep answering\n"
    "  after a fall, the plant frozen; --in-process ends at a fall). Exit 1 if it fell.\n";

typedef struct {
    const char *ifname, *log_path;
    int lockstep, in_process, quiet;
    long ticks, steps;
    drive_timeout_mode_t tmode;
    double drop;
    unsigned long seed;
    long burst_t, burst_len;
    long fault_t;
    int fault_drive, fault_code;
    const char *bus_only, *bus_why; /* the first option given that only a bus run has, and why */
} opts_t;

static volatile sig_atomic_t g_stop;
static void on_signal(int s) { (void)s; g_stop = 1; }

/* The accepted values of each option with a value, for the messages. */
static const char *want_of(const char *opt)
{
    static const struct {
        const char *opt, *want;
    } W[] = {
        {"--if", "an interface name of 1..15 characters"},
        {"--log", "a file name"},
        {"--ticks", "a whole number in [0, 1e9]"},
        {"--steps", "a whole number in [0, 1e9]"},
        {"--seed", "a whole number 0..18446744073709551615"},
        {"--drop", "a probability in [0, 1]"},
        {"--timeout-mode", "limp, damp or disarm"},
        {"--drop-burst", "T:L, whole numbers in [0, 1e9] (plant ticks T .. T+L-1)"},
        {"--fault", "T:D:C with a tick T >= 0, a drive D of 1 or 2 and a code C in 1..255"},
    };
    for (size_t i = 0; i < sizeof W / sizeof W[0]; i++)
        if (!strcmp(opt, W[i].opt)) return W[i].want;
    return "see --help";
}

static int bad(const char *opt, const char *val)
{
    fprintf(stderr, "biped-drives: %s: bad value '%s' (want %s)\n", opt, val ? val : "(missing)", want_of(opt));
    return 2;
}

/* v is a whole number in [0, hi] in the commands' shared syntax (lineio_number: decimal, no
 * blanks, no hex, not empty). 0, or 1 (bad). */
static int parse_long(const char *v, long hi, long *out)
{
    double x = 0.0;
    if (lineio_number(v, &x) != LINEIO_OK || !(x >= 0.0 && x <= (double)hi) || x != floor(x)) return 1;
    *out = (long)x;
    return 0;
}

/* v is exactly n whole numbers in [0, hi] separated by ':' ("T:L", "T:D:C"). 0, or 1 (bad). */
static int parse_fields(const char *v, int n, long hi, long out[])
{
    char buf[64];
    if (strlen(v) >= sizeof buf) return 1;
    memcpy(buf, v, strlen(v) + 1);
    char *p = buf;
    for (int k = 0; k < n; k++) {
        char *c = strchr(p, ':');
        if ((c != NULL) != (k + 1 < n)) return 1; /* a ':' after every field but the last */
        if (c != NULL) *c = '\0';
        if (parse_long(p, hi, &out[k]) != 0) return 1;
        p = c + 1;
    }
    return 0;
}

/* A whole number of decimal digits only (not empty, no sign, no blanks), up to ULONG_MAX
 * (2^64 - 1 here). 0 or 1 (bad). */
static int parse_seed(const char *v, unsigned long *out)
{
    if (v[0] == '\0') return 1;
    for (const char *c = v; *c; c++)
        if (*c < '0' || *c > '9') return 1;
    char *end = NULL;
    errno = 0;
    *out = strtoul(v, &end, 10);
    return errno != 0 || *end != '\0';
}

static void bus_only(opts_t *o, const char *opt, const char *why)
{
    if (o->bus_only == NULL) o->bus_only = opt, o->bus_why = why;
}

static int parse(int argc, char **argv, opts_t *o)
{
    *o = (opts_t){.ifname = "vcan0", .lockstep = 1, .tmode = DRIVE_TIMEOUT_LIMP, .seed = 1, .burst_t = -1, .fault_t = -1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { fputs(USAGE, stdout); exit(outcheck_exit("biped-drives", 0, 1)); }
        else if (!strcmp(a, "--lockstep")) { o->lockstep = 1; continue; }
        else if (!strcmp(a, "--wall")) {
            o->lockstep = 0;
            bus_only(o, a, "in-process the plant advances one tick per exchange, never by the clock");
            continue;
        }
        else if (!strcmp(a, "--in-process")) { o->in_process = 1; continue; }
        else if (!strcmp(a, "--quiet")) { o->quiet = 1; continue; }
        else if (!v) return bad(a, v);
        else if (!strcmp(a, "--if")) {
            if (v[0] == '\0' || strlen(v) >= IFNAMSIZ) return bad(a, v);
            o->ifname = v;
            bus_only(o, a, "in-process no interface is used");
        }
        else if (!strcmp(a, "--log")) o->log_path = v;
        else if (!strcmp(a, "--ticks")) { if (parse_long(v, 1000000000L, &o->ticks)) return bad(a, v); }
        else if (!strcmp(a, "--steps")) { if (parse_long(v, 1000000000L, &o->steps)) return bad(a, v); }
        else if (!strcmp(a, "--seed")) { if (parse_seed(v, &o->seed)) return bad(a, v); }
        else if (!strcmp(a, "--drop")) {
            if (lineio_number(v, &o->drop) != LINEIO_OK || !(o->drop >= 0 && o->drop <= 1)) return bad(a, v);
        } else if (!strcmp(a, "--timeout-mode")) {
            if (!strcmp(v, "limp")) o->tmode = DRIVE_TIMEOUT_LIMP;
            else if (!strcmp(v, "damp")) o->tmode = DRIVE_TIMEOUT_DAMP;
            else if (!strcmp(v, "disarm")) o->tmode = DRIVE_TIMEOUT_DISARM;
            else return bad(a, v);
            bus_only(o, a, "in-process no drive can time out: the firmware's side sends every drive a frame every "
                           "tick and nothing drops commands");
        } else if (!strcmp(a, "--drop-burst")) {
            long f[2];
            if (parse_fields(v, 2, 1000000000L, f) != 0) return bad(a, v);
            o->burst_t = f[0], o->burst_len = f[1];
        } else if (!strcmp(a, "--fault")) {
            long f[3];
            if (parse_fields(v, 3, 1000000000L, f) != 0 || f[1] < 1 || f[1] > 2 || f[2] < 1 || f[2] > 255) return bad(a, v);
            o->fault_t = f[0], o->fault_drive = (int)f[1], o->fault_code = (int)f[2];
        } else {
            fprintf(stderr, "biped-drives: unknown option '%s' (argument %d; see --help)\n", a, i);
            return 2;
        }
        i++;
    }
    if (o->in_process && o->bus_only) {
        fprintf(stderr, "biped-drives: %s applies to a bus run only, not with --in-process: %s\n", o->bus_only,
                o->bus_why);
        return 2;
    }
    return 0;
}

/* splitmix64 -> [0, 1): the --drop draws (same seed = same drops) */
static double rng01(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

/* Whether the reply a drive just built in plant tick `tick` is lost: inside --drop-burst, else
 * one --drop draw per reply, in reply order (the same rule and draws on a bus and in-process). */
static int drop_reply(const opts_t *o, long tick, uint64_t *rng)
{
    return (o->burst_t >= 0 && tick >= o->burst_t && tick < o->burst_t + o->burst_len) ||
           (o->drop > 0 && rng01(rng) < o->drop);
}

/* --fault T:D:C on the far side's drives: raised at tick T after that tick's replies. */
static void schedule_fault(const opts_t *o, drive_t drv[2])
{
    if (o->fault_t >= 0)
        drive_schedule_fault(&drv[o->fault_drive - 1], (uint64_t)o->fault_t * CAN_CFG_TICK_US, (uint8_t)o->fault_code);
}

/* ---- the world: plant, report, stop rules --------------------------------------------- */

typedef struct {
    plant_t plant;
    sim_report_t rep;
    long tick;
    int fell;
    char stop[160];
} world_t;

/* GAIT_DEFAULT's orbit just after an impact: q- = (theta1-, b_swing(1), b_torso(1)),
 * dq- = (1, M (a_M - a_M-1) s', ...) dtheta1- at the Poincare fixed point, then eqs 7-8. */
static int default_init(const model_params_t *mp, plant_state_t *s0)
{
    const gait_fx_t *fx = &GAIT_DEFAULT;
    gait_t g;
    memset(&g, 0, sizeof g);
    g.degree = fx->degree;
    for (int k = 0; k < 2; k++)
        for (int i = 0; i <= fx->degree; i++) g.alpha_rad[k][i] = ldexp((double)fx->alpha_rad[k][i], -29);
    g.theta1_plus_rad = ldexp((double)fx->theta1_plus_rad, -29);
    g.theta1_minus_rad = ldexp((double)fx->theta1_minus_rad, -29);
    gait_zd_t zd;
    if (gait_zd_analyse(&g, mp, 400, &zd) != 0 || !zd.ok) {
        fprintf(stderr, "biped-drives: GAIT_DEFAULT has no periodic orbit (%s)\n", zd.why);
        return -1;
    }
    int M = g.degree;
    double sdot = 1.0 / (g.theta1_minus_rad - g.theta1_plus_rad), w = zd.dtheta1_minus_rad_s;
    double qm[3] = {g.theta1_minus_rad, g.alpha_rad[1][M], g.alpha_rad[0][M]};
    double dqm[3] = {w, M * (g.alpha_rad[1][M] - g.alpha_rad[1][M - 1]) * sdot * w,
                     M * (g.alpha_rad[0][M] - g.alpha_rad[0][M - 1]) * sdot * w};
    double imp[2];
    memset(s0, 0, sizeof *s0);
    if (model_impact(mp, qm, dqm, s0->q_rad, s0->dq_rad_s, imp) != MODEL_OK) return -1;
    s0->stance_leg = PLANT_LEG_A;
    return 0;
}

static int world_init(world_t *w, const opts_t *o)
{
    memset(w, 0, sizeof *w);
    plant_config_t pc;
    plant_config_default(&pc);
    plant_state_t s0;
    if (default_init(&pc.model, &s0) != 0) return -1;
    if (plant_init(&w->plant, &pc, &s0) != PLANT_OK) {
        fprintf(stderr, "biped-drives: %s\n", plant_fall_message(&w->plant));
        return -1;
    }
    char err[300];
    if (sim_report_open(&w->rep, o->log_path, o->quiet ? NULL : stdout, false, err, sizeof err) != 0) {
        fprintf(stderr, "biped-drives: %s\n", err);
        return -1;
    }
    sim_report_table_header(&w->rep);
    return 0;
}

static void world_row(world_t *w, const double tau[2])
{
    sim_tick_info_t ti = {.tick = (uint64_t)w->tick, .t_s = 1e-3 * (double)w->tick, .tau_nm = {tau[0], tau[1]}};
    sim_report_tick(&w->rep, &w->plant, &ti, NULL);
}

/* One plant tick with tau held; 1 when the run is over. */
static int world_step(world_t *w, const opts_t *o, const double tau[2])
{
    if (plant_step(&w->plant, CAN_CFG_TICK_US * 1e-6, tau) == PLANT_FALLEN && !w->fell) {
        w->fell = 1;
        fprintf(stderr, "biped-drives: tick %ld: the walker fell: %s\n", w->tick, plant_fall_message(&w->plant));
        /* in-process the run ends; on a bus the drives keep answering (state frozen) */
        if (o->in_process) snprintf(w->stop, sizeof w->stop, "fall: %.140s", plant_fall_message(&w->plant));
    }
    w->tick++;
    world_row(w, tau);
    unsigned n = plant_impact_count(&w->plant);
    if (o->steps > 0 && n >= (unsigned long)o->steps)
        snprintf(w->stop, sizeof w->stop, "walked %u steps in %.3f s", n, 1e-3 * (double)w->tick);
    else if (o->ticks > 0 && w->tick >= o->ticks)
        snprintf(w->stop, sizeof w->stop, "%ld ticks", w->tick);
    return w->stop[0] != '\0';
}

static int world_end(world_t *w)
{
    if (!w->stop[0]) snprintf(w->stop, sizeof w->stop, "stopped by a signal at tick %ld", w->tick);
    sim_report_summary(&w->rep, &w->plant, w->stop);
    char err[300];
    if (sim_report_close(&w->rep, err, sizeof err) != 0) {
        fprintf(stderr, "biped-drives: %s\n", err);
        return 2; /* the log is incomplete: a failure, whatever the walk did */
    }
    fflush(stdout);
    return w->fell;
}

/* ---- the reference run: firmware + in-memory transport ------------------------------------ */

/* The loop of fw_run with fw_tick's HAL calls on the in-memory transport; FW_CMD_WALK as
 * soon as the firmware is IDLE (as biped-fwcan does). */
static int run_in_process(world_t *w, const opts_t *o)
{
    static fw_t fw;
    fw_config_t fc = fw_config_default();
    if (fw_init(&fw, &fc, &GAIT_DEFAULT) != FW_OK) return 1;
    static hal_sim_wire_t wire;
    hal_sim_wire_init(&wire, CAN_CFG_TICK_US, 0, NULL);
    schedule_fault(o, wire.far.drv);
    uint64_t rng = o->seed;
    uint32_t dropped = 0;
    bool on = false, walked = false;
    double tau[2] = {0, 0};
    world_row(w, tau);
    for (int done = 0; !done && !g_stop;) {
        uint64_t t_us = (uint64_t)w->tick * CAN_CFG_TICK_US;
        hal_sim_wire_exchange(&wire, &w->plant, t_us, tau);
        /* the replies of this tick (the drives' order, then the IMU frame, which is never
         * dropped) lose what --drop / --drop-burst say, as on a bus */
        can_frame8_t f, keep[CAN_MEM_CAP];
        unsigned n = 0;
        while (n < CAN_MEM_CAP && can_mem_pop(&wire.to_host, &f)) {
            if (f.id == CAN_CFG_ID_MASTER && drop_reply(o, w->tick, &rng)) {
                dropped++;
                wire.frames_on_bus--; /* counted as crossing; it did not */
            } else {
                keep[n++] = f;
            }
        }
        for (unsigned k = 0; k < n; k++) (void)can_mem_push(&wire.to_host, &keep[k]);
        done = world_step(w, o, tau);
        uint64_t now_us = (uint64_t)w->tick * CAN_CFG_TICK_US;
        hal_sim_wire_receive(&wire, t_us, now_us);
        hal_sensors_t sn;
        hal_sim_wire_sensors(&wire, now_us, &sn);
        q9_22_t tq[HAL_NLEGS];
        (void)fw_step(&fw, &sn, now_us, tq);
        bool want = fw_drives_wanted(&fw);
        if (want != on && hal_sim_wire_enable(&wire, want, now_us) == HAL_OK) on = want;
        if (want && on) (void)hal_sim_wire_write(&wire, tq);
        fw_telemetry_t tel;
        fw_get_telemetry(&fw, &tel);
        if (tel.state == FW_STATE_IDLE && !walked) walked = fw_command(&fw, FW_CMD_WALK) == FW_OK;
    }
    fw_telemetry_t tel;
    fw_get_telemetry(&fw, &tel);
    const drive_t *d = wire.far.drv;
    if (!o->quiet)
        fprintf(stderr,
                "biped-drives: in-process: ticks=%ld fw_state=%s fw_fault=%s mode=%s cause=%s frames=%u "
                "replies_dropped=%u A{state=%s fault=%u} B{state=%s fault=%u}\n",
                w->tick, fw_state_name(tel.state), fw_fault_name(tel.last_fault_code),
                can_policy_mode_name(wire.pol.mode), can_policy_cause_name(wire.pol.cause), wire.frames_on_bus,
                dropped, drive_state_name(d[0].state), d[0].fault, drive_state_name(d[1].state), d[1].fault);
    return world_end(w);
}

/* ---- the SocketCAN side --------------------------------------------------------------- */

static int open_can(const char *ifname)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        fprintf(stderr, "biped-drives: %s: socket(PF_CAN): %s%s\n", ifname, strerror(errno),
                errno == EAFNOSUPPORT ? " (this kernel has no CAN; see tests/vcan/vm.sh)" : "");
        return -1;
    }
    unsigned idx = if_nametoindex(ifname);
    if (idx == 0) {
        fprintf(stderr, "biped-drives: %s: no such interface: %s\n", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    /* Our two command IDs, any DLC (the drives count wrong DLCs), no EFF/RTR look-alikes. */
    const canid_t m = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    struct can_filter flt[2] = {{.can_id = CAN_CFG_ID_DRIVE_A, .can_mask = m}, {.can_id = CAN_CFG_ID_DRIVE_B, .can_mask = m}};
    struct sockaddr_can addr = {.can_family = AF_CAN, .can_ifindex = (int)idx};
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, sizeof flt) < 0 ||
        bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        fprintf(stderr, "biped-drives: %s: setsockopt/bind: %s\n", ifname, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

static uint32_t g_tx_ok, g_tx_drop, g_tx_err;

static void send_frame(int fd, const can_frame8_t *f)
{
    struct can_frame cf = {.can_id = f->id, .len = f->dlc};
    memcpy(cf.data, f->data, 8);
    ssize_t n = write(fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) g_tx_ok++;
    else if (n < 0 && (errno == ENOBUFS || errno == EAGAIN)) g_tx_drop++;
    else g_tx_err++;
}

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

typedef struct {
    int fd;
    can_mem_far_t far;
    uint64_t rng;
    uint32_t rx, dropped;
    int got[2];
} bus_t;

/* Drain the socket: every command gets its reply (unless dropped). */
static int bus_drain(bus_t *b, world_t *w, const opts_t *o, uint64_t now_us)
{
    for (int k = 0; k < 64; k++) {
        struct can_frame cf;
        ssize_t n = read(b->fd, &cf, sizeof cf);
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
        if (n < 0) { fprintf(stderr, "biped-drives: %s: read: %s\n", o->ifname, strerror(errno)); return -1; }
        if (n != (ssize_t)sizeof cf) continue;
        b->rx++;
        can_frame8_t f = {.id = cf.can_id, .dlc = cf.len > 8 ? 8 : cf.len};
        memcpy(f.data, cf.data, f.dlc);
        can_frame8_t rep;
        int i = can_mem_far_on_frame(&b->far, &w->plant, &f, now_us, &rep);
        if (i < 0) continue;
        b->got[i] = 1;
        if (drop_reply(o, w->tick, &b->rng)) b->dropped++;
        else send_frame(b->fd, &rep);
    }
    return 0;
}

static int run_can(world_t *w, const opts_t *o)
{
    static bus_t b;
    b.fd = open_can(o->ifname);
    if (b.fd < 0) return 2;
    drive_config_t dc[2];
    for (int i = 0; i < 2; i++) {
        drive_config_default(&dc[i], i == 0 ? CAN_CFG_ID_DRIVE_A : CAN_CFG_ID_DRIVE_B);
        dc[i].timeout_mode = o->tmode;
    }
    can_mem_far_init(&b.far, dc);
    schedule_fault(o, b.far.drv);
    b.rng = o->seed;
    double tau[2] = {0, 0};
    world_row(w, tau);
    uint64_t t0 = mono_us();
    for (int done = 0; !done && !g_stop;) {
        uint64_t now_us = o->lockstep ? (uint64_t)w->tick * CAN_CFG_TICK_US : mono_us() - t0;
        uint64_t due = (uint64_t)(w->tick + 1) * CAN_CFG_TICK_US;
        int timeout_ms = o->lockstep ? 1000 : (now_us >= due ? 0 : (int)((due - now_us + 999) / 1000u));
        struct pollfd pfd = {.fd = b.fd, .events = POLLIN};
        int pr = poll(&pfd, 1, timeout_ms);
        if (pr < 0 && errno != EINTR) { fprintf(stderr, "biped-drives: %s: poll: %s\n", o->ifname, strerror(errno)); break; }
        uint64_t t_us = (uint64_t)w->tick * CAN_CFG_TICK_US;
        if (pr > 0 && bus_drain(&b, w, o, t_us) < 0) break;
        int step = o->lockstep ? (b.got[0] && b.got[1]) : mono_us() - t0 >= due;
        if (!step) continue;
        /* End of a tick: the IMU reports the state the replies reported, then the plant moves. */
        can_frame8_t imu;
        can_mem_far_imu(&b.far, &w->plant, &imu);
        send_frame(b.fd, &imu);
        can_mem_far_torques(&b.far, &w->plant, t_us, CAN_CFG_TICK_US * 1e-6, tau);
        done = world_step(w, o, tau);
        b.got[0] = b.got[1] = 0;
    }
    const drive_t *d = b.far.drv;
    if (!o->quiet)
        fprintf(stderr,
                "biped-drives: %s: ticks=%ld rx=%u replies_dropped=%u tx=%u tx_dropped=%u tx_err=%u "
                "A{state=%s fault=%u replies=%u ignored=%u applied=%u timeouts=%u} "
                "B{state=%s fault=%u replies=%u ignored=%u applied=%u timeouts=%u} steps=%u\n",
                o->ifname, w->tick, b.rx, b.dropped, g_tx_ok, g_tx_drop, g_tx_err, drive_state_name(d[0].state),
                d[0].fault, d[0].n_replies, d[0].n_ignored, d[0].n_applied, d[0].n_timeouts, drive_state_name(d[1].state),
                d[1].fault, d[1].n_replies, d[1].n_ignored, d[1].n_applied, d[1].n_timeouts,
                plant_impact_count(&w->plant));
    close(b.fd);
    int fell = world_end(w);
    return g_tx_err ? 2 : fell;
}

int main(int argc, char **argv)
{
    opts_t o;
    int rc = parse(argc, argv, &o);
    if (rc) return rc;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    static world_t w;
    if (world_init(&w, &o) != 0) return 2;
    return outcheck_exit("biped-drives", o.in_process ? run_in_process(&w, &o) : run_can(&w, &o), 2);
}
