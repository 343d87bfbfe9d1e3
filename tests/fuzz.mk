# fuzz.mk - libFuzzer targets for every parser of outside input (tests/fuzz/fuzz_*.c): make fuzz, make fuzz-build
# Each target links its own list of library sources, compiled here with the fuzzer's coverage
# and ASan + UBSan (the target itself with the sanitizers only); tests/fuzz/run.sh runs them
# (make fuzz: 60 s each; tests/check_fuzz.sh: a fixed run count).

FUZZ_SECS  ?= 60
FUZZ_SRCS  := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_NAMES := $(patsubst tests/fuzz/%.c,%,$(FUZZ_SRCS))
FUZZ_BINS  := $(addprefix $(BUILD)/fuzz/,$(FUZZ_NAMES))
FUZZ_OBJ   := $(BUILD)/fuzz/obj
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize=float-divide-by-zero
FUZZ_CFLAGS  := $(WARN) $(INC) $(HOST_DEFS) -O1 -g -MMD -MP -fno-omit-frame-pointer $(FUZZ_SAN)
FUZZ_LDFLAGS := -fsanitize=fuzzer,address,undefined

# what each target parses, and the sources that takes
FUZZ_LIB_fuzz_can_rx  := hal/can/can_proto.c hal/can/can_imu.c hal/can/can_policy.c host_sim/world/drive.c
# every parser reads numbers with lineio_number (lineio.c); gait_io.c's gait_to_fx runs the firmware's ctl_prepare with the default model and gains
FUZZ_LIB_fuzz_gait    := host_sim/gait_io.c host_sim/lineio.c host_sim/infile.c host_sim/outcheck.c firmware/ctl_prep.c firmware/ctl_math.c firmware/fw_init.c \
                         firmware/fw_names.c firmware/fw_estimator.c model/model_fx.c model/fx.c model/fx_trig.c
FUZZ_LIB_fuzz_csvread := host_sim/csvread.c host_sim/lineio.c host_sim/infile.c
FUZZ_LIB_fuzz_lineio  := host_sim/lineio.c
FUZZ_LIB_fuzz_optval  := host_sim/optval.c host_sim/lineio.c
# optval_num_or_exit exits on a bad value: the target catches exit() to check what it printed
FUZZ_LDFLAGS_fuzz_optval := -Wl,--wrap=exit

# the parsers with libFuzzer's coverage; the targets' own checks without it (no feedback from
# them, and their byte loops stay fast), both with the sanitizers
$(FUZZ_OBJ)/%.o: %.c
	@mkdir -p $(@D)
	$(CLANG) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@
$(FUZZ_OBJ)/tests/fuzz/%.o: tests/fuzz/%.c
	@mkdir -p $(@D)
	$(CLANG) $(FUZZ_CFLAGS) -c $< -o $@

define FUZZ_TARGET
$$(if $$(FUZZ_LIB_$(1)),,$$(error tests/fuzz/$(1).c: set FUZZ_LIB_$(1) (the sources it fuzzes) in tests/fuzz.mk))
$(BUILD)/fuzz/$(1): $(FUZZ_OBJ)/tests/fuzz/$(1).o $$(patsubst %.c,$(FUZZ_OBJ)/%.o,$$(FUZZ_LIB_$(1)))
	$(CLANG) $(FUZZ_LDFLAGS) $$(FUZZ_LDFLAGS_$(1)) -o $$@ $$^ -lm
endef
$(foreach t,$(FUZZ_NAMES),$(eval $(call FUZZ_TARGET,$(t))))
-include $(shell find $(FUZZ_OBJ) -name '*.d' 2>/dev/null)

.PHONY: fuzz fuzz-build
fuzz-build: $(FUZZ_BINS)
# one line per target: executions, coverage (the last cov:/ft: of libFuzzer), crashes; non-zero on any crash
fuzz: $(FUZZ_BINS)
	@BUILD=$(BUILD) sh tests/fuzz/run.sh time $(FUZZ_SECS)
