# common/mk/exact_math.mk: round, llround, sqrt, fmin, fmax without libm
# (common/exact_math.h), and the programs linked without libm.
LIB_SRCS += common/exact_math.c  # libm's round, llround, fmin, fmax, bit for bit
LIB_SRCS += common/lazy_pow.c    # libm's pow through dlopen(), for the EBC's non-linear lever
CHECK_SRCS += common/exact_math.c common/lazy_pow.c tests/unit/test_exact_math.c
$(eval $(call unit_test,test_exact_math,tests/unit/test_exact_math.c))

# These daemons call nothing else from libm: not mapping it keeps ~300 kB of
# resident memory out of each (docs/BENCH.md, "Memory"). A libm call added to
# one of them is a link error here, not a silent regrowth.
# ecbs-ebc's only other libm call, pow, is loaded when the configuration needs
# it (common/lazy_pow.h).
NO_LIBM_PROGRAMS := ecbs-gen ecbs-bms ecbs-ebc
$(addprefix $(BIN)/,$(NO_LIBM_PROGRAMS)): LIBM :=
