# linker/mcu.mk - `make firmware`: bare-metal images (Cortex-M: STM32F405 M4F, MPS2 AN385 M3; RISC-V rv32imac on QEMU virt), their PIL tests, budgets, bench
# Included by the top Makefile. Images go to $(BUILD)/mcu/<variant>/; see docs/mcu.md.

MCU_CC      := arm-none-eabi-gcc
MCU_RV_CC   := riscv64-unknown-elf-gcc
MCU_BUILD   := $(BUILD)/mcu
MCU_GCCINC  := $(shell $(MCU_CC) -print-file-name=include 2>/dev/null)
MCU_RV_GCCINC := $(shell $(MCU_RV_CC) -print-file-name=include 2>/dev/null)
MCU_CLANG_RESDIR := $(shell $(CLANG) -print-resource-dir 2>/dev/null)

# variants: m4f = STM32F405 on QEMU netduinoplus2 (default), m3 = Cortex-M3 no FPU on QEMU
# mps2-an385, m4f-hw = the same STM32F405 firmware for the real chip (clock + CAN, no semihosting),
# rv32 = RISC-V rv32imac (no FPU) on QEMU virt (riscv64-unknown-elf-gcc, rv32imac/ilp32 multilib)
MCU_VARIANTS := m4f m3 m4f-hw rv32
# toolchain per variant: compiler, GCC's own headers (-nostdinc)
MCU_CC_m4f := $(MCU_CC)
MCU_CC_m4f-hw := $(MCU_CC)
MCU_CC_m3 := $(MCU_CC)
MCU_CC_rv32 := $(MCU_RV_CC)
MCU_INC_m4f := -isystem $(MCU_GCCINC)
MCU_INC_m4f-hw := $(MCU_INC_m4f)
MCU_INC_m3 := $(MCU_INC_m4f)
MCU_INC_rv32 := -isystem $(MCU_RV_GCCINC)
MCU_CPU_m4f    := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
MCU_CPU_m4f-hw := $(MCU_CPU_m4f)
MCU_CPU_m3     := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
# -misa-spec=2.2 implies Zicsr (csrr/csrw) and keeps the rv32imac/ilp32 libgcc multilib
# -fno-jump-tables: a switch compiles to compares, not to a table and `jr reg`, which
# tests/mcu/stack_depth.sh cannot tell from a call through a pointer (Thumb-2's TBB/TBH
# tables stay inside the function and need no flag)
MCU_CPU_rv32   := -march=rv32imac -mabi=ilp32 -misa-spec=2.2 -mcmodel=medany -fno-jump-tables
MCU_DEFS_m4f    := -DMCU_BOARD_STM32F405 -DMCU_EMULATED -DMCU_SEMIHOST
MCU_DEFS_m4f-hw := -DMCU_BOARD_STM32F405
MCU_DEFS_m3     := -DMCU_BOARD_MPS2 -DMCU_EMULATED -DMCU_SEMIHOST
MCU_DEFS_rv32   := -DMCU_BOARD_VIRT -DMCU_EMULATED -DMCU_SEMIHOST
MCU_LDS_m4f    := stm32f405.ld
MCU_LDS_m4f-hw := stm32f405.ld
MCU_LDS_m3     := mps2_an385.ld
MCU_LDS_rv32   := virt_rv32.ld
MCU_SECT_m4f    := sections.ld
MCU_SECT_m4f-hw := sections.ld
MCU_SECT_m3     := sections.ld
MCU_SECT_rv32   := sections_rv32.ld
MCU_BOARDSRC_m4f    := hal/mcu/board_stm32f405.c hal/mcu/bxcan.c
MCU_BOARDSRC_m4f-hw := hal/mcu/board_stm32f405.c hal/mcu/bxcan.c
MCU_BOARDSRC_m3     := hal/mcu/board_mps2.c
MCU_BOARDSRC_rv32   := hal/mcu/board_virt.c

