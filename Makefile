# ECBS — Electrical Combi Braking System, top-level build.
#
# One non-recursive GNU Makefile. Each directory describes its own sources in a
# module.mk fragment (included below) using the macros defined here; nothing in
# a fragment runs make again. Everything built lands under build/.
#
#   make            build everything (daemons and tools in build/bin/)
#   make test       set up what is missing, build, run unit, sanitizer and vcan tests
#   make demo       set up, bring up vcan (native or UML), run the suite end to end
#   make check      cppcheck + clang-format dry run
#   make bench      benchmarks, reported as ratios against an in-run baseline
#   make install    programs, config, units and docs under $(DESTDIR)$(PREFIX)
#   make test-arm64 the arm64 build under qemu-user and on vcan (docs/DEPLOY.md)
#   make clean
#
# Cross-building: `make CROSS=aarch64-linux-gnu-` builds for that target into
# build/aarch64-linux-gnu/ with $(CROSS)gcc, $(CROSS)ar and $(CROSS)pkg-config
# (after `vcan_scripts/setup.sh --arch arm64`). CC, AR, PKG_CONFIG and HOSTCC
# (the compiler for build-time tools such as dbc2c) may also be given one by
# one.
#
# `make test` and `make demo` first run vcan_scripts/setup.sh (installs missing
# Debian packages when run as root), then re-enter this Makefile for the build,
# because pkg-config can only answer once the packages are there.

.DEFAULT_GOAL := all
SHELL := /bin/bash

CROSS   ?=
ifneq ($(CROSS),)
BUILD   ?= build/$(patsubst %-,%,$(CROSS))
# make's built-in defaults (cc, ar) give way to the cross tools; a CC or AR
# given on the command line or in the environment is kept.
ifeq ($(origin CC),default)
CC      := $(CROSS)gcc
endif
ifeq ($(origin AR),default)
AR      := $(CROSS)ar
endif
PKG_CONFIG ?= $(CROSS)pkg-config
endif
BUILD   ?= build
# Where `make install` puts things (systemd/module.mk); SYSCONFDIR is also
# compiled into common/bus_supervise.c: with no --config the daemons read
# $(SYSCONFDIR)/ecbs/ecbs.ini when it exists.
PREFIX     ?= /usr/local
SYSCONFDIR ?= /etc
# Quiet by default ("CC file"); `make V=1` shows the full commands.
ifeq ($(V),1)
Q :=
say = @true
else
Q := @
say = @printf '  %-6s %s\n' $(1) $(2)
endif
BIN     := $(BUILD)/bin
GEN     := $(BUILD)/gen
NPROC   := $(shell nproc 2>/dev/null || echo 2)
VERSION := $(shell git describe --always --dirty 2>/dev/null || echo 0.1)

CC      ?= cc
AR      ?= ar
HOSTCC  ?= cc
PKG_CONFIG ?= pkg-config
PKGS    := libsocketcan cmocka inih libcrypto
# Errors are not thrown away: the pkg-check step below names a missing package
# before anything compiles (otherwise it would surface as an undefined symbol).
PKG_CFLAGS = $(shell $(PKG_CONFIG) --cflags $(PKGS))
# libcrypto is not linked: the security profile loads it on first use
# (common/secoc_crypto.c; linked, it would cost every daemon ~1.6 MB of RSS).
# Its soname follows OpenSSL's major version (3.x: libcrypto.so.3).
PKG_LIBS   = $(shell $(PKG_CONFIG) --libs $(filter-out libcrypto,$(PKGS))) -ldl
LIBCRYPTO_LIBS = $(shell $(PKG_CONFIG) --libs libcrypto)
LIBCRYPTO_SONAME = libcrypto.so.$(firstword $(subst ., ,$(shell $(PKG_CONFIG) --modversion libcrypto)))

