# tests/fuzz: the libFuzzer targets beyond the DBC parser and the codecs (those two are in dbc/module.mk):
# the configuration reader with the [fault] reader on the same text, the drive-cycle reader, and the fault
# model's decisions. Seed corpora: tests/fuzz/corpus/<target>/.
#
#   make fuzz-long   every target for FUZZ_LONG_RUNS executions (default 10^7), at most FUZZ_LONG_SECONDS
#                    (default 3600: the DBC target at 5400/s on the shared machine at load 8 needs 31 min) each, with the seeds of tests/fuzz/corpus/<target>; prints runs,
#                    executions per second and coverage per target (and into build/fuzz/long/summary.txt);
#                    fails on a crash, a sanitizer report, or fewer runs than FUZZ_LONG_RUNS within the time;
#                    what the run found new is merged back into tests/fuzz/corpus/<target> (minimised: only
#                    inputs that add coverage), to commit. The bound is the run count; the time is only the
#                    cap that says so when a machine is far slower. The slowest target is the DBC parser:
#                    an execution costs in proportion to the input, and libFuzzer grows mutated inputs up
#                    to -max_len. Its limit is 4096 bytes (FUZZ_DBC_MAX_LEN): the seed corpus, whole DBC
#                    files among them, covers 654 edges cut at 4 KB against 655 at 8 KB (632 at 2 KB),
#                    since every DBC statement is line-local and the corpus holds each kind in small
#                    inputs; at 8 KB the target ran about 4000 executions a second on the shared machine,
#                    too few for 10^7 in half an hour. The other targets keep 8192. The cheap targets run
#                    first, so a cap reached by the last one does not hide their numbers.
FUZZ_LONG_RUNS    ?= 10000000
FUZZ_LONG_SECONDS ?= 3600
FUZZ_DBC_MAX_LEN  ?= 4096
FUZZ_INC          := -I. -Icommon -I$(GEN)
FUZZ_MORE         := fuzz_config fuzz_cycle fuzz_faults
FUZZ_ALL          := fuzz_dbc_parser fuzz_codec $(FUZZ_MORE)
CHECK_SRCS += tests/fuzz/fuzz_config.c tests/fuzz/fuzz_cycle.c tests/fuzz/fuzz_faults.c

FUZZ_CONFIG_SRCS := tests/fuzz/fuzz_config.c common/params.c common/errmsg.c common/fault_plan.c \
                    nodes/plant/plant_cfg.c nodes/plant/plant.c nodes/plant/tyre.c nodes/plant/pack.c \
                    nodes/plant/rider.c common/ocv.c common/vehicle.c common/physics.c $(GEN)/ecbs_msgs.c \
                    common/exact_math.c
$(FUZZ_DIR)/fuzz_config: $(FUZZ_CONFIG_SRCS) tests/fuzz/fuzz_file.h common/params.h common/fault_plan.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_INC) $(PKG_CFLAGS) -o $@ $(FUZZ_CONFIG_SRCS) $(PKG_LIBS) -lm

$(FUZZ_DIR)/fuzz_cycle: tests/fuzz/fuzz_cycle.c nodes/plant/cycle_file.c common/errmsg.c tests/fuzz/fuzz_file.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_INC) -o $@ tests/fuzz/fuzz_cycle.c nodes/plant/cycle_file.c common/errmsg.c -lm

$(FUZZ_DIR)/fuzz_faults: tests/fuzz/fuzz_faults.c common/fault_plan.c common/errmsg.c $(GEN)/ecbs_msgs.c common/exact_math.c
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(FUZZ_INC) -o $@ tests/fuzz/fuzz_faults.c common/fault_plan.c common/errmsg.c \
	  $(GEN)/ecbs_msgs.c common/exact_math.c -lm

