/* fuzz_util.h - shared by the libFuzzer targets: invariant checks that abort with a message, inputs as C strings and as files */
/* SPDX-License-Identifier: MIT */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

/* memfd_create; each target includes this header first */
#define _GNU_SOURCE

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The stream a failed invariant is reported on (fuzz_optval points stderr elsewhere meanwhile). */
static FILE *fuzz_report_stream;

/* A broken invariant: say which, then abort (libFuzzer saves the input as a crash). */
#define FUZZ_CHECK(cond)                                                                                      \
    do {                                                                                                      \
        if (!(cond)) {                                                                                        \
            fprintf(fuzz_report_stream ? fuzz_report_stream : stderr, "%s:%d: invariant failed: %s\n", __FILE__, \
                    __LINE__, #cond);                                                                         \
            abort();                                                                                          \
        }                                                                                                     \
    } while (0)

/* Whether s[0..len) is a plain decimal, [sign]digits[.digits][e[+-]digits] with at least one
 * mantissa digit and at most 3 exponent digits, at most 40 characters: the form every parser
 * must take. The sign may be '-', or also '+' when plus_ok. */
static inline int fuzz_plain_decimal(const char *s, size_t len, int plus_ok)
{
    size_t i = 0, digits = 0;
    if (len == 0 || len > 40) return 0;
    if (s[i] == '-' || (plus_ok && s[i] == '+')) i++;
    while (i < len && s[i] >= '0' && s[i] <= '9') i++, digits++;
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && s[i] >= '0' && s[i] <= '9') i++, digits++;
    }
    if (digits == 0) return 0;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        if (i < len && (s[i] == '+' || s[i] == '-')) i++;
        size_t ed = 0;
        while (i < len && s[i] >= '0' && s[i] <= '9') i++, ed++;
        if (ed == 0 || ed > 3) return 0;
    }
    return i == len;
}

/* The input as a NUL-terminated string (it ends at the first NUL byte of the input). */
#define FUZZ_TEXT_MAX 65536
static inline const char *fuzz_text(const uint8_t *data, size_t size)
{
    static char text[FUZZ_TEXT_MAX + 1];
    if (size > FUZZ_TEXT_MAX) size = FUZZ_TEXT_MAX;
    memcpy(text, data, size);
    text[size] = '\0';
    return text;
}

/* The input as a file, byte for byte (NULs included): an in-memory file reached by a path,
 * for the readers that take a path (csvr_open, gait_read). The same file every call. */
static inline const char *fuzz_file(const uint8_t *data, size_t size)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("fuzz-input", 0);
        FUZZ_CHECK(fd >= 0);
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    FUZZ_CHECK(ftruncate(fd, 0) == 0);
    for (size_t off = 0; off < size;) {
        const ssize_t n = pwrite(fd, data + off, size - off, (off_t)off);
        FUZZ_CHECK(n > 0);
        off += (size_t)n;
    }
    return path;
}

/* Does s start with prefix? */
static inline int fuzz_starts(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

#endif /* FUZZ_UTIL_H */
