/* cmd_drives.c - biped-drives: both drive stand-ins, a plant and the torso IMU node on a SocketCAN interface */
/* SPDX-License-Identifier: MIT */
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

#include "can_config.h"
#include "can_imu.h"
#include "drive.h"

static const char USAGE[] =
    "usage: biped-drives [options]\n"
    "  Runs the two hip drive stand-ins (IDs 0x001, 0x002), a plant and the torso IMU node\n"
    "  (ID 0x080) on a CAN interface; replies go to 0x000 (docs/can.md).\n"
    "  --if NAME            interface (default vcan0)\n"
    "  --lockstep           the plant advances one 1 ms tick when both drives got a frame (default)\n"
    "  --wall               the plant advances every 1 ms of wall-clock time\n"
    "  --ticks N            stop after N plant ticks (default 0: until SIGINT/SIGTERM)\n"
    "  --timeout-mode M     limp | damp | disarm (drive command timeout, 25 ms)\n"
    "  --drop F             drop each reply with probability F (0..1, seeded)\n"
    "  --seed N             seed of --drop (default 1)\n"
    "  --drop-burst T:L     drop every reply in plant ticks T .. T+L-1\n"
    "  --fault T:D:C        at tick T drive D (1 or 2) raises fault code C (1..255)\n"
    "  --quiet              no summary on stderr\n"
    "  Plant: each hip joint a rotor J = 0.1 kg m^2 with viscous b = 0.5 N m s/rad\n"
    "  (J phi'' = tau - b phi'); IMU pitch 0.1 sin(pi t) rad; contact A down, B up.\n";

typedef struct {
    const char *ifname;
    int lockstep;
    long ticks;
    drive_timeout_mode_t tmode;
    double drop;
    unsigned long seed;
    long burst_t, burst_len;
    long fault_t;
    int fault_drive, fault_code;
    int quiet;
} opts_t;

static volatile sig_atomic_t g_stop;
static void on_signal(int s) { (void)s; g_stop = 1; }

static int bad(const char *opt, const char *val)
{
    fprintf(stderr, "biped-drives: bad value '%s' for %s (see --help)\n", val ? val : "(missing)", opt);
    return 2;
}

static int parse(int argc, char **argv, opts_t *o)
{
    *o = (opts_t){.ifname = "vcan0", .lockstep = 1, .tmode = DRIVE_TIMEOUT_LIMP, .seed = 1, .burst_t = -1, .fault_t = -1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { fputs(USAGE, stdout); exit(0); }
        else if (!strcmp(a, "--lockstep")) o->lockstep = 1;
        else if (!strcmp(a, "--wall")) o->lockstep = 0;
        else if (!strcmp(a, "--quiet")) o->quiet = 1;
        else if (!v) return bad(a, v);
        else if (!strcmp(a, "--if")) { if (strlen(v) >= IFNAMSIZ) return bad(a, v); o->ifname = v; i++; }
        else if (!strcmp(a, "--ticks")) { o->ticks = strtol(v, &end, 10); if (*end || o->ticks < 0) return bad(a, v); i++; }
        else if (!strcmp(a, "--seed")) { o->seed = strtoul(v, &end, 10); if (*end) return bad(a, v); i++; }
        else if (!strcmp(a, "--drop")) { o->drop = strtod(v, &end); if (*end || !(o->drop >= 0 && o->drop <= 1)) return bad(a, v); i++; }
        else if (!strcmp(a, "--timeout-mode")) {
            if (!strcmp(v, "limp")) o->tmode = DRIVE_TIMEOUT_LIMP;
            else if (!strcmp(v, "damp")) o->tmode = DRIVE_TIMEOUT_DAMP;
            else if (!strcmp(v, "disarm")) o->tmode = DRIVE_TIMEOUT_DISARM;
            else return bad(a, v);
            i++;
        } else if (!strcmp(a, "--drop-burst")) {
            if (sscanf(v, "%ld:%ld", &o->burst_t, &o->burst_len) != 2 || o->burst_t < 0 || o->burst_len < 0) return bad(a, v);
            i++;
        } else if (!strcmp(a, "--fault")) {
            if (sscanf(v, "%ld:%d:%d", &o->fault_t, &o->fault_drive, &o->fault_code) != 3 || o->fault_t < 0 ||
                o->fault_drive < 1 || o->fault_drive > 2 || o->fault_code < 1 || o->fault_code > 255)
                return bad(a, v);
            i++;
        } else {
            fprintf(stderr, "biped-drives: unknown option '%s' (see --help)\n", a);
            return 2;
        }
    }
    return 0;
}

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

typedef struct {
    double phi_rad[2], dphi_rad_s[2];
    double t_s;
} plant_t;

