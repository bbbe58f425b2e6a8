# common/mk/rx_stall.mk: an input's observed silence (its timeout less the receiver's own stalls).
LIB_SRCS += common/rx_stall.c    # observed silence: wall silence less the receiver's stalls
CHECK_SRCS += common/rx_stall.c tests/unit/test_rx_stall.c
$(eval $(call unit_test,test_rx_stall,tests/unit/test_rx_stall.c))
