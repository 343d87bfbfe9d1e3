# gait.mk - the reference controller also compiles freestanding for Cortex-M (float and double), no libc beyond math.h
REFCTL_ARM_FLAGS := $(WARN) -I. -O2 -ffreestanding -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
$(BUILD)/refctl-arm/ok: host_sim/ref_ctl.c host_sim/ref_ctl.h
	@mkdir -p $(@D)
	arm-none-eabi-gcc $(REFCTL_ARM_FLAGS) -c $< -o $(@D)/ref_ctl_double.o
	arm-none-eabi-gcc $(REFCTL_ARM_FLAGS) -DREF_CTL_FLOAT -c $< -o $(@D)/ref_ctl_float.o
	arm-none-eabi-gcc $(REFCTL_ARM_FLAGS) -DREF_CTL_FLOAT -DREF_CTL_NO_FINITE_TIME -c $< -o $(@D)/ref_ctl_float_noft.o
	@if arm-none-eabi-nm -u $(@D)/ref_ctl_float_noft.o | grep -vE ' U (sinf|cosf|memcpy)$$'; then \
	  echo "refctl-arm: FAIL: ref_ctl.c (float, no finite-time) needs more than sinf/cosf (above)"; exit 1; fi
	@if arm-none-eabi-nm -u $(@D)/ref_ctl_float.o | grep -E '__aeabi_d'; then \
	  echo "refctl-arm: FAIL: the float build of ref_ctl.c uses double helpers (above)"; exit 1; fi
	@touch $@
TEST_DEPS += $(BUILD)/refctl-arm/ok
