# nodes/plant: the rest of the motorcycle: pure logic, its frames, a run driver, and the ecbs-plant daemon.
PLANT_LOGIC_SRCS := nodes/plant/plant.c nodes/plant/tyre.c nodes/plant/pack.c nodes/plant/rider.c \
                    nodes/plant/recorder.c nodes/plant/plant_cfg.c nodes/plant/plant_io.c \
                    nodes/plant/plant_run.c nodes/plant/cycle_file.c
CHECK_SRCS += $(PLANT_LOGIC_SRCS)

$(eval $(call unit_test,test_plant,tests/unit/test_plant.c $(PLANT_LOGIC_SRCS)))
$(eval $(call unit_test,test_tyre,tests/unit/test_tyre.c nodes/plant/tyre.c))
$(eval $(call unit_test,test_plant_io,tests/unit/test_plant_io.c $(PLANT_LOGIC_SRCS)))

# Start-up shared by ecbs-plant and ecbs-sim (tables, checks, cycle file, name). It reads the EBC's
# lever characteristic from [ebc] (the rider must know it), hence ebc_cfg.c for the daemon.
PLANT_SETUP_SRCS := nodes/plant/plant_setup.c
# Linked statically (common/mk/static.mk): its libm would otherwise cost ~600 kB resident.
$(eval $(call program,ecbs-plant,nodes/plant/main.c $(PLANT_LOGIC_SRCS) $(PLANT_SETUP_SRCS) nodes/ebc/ebc_cfg.c \
                              $(STATIC_LINKED_SRCS)))
CHECK_SRCS += nodes/plant/main.c $(PLANT_SETUP_SRCS)
$(eval $(call unit_test,test_plant_setup,tests/unit/test_plant_setup.c $(PLANT_LOGIC_SRCS) $(PLANT_SETUP_SRCS) nodes/ebc/ebc_cfg.c))
