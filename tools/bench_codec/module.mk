# tools/bench_codec: `make bench` - pack+unpack ns per message of the generated
# codec beside a memcpy, a shift-and-mask reference with constant shifts (generated
# from the DBC by shift-ref-gen) and the run-time DBC codec, measured in the same run.
CHECK_SRCS += tools/bench_codec/bench_codec.c tools/bench_codec/shift_ref_gen.c
$(eval $(call boot_program,shift-ref-gen,tools/bench_codec/shift_ref_gen.c $(DBC_CLI_SRCS)))
$(GEN)/bench_shift_ref.c: dbc/ecbs.dbc $(BIN)/shift-ref-gen
	@mkdir -p $(@D)
	$(BIN)/shift-ref-gen -o $@ dbc/ecbs.dbc
$(eval $(call bench,bench_codec,tools/bench_codec/bench_codec.c $(GEN)/bench_shift_ref.c))
