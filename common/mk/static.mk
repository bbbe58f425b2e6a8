# common/mk/static.mk: programs linked statically (-static-pie).
#
# ecbs-plant needs libm's sin, cos, atan and pow (its tyre and rider models).
# Mapped as libm.so, libm costs it about 600 kB of resident memory: the
# loader runs every IFUNC resolver of the library and the kernel maps the
# neighbouring pages of each page touched, tables included. Linked
# statically, the program holds the few objects of libm, libc, libsocketcan,
# libinih and libcrypto it calls and nothing else (docs/BENCH.md, "Memory").
# A static program cannot dlopen() a shared library safely (a second C
# library would come with it), so it links the "_linked" forms of the two
# lazy loaders: the same functions, found by the linker.
STATIC_PROGRAMS    := ecbs-plant
STATIC_LINKED_SRCS := common/secoc_crypto_linked.c common/lazy_pow_linked.c
CHECK_SRCS         += $(STATIC_LINKED_SRCS)
STATIC_PKG_LIBS     = $(shell $(PKG_CONFIG) --static --libs libsocketcan inih libcrypto)
$(addprefix $(BIN)/,$(STATIC_PROGRAMS)): LDLIBS_ALL = -static $(STATIC_PKG_LIBS) -lm $(GC_SECTIONS)
