/* sim_report.c - biped-sim's per-tick CSV log, per-step table and run summary */
/* SPDX-License-Identifier: MIT */
#include "host_sim/sim_report.h"

#include <errno.h>
#include <math.h>
#include <string.h>

void sim_ctl_cols_clear(sim_ctl_cols_t *c)
{
    c->s = (double)NAN;
    c->y[0] = c->y[1] = c->dy[0] = c->dy[1] = (double)NAN;
    c->mode = -1;
    c->fault = -1;
    c->stance = -1;
    c->u[0] = c->u[1] = (double)NAN;
    c->compute_us = -1;
}

int sim_report_open(sim_report_t *r, const char *csv_path, FILE *out, bool events, char *err, unsigned err_len)
{
    memset(r, 0, sizeof *r);
    r->out = out;
    r->events = events;
    r->t_first_impact_s = (double)NAN;
    if (csv_path == NULL) return 0;
    r->csv = fopen(csv_path, "w");
    if (r->csv == NULL) {
        snprintf(err, err_len, "cannot open log '%s': %s", csv_path, strerror(errno));
        return -1;
    }
    fputs("t_s,tick,stance_leg,step,th1_rad,th2_rad,th3_rad,dth1_rad_s,dth2_rad_s,dth3_rad_s,"
          "u1_nm,u2_nm,tau_a_nm,tau_b_nm,stance_x_m,foot_x_m,foot_z_m,hip_z_m,energy_j,"
          "ctl_s,ctl_y1,ctl_y2,ctl_dy1,ctl_dy2,ctl_mode,ctl_fault,ctl_stance,ctl_u1_nm,ctl_u2_nm,ctl_compute_us\n",
          r->csv);
    return 0;
}

void sim_report_table_header(sim_report_t *r)
{
    if (r->out == NULL) return;
    fprintf(r->out, "%4s %9s %7s %7s %7s %7s %7s %8s %9s %6s %6s %s\n", "step", "t_imp_s", "len_m", "T_s", "v_m_s",
            "|u1|pk", "|u2|pk", "dKE_J", "clear_mm", "graze", "faults", "impact");
}

static void csv_num(FILE *f, double v)
{
    if (isnan(v))
        fputc(',', f);
    else
        fprintf(f, ",%.9g", v);
}

static void csv_row(sim_report_t *r, const plant_t *p, const sim_tick_info_t *ti, const sim_ctl_cols_t *ctl)
{
    const plant_state_t *s = &p->s;
    double u[2], xz[2];
    plant_model_u(p, ti->tau_nm, u);
    plant_swing_foot(p, xz);
    FILE *f = r->csv;
    fprintf(f, "%.6f,%llu,%c,%u", ti->t_s, (unsigned long long)ti->tick, s->stance_leg == PLANT_LEG_A ? 'A' : 'B',
            (unsigned)plant_impact_count(p));
    for (int i = 0; i < 3; i++) csv_num(f, s->q_rad[i]);
    for (int i = 0; i < 3; i++) csv_num(f, s->dq_rad_s[i]);
    csv_num(f, u[0]);
    csv_num(f, u[1]);
    csv_num(f, ti->tau_nm[0]);
    csv_num(f, ti->tau_nm[1]);
    csv_num(f, s->stance_x_m);
    csv_num(f, xz[0]);
    csv_num(f, xz[1]);
    csv_num(f, plant_hip_height_m(p));
    csv_num(f, model_energy_j(&p->cfg.model, s->q_rad, s->dq_rad_s));
    sim_ctl_cols_t none;
    sim_ctl_cols_clear(&none);
    if (ctl == NULL) ctl = &none;
    csv_num(f, ctl->s);
    csv_num(f, ctl->y[0]);
    csv_num(f, ctl->y[1]);
    csv_num(f, ctl->dy[0]);
    csv_num(f, ctl->dy[1]);
    if (ctl->mode >= 0) fprintf(f, ",%d", ctl->mode); else fputc(',', f);
    if (ctl->fault >= 0) fprintf(f, ",%lld", (long long)ctl->fault); else fputc(',', f);
    if (ctl->stance >= 0) fprintf(f, ",%c", ctl->stance == 0 ? 'A' : 'B'); else fputc(',', f);
    csv_num(f, ctl->u[0]);
    csv_num(f, ctl->u[1]);
    if (ctl->compute_us >= 0) fprintf(f, ",%lld\n", (long long)ctl->compute_us); else fputs(",\n", f);
    r->rows++;
}

