# Contract tier: backend_contract.h run against every backend that can run
# here. host_sim runs in this folder; the QEMU backend runs the same
# contract over the PIL link (tests/target/test_contract_qemu.cc, labels
# target and contract). The STM32F4 backend runs the same contract on the
# host register model (tests/stm32f4_model, label contract).
aquaservo_add_test(test_contract_host_sim LABELS contract SOURCES test_contract_host_sim.cc
  LIBS aquaservo_plant aquaservo_hal_host_sim)
