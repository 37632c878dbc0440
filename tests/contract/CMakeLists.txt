# Contract tier: backend_contract.h run against every backend. host_sim
# runs here; the QEMU backend runs the same contract over the PIL link
# (tests/target).
aquaservo_add_test(test_contract_host_sim LABELS contract SOURCES test_contract_host_sim.cc
  LIBS aquaservo_plant aquaservo_hal_host_sim)
