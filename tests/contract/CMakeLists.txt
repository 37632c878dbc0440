# Contract tier: backend_contract.h run against every backend that can run
# here. host_sim runs in this folder; the QEMU backend runs the same
# contract over the PIL link (tests/target/test_contract_qemu.cc, labels
# target and contract). The STM32F4 backend compiles against the same
# concept and needs a bench (docs/target.md).
aquaservo_add_test(test_contract_host_sim LABELS contract SOURCES test_contract_host_sim.cc
  LIBS aquaservo_plant aquaservo_hal_host_sim)
