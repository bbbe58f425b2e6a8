# common/mk/e2e.mk: end-to-end protection and the cyclic-TX scheduler.
LIB_SRCS += common/crc8.c        # CRC-8/SAE-J1850, table-driven
CHECK_SRCS += common/crc8.c tests/unit/test_crc8.c
$(eval $(call unit_test,test_crc8,tests/unit/test_crc8.c))
LIB_SRCS += common/e2e.c         # E2E protect/check: counter, CRC, timeout, rx status
CHECK_SRCS += common/e2e.c tests/unit/test_e2e.c
$(eval $(call unit_test,test_e2e,tests/unit/test_e2e.c))
LIB_SRCS += common/tx_sched.c    # cyclic-TX scheduler over a node's const table
CHECK_SRCS += common/tx_sched.c tests/unit/test_tx_sched.c
$(eval $(call unit_test,test_tx_sched,tests/unit/test_tx_sched.c))
CHECK_SRCS += tests/unit/test_e2e_quiet.c
$(eval $(call unit_test,test_e2e_quiet,tests/unit/test_e2e_quiet.c))
