/* pil_fw.c - record a walk of the firmware in the host simulator as fw_step PIL vectors (biped-pilgen fw) */
/* SPDX-License-Identifier: MIT */
#include "host_sim/pil_fw.h"

#include <inttypes.h>
#include <math.h>
#include <string.h>

#include "firmware/fw.h"
#include "firmware/gaits.h"
#include "hal/sim/hal_sim.h"
#include "host_sim/pil_fw_replay.h"
#include "host_sim/pil_vectors.h"

/*
 * The firmware runs in the loop exactly as in biped-sim: hal_sim (lockstep, contact mode,
 * defaults), fw_tick per tick. What the firmware read at each tick (hal_read_sensors and
 * hal_time_now_us are constant between two hal_wait_next_tick calls) is packed into a
 * pil_fw_vec_t; the MCU image unpacks it with the same code (host_sim/pil_fw_replay.h). A second, shadow fw_t replays the packed record through fw_step alone; its
 * torques are the expectations, and they must equal what the in-loop firmware sent to the
 * simulator (hal_sim_commanded_torque, an exact double of the q9.22 value) and its state the
 * in-loop state at every tick: so the trace reproduces the closed-loop run bit for bit.
 */

static int pack(const hal_sensors_t *sn, uint64_t now_us, pil_fw_vec_t *v)
{
    const hal_channel_t *ch[3] = {&sn->hip[HAL_LEG_A], &sn->hip[HAL_LEG_B], &sn->imu_pitch};
    memset(v, 0, sizeof *v);
    if (now_us > UINT32_MAX) return -1;
    v->now_us = (uint32_t)now_us;
    for (int i = 0; i < 3; i++) {
        v->angle_rad[i] = ch[i]->angle_rad;
        v->rate_rad_s[i] = ch[i]->rate_rad_s;
        if (ch[i]->age_us > UINT16_MAX) return -1;
        v->age_us[i] = (uint16_t)ch[i]->age_us;
        if (ch[i]->valid) v->flags |= (uint8_t)(PIL_FW_VALID_HIP_A << i);
    }
    if (sn->foot_contact[HAL_LEG_A]) v->flags |= PIL_FW_CONTACT_A;
    if (sn->foot_contact[HAL_LEG_B]) v->flags |= PIL_FW_CONTACT_B;
    if (sn->contact_valid) v->flags |= PIL_FW_CONTACT_VALID;
    for (int i = 0; i < 2; i++) {
        if (sn->drive_fault[i] > UINT8_MAX) return -1;
        v->drive_fault[i] = (uint8_t)sn->drive_fault[i];
    }
    return 0;
}

/* the unpacking the MCU image uses (host_sim/pil_fw_replay.h) */
static void unpack(const pil_fw_vec_t *v, hal_sensors_t *sn)
{
    memset(sn, 0, sizeof *sn);
    pil_fw_unpack(v, sn);
}

static int same_sensors(const hal_sensors_t *a, const hal_sensors_t *b)
{
    const hal_channel_t *ca[3] = {&a->hip[0], &a->hip[1], &a->imu_pitch};
    const hal_channel_t *cb[3] = {&b->hip[0], &b->hip[1], &b->imu_pitch};
    for (int i = 0; i < 3; i++)
        if (ca[i]->angle_rad != cb[i]->angle_rad || ca[i]->rate_rad_s != cb[i]->rate_rad_s ||
            ca[i]->age_us != cb[i]->age_us || ca[i]->valid != cb[i]->valid)
            return 0;
    return a->foot_contact[0] == b->foot_contact[0] && a->foot_contact[1] == b->foot_contact[1] &&
           a->contact_valid == b->contact_valid && a->drive_fault[0] == b->drive_fault[0] &&
           a->drive_fault[1] == b->drive_fault[1];
}

static void put_vec(FILE *f, const pil_fw_vec_t *v)
{
    fprintf(f, "    {{%" PRId32 ", %" PRId32 ", %" PRId32 "}, {%" PRId32 ", %" PRId32 ", %" PRId32 "}, {%" PRId32
               ", %" PRId32 "}, %" PRIu32 "u, {%u, %u, %u}, 0x%02xu, {%u, %u}},\n",
            v->angle_rad[0], v->angle_rad[1], v->angle_rad[2], v->rate_rad_s[0], v->rate_rad_s[1], v->rate_rad_s[2],
            v->torque_nm[0], v->torque_nm[1], v->now_us, (unsigned)v->age_us[0], (unsigned)v->age_us[1],
            (unsigned)v->age_us[2], (unsigned)v->flags, (unsigned)v->drive_fault[0], (unsigned)v->drive_fault[1]);
}

/* the run's state shared by the per-tick steps */
typedef struct {
    fw_t live, shadow;
    uint32_t walk_ticks;
    int commanded;
} run_t;

