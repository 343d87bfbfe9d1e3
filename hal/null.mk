# null.mk - tests/test_hal_null links the firmware against hal/null alone (hal/null/hal_null.o + libcore.a, no other backend): the proof that hal.h is all the firmware needs
define HALNULL_VARIANT
$(BUILD)/$(1)/tests/test_hal_null: $$($(1)_OBJ)/tests/test_hal_null.o $$($(1)_OBJ)/hal/null/hal_null.o $(BUILD)/$(1)/libcore.a
	@mkdir -p $$(@D)
	$$(CC_$(1)) $$(LDFLAGS_$(1)) -o $$@ $$^ -lcmocka
endef
$(eval $(call HALNULL_VARIANT,host))
$(eval $(call HALNULL_VARIANT,asan))
