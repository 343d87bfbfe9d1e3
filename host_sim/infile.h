/* infile.h - open an input file of the host commands: a regular file only, never a FIFO, device or directory */
/* SPDX-License-Identifier: MIT */
#ifndef INFILE_H
#define INFILE_H

#include <stddef.h>
#include <stdio.h>

/*
 * Open path for reading (binary mode, close-on-exec). Anything but a regular file is refused
 * before a byte is read: a FIFO (whose open would wait for a writer, and whose reads never
 * end), a directory, a device such as /dev/zero, a socket. The open itself does not block
 * (O_NONBLOCK, cleared again for the reads). Returns the stream, or NULL with why set to
 * "cannot open: <strerror>" or "not a regular file (a FIFO)" and similar.
 */
FILE *infile_open(const char *path, char *why, size_t why_len);

#endif /* INFILE_H */
