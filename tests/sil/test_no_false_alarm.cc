// No false alarm (issue 8): a seeded sample of 500 fault-free supervised
// runs (short and long steps, wn and Kqa +-20 %, delta +-50 %, sensor noise
// up to 10 um, all drawn uniformly) takes no fault. `aquabench alarms`
// runs the full 10,000.
#include <cstdio>

#include "aquaservo/plant_sim/fault_campaign.h"
#include "check.h"

using namespace aquaservo;

int main() {
  const auto s = plant_sim::run_false_alarm_sweep(1, 500, {});
  std::printf("runs %llu, alarms %llu (first seed %llu, code %d)\n",
              static_cast<unsigned long long>(s.runs), static_cast<unsigned long long>(s.alarms),
              static_cast<unsigned long long>(s.first_alarm_seed), s.first_alarm_code);
  CHECK(s.runs == 500);
  CHECK(s.alarms == 0);
  return test::finish("test_no_false_alarm");
}
