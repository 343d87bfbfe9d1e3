# walk.mk - the closed-loop benchmark (make bench): simulated seconds per wall second, firmware + plant, RK4 1e-4 s, 1 kHz
.PHONY: bench-walk
bench-walk: $(BUILD)/host/biped-sim
	$(BUILD)/host/biped-sim --steps 200 --quiet --bench
BENCH_DEPS += bench-walk
