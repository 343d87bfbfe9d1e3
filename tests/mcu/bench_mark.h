/* bench_mark.h - the two marker functions the icount plugin counts instructions between */
/* SPDX-License-Identifier: MIT */
#ifndef BENCH_MARK_H
#define BENCH_MARK_H

/* Empty, never inlined, never analysed away (noipa): the plugin recognises them by symbol.
 * A window begin..end includes the call of bench_end and the marker instructions; bench images
 * measure an empty window first and subtract it. */
void bench_begin(void);
void bench_end(void);
/* Tag the window just ended (the plugin prints `icount tag <window>`): bench_fw marks WALK ticks. */
void bench_tag(void);

#endif /* BENCH_MARK_H */
