/* hal_socketcan.c - the hal.h backend over SocketCAN CAN_RAW: drain, compute, send; fault policy in can_policy.c */
/* SPDX-License-Identifier: MIT */
#include "hal/socketcan/hal_socketcan.h"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include "hal/can/can_config.h"
#include "hal/hal.h"

static hal_socketcan_config_t g_cfg = {.ifname = "vcan0", .lockstep = false, .lockstep_timeout_ms = 200};
static int g_fd = -1;
static uint32_t g_period_us;
static uint64_t g_tick;            /* ticks since hal_init */
static uint64_t g_t0_ns;           /* CLOCK_MONOTONIC at hal_init */
static can_policy_t g_pol;
static bool g_sent_this_tick;
static q9_22_t g_torque_nm[HAL_NLEGS];
static can_policy_mode_t g_logged_mode;
static uint8_t g_op_code; /* a valid operator command not yet taken (0: none) */
static uint32_t g_op_frames, g_op_bad;
static hal_socketcan_timing_t g_timing;

static uint64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

void hal_socketcan_configure(const hal_socketcan_config_t *cfg)
{
    g_cfg = *cfg;
    if (!g_cfg.ifname) g_cfg.ifname = "vcan0";
    if (g_cfg.lockstep_timeout_ms == 0) g_cfg.lockstep_timeout_ms = 200;
}

const can_policy_t *hal_socketcan_policy(void) { return &g_pol; }

uint64_t hal_time_now_us(void)
{
    if (g_cfg.lockstep) return g_tick * g_period_us;
    return (mono_ns() - g_t0_ns) / 1000u;
}

static hal_err_t open_socket(void)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        fprintf(stderr, "hal_socketcan: %s: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s%s\n", g_cfg.ifname, strerror(errno),
                errno == EAFNOSUPPORT ? " (this kernel has no CAN; see docs/can.md, tests/vcan/vm.sh)" : "");
        return HAL_ERR_IO;
    }
    unsigned idx = if_nametoindex(g_cfg.ifname);
    if (idx == 0) {
        fprintf(stderr, "hal_socketcan: %s: no such interface (if_nametoindex: %s); create it: "
                        "ip link add dev vcan0 type vcan && ip link set up vcan0\n", g_cfg.ifname, strerror(errno));
        close(fd);
        return HAL_ERR_IO;
    }
    const canid_t m = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG; /* standard data frames only */
    /* replies, IMU, and our own command IDs: only another node's frames can arrive with those
     * (a socket does not receive its own frames): a spoofed command, counted */
    struct can_filter flt[5] = {{.can_id = CAN_CFG_ID_MASTER, .can_mask = m}, {.can_id = CAN_CFG_ID_IMU, .can_mask = m},
                                {.can_id = CAN_CFG_ID_DRIVE_A, .can_mask = m}, {.can_id = CAN_CFG_ID_DRIVE_B, .can_mask = m},
                                {.can_id = CAN_CFG_ID_OPERATOR, .can_mask = m}};
    can_err_mask_t err = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED;
    int one = 1;
    struct sockaddr_can addr = {.can_family = AF_CAN, .can_ifindex = (int)idx};
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, sizeof flt) < 0 ||
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err, sizeof err) < 0 ||
        setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0) {
        fprintf(stderr, "hal_socketcan: %s: setsockopt: %s\n", g_cfg.ifname, strerror(errno));
        close(fd);
        return HAL_ERR_IO;
    }
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        fprintf(stderr, "hal_socketcan: %s: bind: %s\n", g_cfg.ifname, strerror(errno));
        close(fd);
        return HAL_ERR_IO;
    }
    g_fd = fd;
    return HAL_OK;
}

hal_err_t hal_init(uint32_t tick_period_us)
{
    if (tick_period_us < 100u || tick_period_us > 100000u) return HAL_ERR_ARG;
    g_period_us = tick_period_us;
    g_tick = 0;
    g_t0_ns = mono_ns();
    g_sent_this_tick = false;
    memset(&g_timing, 0, sizeof g_timing);
    memset(g_torque_nm, 0, sizeof g_torque_nm);
    can_policy_config_t pc;
    can_policy_config_default(&pc);
    can_policy_init(&g_pol, &pc, 0);
    g_logged_mode = CAN_POLICY_OK;
    if (g_fd >= 0) close(g_fd);
    g_fd = -1;
    return open_socket();
}