# the control path: fixed point only (no C library headers either: -nostdinc + GCC's own)
MCU_CTL_SRCS := $(sort $(filter-out model/model_fx_conv.c,$(wildcard model/fx*.c model/model_fx*.c)) $(wildcard firmware/*.c hal/can/*.c))
# the HAL per core: startup + control tick (SysTick on Cortex-M, the CLINT timer on RISC-V)
MCU_HAL_COMMON := hal/mcu/hal_mcu.c hal/mcu/semihost.c hal/mcu/mcu_mem.c
MCU_HAL_SRCS_ARM := hal/mcu/startup.c hal/mcu/tick_systick.c $(MCU_HAL_COMMON)
MCU_HAL_SRCS_m4f := $(MCU_HAL_SRCS_ARM)
MCU_HAL_SRCS_m4f-hw := $(MCU_HAL_SRCS_ARM)
MCU_HAL_SRCS_m3 := $(MCU_HAL_SRCS_ARM)
MCU_HAL_SRCS_rv32 := hal/mcu/start_rv32.S hal/mcu/startup_rv32.c hal/mcu/tick_clint.c $(MCU_HAL_COMMON)
MCU_CFLAGS := $(WARN) $(INC) -O2 -g -ffreestanding -fno-common -ffunction-sections -fdata-sections \
              -fstack-usage -fno-tree-loop-distribute-patterns -nostdinc
# code generation of the law (firmware/ctl_fast.c; the same arithmetic, the PIL checks it bit
# for bit): GCC's register renaming after allocation (it removes register moves the allocator
# leaves in the law), on RV32 also the first scheduling pass with register-pressure awareness
# (fewer spills), and -O3 on Thumb-2 (a shorter step on the M4F: `make bench`). Per object
# rather than __attribute__((optimize)), which GCC documents as for debugging only.
$(foreach v,m4f m4f-hw m3,$(MCU_BUILD)/$(v)/obj/firmware/ctl_fast.o): MCU_OBJ_CFLAGS := -O3 -frename-registers
$(MCU_BUILD)/rv32/obj/firmware/ctl_fast.o: MCU_OBJ_CFLAGS := -fschedule-insns -fsched-pressure -frename-registers
# the drive link's protocol and policy (hal/can/can_*.c) run once a tick outside fw_step: built
# for size (-Os: it keeps the chip's control image within the 16 KiB flash goal)
$(foreach v,$(MCU_VARIANTS),$(foreach f,can_policy can_proto can_imu,$(MCU_BUILD)/$(v)/obj/hal/can/$(f).o)): MCU_OBJ_CFLAGS := -Os
# and the set-up (firmware/ctl_prep.c, fw_init.c: at fw_init and on new model parameters only)
$(foreach v,$(MCU_VARIANTS),$(foreach f,ctl_prep fw_init,$(MCU_BUILD)/$(v)/obj/firmware/$(f).o)): MCU_OBJ_CFLAGS := -Os
# likewise the board bring-up and the bus driver under the link (once at reset / once a tick)
$(foreach v,m4f m4f-hw,$(foreach f,board_stm32f405 bxcan can_bxcan link_can,$(MCU_BUILD)/$(v)/obj/hal/mcu/$(f).o)): MCU_OBJ_CFLAGS := -Os
MCU_LDFLAGS := -nostdlib -Wl,--gc-sections -Llinker -Wl,--fatal-warnings
# the float/double twin (host_sim/ref_ctl.c) needs <math.h>'s prototypes; tests/mcu/twin_libm.c defines them
MCU_TWIN_CFLAGS := $(MCU_CFLAGS) -Itests/mcu/include
MCU_TWIN_DEFS_m4f := -DREF_CTL_FLOAT -DREF_CTL_NO_FINITE_TIME
MCU_TWIN_DEFS_m3  := -DREF_CTL_NO_FINITE_TIME
MCU_TWIN_DEFS_rv32 := -DREF_CTL_NO_FINITE_TIME
# rv32 also builds the float twin (bench_ref_f; soft float too, rv32imac has no FPU)
MCU_TWINF_DEFS := -DREF_CTL_FLOAT -DREF_CTL_NO_FINITE_TIME

HAVE_MODEL_FX := $(wildcard model/model_fx.c)
HAVE_REF_CTL  := $(wildcard host_sim/ref_ctl.c)
HAVE_FW       := $(wildcard firmware/fw.h)

# the data side of hal_mcu.c per image (hal/mcu/mcu_link.h): a sensor snapshot + torque latch
# (link_none.c) unless an image names another; the chip's control image runs the CAN drive link
# over bxCAN, pil_link the same link over a recorded bus (its transport is in the test)
MCU_LINK_DEFAULT := hal/mcu/link_none.c
MCU_LINK_m4f-hw_control := hal/mcu/link_can.c hal/mcu/can_bxcan.c
MCU_LINK_pil_link := hal/mcu/link_can.c
MCU_LINK_pil_link_bad := hal/mcu/link_can.c
MCU_LINK_link_ops := hal/mcu/link_can.c
mcu_link_srcs = $(or $(MCU_LINK_$(1)_$(2)),$(MCU_LINK_$(2)),$(MCU_LINK_DEFAULT))

# images built for every emulated variant; the hardware variant gets the control image only
MCU_IMAGES := selftest faulttest $(if $(HAVE_MODEL_FX),pil_qddot pil_qddot_bad bench_qddot) \
              $(if $(HAVE_REF_CTL),bench_ref) $(if $(HAVE_FW),pil_fw pil_fw_bad pil_link pil_link_bad link_ops bench_fw bench_slow control)
MCU_IMAGES_HW := $(if $(HAVE_FW),control)

# sources per image (besides the HAL and board)
MCU_SRC_selftest      := tests/mcu/selftest.c
MCU_SRC_faulttest     := tests/mcu/faulttest.c
MCU_SRC_pil_qddot     := tests/mcu/pil_qddot.c $(MCU_BUILD)/gen/pil_qddot_vec.c $(MCU_CTL_SRCS)
MCU_SRC_pil_qddot_bad := tests/mcu/pil_qddot.c $(MCU_BUILD)/gen/pil_qddot_bad.c $(MCU_CTL_SRCS)
MCU_SRC_bench_qddot   := tests/mcu/bench_qddot.c tests/mcu/bench_mark.c $(MCU_CTL_SRCS)
MCU_SRC_pil_fw        := tests/mcu/pil_fw.c $(MCU_BUILD)/gen/pil_fw_vec.c $(MCU_CTL_SRCS)
MCU_SRC_pil_fw_bad    := tests/mcu/pil_fw.c $(MCU_BUILD)/gen/pil_fw_bad.c $(MCU_CTL_SRCS)
MCU_SRC_pil_link      := tests/mcu/pil_link.c $(MCU_BUILD)/gen/pil_link_vec.c $(MCU_CTL_SRCS)
MCU_SRC_pil_link_bad  := tests/mcu/pil_link.c $(MCU_BUILD)/gen/pil_link_bad.c $(MCU_CTL_SRCS)
MCU_SRC_link_ops      := tests/mcu/link_ops.c $(MCU_CTL_SRCS)
MCU_SRC_bench_fw      := tests/mcu/bench_fw.c tests/mcu/bench_mark.c $(MCU_BUILD)/gen/pil_fw_vec.c $(MCU_CTL_SRCS)
MCU_SRC_bench_slow    := tests/mcu/bench_slow.c tests/mcu/bench_mark.c $(MCU_BUILD)/gen/pil_fw_vec.c $(MCU_CTL_SRCS)
MCU_SRC_control       := firmware/app/app_main.c $(MCU_CTL_SRCS)
MCU_SRC_bench_ref     := tests/mcu/bench_ref.c tests/mcu/bench_mark.c tests/mcu/twin_libm.c host_sim/ref_ctl.c
MCU_SRC_bench_ref_f   := $(MCU_SRC_bench_ref)
# rv32 images: the same set, plus the float twin
MCU_IMAGES_rv32 := $(MCU_IMAGES) $(if $(HAVE_REF_CTL),bench_ref_f)

# object path of a source for a variant ($1 variant, $2 sources); generated files keep gen/
mcu_objs = $(patsubst %.S,$(MCU_BUILD)/$(1)/obj/%.o,$(patsubst %.c,$(MCU_BUILD)/$(1)/obj/%.o,$(patsubst $(MCU_BUILD)/%,%,$(2))))

define MCU_VARIANT_RULES
$(MCU_BUILD)/$(1)/obj/%.o: %.c
	@mkdir -p $$(@D)
	$(MCU_CC_$(1)) $(MCU_CFLAGS) $$(MCU_OBJ_CFLAGS) $(MCU_INC_$(1)) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) -MMD -MP -c $$< -o $$@
$(MCU_BUILD)/$(1)/obj/%.o: %.S
	@mkdir -p $$(@D)
	$(MCU_CC_$(1)) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) -g -Wall -Werror -Wa,--fatal-warnings -MMD -MP -c $$< -o $$@
$(MCU_BUILD)/$(1)/obj/gen/%.o: $(MCU_BUILD)/gen/%.c
	@mkdir -p $$(@D)
	$(MCU_CC_$(1)) $(MCU_CFLAGS) $(MCU_INC_$(1)) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) -MMD -MP -c $$< -o $$@
# the twin is float/double code: its own flags, its own object directory (twinf: the float one)
$(MCU_BUILD)/$(1)/twin/%.o: %.c
	@mkdir -p $$(@D)
	$(MCU_CC_$(1)) $(MCU_TWIN_CFLAGS) $(MCU_INC_$(1)) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) $(MCU_TWIN_DEFS_$(1)) -MMD -MP -c $$< -o $$@
$(MCU_BUILD)/$(1)/twinf/%.o: %.c
	@mkdir -p $$(@D)
	$(MCU_CC_$(1)) $(MCU_TWIN_CFLAGS) $(MCU_INC_$(1)) $(MCU_CPU_$(1)) $(MCU_DEFS_$(1)) $(MCU_TWINF_DEFS) -MMD -MP -c $$< -o $$@
-include $$(shell find $(MCU_BUILD)/$(1) -name '*.d' 2>/dev/null)
endef
$(foreach v,$(MCU_VARIANTS),$(eval $(call MCU_VARIANT_RULES,$(v))))

# $1 variant, $2 image: link with the board script; keep the map file
mcu_image_objs = $(if $(filter bench_ref,$(2)),$(call mcu_twin_objs,$(1),$(MCU_SRC_$(2))),$(if $(filter bench_ref_f,$(2)),$(call mcu_twinf_objs,$(1),$(MCU_SRC_$(2))),$(call mcu_objs,$(1),$(MCU_SRC_$(2)))))
define MCU_IMAGE_RULE
$(MCU_BUILD)/$(1)/$(2).elf: $(call mcu_image_objs,$(1),$(2)) \
                           $(call mcu_objs,$(1),$(MCU_HAL_SRCS_$(1)) $(call mcu_link_srcs,$(1),$(2)) $(MCU_BOARDSRC_$(1))) \
                           linker/$(MCU_SECT_$(1)) linker/$(MCU_LDS_$(1))
	$(MCU_CC_$(1)) $(MCU_CPU_$(1)) $(MCU_LDFLAGS) -T$(MCU_LDS_$(1)) -Wl,-Map=$$(@:.elf=.map) -o $$@ $$(filter %.o,$$^) -lgcc
endef
mcu_twin_objs = $(patsubst %.c,$(MCU_BUILD)/$(1)/twin/%.o,$(2))
mcu_twinf_objs = $(patsubst %.c,$(MCU_BUILD)/$(1)/twinf/%.o,$(2))
$(foreach v,m4f m3,$(foreach i,$(MCU_IMAGES),$(eval $(call MCU_IMAGE_RULE,$(v),$(i)))))
$(foreach i,$(MCU_IMAGES_HW),$(eval $(call MCU_IMAGE_RULE,m4f-hw,$(i))))
# the MPS2 AN385 models a real watchdog (the CMSDK APB watchdog; netduinoplus2's IWDG is a stub)
MCU_SRC_wdt_test := tests/mcu/wdt_test.c
$(eval $(call MCU_IMAGE_RULE,m3,wdt_test))
$(foreach i,$(MCU_IMAGES_rv32),$(eval $(call MCU_IMAGE_RULE,rv32,$(i))))

MCU_ELFS := $(foreach v,m4f m3,$(foreach i,$(MCU_IMAGES),$(MCU_BUILD)/$(v)/$(i).elf)) \
            $(foreach i,$(MCU_IMAGES_HW),$(MCU_BUILD)/m4f-hw/$(i).elf) $(MCU_BUILD)/m3/wdt_test.elf \
            $(foreach i,$(MCU_IMAGES_rv32),$(MCU_BUILD)/rv32/$(i).elf) \
            $(MCU_BUILD)/m4f-hw/bxcan_check.o

# rv32: the same sources (HAL, control path, PIL/selftest images; not bench_mark.c, GCC's noipa)
# compile warning-free with clang for riscv32 too (compile only; the images are GCC's)
MCU_RV_CLANG_SRCS := $(filter %.c,$(MCU_HAL_SRCS_rv32) $(MCU_BOARDSRC_rv32)) hal/mcu/link_none.c hal/mcu/link_can.c \
                     $(MCU_CTL_SRCS) firmware/app/app_main.c \
                     tests/mcu/selftest.c tests/mcu/faulttest.c $(if $(HAVE_MODEL_FX),tests/mcu/pil_qddot.c) $(if $(HAVE_FW),tests/mcu/pil_fw.c tests/mcu/pil_link.c tests/mcu/link_ops.c)
MCU_RV_CLANG_OBJS := $(patsubst %.c,$(MCU_BUILD)/rv32/clang/%.o,$(MCU_RV_CLANG_SRCS))
$(MCU_BUILD)/rv32/clang/%.o: %.c
	@mkdir -p $(@D)
	$(CLANG) --target=riscv32-unknown-elf -march=rv32imac -mabi=ilp32 -mcmodel=medany $(WARN) $(INC) -O2 \
	    -ffreestanding -nostdinc -isystem $(MCU_CLANG_RESDIR)/include $(MCU_DEFS_rv32) -c $< -o $@
# the link must fail when RAM cannot hold .data + .bss + the stack (linker/sections_rv32.ld ASSERT):
# link the selftest with a 64 KiB stack (all of RAM) and require the ASSERT's message
$(MCU_BUILD)/rv32/ld_assert.ok: $(call mcu_objs,rv32,$(MCU_SRC_selftest) $(MCU_HAL_SRCS_rv32) $(MCU_BOARDSRC_rv32)) linker/sections_rv32.ld linker/virt_rv32.ld
	@if $(MCU_CC_rv32) $(MCU_CPU_rv32) $(MCU_LDFLAGS) -Tvirt_rv32.ld -Wl,--defsym=STACK_SIZE=0x10000 -o $(@:.ok=.elf) $(filter %.o,$^) -lgcc \
	      >$(@:.ok=.log) 2>&1; then echo "rv32: FAIL: a 64 KiB stack in 64 KiB of RAM linked"; rm -f $(@:.ok=.elf); exit 1; fi
	@grep -q "RAM overflow" $(@:.ok=.log) || { cat $(@:.ok=.log); echo "rv32: FAIL: the link failed, but not on the RAM ASSERT"; exit 1; }
	@echo "rv32: the RAM-overflow ASSERT fires (64 KiB stack refused)"
	@touch $@
MCU_ELFS += $(MCU_RV_CLANG_OBJS) $(MCU_BUILD)/rv32/ld_assert.ok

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
$(MCU_BUILD)/gen/pil_link_vec.c: $(BUILD)/host/biped-pilgen
	@mkdir -p $(@D)
	$(BUILD)/host/biped-pilgen link -o $@
$(MCU_BUILD)/gen/pil_link_bad.c: $(BUILD)/host/biped-pilgen
	@mkdir -p $(@D)
	$(BUILD)/host/biped-pilgen link --corrupt 4001 -o $@

# the instruction-counting TCG plugin (host gcc; declares the QEMU plugin v1 API itself)
$(MCU_BUILD)/libicount.so: tests/mcu/icount_plugin.c
	@mkdir -p $(@D)
	$(CC) -std=c11 -Wall -Wextra -Werror -O2 -shared -fPIC -fvisibility=hidden -o $@ $<

.PHONY: firmware mcu-bench
firmware: $(MCU_ELFS)
	@for f in $(filter %.elf,$(MCU_ELFS)); do case $$f in */rv32/*) b=riscv64-unknown-elf-;; *) b=arm-none-eabi-;; esac; \
	    $${b}size $$f | tail -n 1; done

TEST_DEPS  += $(MCU_ELFS) $(MCU_BUILD)/libicount.so
BENCH_DEPS += mcu-bench
mcu-bench: $(MCU_ELFS) $(MCU_BUILD)/libicount.so
	@BUILD=$(BUILD) sh tests/mcu/bench.sh
