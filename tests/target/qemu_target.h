// The start every QEMU target test shares: the image is its only argument,
// the target is started and greeted, and a failure is one line on stderr.
#pragma once

#include <cstdio>
#include <string>

#include "aquaservo/plant_sim/pil_run.h"

namespace aquaservo::test {

/// Opens the QEMU image argv[1] into target (icount: -icount shift=0).
/// Returns 0 when it answered hello, else the exit code the test returns:
/// 2 for a wrong command line, 1 when the target did not start.
inline int open_qemu_target(int argc, char** argv, const char* name, bool icount,
                            plant_sim::PilTarget& target) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s IMAGE.elf\n", name);
    return 2;
  }
  plant_sim::PilLink link;
  link.path = argv[1];
  std::string err;
  if (!target.open(link, icount, err)) {
    std::fprintf(stderr, "%s: %s\n", name, err.c_str());
    return 1;
  }
  return 0;
}

}  // namespace aquaservo::test