# -Wno-missing-field-initializers: parameter tables list rows positionally and leave the
# type-specific trailing fields (choices, str_size) to zero on purpose.
WARN    := -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wformat=2 -Wundef -Wpointer-arith -Wcast-qual -Wvla \
           -Wno-missing-field-initializers
# -ffp-contract=off: no fused multiply-add, on any target, so that every build
# (native, arm64, clang, the simulator's link-time optimised one) computes the
# same doubles and the traces stay byte-identical (ISO C mode implies it in gcc;
# said here so no other flag can change it).
CSTD    := -std=c11 -D_GNU_SOURCE -ffp-contract=off
OPT     ?= -O2 -g
# Link-time optimisation of ecbs-sim (gcc only, SIM_LTO= turns it off): its
# per-frame path crosses many small functions of common/ (receive dispatch,
# E2E check, CRC, schedulers) that only the link sees together. The objects
# carry gcc's intermediate code beside their machine code (fat LTO objects),
# so every other program links from the same objects as before, unchanged.
CC_IS_GCC := $(shell $(CC) --version 2>/dev/null | grep -q 'Free Software Foundation' && echo 1)
SIM_LTO ?= $(if $(CC_IS_GCC),-flto=auto)
OBJ_LTO  = $(if $(SIM_LTO),$(SIM_LTO) -ffat-lto-objects)
# gcc optimises at link time on its own when an object carries that code: the
# other links say -fno-lto (a -fno-lto anywhere wins, so not ecbs-sim's).
LINK_LTO = $(if $(SIM_LTO),-fno-lto)
CFLAGS  ?=
CPPFLAGS_ALL = -I. -Icommon -I$(GEN) -DECBS_VERSION='"$(VERSION)"' $(PKG_CFLAGS)
# -fno-math-errno: sqrt is then the one instruction it is in IEEE arithmetic, not a call
# into libm for negative inputs (common/exact_math.h); no result changes.
MATHFLAGS := -fno-math-errno
# Each function and object in its own section, and the linker (GC_SECTIONS, on the
# link lines through LDLIBS_ALL) drops those no one calls: 36 to 48 kB less of each
# daemon's own pages resident (docs/BENCH.md, "Memory").
SECTIONFLAGS := -ffunction-sections -fdata-sections
GC_SECTIONS  := -Wl,--gc-sections
CFLAGS_ALL   = $(CSTD) $(OPT) $(WARN) $(MATHFLAGS) $(SECTIONFLAGS) $(CFLAGS)
# libm, unless a program's fragment empties LIBM for it (common/mk/exact_math.mk):
# a program that maps libm pays ~300 kB of resident memory for it.
LIBM         := -lm
LDLIBS_ALL   = $(PKG_LIBS) $(LIBM) $(GC_SECTIONS)

# Sanitizer variant: unit tests and the in-process simulator are also built with
# ASan + UBSan into $(BUILD)/asan/ and run by `make test` on the host (ASan's
# shadow memory clashes with User-Mode Linux's address space, see docs/VCAN.md).
SAN_FLAGS := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

# ---------------------------------------------------------------------------
# Variables the fragments append to
LIB_SRCS   :=   # common/ library sources (everything links libecbs.a)
GEN_SRCS   :=   # generated C sources (under $(GEN)/)
GEN_HDRS   :=   # generated headers, made before anything compiles
PROGRAMS   :=   # build/bin/<name> targets
UNIT_TESTS :=   # build/tests/<name> targets (and their asan twins)
BENCHES    :=   # build/bench/<name> targets, run by `make bench`
TEST_STEPS :=   # extra phony steps that `make test` runs after the unit tests
CHECK_SRCS  =   # sources cppcheck and clang-format look at (hand-written only)

obj     = $(patsubst %.c,$(BUILD)/obj/%.o,$(1))
asanobj = $(patsubst %.c,$(BUILD)/asan/obj/%.o,$(1))

