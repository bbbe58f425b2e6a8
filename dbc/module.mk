# dbc/module.mk: the protocol (dbc/ecbs.dbc) and the C generated from it.
#
# dbc2c is a boot program: it is built from the DBC library's sources
# ($(DBC_LIB_SRCS), common/mk/dbc.mk) and its own source without libecbs.a (which holds the generated code) and before any generated
# header exists. Its output lands in $(GEN)/ and is never edited by hand.

DBC2C_SRCS := tools/dbc2c/dbc2c.c $(DBC_CLI_SRCS)
$(eval $(call boot_program,dbc2c,$(DBC2C_SRCS)))
PROGRAMS += $(BIN)/dbc2c
CHECK_SRCS += tools/dbc2c/dbc2c.c

$(GEN)/ecbs_msgs.h $(GEN)/ecbs_msgs.c &: dbc/ecbs.dbc $(BIN)/dbc2c
	@mkdir -p $(GEN)
	$(BIN)/dbc2c --strict --prefix ecbs -o $(GEN) dbc/ecbs.dbc

GEN_SRCS += $(GEN)/ecbs_msgs.c
GEN_HDRS += $(GEN)/ecbs_msgs.h

# ---------------------------------------------------------------------------
# Tests. tests/dbc/test_layouts.dbc (Motorola, signed, 64-bit, multiplexed,
# extended id) is generated with prefix "tl" for test_codec and the codec
# fuzzer only; it is not part of libecbs.a.
$(GEN)/tl_msgs.h $(GEN)/tl_msgs.c &: tests/dbc/test_layouts.dbc $(BIN)/dbc2c
	@mkdir -p $(GEN)
	$(BIN)/dbc2c --prefix tl -o $(GEN) tests/dbc/test_layouts.dbc

GEN_HDRS += $(GEN)/tl_msgs.h

$(eval $(call unit_test,test_dbc_parser,tests/unit/test_dbc_parser.c))
$(eval $(call unit_test,test_codec,tests/unit/test_codec.c $(GEN)/tl_msgs.c))
CHECK_SRCS += tests/unit/test_dbc_parser.c tests/unit/test_codec.c tests/fuzz/fuzz_dbc_parser.c tests/fuzz/fuzz_codec.c

# Every bad fixture through dbc2c: exit status 2 and "file:line:col: message".
.PHONY: dbc2c-errors
dbc2c-errors: $(BIN)/dbc2c
	@tests/dbc/check_errors.sh $(BIN)/dbc2c

# ---------------------------------------------------------------------------
# libFuzzer targets, always built with clang: the DBC parser, and
# unpack -> pack -> unpack of every generated message (ecbs and tl).
#   make fuzz               FUZZ_SECONDS (default 60) per target
#   make fuzz-short         FUZZ_SHORT_SECONDS (default 10) per target, part of `make test`
FUZZ_CC            ?= clang
FUZZ_SECONDS       ?= 60
FUZZ_SHORT_SECONDS ?= 10
FUZZ_DIR           := $(BUILD)/fuzz
FUZZ_CFLAGS        := $(CSTD) -g -O1 $(WARN) -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_TARGETS       := fuzz_dbc_parser fuzz_codec

$(FUZZ_DIR)/fuzz_dbc_parser: tests/fuzz/fuzz_dbc_parser.c $(DBC_LIB_SRCS) common/dbc.h common/dbc_internal.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Icommon -o $@ tests/fuzz/fuzz_dbc_parser.c $(DBC_LIB_SRCS) -lm

# (the generated encoders round with common/exact_math.c)
$(FUZZ_DIR)/fuzz_codec: tests/fuzz/fuzz_codec.c $(GEN)/ecbs_msgs.c $(GEN)/ecbs_msgs.h $(GEN)/tl_msgs.c $(GEN)/tl_msgs.h \
                        common/exact_math.c common/exact_math.h
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Icommon -I$(GEN) -o $@ tests/fuzz/fuzz_codec.c $(GEN)/ecbs_msgs.c $(GEN)/tl_msgs.c \
	  common/exact_math.c -lm

# $(call fuzz_run,TARGET,SECONDS,SEED_DIRS): the corpus grows in $(FUZZ_DIR)/corpus/TARGET;
# a crash leaves $(FUZZ_DIR)/TARGET-crash-* and fails the step with the log's tail.
define fuzz_run
	@mkdir -p $(FUZZ_DIR)/corpus/$(1)
	@if $(FUZZ_DIR)/$(1) -max_total_time=$(2) -artifact_prefix=$(FUZZ_DIR)/$(1)- \
	      $(FUZZ_DIR)/corpus/$(1) $(3) >$(FUZZ_DIR)/$(1).log 2>&1; then \
	  echo "$(1): $$(grep -o 'Done [0-9]* runs in [0-9]* second' $(FUZZ_DIR)/$(1).log), no crash, no sanitizer report"; \
	else \
	  tail -40 $(FUZZ_DIR)/$(1).log; echo "$(1): FAILED (log: $(FUZZ_DIR)/$(1).log)"; exit 1; \
	fi
endef

.PHONY: fuzz fuzz-short
fuzz: $(addprefix $(FUZZ_DIR)/,$(FUZZ_TARGETS))
	$(call fuzz_run,fuzz_dbc_parser,$(FUZZ_SECONDS),tests/fuzz/corpus/fuzz_dbc_parser tests/dbc dbc)
	$(call fuzz_run,fuzz_codec,$(FUZZ_SECONDS),)

fuzz-short: $(addprefix $(FUZZ_DIR)/,$(FUZZ_TARGETS))
	$(call fuzz_run,fuzz_dbc_parser,$(FUZZ_SHORT_SECONDS),tests/fuzz/corpus/fuzz_dbc_parser tests/dbc dbc)
	$(call fuzz_run,fuzz_codec,$(FUZZ_SHORT_SECONDS),)

TEST_STEPS += dbc2c-errors fuzz-short