void sim_report_set_phase(sim_report_t *r, double th1_plus, double th1_minus)
{
    r->clr_phase_set = th1_minus > th1_plus;
    r->clr_th1_plus_rad = th1_plus;
    r->clr_th1_minus_rad = th1_minus;
    sim_report_clearance_reset(r);
}

void sim_report_clearance_reset(sim_report_t *r)
{
    r->clr_min_m = (double)INFINITY;
    r->clr_have_prev = false;
}

static bool in_window(double s) { return (s >= 0.1 && s <= 0.4) || (s >= 0.6 && s <= 0.9); }

void sim_report_clearance_sample(sim_report_t *r, double s, double z)
{
    static const double EDGE[4] = {0.1, 0.4, 0.6, 0.9};
    if (in_window(s) && z < r->clr_min_m) r->clr_min_m = z;
    for (int i = 0; r->clr_have_prev && i < 4; i++) {
        double a = r->clr_prev_s - EDGE[i], b = s - EDGE[i];
        if (!((a < 0.0 && b > 0.0) || (a > 0.0 && b < 0.0))) continue; /* edge strictly between */
        double ze = r->clr_prev_z_m + (z - r->clr_prev_z_m) * a / (a - b);
        if (ze < r->clr_min_m) r->clr_min_m = ze;
    }
    r->clr_prev_s = s, r->clr_prev_z_m = z, r->clr_have_prev = true;
}

static void clearance_tick(sim_report_t *r, const plant_t *p)
{
    if (!r->clr_phase_set) return;
    double xz[2];
    plant_swing_foot(p, xz);
    double s = (p->s.q_rad[0] - r->clr_th1_plus_rad) / (r->clr_th1_minus_rad - r->clr_th1_plus_rad);
    sim_report_clearance_sample(r, s, xz[1]);
}

static void table_row(sim_report_t *r, const plant_t *p, const plant_impact_t *im)
{
    if (im->step == 1) {
        r->t_first_impact_s = im->t_s;
        r->x_first_impact_m = im->stance_x_after_m;
    }
    uint32_t faults = r->faults_prev_tick - r->faults_at_step_start;
    r->faults_at_step_start = r->faults_prev_tick;
    if (r->out == NULL) return;
    double clr_m = r->clr_phase_set ? r->clr_min_m : im->min_clearance_m;
    double clear_mm = isfinite(clr_m) ? 1e3 * clr_m : (double)NAN;
    fprintf(r->out, "%4u %9.4f %7.4f %7.4f %7.4f %7.2f %7.2f %8.3f %9.2f %6u %6u %s", (unsigned)im->step, im->t_s,
            im->step_length_m, im->period_s, im->period_s > 0.0 ? im->step_length_m / im->period_s : 0.0,
            im->peak_u_nm[0], im->peak_u_nm[1], im->ke_minus_j - im->ke_plus_j, clear_mm, (unsigned)im->grazes,
            (unsigned)faults, im->invalid == 0 ? "ok" : "INVALID");
    if (faults > 0) fprintf(r->out, " (last fault code %u)", (unsigned)r->fault_code_prev_tick);
    fputc('\n', r->out);
    if (im->invalid != 0) {
        char txt[200];
        plant_impact_violation_text(p, im, txt, sizeof txt);
        fprintf(r->out, "     invalid impact: %s\n", txt);
    }
}

static void orbit_note(sim_report_t *r, const plant_impact_t *im)
{
    double d = im->dq_minus_rad_s[0];
    if (im->step >= 2 && im->step >= r->orbit_from_step && fabs(d - r->prev_dth1_minus) > r->orbit_max_change)
        r->orbit_max_change = fabs(d - r->prev_dth1_minus);
    r->prev_dth1_minus = d;
    unsigned k = (unsigned)(im->step % SIM_REPORT_LAST);
    r->last_dth1[k] = d;
    r->last_period_s[k] = im->period_s;
    r->last_len_m[k] = im->step_length_m;
}

