# common/mk/node_filters.mk: a node's receive side from the DBC's receiver lists: kernel filters, dispatch.
LIB_SRCS += common/node_filters.c  # ecbs_<node>_rx_ids[] (generated) -> exact-id struct can_filter
CHECK_SRCS += common/node_filters.c common/node_filters.h
LIB_SRCS += common/node_rx.c       # the nodes' one receive dispatch: msg_io + the DBC's range policy
CHECK_SRCS += common/node_rx.c common/node_rx.h
LIB_SRCS += common/node_sched.c       # the nodes' cyclic TX from the DBC's transmit lists (tx_sched, msg_io)
CHECK_SRCS += common/node_sched.c common/node_sched.h
LIB_SRCS += common/node_heartbeat.c  # the one heartbeat (State, FaultCode, FaultCount, RxErrorCount) of every node
CHECK_SRCS += common/node_heartbeat.c common/node_heartbeat.h

$(eval $(call unit_test,test_node_filters,tests/unit/test_node_filters.c))
CHECK_SRCS += tests/unit/test_node_filters.c
CHECK_SRCS += tests/unit/test_node_rx_index.c
$(eval $(call unit_test,test_node_rx_index,tests/unit/test_node_rx_index.c))
