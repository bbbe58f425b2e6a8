# tools/keygen: ecbs-keygen, key files for the security profile, and its test step.
CHECK_SRCS += tools/keygen/keygen.c
# RAND_bytes: the key generator links libcrypto itself (the daemons load it only for the profile).
$(eval $(call program,ecbs-keygen,tools/keygen/keygen.c,$$(LIBCRYPTO_LIBS)))
TEST_STEPS += keygen-check
.PHONY: keygen-check
keygen-check: $(BIN)/ecbs-keygen
	tools/keygen/test_keygen.sh $(BIN)/ecbs-keygen
