/* pil_qddot.c - MCU PIL image: model_fx_qddot on every generated vector, compared bit for bit with the host's output */
/* SPDX-License-Identifier: MIT */
#include <stdint.h>

#include "model/model_fx.h"
#include "host_sim/pil_vectors.h"
#include "hal/mcu/semihost.h"

#define PIL_MAX_REPORTS 5u

static void report(uint32_t k, const q8_23_t got[3], int32_t got_err, const pil_qddot_vec_t *v)
{
    semihost_puts("pil qddot: MISMATCH at vector ");
    semihost_put_u32(k);
    semihost_puts(": target");
    for (unsigned i = 0; i < 3u; i++) {
        semihost_puts(" ");
        semihost_put_i32(got[i]);
    }
    semihost_puts(" err ");
    semihost_put_i32(got_err);
    semihost_puts(" host");
    for (unsigned i = 0; i < 3u; i++) {
        semihost_puts(" ");
        semihost_put_i32(v->ddq_rad_s2[i]);
    }
    semihost_puts(" err ");
    semihost_put_i32(v->err);
    semihost_puts("\n");
}

int main(void)
{
    uint32_t mismatches = 0;
    for (uint32_t k = 0; k < pil_qddot_count; k++) {
        const pil_qddot_vec_t *v = &pil_qddot_vec[k];
        q8_23_t ddq[3] = {0, 0, 0};
        const int32_t err = (int32_t)model_fx_qddot(&MODEL_FX_PARAMS_DEFAULT, v->q_rad, v->dq_rad_s, v->u_nm, ddq);
        if (ddq[0] != v->ddq_rad_s2[0] || ddq[1] != v->ddq_rad_s2[1] || ddq[2] != v->ddq_rad_s2[2] || err != v->err) {
            if (mismatches < PIL_MAX_REPORTS)
                report(k, ddq, err, v);
            mismatches++;
        }
    }
    semihost_puts("pil qddot: ");
    semihost_put_u32(pil_qddot_count);
    semihost_puts(" vectors, ");
    semihost_put_u32(mismatches);
    semihost_puts(" mismatches\n");
    return mismatches == 0u && pil_qddot_count > 0u ? 0 : 1;
}
