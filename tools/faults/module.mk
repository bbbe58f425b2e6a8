# tools/faults: ecbs-faults, the fault campaign through ecbs-sim, and docs/RELIABILITY.md.
FAULTS_SRCS := tools/faults/campaign.c tools/faults/trace_stats.c nodes/plant/tyre.c
CHECK_SRCS += tools/faults/main.c tools/faults/campaign.c tools/faults/trace_stats.c tests/unit/test_trace_stats.c
$(eval $(call program,ecbs-faults,tools/faults/main.c $(FAULTS_SRCS)))
$(eval $(call unit_test,test_trace_stats,tests/unit/test_trace_stats.c tools/faults/trace_stats.c))

# make faults: the whole campaign, the node faults on vcan in real time first (through the runner: native
# vcan or User-Mode Linux, a few minutes), then the cases in ecbs-sim; writes docs/RELIABILITY.md and fails when
# a case misses its bar. The host's load average goes to build/faults/vcan/host_load once a second while the
# vcan campaign runs (its rows quote it: inside User-Mode Linux /proc/loadavg is the guest's). The vcan script's own status is not final: its rows are counted by ecbs-faults, and
# when it could not run at all (no rows) that is a missed case there.
.PHONY: faults faults-short
faults: setup
	@$(MAKE) --no-print-directory -j$(NPROC) all
	@rm -f $(BUILD)/faults/vcan/rows.md && mkdir -p $(BUILD)/faults/vcan
	@while :; do cut -d' ' -f1 /proc/loadavg >$(BUILD)/faults/vcan/host_load; sleep 1; done & sampler=$$!; \
	  vcan_scripts/vcan-run.sh -- tools/faults/vcan-campaign.sh $(BUILD)/faults/vcan || true; \
	  kill $$sampler
	@$(BIN)/ecbs-faults --sim $(BIN)/ecbs-sim --work $(BUILD)/faults --out docs/RELIABILITY.md \
	  --vcan $(BUILD)/faults/vcan/rows.md

# make test: a few cases per class, the report into build/ (docs/RELIABILITY.md is make faults' alone).
faults-short: $(BIN)/ecbs-faults $(BIN)/ecbs-sim
	@$(BIN)/ecbs-faults --short -q --sim $(BIN)/ecbs-sim --work $(BUILD)/faults-short \
	  --out $(BUILD)/faults-short/RELIABILITY.md
TEST_STEPS += faults-short