static void send_frame(const can_frame8_t *f)
{
    struct can_frame cf = {.can_id = f->id, .len = f->dlc};
    memcpy(cf.data, f->data, 8);
    ssize_t n = write(g_fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        g_pol.st.tx_frames++;
    } else if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
        g_pol.st.tx_dropped++; /* a full queue: drop and count, never retry inside the tick */
    } else {
        fprintf(stderr, "hal_socketcan: %s: write: %s\n", g_cfg.ifname, n < 0 ? strerror(errno) : "short write");
        g_pol.st.tx_dropped++;
        can_policy_go_safe(&g_pol, CAN_POLICY_CAUSE_IO);
    }
}

/* Step 3 of the tick: one frame per drive, non-blocking. */
static void send_tick(void)
{
    can_policy_tx_t kind = can_policy_next_tx(&g_pol);
    for (unsigned i = 0; i < HAL_NLEGS; i++) {
        can_frame8_t f;
        can_policy_tx_frame(&g_pol, kind, i, g_torque_nm[i], &f);
        send_frame(&f);
    }
    g_sent_this_tick = true;
}

/* Read one frame with its receive timestamp. 1 = got one, 0 = none, -1 = error. */
static int recv_one(can_frame8_t *out, uint64_t *rx_us, bool *is_err)
{
    struct can_frame cf;
    struct iovec iov = {.iov_base = &cf, .iov_len = sizeof cf};
    char ctrl[CMSG_SPACE(sizeof(struct timespec)) + 64];
    struct msghdr msg = {.msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctrl, .msg_controllen = sizeof ctrl};
    ssize_t n = recvmsg(g_fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
        fprintf(stderr, "hal_socketcan: %s: recvmsg: %s\n", g_cfg.ifname, strerror(errno));
        return -1;
    }
    if ((size_t)n < sizeof cf) return 0; /* not a classical frame: ignore */
    *rx_us = hal_time_now_us();
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS && !g_cfg.lockstep) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof ts);
            struct timespec now_rt, now_mono;
            clock_gettime(CLOCK_REALTIME, &now_rt);
            clock_gettime(CLOCK_MONOTONIC, &now_mono);
            /* The kernel stamps in CLOCK_REALTIME: map to our monotonic base. */
            int64_t age_ns = ((int64_t)now_rt.tv_sec - ts.tv_sec) * 1000000000 + (now_rt.tv_nsec - ts.tv_nsec);
            uint64_t mono = (uint64_t)now_mono.tv_sec * 1000000000u + (uint64_t)now_mono.tv_nsec;
            if (age_ns >= 0 && (uint64_t)age_ns < mono - g_t0_ns) *rx_us = (mono - (uint64_t)age_ns - g_t0_ns) / 1000u;
        }
    }
    out->id = cf.can_id;
    out->dlc = cf.len > 8 ? 8 : cf.len;
    memset(out->data, 0, 8);
    memcpy(out->data, cf.data, out->dlc);
    *is_err = (cf.can_id & CAN_ERR_FLAG) != 0;
    return 1;
}

/* Step 1: drain without blocking. Returns true if an IMU frame came (lockstep marker). */
static bool drain(void)
{
    bool imu = false;
    for (unsigned k = 0; k < 256u; k++) {
        can_frame8_t f;
        uint64_t t;
        bool is_err = false;
        int r = recv_one(&f, &t, &is_err);
        if (r == 0) break;
        if (r < 0) {
            can_policy_go_safe(&g_pol, CAN_POLICY_CAUSE_IO);
            break;
        }
        if (is_err) {
            can_policy_error_frame(&g_pol, f.id & CAN_ERR_MASK);
            continue;
        }
        if (f.id == CAN_CFG_ID_OPERATOR) { /* the operator's commands: not the policy's */
            uint8_t c = 0;
            g_op_frames++;
            if (can_proto_operator_decode(&f, &c) == CAN_PROTO_OK) g_op_code = c;
            else g_op_bad++;
            continue;
        }
        if (can_policy_rx(&g_pol, &f, t) == CAN_PROTO_OK && (f.id & CAN_SFF_MASK) == CAN_CFG_ID_IMU) imu = true;
    }
    return imu;
}

static void log_mode(void)
{
    if (g_pol.mode != g_logged_mode && g_cfg.verbose)
        fprintf(stderr, "hal_socketcan: %s: tick %llu: %s -> %s (cause: %s)\n", g_cfg.ifname, (unsigned long long)g_tick,
                can_policy_mode_name(g_logged_mode), can_policy_mode_name(g_pol.mode),
                can_policy_cause_name(g_pol.cause));
    g_logged_mode = g_pol.mode;
}

