# common/mk/secoc.mk: the security profile (AES-128-CMAC over libcrypto, freshness, keys).
LIB_SRCS += common/secoc.c        # truncated CMAC sign/verify (EVP_MAC "CMAC")
LIB_SRCS += common/secoc_crypto.c # libcrypto loaded on first use (not linked: RSS)
$(call obj,common/secoc_crypto.c) $(call asanobj,common/secoc_crypto.c): CPPFLAGS_ALL += -DECBS_LIBCRYPTO_SONAME='"$(LIBCRYPTO_SONAME)"'
LIB_SRCS += common/secoc_fv.c     # freshness values: trip, reset period, message counter
LIB_SRCS += common/secoc_keys.c   # key files: owner/mode checks, key ids
LIB_SRCS += common/secoc_state.c  # the persisted trip counters
LIB_SRCS += common/secoc_frame.c  # the trailer (TFV + MAC) and the synchronisation message
LIB_SRCS += common/secoc_link.c   # one node's profile on the send/receive path (generated table)
CHECK_SRCS += common/secoc.c common/secoc_crypto.c common/secoc_fv.c common/secoc_keys.c common/secoc_state.c common/secoc_frame.c common/secoc_link.c
CHECK_SRCS += tests/unit/test_secoc.c tests/unit/test_secoc_fv.c tests/unit/test_secoc_keys.c tests/unit/test_secoc_link.c
$(eval $(call unit_test,test_secoc,tests/unit/test_secoc.c))
$(eval $(call unit_test,test_secoc_fv,tests/unit/test_secoc_fv.c))
$(eval $(call unit_test,test_secoc_keys,tests/unit/test_secoc_keys.c))
$(eval $(call unit_test,test_secoc_link,tests/unit/test_secoc_link.c))

# The profile's tables from the DBC (secoc-gen, a boot program like dbc2c).
SECOC_GEN_SRCS := tools/secoc_gen/secoc_gen.c $(DBC_CLI_SRCS)
$(eval $(call boot_program,secoc-gen,$(SECOC_GEN_SRCS)))
CHECK_SRCS += tools/secoc_gen/secoc_gen.c
$(GEN)/ecbs_secoc.h $(GEN)/ecbs_secoc.c &: dbc/ecbs.dbc $(BIN)/secoc-gen
	@mkdir -p $(GEN)
	$(BIN)/secoc-gen -o $(GEN) dbc/ecbs.dbc
GEN_SRCS += $(GEN)/ecbs_secoc.c
GEN_HDRS += $(GEN)/ecbs_secoc.h

# The profile in the node daemons' shell (logs, files): common/node_daemon.c calls it.
LIB_SRCS += common/node_secoc.c
CHECK_SRCS += common/node_secoc.c
TEST_STEPS += secoc-gen-check
.PHONY: secoc-gen-check
secoc-gen-check: $(BIN)/secoc-gen
	@tools/secoc_gen/test_secoc_gen.sh $(BIN)/secoc-gen
