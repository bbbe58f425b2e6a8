# tests/integration: shell tests run on a vcan interface through the runner.
#
#   make integration               every tests/integration/test_*.sh, one runner
#                                  start (one UML boot) for all of them
#   make integration T=test_foo    just that one (several: T="test_a test_b")
#   make runner-contract           the runner's own contract, from the host
#
# `make test` runs both after the unit tests. `integration` builds the
# programs first (`make -o all integration` skips that).

.PHONY: integration runner-contract

integration: all
	@vcan_scripts/vcan-run.sh -- tests/integration/run-all.sh $(T)

runner-contract:
	@tests/integration/runner_contract.sh

TEST_STEPS += runner-contract integration

# The stand-in for systemd's NOTIFY_SOCKET that test_systemd_notify.sh listens with.
$(eval $(call program,ecbs-notify-listen,tests/integration/notify_listen.c))
CHECK_SRCS += tests/integration/notify_listen.c

# The attacker of test_secoc_attack.sh: forged, replayed and re-freshened frames on a secured bus.
$(eval $(call program,ecbs-secoc-attack,tests/integration/secoc_attack.c tools/decode/candump_line.c))
CHECK_SRCS += tests/integration/secoc_attack.c
