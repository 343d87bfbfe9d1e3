/* icount_plugin.c - QEMU TCG plugin: exact guest instruction counts between calls of two marker functions */
/* SPDX-License-Identifier: MIT */
/*
 * Debian's qemu-system-arm exports the plugin API (version 1) but ships no qemu-plugin.h,
 * so the few prototypes used here are declared by hand, as in QEMU 7.2's include/qemu/qemu-plugin.h.
 *
 * Arguments: begin=SYMBOL,end=SYMBOL,tag=SYMBOL (defaults bench_begin, bench_end, bench_tag),
 * prof=on. Every executed guest
 * instruction adds 1 to a counter (inline, no callback); the first instruction of each marker
 * function gets an exec callback. At each `end` it prints
 *     icount window <n> <instructions since the last begin>
 * and at each `tag` `icount tag <number of the last window>`, and at exit `icount total <all
 * instructions>`. With prof=on each instruction also adds 1 to its function's counter, and at
 * exit `icount func <symbol> <instructions inside windows>` lists every function that ran inside
 * a begin..end window (windows summed). Output goes through qemu_plugin_outs: run with
 * `-d plugin -D FILE`. Single vCPU (Cortex-M).
 */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS = 0 };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn, enum qemu_plugin_op op, void *ptr,
                                                uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn, qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void *userdata);
const char *qemu_plugin_insn_symbol(const struct qemu_plugin_insn *insn);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_outs(const char *string);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);

#define PLUGIN_EXPORT __attribute__((visibility("default")))
PLUGIN_EXPORT int qemu_plugin_version = 1;

static uint64_t g_total;        /* every executed instruction */
static uint64_t g_begin;        /* g_total at the last begin marker */
static unsigned g_windows;
static char g_begin_sym[64] = "bench_begin";
static char g_end_sym[64] = "bench_end";
static char g_tag_sym[64] = "bench_tag";
static uint64_t g_begin_addr = UINT64_MAX, g_end_addr = UINT64_MAX, g_tag_addr = UINT64_MAX;

/* per-function profile: counters per symbol, their values at the last begin, sums over windows */
#define MAX_FN 1024
static int g_prof;
static unsigned g_nfn;
static const char *g_fn_name[MAX_FN];
static uint64_t g_fn_count[MAX_FN], g_fn_at_begin[MAX_FN], g_fn_in_windows[MAX_FN];

/* counter index of a symbol (added on first sight); MAX_FN - 1 collects the overflow and unnamed code */
static unsigned fn_index(const char *sym)
{
    if (sym == NULL)
        sym = "?";
    for (unsigned i = 0; i < g_nfn; i++)
        if (strcmp(g_fn_name[i], sym) == 0)
            return i;
    if (g_nfn >= MAX_FN - 1u) {
        g_fn_name[MAX_FN - 1u] = "(other)";
        return MAX_FN - 1u;
    }
    g_fn_name[g_nfn] = sym;
    return g_nfn++;
}

static void on_begin(unsigned int vcpu, void *ud)
{
    (void)vcpu;
    (void)ud;
    g_begin = g_total;
    if (g_prof)
        memcpy(g_fn_at_begin, g_fn_count, sizeof g_fn_count);
}

static void on_end(unsigned int vcpu, void *ud)
{
    (void)vcpu;
    (void)ud;
    char line[96];
    snprintf(line, sizeof line, "icount window %u %" PRIu64 "\n", g_windows++, g_total - g_begin);
    qemu_plugin_outs(line);
    if (g_prof)
        for (unsigned i = 0; i < MAX_FN; i++)
            g_fn_in_windows[i] += g_fn_count[i] - g_fn_at_begin[i];
}

static void on_tag(unsigned int vcpu, void *ud)
{
    (void)vcpu;
    (void)ud;
    char line[64];
    snprintf(line, sizeof line, "icount tag %u\n", g_windows > 0u ? g_windows - 1u : 0u);
    qemu_plugin_outs(line);
}

/* The marker's first instruction is the lowest address seen with its symbol. */
static int is_marker_start(const char *sym, const char *want, uint64_t vaddr, uint64_t *addr)
{
    if (sym == NULL || strcmp(sym, want) != 0)
        return 0;
    if (vaddr < *addr)
        *addr = vaddr;
    return vaddr == *addr;
}

static void on_tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    const size_t n = qemu_plugin_tb_n_insns(tb);
    for (size_t i = 0; i < n; i++) {
        struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
        qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &g_total, 1);
        const char *sym = qemu_plugin_insn_symbol(insn);
        if (g_prof)
            qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &g_fn_count[fn_index(sym)], 1);
        const uint64_t va = qemu_plugin_insn_vaddr(insn);
        if (is_marker_start(sym, g_begin_sym, va, &g_begin_addr))
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
        else if (is_marker_start(sym, g_end_sym, va, &g_end_addr))
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
        else if (is_marker_start(sym, g_tag_sym, va, &g_tag_addr))
            qemu_plugin_register_vcpu_insn_exec_cb(insn, on_tag, QEMU_PLUGIN_CB_NO_REGS, NULL);
    }
}

static void on_exit(qemu_plugin_id_t id, void *ud)
{
    (void)id;
    (void)ud;
    char line[160];
    for (unsigned i = 0; g_prof && i < MAX_FN; i++) {
        if (g_fn_in_windows[i] == 0u)
            continue;
        snprintf(line, sizeof line, "icount func %.100s %" PRIu64 "\n", g_fn_name[i], g_fn_in_windows[i]);
        qemu_plugin_outs(line);
    }
    snprintf(line, sizeof line, "icount total %" PRIu64 "\n", g_total);
    qemu_plugin_outs(line);
}

PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const struct qemu_info_t *info, int argc, char **argv);
int qemu_plugin_install(qemu_plugin_id_t id, const struct qemu_info_t *info, int argc, char **argv)
{
    (void)info;
    for (int i = 0; i < argc; i++) {
        if (strncmp(argv[i], "begin=", 6) == 0)
            snprintf(g_begin_sym, sizeof g_begin_sym, "%s", argv[i] + 6);
        else if (strncmp(argv[i], "end=", 4) == 0)
            snprintf(g_end_sym, sizeof g_end_sym, "%s", argv[i] + 4);
        else if (strncmp(argv[i], "tag=", 4) == 0)
            snprintf(g_tag_sym, sizeof g_tag_sym, "%s", argv[i] + 4);
        else if (strcmp(argv[i], "prof=on") == 0)
            g_prof = 1;
        else {
            fprintf(stderr, "icount plugin: unknown argument '%s' (begin=SYM, end=SYM, tag=SYM, prof=on)\n", argv[i]);
            return -1;
        }
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_trans);
    qemu_plugin_register_atexit_cb(id, on_exit, NULL);
    return 0;
}