# $(call fuzz_long,TARGET,EXTRA_SEED_DIRS[,MAX_LEN]): a bounded run into a scratch corpus, its numbers, then
# the merge.
define fuzz_long
	@rm -rf $(FUZZ_DIR)/long/$(1) && mkdir -p $(FUZZ_DIR)/long/$(1) tests/fuzz/corpus/$(1)
	@t0=$$(date +%s); if $(FUZZ_DIR)/$(1) -runs=$(FUZZ_LONG_RUNS) -max_total_time=$(FUZZ_LONG_SECONDS) \
	      -print_final_stats=1 -max_len=$(or $(3),8192) \
	      -artifact_prefix=$(FUZZ_DIR)/$(1)- $(FUZZ_DIR)/long/$(1) tests/fuzz/corpus/$(1) $(2) \
	      >$(FUZZ_DIR)/$(1).long.log 2>&1; then \
	  runs=$$(sed -n 's/^stat::number_of_executed_units: *//p' $(FUZZ_DIR)/$(1).long.log); \
	  rate=$$(sed -n 's/^stat::average_exec_per_sec: *//p' $(FUZZ_DIR)/$(1).long.log); \
	  cov=$$(grep -o 'cov: [0-9]* ft: [0-9]*' $(FUZZ_DIR)/$(1).long.log | tail -1); \
	  line="$(1): $$runs runs in $$(($$(date +%s) - t0)) s ($$rate/s), $$cov, no crash, no sanitizer report"; \
	  echo "$$line" | tee -a $(FUZZ_DIR)/long/summary.txt; \
	  [ "$$runs" -ge $(FUZZ_LONG_RUNS) ] || { echo "$(1): FAILED: $$runs runs < $(FUZZ_LONG_RUNS) in" \
	    "$(FUZZ_LONG_SECONDS) s"; exit 1; }; \
	else \
	  tail -40 $(FUZZ_DIR)/$(1).long.log; echo "$(1): FAILED (log: $(FUZZ_DIR)/$(1).long.log)"; exit 1; \
	fi
	@$(FUZZ_DIR)/$(1) -merge=1 -max_len=$(or $(3),8192) tests/fuzz/corpus/$(1) $(FUZZ_DIR)/long/$(1) \
	  >$(FUZZ_DIR)/$(1).merge.log 2>&1 || { tail -20 $(FUZZ_DIR)/$(1).merge.log; exit 1; }
	@echo "$(1): corpus tests/fuzz/corpus/$(1): $$(ls tests/fuzz/corpus/$(1) | wc -l) inputs"

endef

.PHONY: fuzz-long fuzz-more-short
# FUZZ_LONG_TARGETS picks some of them (make fuzz-long FUZZ_LONG_TARGETS="fuzz_dbc_parser fuzz_config"),
# in this order; the summary of a run collects the lines of the targets it ran.
FUZZ_LONG_TARGETS ?= fuzz_codec fuzz_cycle fuzz_faults fuzz_config fuzz_dbc_parser
FUZZ_SEEDS_fuzz_cycle      := tools/cycles
FUZZ_SEEDS_fuzz_config     := tools/scenarios
FUZZ_SEEDS_fuzz_dbc_parser := tests/dbc dbc
FUZZ_MAXLEN_fuzz_dbc_parser = $(FUZZ_DBC_MAX_LEN)

fuzz-long: $(addprefix $(FUZZ_DIR)/,$(FUZZ_ALL))
	@[ -z "$(filter-out $(FUZZ_ALL),$(FUZZ_LONG_TARGETS))" ] || \
	  { echo "fuzz-long: no such target: $(filter-out $(FUZZ_ALL),$(FUZZ_LONG_TARGETS))"; exit 2; }
	@mkdir -p $(FUZZ_DIR)/long && : >$(FUZZ_DIR)/long/summary.txt
	$(foreach t,$(FUZZ_LONG_TARGETS),$(call fuzz_long,$(t),$(FUZZ_SEEDS_$(t)),$(FUZZ_MAXLEN_$(t))))

# make test: the new targets for FUZZ_SHORT_SECONDS each, as fuzz-short does for the first two.
fuzz-more-short: $(addprefix $(FUZZ_DIR)/,$(FUZZ_MORE))
	$(call fuzz_run,fuzz_config,$(FUZZ_SHORT_SECONDS),tests/fuzz/corpus/fuzz_config tools/scenarios)
	$(call fuzz_run,fuzz_cycle,$(FUZZ_SHORT_SECONDS),tests/fuzz/corpus/fuzz_cycle)
	$(call fuzz_run,fuzz_faults,$(FUZZ_SHORT_SECONDS),tests/fuzz/corpus/fuzz_faults)
TEST_STEPS += fuzz-more-short
