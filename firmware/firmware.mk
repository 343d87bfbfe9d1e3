# firmware.mk - the controller benchmark (make bench): biped-benchctl prints ns per fixed and double step
.PHONY: bench-ctl
bench-ctl: $(BUILD)/host/biped-benchctl
	$(BUILD)/host/biped-benchctl --runs 7 --iters 20000
BENCH_DEPS += bench-ctl
