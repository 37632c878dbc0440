// The names the host tools print for fault-history codes
// (plant_sim::fault_code_name: `aquasim board faults`, the fault campaign,
// run metrics). Every monitor code 1..14 has its own name; the boot
// entries a board records after a reset (supervisor/fault_code.h) are
// named as the issue puts them - 0x40 watchdog reset, 0x41 brown-out,
// 0x42 power-on, 0x43 reset pin or software, 0x44 backup clock - and the
// codes between and beyond are "?", never a neighbour's name.
#include <cstring>
#include <set>
#include <string>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "aquaservo/supervisor/fault_code.h"
#include "check.h"

using aquaservo::plant_sim::fault_code_name;
namespace sv = aquaservo::supervisor;

int main() {
  std::set<std::string> names;
  for (unsigned c = 1; c <= sv::kMaxFaultCode; ++c) {
    CHECK(std::strcmp(fault_code_name(static_cast<std::uint8_t>(c)), "?") != 0);
    names.insert(fault_code_name(static_cast<std::uint8_t>(c)));
  }
  CHECK(names.size() == sv::kMaxFaultCode);
  CHECK(std::strcmp(fault_code_name(static_cast<std::uint8_t>(sv::FaultCode::kDacReadback)), "dac-readback") == 0);
  CHECK(std::strcmp(fault_code_name(sv::kResetWatchdog), "watchdog-reset") == 0);
  CHECK(std::strcmp(fault_code_name(sv::kResetBrownOut), "brown-out-reset") == 0);
  CHECK(std::strcmp(fault_code_name(sv::kResetPowerOn), "power-on-reset") == 0);
  CHECK(std::strcmp(fault_code_name(sv::kResetOther), "pin-or-software-reset") == 0);
  CHECK(std::strcmp(fault_code_name(sv::kBootBackupClock), "backup-clock") == 0);
  CHECK(sv::kResetWatchdog == 0x40 && sv::kBootBackupClock == 0x44);
  for (unsigned c : {15u, 0x3Fu, 0x45u, 0xFFu}) CHECK(std::strcmp(fault_code_name(static_cast<std::uint8_t>(c)), "?") == 0);
  return aquaservo::test::finish("test_fault_code_names");
}
