# linker/mcu.mk - `make firmware`: bare-metal Cortex-M images (STM32F405 M4F, MPS2 AN385 M3), their PIL tests, budgets, bench
# Included by the top Makefile. Images go to $(BUILD)/mcu/<variant>/; see docs/mcu.md.

MCU_CC      := arm-none-eabi-gcc
MCU_BUILD   := $(BUILD)/mcu
MCU_GCCINC  := $(shell $(MCU_CC) -print-file-name=include 2>/dev/null)

# variants: m4f = STM32F405 on QEMU netduinoplus2 (default), m3 = Cortex-M3 no FPU on QEMU
# mps2-an385, m4f-hw = the same STM32F405 firmware for the real chip (clock + CAN, no semihosting)
MCU_VARIANTS := m4f m3 m4f-hw
MCU_CPU_m4f    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
MCU_CPU_m4f-hw := $(MCU_CPU_m4f)
MCU_CPU_m3     := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
MCU_DEFS_m4f    := -DMCU_BOARD_STM32F405 -DMCU_EMULATED -DMCU_SEMIHOST
MCU_DEFS_m4f-hw := -DMCU_BOARD_STM32F405
MCU_DEFS_m3     := -DMCU_BOARD_MPS2 -DMCU_EMULATED -DMCU_SEMIHOST
MCU_LDS_m4f    := stm32f405.ld
MCU_LDS_m4f-hw := stm32f405.ld
MCU_LDS_m3     := mps2_an385.ld
MCU_BOARDSRC_m4f    := hal/mcu/board_stm32f405.c hal/mcu/bxcan.c
MCU_BOARDSRC_m4f-hw := hal/mcu/board_stm32f405.c hal/mcu/bxcan.c
MCU_BOARDSRC_m3     := hal/mcu/board_mps2.c

