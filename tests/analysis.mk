# analysis.mk - static analysis and line coverage: `make lint` (cppcheck + clang-tidy), `make coverage` (gcovr)
# tests/check_lint.sh and tests/check_coverage.sh run them in `make test`; docs/firmware.md ("Static analysis and coverage") says what each holds.

# --- make lint -------------------------------------------------------------------------------
# Every compiled source: the host ones with the host flags, the MCU ones with the flags of the
# board they are built for (linker/mcu.mk). Findings cppcheck gets wrong are in
# tests/cppcheck.supp, each with its reason; clang-tidy's check set is .clang-tidy (tests/.clang-tidy
# for the suites), each exclusion with its reason.
LINT_HOST_SRCS = $(sort $(CORE_SRCS) $(HOSTLIB_SRCS) $(CMD_SRCS) $(TEST_SRCS) $(filter-out hal/mcu/%,$(wildcard hal/*/*.c)))
# the MCU sources outside the control path (that is linted with the host set): per board
LINT_MCU_RV_SRCS  = $(sort $(filter-out $(MCU_CTL_SRCS),$(MCU_RV_CLANG_SRCS)))
LINT_MCU_M4F_SRCS = $(sort $(filter %.c,$(MCU_HAL_SRCS_m4f) $(MCU_BOARDSRC_m4f) $(MCU_LINK_m4f-hw_control)) firmware/app/app_main.c hal/mcu/link_none.c)
LINT_MCU_M3_SRCS  = $(sort $(filter %.c,$(MCU_HAL_SRCS_m3) $(MCU_BOARDSRC_m3)))
LINT_MCU_INC = $(INC) -Itests/mcu/include
LINT_MCU_ARGS_rv32 = --target=riscv32-unknown-elf -march=rv32imac -mabi=ilp32 $(MCU_DEFS_rv32)
LINT_MCU_ARGS_m4f  = --target=thumbv7em-none-eabi -mcpu=cortex-m4 -mfloat-abi=hard -mfpu=fpv4-sp-d16 $(MCU_DEFS_m4f)
LINT_MCU_ARGS_m3   = --target=thumbv7m-none-eabi -mcpu=cortex-m3 -mfloat-abi=soft $(MCU_DEFS_m3)
LINT_MCU_FREE = -ffreestanding -nostdinc -isystem $(MCU_CLANG_RESDIR)/include
CPPCHECK := cppcheck --enable=warning,style,performance,portability --std=c11 --error-exitcode=1 --inline-suppr -q \
            --suppressions-list=tests/cppcheck.supp --template='{file}:{line}: {severity} {id}: {message}'
# clang-tidy over a file list, two at a time (xargs -P2, 8 files a call)
TIDY = xargs -P2 -n8 sh -c 'clang-tidy --quiet "$$@" -- $(1)' clang-tidy

.PHONY: lint
lint:
	$(CPPCHECK) -j2 $(INC) $(HOST_DEFS) $(LINT_HOST_SRCS)
	$(CPPCHECK) $(LINT_MCU_INC) $(MCU_DEFS_rv32) $(LINT_MCU_RV_SRCS)
	$(CPPCHECK) $(LINT_MCU_INC) $(MCU_DEFS_m4f) $(LINT_MCU_M4F_SRCS)
	$(CPPCHECK) $(LINT_MCU_INC) $(MCU_DEFS_m3) $(LINT_MCU_M3_SRCS)
	@echo "lint: cppcheck clean"
	echo $(LINT_HOST_SRCS) | $(call TIDY,$(WARN) $(INC) $(HOST_DEFS))
	echo $(LINT_MCU_RV_SRCS) | $(call TIDY,$(WARN) $(LINT_MCU_INC) $(LINT_MCU_FREE) $(LINT_MCU_ARGS_rv32))
	echo $(LINT_MCU_M4F_SRCS) | $(call TIDY,$(WARN) $(LINT_MCU_INC) $(LINT_MCU_FREE) $(LINT_MCU_ARGS_m4f))
	echo $(LINT_MCU_M3_SRCS) | $(call TIDY,$(WARN) $(LINT_MCU_INC) $(LINT_MCU_FREE) $(LINT_MCU_ARGS_m3))
	@echo "lint: cppcheck and clang-tidy clean over $(words $(sort $(LINT_HOST_SRCS) $(LINT_MCU_RV_SRCS) $(LINT_MCU_M4F_SRCS) $(LINT_MCU_M3_SRCS))) sources"

# --- make coverage ---------------------------------------------------------------------------
# The host suites and commands built with gcc --coverage (-O0) into $(BUILD)/cov/; the suites
# and a set of command runs (tests/coverage_run.sh) write .gcda files there, gcovr reads them.
CC_cov := $(CC)
CFLAGS_cov := $(WARN) $(INC) $(HOST_DEFS) -O0 -g -MMD -MP --coverage
LDFLAGS_cov := --coverage
$(eval $(call VARIANT,cov))
$(if $(value HALCAN_VARIANT),$(eval $(call HALCAN_VARIANT,cov)))
# every suite but test_hal_null, which links the null backend alone (hal/null.mk) where the
# variant's libraries hold the sim backend
COV_TESTS := $(addprefix $(BUILD)/cov/tests/,$(filter-out test_hal_null,$(TEST_NAMES)))
COV_CMDS  := $(addprefix $(BUILD)/cov/biped-,$(CMD_NAMES))
# the folders with a floor (percent of lines); hal/socketcan is measured in the vcan guest
COV_FLOOR   ?= 90
COV_FOLDERS := firmware model hal/can hal/sim

.PHONY: coverage coverage-build
coverage-build: $(COV_TESTS) $(COV_CMDS)
coverage: coverage-build
	@BUILD=$(BUILD) COV_FLOOR=$(COV_FLOOR) COV_FOLDERS="$(COV_FOLDERS)" sh tests/coverage_run.sh