# $(call program,NAME,SOURCES[,EXTRA_LDLIBS])
#   build/bin/NAME from SOURCES linked against libecbs.a.
define program
PROGRAMS += $(BIN)/$(1)
$(BIN)/$(1): $(call obj,$(2)) $(BUILD)/libecbs.a
	@mkdir -p $$(@D)
	$$(call say,LD,$$@)
	$$(Q)$$(CC) $$(CFLAGS_ALL) $$(if $$(findstring -flto,$(3)),,$$(LINK_LTO)) -o $$@ $(call obj,$(2)) $(BUILD)/libecbs.a $$(LDLIBS_ALL) $(3)
endef

# $(call asan_program,NAME,SOURCES[,EXTRA_LDLIBS])
#   build/asan/bin/NAME: the same program with ASan + UBSan.
define asan_program
PROGRAMS += $(BUILD)/asan/bin/$(1)
$(BUILD)/asan/bin/$(1): $(call asanobj,$(2)) $(BUILD)/asan/libecbs.a
	@mkdir -p $$(@D)
	$$(call say,LD,$$@)
	$$(Q)$$(CC) $$(CFLAGS_ALL) $$(SAN_FLAGS) -o $$@ $(call asanobj,$(2)) $(BUILD)/asan/libecbs.a $$(LDLIBS_ALL) $(3)
endef

# $(call unit_test,NAME,SOURCES[,EXTRA_LDFLAGS])
#   A CMocka test built twice: build/tests/NAME and build/asan/tests/NAME.
#   SOURCES normally is tests/unit/NAME.c; a test that reaches internals by
#   #including a module's .c lists only itself and must not need that module
#   from libecbs.a. EXTRA_LDFLAGS carries -Wl,--wrap=... for faked syscalls.
define unit_test
UNIT_TESTS += $(BUILD)/tests/$(1) $(BUILD)/asan/tests/$(1)
$(BUILD)/tests/$(1): $(call obj,$(2)) $(BUILD)/libecbs.a
	@mkdir -p $$(@D)
	$$(call say,LD,$$@)
	$$(Q)$$(CC) $$(CFLAGS_ALL) $$(LINK_LTO) -o $$@ $(call obj,$(2)) $(BUILD)/libecbs.a $$(LDLIBS_ALL) $(3)
$(BUILD)/asan/tests/$(1): $(call asanobj,$(2)) $(BUILD)/asan/libecbs.a
	@mkdir -p $$(@D)
	$$(call say,LD,$$@)
	$$(Q)$$(CC) $$(CFLAGS_ALL) $$(SAN_FLAGS) -o $$@ $(call asanobj,$(2)) $(BUILD)/asan/libecbs.a $$(LDLIBS_ALL) $(3)
endef

# $(call boot_program,NAME,SOURCES)
#   A build-time tool (the DBC code generator) that must exist before the
#   generated headers do: its objects go to $(BUILD)/boot/ and do not wait for
#   $(GEN_HDRS), and it does not link libecbs.a (which holds generated code).
#   Built with $(HOSTCC): it runs on the build machine, also when cross-building.
define boot_program
$(BIN)/$(1): $(patsubst %.c,$(BUILD)/boot/obj/%.o,$(2))
	@mkdir -p $$(@D)
	$$(call say,LD,$$@)
	$$(Q)$$(HOSTCC) $$(CFLAGS_ALL) -o $$@ $$^ -lm
endef

# $(call bench,NAME,SOURCES)
define bench
BENCHES += $(BUILD)/bench/$(1)
$(BUILD)/bench/$(1): $(call obj,$(2)) $(BUILD)/libecbs.a
	@mkdir -p $$(@D)
	$$(call say,LD,$$@)
	$$(Q)$$(CC) $$(CFLAGS_ALL) $$(LINK_LTO) -o $$@ $(call obj,$(2)) $(BUILD)/libecbs.a $$(LDLIBS_ALL)
endef

# ---------------------------------------------------------------------------
# Fragments. Order matters only in that common/ and dbc/ come first.
include common/module.mk
-include dbc/module.mk
include $(sort $(filter-out common/module.mk dbc/module.mk,\
          $(wildcard */module.mk */*/module.mk tests/*/module.mk)))