# the control path: fixed point only (no C library headers either: -nostdinc + GCC's own)
MCU_CTL_SRCS := $(sort $(filter-out model/model_fx_conv.c,$(wildcard model/fx*.c model/model_fx*.c)) $(wildcard firmware/*.c))
MCU_HAL_SRCS := hal/mcu/startup.c hal/mcu/hal_mcu.c hal/mcu/semihost.c hal/mcu/mcu_mem.c
MCU_CFLAGS := $(WARN) $(INC) -Ihal/mcu -Itests/mcu -O2 -g -ffreestanding -fno-common -ffunction-sections -fdata-sections \
              -fstack-usage -fno-tree-loop-distribute-patterns -nostdinc -isystem $(MCU_GCCINC)
MCU_LDFLAGS := -nostdlib -Wl,--gc-sections -Llinker -Wl,--fatal-warnings
# the float/double twin (host_sim/ref_ctl.c) needs <math.h>'s prototypes; tests/mcu/twin_libm.c defines them
MCU_TWIN_CFLAGS := $(MCU_CFLAGS) -Itests/mcu/include
MCU_TWIN_DEFS_m4f := -DREF_CTL_FLOAT -DREF_CTL_NO_FINITE_TIME
MCU_TWIN_DEFS_m3  := -DREF_CTL_NO_FINITE_TIME

HAVE_MODEL_FX := $(wildcard model/model_fx.c)
HAVE_REF_CTL  := $(wildcard host_sim/ref_ctl.c)
HAVE_FW       := $(wildcard firmware/fw.h)

# images built for every emulated variant; the hardware variant gets the control image only
MCU_IMAGES := selftest faulttest $(if $(HAVE_MODEL_FX),pil_qddot pil_qddot_bad bench_qddot) \
              $(if $(HAVE_REF_CTL),bench_ref) $(if $(HAVE_FW),pil_fw pil_fw_bad bench_fw control)
MCU_IMAGES_HW := $(if $(HAVE_FW),control)

# sources per image (besides the HAL and board)
MCU_SRC_selftest      := tests/mcu/selftest.c
MCU_SRC_faulttest     := tests/mcu/faulttest.c
MCU_SRC_pil_qddot     := tests/mcu/pil_qddot.c $(MCU_BUILD)/gen/pil_qddot_vec.c $(MCU_CTL_SRCS)
MCU_SRC_pil_qddot_bad := tests/mcu/pil_qddot.c $(MCU_BUILD)/gen/pil_qddot_bad.c $(MCU_CTL_SRCS)
MCU_SRC_bench_qddot   := tests/mcu/bench_qddot.c tests/mcu/bench_mark.c $(MCU_CTL_SRCS)
MCU_SRC_pil_fw        := tests/mcu/pil_fw.c $(MCU_BUILD)/gen/pil_fw_vec.c $(MCU_CTL_SRCS)
MCU_SRC_pil_fw_bad    := tests/mcu/pil_fw.c $(MCU_BUILD)/gen/pil_fw_bad.c $(MCU_CTL_SRCS)
MCU_SRC_bench_fw      := tests/mcu/bench_fw.c tests/mcu/bench_mark.c $(MCU_BUILD)/gen/pil_fw_vec.c $(MCU_CTL_SRCS)
MCU_SRC_control       := hal/mcu/app_main.c $(MCU_CTL_SRCS)
MCU_SRC_bench_ref     := tests/mcu/bench_ref.c tests/mcu/bench_mark.c tests/mcu/twin_libm.c host_sim/ref_ctl.c

# object path of a source for a variant ($1 variant, $2 sources); generated files keep gen/
mcu_objs = $(patsubst %.c,$(MCU_BUILD)/$(1)/obj/%.o,$(patsubst $(MCU_BUILD)/%,%,$(2)))

define MCU_VARIANT_RULES
$(MCU_BUILD)/$(1)/obj/%.o: %.c
	@mkdir -p $$(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) -MMD -MP -c $$< -o $$@
$(MCU_BUILD)/$(1)/obj/gen/%.o: $(MCU_BUILD)/gen/%.c
	@mkdir -p $$(@D)
	$(MCU_CC) $(MCU_CFLAGS) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) -MMD -MP -c $$< -o $$@
# the twin is float/double code: its own flags, its own object directory
$(MCU_BUILD)/$(1)/twin/%.o: %.c
	@mkdir -p $$(@D)
	$(MCU_CC) $(MCU_TWIN_CFLAGS) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) $(MCU_TWIN_DEFS_$(1)) -MMD -MP -c $$< -o $$@
-include $$(shell find $(MCU_BUILD)/$(1) -name '*.d' 2>/dev/null)
endef
$(foreach v,$(MCU_VARIANTS),$(eval $(call MCU_VARIANT_RULES,$(v))))

# $1 variant, $2 image: link with the board script; keep the map file
define MCU_IMAGE_RULE
$(MCU_BUILD)/$(1)/$(2).elf: $(if $(filter bench_ref,$(2)),$(call mcu_twin_objs,$(1),$(MCU_SRC_$(2))),$(call mcu_objs,$(1),$(MCU_SRC_$(2)))) \
                           $(call mcu_objs,$(1),$(MCU_HAL_SRCS) $(MCU_BOARDSRC_$(1))) linker/sections.ld linker/$(MCU_LDS_$(1))
	$(MCU_CC) $(MCU_CPU_$(1)) $(MCU_LDFLAGS) -T$(MCU_LDS_$(1)) -Wl,-Map=$$(@:.elf=.map) -o $$@ $$(filter %.o,$$^) -lgcc
endef
mcu_twin_objs = $(patsubst %.c,$(MCU_BUILD)/$(1)/twin/%.o,$(2))
$(foreach v,m4f m3,$(foreach i,$(MCU_IMAGES),$(eval $(call MCU_IMAGE_RULE,$(v),$(i)))))
$(foreach i,$(MCU_IMAGES_HW),$(eval $(call MCU_IMAGE_RULE,m4f-hw,$(i))))

MCU_ELFS := $(foreach v,m4f m3,$(foreach i,$(MCU_IMAGES),$(MCU_BUILD)/$(v)/$(i).elf)) \
            $(foreach i,$(MCU_IMAGES_HW),$(MCU_BUILD)/m4f-hw/$(i).elf) \
            $(MCU_BUILD)/m4f-hw/bxcan_check.o

# bxcan.c must compile warning-free for the real chip even while no control image links it
$(MCU_BUILD)/m4f-hw/bxcan_check.o: $(MCU_BUILD)/m4f-hw/obj/hal/mcu/bxcan.o $(MCU_BUILD)/m4f-hw/obj/hal/mcu/board_stm32f405.o
	@cp $< $@

# the generated PIL vectors: trace + expected outputs computed by the host build of the same C code
$(MCU_BUILD)/gen/pil_qddot_vec.c: $(BUILD)/host/biped-pilgen
	@mkdir -p $(@D)
	$(BUILD)/host/biped-pilgen qddot -o $@
$(MCU_BUILD)/gen/pil_qddot_bad.c: $(BUILD)/host/biped-pilgen
	@mkdir -p $(@D)
	$(BUILD)/host/biped-pilgen qddot --corrupt 17 -o $@
$(MCU_BUILD)/gen/pil_fw_vec.c: $(BUILD)/host/biped-pilgen
	@mkdir -p $(@D)
	$(BUILD)/host/biped-pilgen fw -o $@
$(MCU_BUILD)/gen/pil_fw_bad.c: $(BUILD)/host/biped-pilgen
	@mkdir -p $(@D)
	$(BUILD)/host/biped-pilgen fw --corrupt 23 -o $@

# the instruction-counting TCG plugin (host gcc; declares the QEMU plugin v1 API itself)
$(MCU_BUILD)/libicount.so: tests/mcu/icount_plugin.c
	@mkdir -p $(@D)
	$(CC) -std=c11 -Wall -Wextra -Werror -O2 -shared -fPIC -fvisibility=hidden -o $@ $<

.PHONY: firmware mcu-bench
firmware: $(MCU_ELFS)
	@for f in $(filter %.elf,$(MCU_ELFS)); do arm-none-eabi-size $$f | tail -n 1; done

TEST_DEPS  += $(MCU_ELFS) $(MCU_BUILD)/libicount.so
BENCH_DEPS += mcu-bench
mcu-bench: $(MCU_ELFS) $(MCU_BUILD)/libicount.so
	@BUILD=$(BUILD) sh tests/mcu/bench.sh
