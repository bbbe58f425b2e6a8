# common/mk/startup_grace.mk: the start-up grace every node shares (an input never received yet is no fault).
LIB_SRCS += common/startup_grace.c    # start-up grace: never-seen inputs excused until it ends
CHECK_SRCS += common/startup_grace.c tests/unit/test_startup_grace.c
$(eval $(call unit_test,test_startup_grace,tests/unit/test_startup_grace.c))
