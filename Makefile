# Makefile - one build for the host tools, the tests (plain and sanitized), the no-float proof and the MCU images
# Builds go out of tree under $(BUILD)/; `make -j2` is safe. Directory fragments (*/*.mk) add targets.

BUILD   ?= build
CC      := gcc
CLANG   ?= clang
PYTHON  ?= python3

WARN := -std=c11 -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow \
        -Wdouble-promotion -Wundef -Wcast-align -Wswitch-enum -Werror
# every include names its file from the top (#include "hal/can/can_proto.h"): the layers
# (docs/layers.md) read from the include lines, checked by tests/check_layers.sh
INC  := -I.
HOST_DEFS := -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE

# --- source sets -------------------------------------------------------------
# core: the platform-neutral firmware and model (fixed point and double), the CAN link logic
CORE_SRCS    := $(sort $(wildcard model/*.c firmware/*.c hal/can/*.c))
# host library: the simulated robot (host_sim/world), reference controller, I/O helpers (not the command mains)
HOSTLIB_SRCS := $(sort $(filter-out host_sim/cmd_%.c,$(wildcard host_sim/*.c)) $(wildcard host_sim/world/*.c))
# the lockstep simulator backend of hal.h
HALSIM_SRCS  := $(sort $(wildcard hal/sim/*.c))
HALNULL_SRCS := $(sort $(wildcard hal/null/*.c))
# every host_sim/cmd_NAME.c is the command build/host/biped-NAME (biped-fwcan: on hal/socketcan, hal/socketcan.mk)
CMD_SRCS     := $(sort $(wildcard host_sim/cmd_*.c))
CMD_NAMES    := $(patsubst host_sim/cmd_%.c,%,$(CMD_SRCS))
# every tests/test_NAME.c is its own cmocka executable
TEST_SRCS    := $(sort $(wildcard tests/test_*.c))
TEST_NAMES   := $(patsubst tests/%.c,%,$(TEST_SRCS))
# the fixed-point paths: these must compile with no floating point at all
NOFLOAT_SRCS := $(sort $(filter-out model/model_fx_conv.c,$(wildcard model/fx*.c model/model_fx*.c)) \
                       $(wildcard firmware/*.c hal/can/*.c) $(HALNULL_SRCS))

LDLIBS_HOST := -lnlopt -lm
LDLIBS_TEST := -lcmocka -lnlopt -lm

# --- build variants ------------------------------------------------------------
# host: gcc -O2 (the tools, `make run`, the benches); asan: clang with ASan + UBSan (tests only)
CFLAGS_host := $(WARN) $(INC) $(HOST_DEFS) -O2 -g -MMD -MP
CFLAGS_asan := $(WARN) $(INC) $(HOST_DEFS) -O1 -g -MMD -MP -fno-omit-frame-pointer \
               -fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=float-divide-by-zero
LDFLAGS_host :=
LDFLAGS_asan := -fsanitize=address,undefined
CC_host := $(CC)
CC_asan := $(CLANG)

define VARIANT
$(1)_OBJ := $(BUILD)/$(1)/obj
$(1)_CORE_OBJS    := $$(patsubst %.c,$$($(1)_OBJ)/%.o,$(CORE_SRCS))
$(1)_HOSTLIB_OBJS := $$(patsubst %.c,$$($(1)_OBJ)/%.o,$(HOSTLIB_SRCS))
$(1)_HALSIM_OBJS  := $$(patsubst %.c,$$($(1)_OBJ)/%.o,$(HALSIM_SRCS))
$(1)_LIBS := $(BUILD)/$(1)/libhalsim.a $(BUILD)/$(1)/libhost.a $(BUILD)/$(1)/libcore.a

$$($(1)_OBJ)/%.o: %.c
	@mkdir -p $$(@D)
	$$(CC_$(1)) $$(CFLAGS_$(1)) -c $$< -o $$@

$(BUILD)/$(1)/libcore.a: $$($(1)_CORE_OBJS)
	@mkdir -p $$(@D)
	@rm -f $$@
	ar rcs $$@ $$^
$(BUILD)/$(1)/libhost.a: $$($(1)_HOSTLIB_OBJS)
	@mkdir -p $$(@D)
	@rm -f $$@
	ar rcs $$@ $$^
$(BUILD)/$(1)/libhalsim.a: $$($(1)_HALSIM_OBJS)
	@mkdir -p $$(@D)
	@rm -f $$@
	ar rcs $$@ $$^

$(BUILD)/$(1)/biped-%: $$($(1)_OBJ)/host_sim/cmd_%.o $$($(1)_LIBS)
	$$(CC_$(1)) $$(LDFLAGS_$(1)) -o $$@ $$< $$($(1)_LIBS) $(LDLIBS_HOST)
$(BUILD)/$(1)/tests/test_%: $$($(1)_OBJ)/tests/test_%.o $$($(1)_LIBS)
	@mkdir -p $$(@D)
	$$(CC_$(1)) $$(LDFLAGS_$(1)) -o $$@ $$< $$($(1)_LIBS) $(LDLIBS_TEST)

-include $$(shell find $(BUILD)/$(1)/obj -name '*.d' 2>/dev/null)
endef
$(eval $(call VARIANT,host))
$(eval $(call VARIANT,asan))

HOST_CMDS  := $(addprefix $(BUILD)/host/biped-,$(CMD_NAMES))
HOST_TESTS := $(addprefix $(BUILD)/host/tests/,$(TEST_NAMES))
ASAN_TESTS := $(addprefix $(BUILD)/asan/tests/,$(TEST_NAMES))
ASAN_CMDS  := $(addprefix $(BUILD)/asan/biped-,$(CMD_NAMES))

# --- proof that the fixed-point paths contain no floating point ------------------
# 1) x86-64 gcc with -mgeneral-regs-only: any float or double use is a compile error.
# 2) arm-none-eabi soft-float objects: `nm` must show no floating-point helper.
NOFLOAT_X86 := $(patsubst %.c,$(BUILD)/nofloat/x86/%.o,$(NOFLOAT_SRCS))
NOFLOAT_ARM := $(patsubst %.c,$(BUILD)/nofloat/arm/%.o,$(NOFLOAT_SRCS))
$(BUILD)/nofloat/x86/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(WARN) $(INC) -O2 -ffreestanding -mgeneral-regs-only -c $< -o $@
$(BUILD)/nofloat/arm/%.o: %.c
	@mkdir -p $(@D)
	arm-none-eabi-gcc $(WARN) $(INC) -O2 -ffreestanding -mcpu=cortex-m3 -mthumb -mfloat-abi=soft -c $< -o $@
$(BUILD)/nofloat/ok: $(NOFLOAT_X86) $(NOFLOAT_ARM)
	@mkdir -p $(@D)
	@if [ -n "$(NOFLOAT_ARM)" ] && arm-none-eabi-nm -u $(NOFLOAT_ARM) | grep -E '__aeabi_([fd]|[ui]?[il]2[fd]|[fd]2)|__(add|sub|mul|div)[sd]f3|__float|__fix'; then \
	  echo "nofloat: FAIL: a fixed-point object references a floating-point helper (above)"; exit 1; fi
	@echo "nofloat: $(words $(NOFLOAT_SRCS)) fixed-point sources compile with -mgeneral-regs-only and link no float helper"
	@touch $@

# --- clang build of everything with the same warnings (compile only) -------------
CLANG_OBJS := $(patsubst %.c,$(BUILD)/clang/%.o,$(CORE_SRCS) $(HOSTLIB_SRCS) $(HALSIM_SRCS) $(HALNULL_SRCS) $(CMD_SRCS) $(TEST_SRCS))
$(BUILD)/clang/%.o: %.c
	@mkdir -p $(@D)
	$(CLANG) $(WARN) $(INC) $(HOST_DEFS) -O2 -c $< -o $@

# --- top-level targets ----------------------------------------------------------------
.PHONY: all run test test-build test-fresh bench deps clean help
.DEFAULT_GOAL := all
.SECONDARY:
.DELETE_ON_ERROR:

# fragments add to these
TEST_DEPS  :=
BENCH_DEPS :=
include $(sort $(wildcard firmware/*.mk hal/*.mk model/*.mk host_sim/*.mk tests/*.mk linker/*.mk))

# every command the README lists: the cmd_*.c programs (biped-fwcan: hal/socketcan.mk)
all: $(HOST_CMDS)

help:
	@echo "make            build the host tools into $(BUILD)/host/ (biped-sim, biped-model, ...)"
	@echo "make run        walk the robot in the host simulator (20 steps, per-step table)"
	@echo "make test       install missing Debian packages, build everything, run every test"
	@echo "make test-fresh make test && make run in a fresh minimal Debian 12 root (as root, network; 10-17 min here)"
	@echo "make bench      print the performance figures"
	@echo "make firmware   build the MCU images"
	@echo "make plots      walk 20 steps and write SVG plots + an animation to $(BUILD)/plots/"
	@echo "make fuzz       run libFuzzer on every parser (CAN frames, gait files, CSV logs, biped-model lines, options; 60 s each)"
	@echo "make clean      remove $(BUILD)/"

run: $(BUILD)/host/biped-sim
	$(BUILD)/host/biped-sim --steps 20

deps:
	@sh tests/deps.sh

test-build: $(HOST_CMDS) $(HOST_TESTS) $(ASAN_TESTS) $(ASAN_CMDS) $(CLANG_OBJS) $(BUILD)/nofloat/ok $(TEST_DEPS)

test: deps
	@$(MAKE) --no-print-directory test-build
	@BUILD=$(BUILD) sh tests/run-tests.sh

# the README's two commands on a fresh Debian 12: debootstrap, chroot, a clone of HEAD (tests/fresh.sh)
test-fresh:
	@BUILD=$(BUILD) sh tests/fresh.sh

bench: $(BUILD)/host/biped-bench $(BENCH_DEPS)
	$(BUILD)/host/biped-bench

clean:
	rm -rf $(BUILD)
