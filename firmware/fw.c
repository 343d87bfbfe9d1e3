/* fw.c - the firmware core: the pure control step and its state machine, commands, telemetry (set-up: fw_init.c) */
/* SPDX-License-Identifier: MIT */
#include "firmware/fw.h"

#include <stddef.h>

#include "firmware/fw_supervisor.h"

/* The fault's time: this tick's now_us, which fw_sup_check_time stored as last_now_us (read
 * back here, so that fw_step need not keep now_us in registers across the walk step). */
static void latch_fault(fw_t *fw, uint32_t code)
{
    fw->tel.state = FW_STATE_FAULT;
    fw->tel.fault_code = code;
    fw->tel.last_fault_code = code;
    fw->tel.fault_time_us = fw->last_now_us;
    fw->fault_reported = false;
    fw->tel.u_nm[0] = 0;
    fw->tel.u_nm[1] = 0;
}

/* fw_est_t and fw_telemetry_t, ctl_out_t and fw_telemetry_t: the same order (copy_estimate) */
#define SAME_OFFSET(ta, fa, a0, tb, fb, b0) \
    _Static_assert(offsetof(ta, fa) - offsetof(ta, a0) == offsetof(tb, fb) - offsetof(tb, b0), #fa " / " #fb)
SAME_OFFSET(fw_est_t, q_rad, stance_leg, fw_telemetry_t, q_rad, stance_leg);
SAME_OFFSET(fw_est_t, dq_rad_s, stance_leg, fw_telemetry_t, dq_rad_s, stance_leg);
SAME_OFFSET(fw_est_t, s, stance_leg, fw_telemetry_t, s, stance_leg);
SAME_OFFSET(fw_est_t, swaps, stance_leg, fw_telemetry_t, stance_swaps, stance_leg);
SAME_OFFSET(ctl_out_t, dy_rad_s, y_rad, fw_telemetry_t, dy_rad_s, y_rad);
#define EST_BLOCK (offsetof(fw_est_t, swaps) + sizeof(uint32_t) - offsetof(fw_est_t, stance_leg))
#define OUT_BLOCK (offsetof(ctl_out_t, dy_rad_s) + 2 * sizeof(q5_26_t) - offsetof(ctl_out_t, y_rad))

/* The estimate and the outputs into the telemetry. On Thumb-2 (M3, M4F) as blocks of words
 * through LDM / STM: the estimate's nine words (stance_leg, theta1..3, dtheta1..3, s, swaps)
 * in two pairs with write-back (4 + 5 words, 4 instructions instead of 9 loads and 9 stores
 * at fw-relative offsets; GCC does not form them itself, neither from these copies nor from a
 * __builtin_memcpy of the block), the outputs' four words y, dy in one pair. What it buys:
 * 14 instructions on the worst WALK tick and 18 on the mean one (M4F 775 / 753.0 with it,
 * 789 / 771.0 field by field; M3 908 / 885.8 and 922 / 902.8; `make bench`), more than half
 * of the headroom under the 800-instruction goal. What it costs: the fields keep the same
 * order in fw_est_t / fw_telemetry_t and ctl_out_t; the SAME_OFFSET assertions above check
 * that at compile time (a reordering stops the build, naming the field), the asm's memory
 * operands tell the compiler exactly what is read and written, and the PIL compares the
 * telemetry's torques with the host's. Elsewhere (host, RV32) field by field; the same values. */
#if defined(__GNUC__) && defined(__thumb2__)
typedef struct {
    int32_t w[4];
} words4_t;
typedef struct {
    int32_t w[9];
} words9_t;
static inline void copy4(int32_t *d, const int32_t *s)
{
    /* r1-r3, r12: r0 is left alone (it holds ctl_law_fast's result across the output copy) */
    __asm__("ldmia %[s], {r1, r2, r3, r12}\n\tstmia %[d], {r1, r2, r3, r12}"
            : "=m"(*(words4_t *)d)
            : [d] "r"(d), [s] "r"(s), "m"(*(const words4_t *)s)
            : "r1", "r2", "r3", "r12");
}

static void copy_estimate(fw_t *fw)
{
    _Static_assert(EST_BLOCK == 9u * sizeof(int32_t), "estimate block: 4 + 5 words");
    words9_t *dm = (words9_t *)(void *)&fw->tel.stance_leg;
    const words9_t *sm = (const words9_t *)(const void *)&fw->est.stance_leg;
    int32_t *d = &fw->tel.stance_leg;
    const int32_t *s = &fw->est.stance_leg;
    /* stance_leg, theta1..3; then dtheta1..3, s, swaps */
    __asm__("ldmia %[s]!, {r0, r1, r2, r3}\n\tstmia %[d]!, {r0, r1, r2, r3}\n\t"
            "ldmia %[s], {r0, r1, r2, r3, r12}\n\tstmia %[d], {r0, r1, r2, r3, r12}"
            : "=m"(*dm), [d] "+r"(d), [s] "+r"(s)
            : "m"(*sm)
            : "r0", "r1", "r2", "r3", "r12");
}

static void copy_outputs(fw_t *fw, const ctl_out_t *out)
{
    _Static_assert(OUT_BLOCK == 4u * sizeof(int32_t), "output block");
    copy4(fw->tel.y_rad, out->y_rad); /* y_rad, dy_rad_s */
    fw->tel.det_lglfh = out->det_lglfh;
}
#else
static void copy_estimate(fw_t *fw)
{
    fw->tel.stance_leg = fw->est.stance_leg;
    fw->tel.s = fw->est.s;
    for (int i = 0; i < 3; i++) {
        fw->tel.q_rad[i] = fw->est.q_rad[i];
        fw->tel.dq_rad_s[i] = fw->est.dq_rad_s[i];
    }
    fw->tel.stance_swaps = fw->est.swaps;
}

static void copy_outputs(fw_t *fw, const ctl_out_t *out)
{
    for (int k = 0; k < 2; k++) {
        fw->tel.y_rad[k] = out->y_rad[k];
        fw->tel.dy_rad_s[k] = out->dy_rad_s[k];
    }
    fw->tel.det_lglfh = out->det_lglfh;
}
#endif

/* WALK: estimate, fall check, control law, saturation. Returns a fault code; writes both
 * torques when it returns FW_FAULT_NONE (only then). */
static uint32_t walk_step(fw_t *fw, const hal_sensors_t *sn, q9_22_t torque_nm[HAL_NLEGS])
{
    (void)fw_est_update_inline(&fw->est, &fw->gait, sn, &fw->cfg.contact_debounce_ticks, &fw->cfg.swap_phase_min,
                               &fw->swap_theta1_min);
    copy_estimate(fw);
    ctl_trig_t trig; /* once per tick: the fall check and the law share it */
    ctl_trig(fw->est.q_rad, &trig);
    uint32_t f = fw_sup_check_fall_cos(&fw->cfg, fw->est.q_rad, trig.cos_q[0]);
    if (f != FW_FAULT_NONE) return f;
    ctl_out_t out;
    ctl_err_t e = ctl_law_fast(&fw->prep, &fw->est.x, &trig, &out);
    copy_outputs(fw, &out);
    if (e != CTL_OK) return e == CTL_ESINGULAR ? FW_FAULT_SINGULAR : FW_FAULT_NUMERIC;
    /* ctl_saturate only when a torque is out of range (it changes nothing and returns false
     * otherwise): fw_sup_in_sym_range is exact for 0 < u_max < 2^31 (validated: <= 500 N m,
     * below 512 in Q9.22) */
    const q9_22_t u_max_nm = fw->cfg.u_max_nm;
    bool sat = false;
    if (!(fw_sup_in_sym_range(out.u_nm[0], u_max_nm) && fw_sup_in_sym_range(out.u_nm[1], u_max_nm)))
        sat = ctl_saturate(out.u_nm, u_max_nm);
    fw->tel.u_nm[0] = out.u_nm[0];
    fw->tel.u_nm[1] = out.u_nm[1];
    f = fw_sup_check_torque(fw, sat);
    if (f != FW_FAULT_NONE) return f;
    const int32_t st = fw->est.stance_leg; /* once: torque_nm may alias fw for the compiler */
    torque_nm[st] = out.u_nm[0];           /* tau_st = u1 */
    torque_nm[1 - st] = out.u_nm[1];       /* tau_sw = u2 */
    return FW_FAULT_NONE;
}

fw_state_t fw_step(fw_t *fw, const hal_sensors_t *sn, uint64_t now_us, q9_22_t torque_nm[HAL_NLEGS])
{
    const uint32_t ticks = fw->tel.ticks + 1u; /* saturating: wraps to 0 only from UINT32_MAX */
    if (ticks != 0u) fw->tel.ticks = ticks;
    uint32_t f_time = fw_sup_check_time(fw, now_us); /* always: keeps the time stamp current */
    const fw_state_t st = fw->tel.state;
    if (st == FW_STATE_WALK) { /* the hot path, tested first */
        uint32_t f = fw_sup_check_sensors(fw, sn);
        if (f == FW_FAULT_NONE) f = f_time;
        if (f == FW_FAULT_NONE) f = walk_step(fw, sn, torque_nm);
        if (f == FW_FAULT_NONE) return FW_STATE_WALK; /* walk_step wrote both torques */
        latch_fault(fw, f);
        torque_nm[HAL_LEG_A] = 0;
        torque_nm[HAL_LEG_B] = 0;
        return FW_STATE_FAULT;
    }
    torque_nm[HAL_LEG_A] = 0; /* zero torque unless WALK */
    torque_nm[HAL_LEG_B] = 0;
    if (st == FW_STATE_FAULT) return st;
    uint32_t f = fw_sup_check_sensors(fw, sn);
    if (f == FW_FAULT_NONE) f = f_time;
    if (st == FW_STATE_INIT) {
        if (f == FW_FAULT_NONE) fw->tel.state = FW_STATE_IDLE; /* first healthy tick */
        return fw->tel.state;
    }
    if (f == FW_FAULT_NONE && st == FW_STATE_IDLE) {
        /* not walking: follow which leg would be the stance leg at the start */
        fw_est_init(&fw->est, fw_est_pick_stance(sn));
        fw->est.swaps = fw->tel.stance_swaps;
        (void)fw_est_update(&fw->est, &fw->gait, sn, UINT32_MAX, FX_ONE_Q1_30);
        copy_estimate(fw);
        fw->tel.u_nm[0] = 0;
        fw->tel.u_nm[1] = 0;
    }
    if (f != FW_FAULT_NONE) latch_fault(fw, f);
    return fw->tel.state;
}

bool fw_drives_wanted(const fw_t *fw)
{
    return fw->tel.state == FW_STATE_IDLE || fw->tel.state == FW_STATE_WALK;
}

void fw_notify_missed_tick(fw_t *fw) { fw->missed_tick = true; }

void fw_note_compute_us(fw_t *fw, uint32_t compute_us)
{
    fw->tel.last_compute_us = compute_us;
    if (compute_us > fw->tel.max_compute_us) fw->tel.max_compute_us = compute_us;
    if (compute_us > fw->cfg.tick_us && fw->tel.overruns < UINT32_MAX) fw->tel.overruns++;
}

fw_err_t fw_command(fw_t *fw, fw_cmd_t cmd)
{
    if (fw == NULL) return FW_ENULL;
    fw_state_t st = fw->tel.state;
    switch (cmd) {
    case FW_CMD_WALK:
        if (st != FW_STATE_IDLE) return FW_ESTATE;
        fw->sat_run_ticks = 0;
        fw->est.contact_ticks = 0;
        fw->tel.state = FW_STATE_WALK;
        return FW_OK;
    case FW_CMD_STOP:
        if (st != FW_STATE_WALK) return FW_ESTATE;
        fw->tel.state = FW_STATE_IDLE;
        fw->tel.u_nm[0] = 0;
        fw->tel.u_nm[1] = 0;
        return FW_OK;
    case FW_CMD_REENABLE:
        if (st != FW_STATE_FAULT) return FW_ESTATE;
        fw->tel.state = FW_STATE_INIT;
        fw->tel.fault_code = FW_FAULT_NONE;
        fw->sat_run_ticks = 0;
        return FW_OK;
    }
    return FW_ECMD;
}

void fw_get_telemetry(const fw_t *fw, fw_telemetry_t *out) { *out = fw->tel; }
