/* outcheck.c - the commands' write checks: flush or close an output and say what could not be written */
/* SPDX-License-Identifier: MIT */
#include "host_sim/outcheck.h"

#include <errno.h>
#include <string.h>

int outcheck_close(FILE *f, char *why, size_t why_len)
{
    const int earlier = ferror(f) != 0;
    errno = 0;
    const int rc = (f == stdout || f == stderr) ? fflush(f) : fclose(f);
    const int e = errno;
    if (rc == 0 && !earlier) return 0;
    if (rc != 0 && e != 0) snprintf(why, why_len, "%s", strerror(e));
    else snprintf(why, why_len, "an earlier write failed");
    return -1;
}

int outcheck_report(const char *prog, FILE *f, const char *what)
{
    char why[120];
    if (outcheck_close(f, why, sizeof why) == 0) return 0;
    fprintf(stderr, "%s: cannot write %s: %s\n", prog, what, why);
    return -1;
}

int outcheck_exit(const char *prog, int rc, int fail_rc)
{
    if (outcheck_report(prog, stdout, "standard output") == 0) return rc;
    return rc != 0 ? rc : fail_rc;
}
