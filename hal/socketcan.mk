# socketcan.mk - the SocketCAN backend (libhalcan.a), the controller-side program biped-fwcan, its tests
# The Makefile's generic rules compile every .c into $(BUILD)/<variant>/obj; this links them.

HALCAN_SRCS := $(sort $(wildcard hal/socketcan/*.c))

define HALCAN_VARIANT
$(1)_HALCAN_OBJS := $$(patsubst %.c,$$($(1)_OBJ)/%.o,$(HALCAN_SRCS))
$(BUILD)/$(1)/libhalcan.a: $$($(1)_HALCAN_OBJS)
	@mkdir -p $$(@D)
	@rm -f $$@
	ar rcs $$@ $$^
# libhalcan twice: libcore's firmware calls hal_* (resolved by the second pass)
$(BUILD)/$(1)/biped-fwcan: $$($(1)_OBJ)/host_sim/cmd_fwcan.o $(BUILD)/$(1)/libhalcan.a $(BUILD)/$(1)/libhost.a $(BUILD)/$(1)/libcore.a
	$$(CC_$(1)) $$(LDFLAGS_$(1)) -o $$@ $$< $(BUILD)/$(1)/libhalcan.a $(BUILD)/$(1)/libhost.a $(BUILD)/$(1)/libcore.a $(BUILD)/$(1)/libhalcan.a $(LDLIBS_HOST)
endef
$(eval $(call HALCAN_VARIANT,host))
$(eval $(call HALCAN_VARIANT,asan))

TEST_DEPS += $(BUILD)/host/biped-fwcan $(BUILD)/asan/biped-fwcan

# make bench: bus load from the frames actually sent (and latency over vcan)
.PHONY: bench-can
bench-can: $(BUILD)/host/biped-drives $(BUILD)/host/biped-fwcan
	@BUILD=$(BUILD) sh tests/vcan/bench.sh
BENCH_DEPS += bench-can
