/* gait_io.h - gait text files: reader with file:line errors, writer, fixed-point conversion, header generator */
/* SPDX-License-Identifier: MIT */
#ifndef GAIT_IO_H
#define GAIT_IO_H

#include <stddef.h>
#include <stdio.h>

#include "host_sim/gait.h"
#include "host_sim/ref_ctl.h"
#include "firmware/gait.h"

/*
 * The file format (docs/gait.md): UTF-8/ASCII text, one `key value...` per line,
 * '#' starts a comment (to the end of the line), blank lines ignored, each key at
 * most once. Required: degree (3..6, before the alpha lines), theta1_plus,
 * theta1_minus (rad), alpha_torso and alpha_swing (exactly degree+1 numbers, rad); every
 * angle in [-pi, pi]. Optional: name (1..GAIT_IO_MAX_NAME letters, digits, '_': it becomes
 * the firmware macro GAIT_<NAME>_INIT), and the informative facts dtheta1_minus (within
 * +-GAIT_IO_MAX_RATE_RAD_S), period, step_length, speed, delta2, peak_u1, peak_u2,
 * min_clearance, impact_fz, impact_friction, g (0..GAIT_IO_MAX_G_M_S2). Numbers are decimal
 * (lineio_number: no hex, no inf/nan). The file must be a regular file (infile_open).
 *
 * Every function returning int returns 0 on success, -1 on error with a message in
 * err ("file:line: what was wrong", or "file: ..." when no line applies); on error
 * the output gait is left untouched.
 */

#define GAIT_IO_MAX_BYTES 65536     /* larger files are rejected */
#define GAIT_IO_MAX_NAME 31         /* characters of a name (gait_t.name holds 31 + NUL) */
#define GAIT_IO_MAX_RATE_RAD_S 32.0 /* |dtheta1_minus|: the firmware's rate format Q5.26 */
#define GAIT_IO_MAX_G_M_S2 100.0    /* g: the largest --g of biped-sim and biped-gait */

/* Check a gait's values (degree, finite coefficients, theta1_minus != theta1_plus). */
int gait_validate(const gait_t *g, char *err, size_t errlen);
/* gait_validate and everything the reader checks (name, ranges): what gait_write accepts. */
int gait_validate_file(const gait_t *g, char *err, size_t errlen);
/* A name of a gait file and of its header: 1..GAIT_IO_MAX_NAME letters, digits or '_'. */
int gait_name_check(const char *name, char *err, size_t errlen);
/* Parse text (NUL-terminated); fname is only used in messages. */
int gait_parse(const char *text, const char *fname, gait_t *out, char *err, size_t errlen);
/* Read and parse a file. */
int gait_read(const char *path, gait_t *out, char *err, size_t errlen);
/* Write the gait as a gait file; header_comment (may be NULL) becomes leading '#' lines.
 * gait_write refuses a gait that gait_validate_file refuses (the reader would), and reports a
 * failed write ("PATH: cannot write: REASON"). */
int gait_write_stream(FILE *f, const gait_t *g, const char *header_comment);
int gait_write(const char *path, const gait_t *g, const char *header_comment, char *err, size_t errlen);

/* gait_t -> gait_fx_t of firmware/gait.h, rounding to nearest as FX_CONST does, with
 * range checks (angles |x| <= pi, ds/dtheta1 inside Q5.26). */
int gait_to_fx(const gait_t *g, gait_fx_t *out, char *err, size_t errlen);
/* Write firmware/gait_<name>.h: `#define GAIT_<NAME>_INIT { ... }` (FX_Q2_29/FX_Q5_26),
 * headed by a comment saying it is generated, from which file and by which command. */
int gait_write_header(const char *path, const gait_t *g, const char *name, const char *source,
                      const char *command, char *err, size_t errlen);

/* gait_t -> the reference controller's ref_gait_t. */
void gait_to_ref(const gait_t *g, ref_gait_t *out);

#endif /* GAIT_IO_H */
