# common/mk/fmt.mk: number formatting without printf (the traces' rows).
LIB_SRCS += common/fmt_fixed.c    # "%.Nf", "%d", "%u" byte for byte as printf, exact
CHECK_SRCS += common/fmt_fixed.c tests/unit/test_fmt_fixed.c
$(eval $(call unit_test,test_fmt_fixed,tests/unit/test_fmt_fixed.c))
