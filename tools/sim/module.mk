# tools/sim: ecbs-sim, every node's logic and the plant in one process over an in-memory bus.
SIM_BUS_SRCS := tools/sim/membus.c
SIM_SECOC_SRCS := tools/sim/sim_secoc.c
CHECK_SRCS += $(SIM_BUS_SRCS)
$(eval $(call unit_test,test_membus,tests/unit/test_membus.c $(SIM_BUS_SRCS)))

# The simulator links each node exactly as its daemon does (the *_NODE_SRCS
# lists of nodes/*/module.mk) and the plant's run driver.
SIM_SRCS := tools/sim/sim.c $(SIM_BUS_SRCS) $(SIM_SECOC_SRCS) $(EBC_NODE_SRCS) $(GENERATOR_NODE_SRCS) $(BMS_NODE_SRCS) \
            $(PLANT_LOGIC_SRCS) $(PLANT_SETUP_SRCS)
# Linked with link-time optimisation where the compiler has it (SIM_LTO, the Makefile).
$(eval $(call program,ecbs-sim,$(SIM_SRCS),$(SIM_LTO)))
$(eval $(call asan_program,ecbs-sim,$(SIM_SRCS)))
CHECK_SRCS += tools/sim/sim.c $(SIM_SECOC_SRCS)

# make test: the simulator under ASan + UBSan on the host (it cannot run inside
# UML), on a single stop and on the 10 km urban cycle; its traces must equal
# the plain build's byte for byte.
.PHONY: sim-asan
sim-asan: $(BIN)/ecbs-sim $(BUILD)/asan/bin/ecbs-sim
	@mkdir -p $(BUILD)/sim-asan
	@set -e; for s in stop20 urban baseline-stop40; do \
	  $(BIN)/ecbs-sim -q -c tools/scenarios/$$s.ini -t $(BUILD)/sim-asan/$$s.plain.csv >/dev/null 2>&1; \
	  $(BUILD)/asan/bin/ecbs-sim -q -c tools/scenarios/$$s.ini -t $(BUILD)/sim-asan/$$s.asan.csv \
	    >/dev/null 2>$(BUILD)/sim-asan/$$s.asan.err || { cat $(BUILD)/sim-asan/$$s.asan.err; exit 1; }; \
	  cmp $(BUILD)/sim-asan/$$s.plain.csv $(BUILD)/sim-asan/$$s.asan.csv; \
	  echo "sim-asan: $$s: ASan+UBSan run clean, trace equals the plain build's"; \
	done
	@# the security profile: the same keys, both builds on trip 1; their buses carry the same bytes
	@set -e; d=$(BUILD)/sim-asan/secoc; rm -rf $$d; mkdir -p $$d/keys $$d/fv-plain $$d/fv-asan; \
	$(BIN)/ecbs-keygen --id 1 $$d/keys/EBC.key $$d/keys/GEN.key $$d/keys/BMS.key $$d/keys/PLANT.key 2>/dev/null; \
	for b in plain asan; do \
	  bin=$(BIN); [ $$b = asan ] && bin=$(BUILD)/asan/bin; \
	  $$bin/ecbs-sim -q -c tools/scenarios/stop20.ini --set bus.security=secoc --set bus.key_dir=$$d/keys \
	    --set bus.freshness_dir=$$d/fv-$$b -t $$d/$$b.csv --candump $$d/$$b.log >/dev/null 2>$$d/$$b.err || \
	    { cat $$d/$$b.err; exit 1; }; \
	done; \
	cmp $$d/plain.csv $$d/asan.csv; cmp $$d/plain.log $$d/asan.log; cmp $$d/plain.csv $(BUILD)/sim-asan/stop20.plain.csv; \
	echo "sim-asan: stop20 secured: ASan+UBSan run clean, trace and bus (CAN FD, MACs) equal the plain build's"
TEST_STEPS += sim-asan