void sim_report_orbit(const sim_report_t *r)
{
    uint32_t n = r->impacts_seen;
    if (r->out == NULL || n < 2) return;
    unsigned m = n - 1 < SIM_REPORT_LAST ? (unsigned)(n - 1) : SIM_REPORT_LAST; /* skip step 1 (from the start) */
    double sd = 0.0, sp = 0.0, sl = 0.0;
    for (unsigned i = 0; i < m; i++) {
        unsigned k = (unsigned)((n - i) % SIM_REPORT_LAST);
        sd += r->last_dth1[k], sp += r->last_period_s[k], sl += r->last_len_m[k];
    }
    fprintf(r->out, "orbit: last %u steps: mean dth1- %.6f rad/s, period %.6f s, speed %.6f m/s; "
            "last dth1- %.9f rad/s\n", m, sd / m, sp / m, sl / sp, r->prev_dth1_minus);
    if (n >= r->orbit_from_step)
        fprintf(r->out, "orbit: max step-to-step |change of dth1-| over steps %u..%u: %.3e rad/s\n",
                (unsigned)(r->orbit_from_step > 2 ? r->orbit_from_step : 2), (unsigned)n, r->orbit_max_change);
}

static void print_events(sim_report_t *r, const plant_t *p)
{
    for (; r->events_seen < plant_event_count(p); r->events_seen++) {
        const plant_event_t *e = plant_event_get(p, r->events_seen);
        if (e == NULL || r->out == NULL || !r->events) continue;
        fprintf(r->out, "     %s at t = %.6f s, x = %+.4f m", plant_event_name(e->kind), e->t_s, e->x_m);
        if (e->kind == PLANT_EV_PENETRATION) fprintf(r->out, ", depth %.3f mm", 1e3 * e->depth_m);
        fputc('\n', r->out);
    }
}

void sim_report_tick(sim_report_t *r, const plant_t *p, const sim_tick_info_t *ti, const sim_ctl_cols_t *ctl)
{
    if (r->csv != NULL) csv_row(r, p, ti, ctl);
    print_events(r, p);
    for (; r->impacts_seen < plant_impact_count(p); r->impacts_seen++) {
        const plant_impact_t *im = plant_impact_get(p, r->impacts_seen);
        if (im != NULL) table_row(r, p, im);
        if (im != NULL) orbit_note(r, im);
        sim_report_clearance_reset(r);
        uint32_t k = r->impacts_seen + 1;
        if (r->progress != NULL && r->progress_every > 0 && k % r->progress_every == 0 && im != NULL)
            fprintf(r->progress, "biped-sim: step %u of %u at t = %.3f s\n", (unsigned)k, (unsigned)r->steps_target,
                    im->t_s);
    }
    clearance_tick(r, p); /* after the rows: this tick's state belongs to the new step */
    r->faults_prev_tick = ti->faults_total;
    r->fault_code_prev_tick = ti->last_fault_code;
    r->t_last_s = ti->t_s;
}

void sim_report_summary(const sim_report_t *r, const plant_t *p, const char *stop_text)
{
    if (r->out == NULL) return;
    uint32_t n = plant_impact_count(p);
    fprintf(r->out, "summary: %u steps in %.3f s, stance foot at x = %.4f m", (unsigned)n, r->t_last_s,
            p->s.stance_x_m);
    const plant_impact_t *last = n > 0 ? plant_impact_get(p, n - 1) : NULL;
    if (n >= 2 && last != NULL && last->t_s > r->t_first_impact_s)
        fprintf(r->out, ", average speed %.4f m/s over steps 2..%u",
                (last->stance_x_after_m - r->x_first_impact_m) / (last->t_s - r->t_first_impact_s), (unsigned)n);
    fputc('\n', r->out);
    fprintf(r->out, "summary: max foot penetration %.3f mm (t = %.4f s), %u grazes, %u scuffs, %llu dynamics evaluations\n",
            1e3 * p->max_penetration_m, p->max_penetration_t_s, (unsigned)p->n_grazes, (unsigned)p->n_scuffs,
            (unsigned long long)p->n_rhs);
    fprintf(r->out, "end: %s\n", stop_text[0] != '\0' ? stop_text : "stopped");
}

int sim_report_close(sim_report_t *r, char *err, unsigned err_len)
{
    if (r->csv == NULL) return 0;
    int bad = ferror(r->csv);
    if (fclose(r->csv) != 0) bad = 1;
    r->csv = NULL;
    if (bad) {
        snprintf(err, err_len, "error writing the log: %s", strerror(errno));
        return -1;
    }
    return 0;
}