static void plant_step(plant_t *p, const double tau_nm[2], double dt_s)
{
    for (int i = 0; i < 2; i++) { /* semi-implicit Euler of J phi'' = tau - b phi' */
        p->dphi_rad_s[i] += dt_s * (tau_nm[i] - 0.5 * p->dphi_rad_s[i]) / 0.1;
        p->phi_rad[i] += dt_s * p->dphi_rad_s[i];
    }
    p->t_s += dt_s;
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

static void send_imu(int fd, const plant_t *p, uint8_t counter)
{
    const double pi = 3.14159265358979323846;
    can_imu_msg_t m = {.pitch_rad = (int32_t)lrint(ldexp(0.1 * sin(pi * p->t_s), 29)),
                       .pitch_rate_rad_s = (int32_t)lrint(ldexp(0.1 * pi * cos(pi * p->t_s), 26)),
                       .counter = counter, .status = CAN_IMU_STATUS_CONTACT_A | CAN_IMU_STATUS_CONTACT_VALID};
    can_frame8_t f;
    can_imu_pack(&m, &f);
    send_frame(fd, &f);
}

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

int main(int argc, char **argv)
{
    opts_t o;
    int rc = parse(argc, argv, &o);
    if (rc) return rc;
    int fd = open_can(o.ifname);
    if (fd < 0) return 1;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    drive_t drv[2];
    for (int i = 0; i < 2; i++) {
        drive_config_t c;
        drive_config_default(&c, i == 0 ? CAN_CFG_ID_DRIVE_A : CAN_CFG_ID_DRIVE_B);
        c.timeout_mode = o.tmode;
        drive_init(&drv[i], &c);
    }
    plant_t pl = {{0, 0}, {0, 0}, 0};
    long tick = 0;
    uint32_t dropped = 0, rx = 0;
    int got[2] = {0, 0};
    uint8_t counter = 0;
    srand((unsigned)o.seed);
    uint64_t t0 = mono_us();
    while (!g_stop && (o.ticks == 0 || tick < o.ticks)) {
        uint64_t now_us = o.lockstep ? (uint64_t)tick * CAN_CFG_TICK_US : mono_us() - t0;
        int timeout_ms = o.lockstep ? 1000 : (int)(((uint64_t)(tick + 1) * CAN_CFG_TICK_US - now_us) / 1000u);
        struct pollfd pfd = {.fd = fd, .events = POLLIN};
        int pr = poll(&pfd, 1, timeout_ms < 0 ? 0 : timeout_ms);
        if (pr < 0 && errno != EINTR) { fprintf(stderr, "biped-drives: %s: poll: %s\n", o.ifname, strerror(errno)); break; }
        for (int k = 0; k < 64 && pr > 0; k++) {
            struct can_frame cf;
            ssize_t n = read(fd, &cf, sizeof cf);
            if (n < 0 && (errno == EAGAIN || errno == EINTR)) break;
            if (n < 0) { fprintf(stderr, "biped-drives: %s: read: %s\n", o.ifname, strerror(errno)); g_stop = 1; break; }
            if (n != (ssize_t)sizeof cf) continue;
            rx++;
            can_frame8_t f = {.id = cf.can_id, .dlc = cf.len > 8 ? 8 : cf.len};
            memcpy(f.data, cf.data, f.dlc);
            for (int i = 0; i < 2; i++) {
                drive_set_measured(&drv[i], pl.phi_rad[i], pl.dphi_rad_s[i]);
                can_frame8_t rep;
                if (!drive_on_frame(&drv[i], &f, now_us, &rep)) continue;
                got[i] = 1;
                int drop = (o.burst_t >= 0 && tick >= o.burst_t && tick < o.burst_t + o.burst_len) ||
                           (o.drop > 0 && (double)rand() / RAND_MAX < o.drop);
                if (drop) dropped++;
                else send_frame(fd, &rep);
            }
        }
        now_us = o.lockstep ? (uint64_t)tick * CAN_CFG_TICK_US : mono_us() - t0;
        int step = o.lockstep ? (got[0] && got[1]) : now_us >= (uint64_t)(tick + 1) * CAN_CFG_TICK_US;
        if (!step) continue;
        /* End of a tick: the IMU reports the state the replies reported, then the plant moves. */
        send_imu(fd, &pl, counter);
        counter = (uint8_t)((counter + 1u) & 0xFu);
        if (tick == o.fault_t) drive_inject_fault(&drv[o.fault_drive - 1], (uint8_t)o.fault_code);
        double tau[2];
        for (int i = 0; i < 2; i++) {
            drive_set_measured(&drv[i], pl.phi_rad[i], pl.dphi_rad_s[i]);
            tau[i] = drive_torque_nm(&drv[i], now_us);
            drive_step_thermal(&drv[i], CAN_CFG_TICK_US * 1e-6);
        }
        plant_step(&pl, tau, CAN_CFG_TICK_US * 1e-6);
        got[0] = got[1] = 0;
        tick++;
    }
    if (!o.quiet)
        fprintf(stderr,
                "biped-drives: %s: ticks=%ld rx=%u replies_dropped=%u tx=%u tx_dropped=%u tx_err=%u "
                "A{state=%s fault=%u replies=%u ignored=%u applied=%u timeouts=%u} "
                "B{state=%s fault=%u replies=%u ignored=%u applied=%u timeouts=%u} phi=(%.6f, %.6f)\n",
                o.ifname, tick, rx, dropped, g_tx_ok, g_tx_drop, g_tx_err, drive_state_name(drv[0].state),
                drv[0].fault, drv[0].n_replies, drv[0].n_ignored, drv[0].n_applied, drv[0].n_timeouts,
                drive_state_name(drv[1].state), drv[1].fault, drv[1].n_replies, drv[1].n_ignored, drv[1].n_applied,
                drv[1].n_timeouts, pl.phi_rad[0], pl.phi_rad[1]);
    close(fd);
    return g_tx_err ? 1 : 0;
}
