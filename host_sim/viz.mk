# viz.mk - `make plots`: walk the robot in biped-sim (default gait, 20 steps, logged) and draw the log with biped-plot
PLOTS_DIR := $(BUILD)/plots
.PHONY: plots
# biped-sim exits 1 when the walker falls or stops short: still plot what it logged; exit 2 (bad use) stops.
plots: $(BUILD)/host/biped-sim $(BUILD)/host/biped-plot
	@mkdir -p $(PLOTS_DIR)
	@rc=0; $(BUILD)/host/biped-sim --steps 20 --quiet --log $(PLOTS_DIR)/walk.csv || rc=$$?; \
	  if [ $$rc -gt 1 ]; then exit $$rc; fi; \
	  if [ $$rc -eq 1 ]; then echo "plots: biped-sim did not walk 20 steps (exit 1); plotting what it logged"; fi
	@$(BUILD)/host/biped-plot $(PLOTS_DIR)/walk.csv -o $(PLOTS_DIR) >$(PLOTS_DIR)/summary.txt || { rc=$$?; cat $(PLOTS_DIR)/summary.txt; exit $$rc; }
	@head -n 2 $(PLOTS_DIR)/summary.txt
	@echo "plots: open $(abspath $(PLOTS_DIR))/index.html"
