# tools/bench: what the bench tools (ecbs-monitor, ecbs-plot, ecbs-replay) share: signals
# by Message.Signal name from the generated table, VAL_ names from the DBC file, candump
# logs read whole, the command-line helpers (bench_cli.c, ecbs-bustest's too). The candump line parser and the frame-length formula are the ones
# ecbs-decode and ecbs-busload use; the DBC parser is in libecbs.a. (Fragments are
# included in sorted order: this one comes before the tools that use BENCH_SRCS.)
BENCH_SRCS := tools/bench/bench_sig.c tools/bench/bench_names.c tools/bench/bench_log.c tools/bench/bench_cli.c \
              tools/decode/candump_line.c tools/busload/busload.c
CHECK_SRCS += tools/bench/bench_sig.c tools/bench/bench_names.c tools/bench/bench_log.c tools/bench/bench_cli.c
$(eval $(call unit_test,test_bench_cli,tests/unit/test_bench_cli.c tools/bench/bench_cli.c))
CHECK_SRCS += tests/unit/test_bench_cli.c
