# tools/bustest: ecbs-bustest, the bus exchange / ping-pong tool over the CAN layer
# (its --help, --version and option errors through the bench tools' bench_cli.c).
$(eval $(call program,ecbs-bustest,tools/bustest/bustest.c tools/bench/bench_cli.c))
CHECK_SRCS += tools/bustest/bustest.c