# ---------------------------------------------------------------------------
# Pattern rules
$(BUILD)/obj/%.o: %.c | $(GEN_HDRS) pkg-check
	@mkdir -p $(@D)
	$(call say,CC,$<)
	$(Q)$(CC) $(CPPFLAGS_ALL) $(CFLAGS_ALL) $(OBJ_LTO) -MMD -MP -c -o $@ $<

$(BUILD)/boot/obj/%.o: %.c
	@mkdir -p $(@D)
	$(call say,HOSTCC,$<)
	$(Q)$(HOSTCC) -I. -Icommon $(CFLAGS_ALL) -MMD -MP -c -o $@ $<

$(BUILD)/asan/obj/%.o: %.c | $(GEN_HDRS) pkg-check
	@mkdir -p $(@D)
	$(call say,CC-SAN,$<)
	$(Q)$(CC) $(CPPFLAGS_ALL) $(CFLAGS_ALL) $(SAN_FLAGS) -MMD -MP -c -o $@ $<

$(BUILD)/libecbs.a: $(call obj,$(LIB_SRCS) $(GEN_SRCS))
	@mkdir -p $(@D)
	$(call say,AR,$@)
	$(Q)rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/asan/libecbs.a: $(call asanobj,$(LIB_SRCS) $(GEN_SRCS))
	@mkdir -p $(@D)
	$(call say,AR,$@)
	$(Q)rm -f $@ && $(AR) rcs $@ $^

# (a cross build's tree under build/ is not this build's)
-include $(shell find $(BUILD) -path '$(BUILD)/*-*-*' -prune -o -name '*.d' -print 2>/dev/null)

# Every package pkg-config must know, checked once per make run before the
# first compile: a missing one is named, with the pkg-config in use.
.PHONY: pkg-check
pkg-check:
	@missing=; for p in $(PKGS); do $(PKG_CONFIG) --exists $$p 2>/dev/null || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "error: $(PKG_CONFIG) does not know:$$missing (its .pc files are missing: run vcan_scripts/setup.sh$(if $(CROSS), --arch <arch>))" >&2; \
	  exit 1; fi

# ---------------------------------------------------------------------------
# Top-level targets
.PHONY: all build-tests setup test test-run unit-test demo demo-run check bench clean

all: $(filter-out $(BUILD)/asan/%,$(PROGRAMS))

build-tests: $(PROGRAMS) $(UNIT_TESTS)

setup:
	@vcan_scripts/setup.sh

# The README's test command. Set-up first, then the build and the runs with
# pkg-config answering.
test: setup
	@$(MAKE) --no-print-directory -j$(NPROC) build-tests
	@$(MAKE) --no-print-directory test-run

# Unit tests (plain, then ASan + UBSan), then every registered step, in order.
test-run: unit-test $(TEST_STEPS)

unit-test: $(UNIT_TESTS)
	@tests/run-unit.sh $(UNIT_TESTS)

# The unit tests without their sanitizer twins (what a cross build runs under qemu).
.PHONY: unit-test-bins
unit-test-bins: $(filter-out $(BUILD)/asan/%,$(UNIT_TESTS))

demo: setup
	@$(MAKE) --no-print-directory -j$(NPROC) all
	@$(MAKE) --no-print-directory demo-run

check:
	cppcheck --quiet --error-exitcode=1 --std=c11 --enable=warning,style,performance,portability \
	  --inline-suppr --suppress=missingIncludeSystem -I common -I $(GEN) $(CHECK_SRCS)
	clang-format --dry-run --Werror $(CHECK_SRCS) $(wildcard $(addsuffix *.h,$(sort $(dir $(CHECK_SRCS)))))

bench: $(BENCHES)
	@set -e; for b in $(BENCHES); do echo "== $$b"; $$b; done

clean:
	rm -rf $(BUILD)
