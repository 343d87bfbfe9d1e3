/* bench_mark.c - bench_begin()/bench_end(): empty marker functions for the instruction-counting plugin */
/* SPDX-License-Identifier: MIT */
#include "tests/mcu/bench_mark.h"

__attribute__((noinline, noipa)) void bench_begin(void)
{
    __asm__ volatile("" ::: "memory");
}

__attribute__((noinline, noipa)) void bench_end(void)
{
    __asm__ volatile("" ::: "memory");
}

__attribute__((noinline, noipa)) void bench_tag(void)
{
    __asm__ volatile("" ::: "memory");
}