static hal_err_t wait_lockstep(void)
{
    uint64_t deadline = mono_ns() + (uint64_t)g_cfg.lockstep_timeout_ms * 1000000u;
    for (unsigned k = 0; k < 100000u; k++) {
        if (drain()) return HAL_OK;
        uint64_t now = mono_ns();
        if (now >= deadline) return HAL_ERR_TIMEOUT;
        struct pollfd pfd = {.fd = g_fd, .events = POLLIN};
        int ms = (int)((deadline - now) / 1000000u) + 1;
        if (poll(&pfd, 1, ms) < 0 && errno != EINTR) {
            fprintf(stderr, "hal_socketcan: %s: poll: %s\n", g_cfg.ifname, strerror(errno));
            return HAL_ERR_IO;
        }
    }
    return HAL_ERR_TIMEOUT;
}

hal_err_t hal_wait_next_tick(void)
{
    if (g_fd < 0) return HAL_ERR_STATE;
    if (!g_sent_this_tick) send_tick(); /* the drives are polled every tick */
    hal_err_t rc = HAL_OK;
    g_timing.ticks++;
    if (g_cfg.lockstep) {
        const hal_err_t w = wait_lockstep();
        if (w == HAL_ERR_IO) can_policy_go_safe(&g_pol, CAN_POLICY_CAUSE_IO);
        if (w == HAL_ERR_TIMEOUT) g_timing.lockstep_timeouts++;
        g_tick++;
    } else {
        g_tick++;
        uint64_t due = g_t0_ns + g_tick * (uint64_t)g_period_us * 1000u;
        if (mono_ns() > due) rc = HAL_ERR_TIMEOUT, g_timing.late++;
        struct timespec ts = {.tv_sec = (time_t)(due / 1000000000u), .tv_nsec = (long)(due % 1000000000u)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {}
        const uint64_t woke = mono_ns();
        const uint64_t late_us = woke > due ? (woke - due) / 1000u : 0u;
        g_timing.wake_sum_us += late_us;
        if (late_us > g_timing.wake_max_us) g_timing.wake_max_us = late_us > UINT32_MAX ? UINT32_MAX : (uint32_t)late_us;
        drain();
    }
    can_policy_end_tick(&g_pol, hal_time_now_us());
    log_mode();
    g_sent_this_tick = false;
    return rc;
}

hal_err_t hal_read_sensors(hal_sensors_t *out)
{
    if (!out) return HAL_ERR_ARG;
    can_policy_sensors(&g_pol, hal_time_now_us(), g_period_us, out);
    return HAL_OK;
}

hal_err_t hal_write_torques(const q9_22_t torque_nm[HAL_NLEGS])
{
    if (!torque_nm) return HAL_ERR_ARG;
    if (g_fd < 0) return HAL_ERR_STATE;
    if (g_pol.mode == CAN_POLICY_SAFE || !g_pol.want_motor) return HAL_ERR_STATE;
    if (g_sent_this_tick) return HAL_OK; /* one command per drive per tick */
    for (unsigned i = 0; i < HAL_NLEGS; i++) g_torque_nm[i] = torque_nm[i];
    send_tick();
    return HAL_OK;
}

hal_err_t hal_drives_enable(bool enable)
{
    if (g_fd < 0) return HAL_ERR_STATE;
    if (!enable) memset(g_torque_nm, 0, sizeof g_torque_nm);
    return can_policy_set_motor(&g_pol, enable, hal_time_now_us()) ? HAL_OK : HAL_ERR_STATE;
}

void hal_report_fault(const hal_fault_t *fault)
{
    if (fault && g_cfg.verbose)
        fprintf(stderr, "hal_socketcan: %s: firmware fault %u at %llu us\n", g_cfg.ifname, (unsigned)fault->code,
                (unsigned long long)fault->time_us);
}

hal_cmd_t hal_take_command(void)
{
    const uint8_t c = g_op_code;
    g_op_code = 0u;
    if (c == CAN_CFG_OP_REENABLE) hal_socketcan_reenable(); /* the SAFE latch first, then the firmware's */
    return (hal_cmd_t)c; /* can_proto_operator_decode: 0 (none) or a code of hal_cmd_t */
}

void hal_socketcan_queue_command(hal_cmd_t cmd) { g_op_code = (uint8_t)cmd; }

void hal_socketcan_operator_counts(uint32_t *frames, uint32_t *bad)
{
    *frames = g_op_frames;
    *bad = g_op_bad;
}

void hal_socketcan_timing(hal_socketcan_timing_t *out) { *out = g_timing; }

void hal_socketcan_reenable(void)
{
    can_policy_reenable(&g_pol, hal_time_now_us());
    log_mode();
}

void hal_socketcan_shutdown(void)
{
    if (g_fd < 0) return;
    for (unsigned i = 0; i < HAL_NLEGS; i++) {
        can_frame8_t f;
        can_proto_special_frame(CAN_SPECIAL_EXIT, g_pol.cfg.drive_id[i], &f);
        send_frame(&f);
    }
    close(g_fd);
    g_fd = -1;
}
