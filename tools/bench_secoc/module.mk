# tools/bench_secoc: `make bench` - sign/verify cost of the security profile against the E2E CRC-8, same run.
CHECK_SRCS += tools/bench_secoc/bench_secoc.c
$(eval $(call bench,bench_secoc,tools/bench_secoc/bench_secoc.c))
# The lockstep tick with the profile off and on (one vcan run), after the suite bench.
.PHONY: bench-secoc-lockstep
bench-secoc-lockstep: all | bench-suite
	@tools/bench_secoc/bench_lockstep.sh
bench: bench-secoc-lockstep
# The real-time lever -> command latency with the profile off and on (two vcan runs), after the real-time bench.
.PHONY: bench-secoc-realtime
bench-secoc-realtime: all | bench-realtime bench-secoc-lockstep
	@echo "== tools/bench_secoc/bench_realtime_secoc.sh"
	@ECBS_BIN=$(BIN) ECBS_BENCH_OUT=$(BUILD)/bench tools/bench_secoc/bench_realtime_secoc.sh
bench: bench-secoc-realtime