/* One recorded tick: the live firmware through the HAL, the shadow through fw_step alone. */
static int record_tick(run_t *r, uint32_t k, pil_fw_vec_t *v)
{
    if (!r->commanded && r->live.tel.state == FW_STATE_IDLE) {
        if (fw_command(&r->live, FW_CMD_WALK) != FW_OK || fw_command(&r->shadow, FW_CMD_WALK) != FW_OK) {
            fprintf(stderr, "biped-pilgen: fw: FW_CMD_WALK refused at tick %" PRIu32 "\n", k);
            return -1;
        }
        r->commanded = 1;
        v->flags |= PIL_FW_CMD_WALK;
    }
    hal_sensors_t sn, back;
    const uint64_t now_us = hal_time_now_us();
    if (hal_read_sensors(&sn) != HAL_OK) return -1;
    (void)fw_tick(&r->live);
    const uint8_t cmd = v->flags & PIL_FW_CMD_WALK;
    if (pack(&sn, now_us, v) != 0) {
        fprintf(stderr, "biped-pilgen: fw: tick %" PRIu32 ": an age, drive code or time does not fit the record\n", k);
        return -1;
    }
    v->flags |= cmd;
    unpack(v, &back);
    q9_22_t tau[HAL_NLEGS];
    const fw_state_t st = fw_step(&r->shadow, &back, (uint64_t)v->now_us, tau);
    double cmd_nm[HAL_NLEGS];
    hal_sim_commanded_torque(cmd_nm);
    int same = same_sensors(&sn, &back) && st == r->live.tel.state &&
               r->shadow.tel.stance_swaps == r->live.tel.stance_swaps;
    for (int i = 0; i < HAL_NLEGS; i++)
        same = same && (!hal_sim_drives_enabled() || ldexp((double)tau[i], -FX_F_Q9_22) == cmd_nm[i]);
    if (!same) {
        fprintf(stderr, "biped-pilgen: fw: tick %" PRIu32 ": the recorded trace does not reproduce the run\n", k);
        return -1;
    }
    v->torque_nm[0] = tau[HAL_LEG_A];
    v->torque_nm[1] = tau[HAL_LEG_B];
    r->walk_ticks += st == FW_STATE_WALK;
    return 0;
}

static pil_fw_vec_t g_vec[PIL_FW_MAX_TICKS];
static run_t g_run;

/* the simulator and both firmware instances, ready for tick 0 */
static int start(run_t *r, const hal_sim_config_t *c)
{
    const fw_config_t cfg = fw_config_default();
    if (hal_sim_configure(c) != HAL_OK || hal_init(cfg.tick_us) != HAL_OK) {
        fprintf(stderr, "biped-pilgen: fw: %s\n", hal_sim_error_text());
        return -1;
    }
    memset(r, 0, sizeof *r);
    fw_err_t e = fw_init(&r->live, &cfg, &GAIT_DEFAULT);
    if (e == FW_OK) e = fw_init(&r->shadow, &cfg, &GAIT_DEFAULT);
    if (e != FW_OK) {
        fprintf(stderr, "biped-pilgen: fw: fw_init: %s\n", fw_strerror(e));
        return -1;
    }
    return 0;
}

int pil_fw_write(FILE *f, const pil_fw_opts_t *o)
{
    run_t *r = &g_run;
    if (o->ticks == 0u || o->ticks > PIL_FW_MAX_TICKS || start(r, &o->sim) != 0) return 1;
    uint32_t n = 0;
    for (; n < o->ticks; n++) {
        if (n > 0u && hal_wait_next_tick() != HAL_OK) break; /* the run ended (fall, stop) */
        if (record_tick(r, n, &g_vec[n]) != 0) return 1;
    }
    if (o->corrupt >= (long)n) {
        fprintf(stderr, "biped-pilgen: fw: --corrupt %ld is past the last tick (%" PRIu32 ")\n", o->corrupt, n - 1u);
        return 1;
    }
    if (o->corrupt >= 0) g_vec[o->corrupt].torque_nm[0] ^= 1;
    const fw_telemetry_t *t = &r->shadow.tel;
    fprintf(f, "/* pil_fw vectors - generated by biped-pilgen fw -n %" PRIu32 "%s; do not edit */\n"
               "/* SPDX-License-Identifier: MIT */\n#include \"host_sim/pil_vectors.h\"\n\n",
            o->ticks, o->corrupt >= 0 ? " --corrupt (NEGATIVE TEST: one expected torque is wrong)" : "");
    fprintf(f, "/* hal/sim defaults (contact mode), GAIT_DEFAULT, fw_config_default, %" PRIu32 " ticks of %" PRIu32
               " us; end: %s */\n", n, r->live.cfg.tick_us, hal_sim_stop_text()[0] ? hal_sim_stop_text() : "recorded all ticks");
    fprintf(f, "const pil_fw_final_t pil_fw_final = {%d, %" PRIu32 "u, %" PRIu32 "u, %" PRIu32 "u, %" PRIu32 "u};\n",
            (int)t->state, t->stance_swaps, t->fault_code, t->ticks, r->walk_ticks);
    fprintf(f, "const uint32_t pil_fw_count = %" PRIu32 "u;\n", n);
    fprintf(f, "const pil_fw_vec_t pil_fw_vec[%" PRIu32 "] = {\n", n);
    for (uint32_t k = 0; k < n; k++) put_vec(f, &g_vec[k]);
    fprintf(f, "};\n");
    fprintf(stderr, "biped-pilgen: fw: %" PRIu32 " ticks (%" PRIu32 " in WALK), %" PRIu32 " stance swaps, state %s, fault %s%s%s\n",
            n, r->walk_ticks, t->stance_swaps, fw_state_name(t->state), fw_fault_name(t->fault_code),
            hal_sim_stop_text()[0] ? "; simulator: " : "", hal_sim_stop_text());
    return 0;
}
