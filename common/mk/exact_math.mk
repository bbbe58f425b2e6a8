# common/mk/exact_math.mk: round, llround, sqrt, fmin, fmax without libm
# (common/exact_math.h, a header only), and the programs linked without libm.
CHECK_SRCS += tests/unit/test_exact_math.c
$(eval $(call unit_test,test_exact_math,tests/unit/test_exact_math.c))

# These daemons call nothing else from libm: not mapping it keeps ~300 kB of
# resident memory out of each (docs/BENCH.md, "Memory"). A libm call added to
# one of them is a link error here, not a silent regrowth.
NO_LIBM_PROGRAMS := ecbs-gen ecbs-bms
$(addprefix $(BIN)/,$(NO_LIBM_PROGRAMS)): LIBM :=
