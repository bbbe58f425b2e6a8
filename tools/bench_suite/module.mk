# tools/bench_suite: `make bench` also runs the suite benchmark (docs/BENCH.md):
# ecbs-sim speed on the urban cycle, lockstep on vcan (native or User-Mode
# Linux) and the raw frame round trip measured in the same vcan run. Results:
# a table on stdout and $(BUILD)/bench/suite.json.
#
# The top-level `bench` recipe runs every binary in $(BENCHES); this fragment
# adds a phony prerequisite to it instead. It waits for the bench binaries and
# the suite's programs, so nothing is compiling while it measures; its
# recipe runs before `bench`'s own (bench_codec).
SUITE_BENCH_PROGS := $(addprefix $(BIN)/,ecbs-sim ecbs-plant ecbs-ebc ecbs-gen ecbs-bms ecbs-bustest)

.PHONY: bench-suite
bench-suite: $(SUITE_BENCH_PROGS) $(BENCHES)
	@echo "== tools/bench_suite/bench_suite.sh"
	@ECBS_BIN=$(BIN) ECBS_BENCH_OUT=$(BUILD)/bench tools/bench_suite/bench_suite.sh

bench: bench-suite

# The real-time part (docs/BENCH.md, "Real time"): the four daemons in real
# time beside a minimal node, with candump open; $(BUILD)/bench/realtime.json.
# After the suite part, so the two vcan runs do not overlap.
.PHONY: bench-realtime
bench-realtime: $(SUITE_BENCH_PROGS) $(BIN)/ecbs-decode $(BENCHES) | bench-suite
	@echo "== tools/bench_suite/bench_realtime.sh"
	@ECBS_BIN=$(BIN) ECBS_BENCH_OUT=$(BUILD)/bench tools/bench_suite/bench_realtime.sh

bench: bench-realtime

# The start-up order part (docs/BENCH.md, "Start-up in any order"): the four
# programs started in four orders in real time, candump open, counted as
# orders started clean; $(BUILD)/bench/startup.json. After the real-time parts,
# so the vcan runs do not overlap.
.PHONY: bench-startup
bench-startup: $(SUITE_BENCH_PROGS) $(BIN)/ecbs-decode $(BENCHES) | bench-realtime bench-secoc-realtime
	@echo "== tools/bench_suite/bench_startup.sh"
	@ECBS_BIN=$(BIN) ECBS_BENCH_OUT=$(BUILD)/bench tools/bench_suite/bench_startup.sh

bench: bench-startup

# The targets' condition in one command (docs/BENCH.md, "Re-measuring at the
# targets' condition"): the 10-minute real-time run (the EBC and the minimal
# node at SCHED_FIFO BENCH_RT_PRIORITY, the other programs one below, 0 for
# off; under UML the guest at that host priority too) and the start-up orders, each with a niced build
# of the tree looping on the host's other CPU. About 25 minutes.
BENCH_RT_PRIORITY ?= 50
.PHONY: bench-rt-targets
bench-rt-targets: $(SUITE_BENCH_PROGS) $(BIN)/ecbs-decode
	@echo "== tools/bench_suite/bench_realtime.sh (10 minutes, niced build beside it)"
	@ECBS_BIN=$(BIN) ECBS_BENCH_OUT=$(BUILD)/bench ECBS_BENCH_RT_LOAD=build \
	    ECBS_BENCH_RT_PRIORITY=$(BENCH_RT_PRIORITY) ECBS_BENCH_RT_SET="events=90 v0_kmh=20 spacing_m=20 dwell_s=0.5" \
	    tools/bench_suite/bench_realtime.sh
	@echo "== tools/bench_suite/bench_startup.sh (niced build beside it)"
	@ECBS_BIN=$(BIN) ECBS_BENCH_OUT=$(BUILD)/bench ECBS_BENCH_RT_LOAD=build tools/bench_suite/bench_startup.sh
