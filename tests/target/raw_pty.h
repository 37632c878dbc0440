// A pseudo-terminal pair in raw mode for the tests that serve the link
// protocol themselves (a liar, the application over a board double): the
// host side opens `name` as it would a USB-serial adapter.
#pragma once

#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include "check.h"

namespace aquaservo::test {

/// Both ends of one pty; closed on destruction.
struct RawPty {
  int master = -1, slave = -1;
  char name[128] = {};
  RawPty() {
    CHECK(openpty(&master, &slave, name, nullptr, nullptr) == 0);
    termios raw{};
    tcgetattr(master, &raw);
    cfmakeraw(&raw);
    tcsetattr(master, TCSANOW, &raw);
  }
  ~RawPty() {
    if (master >= 0) close(master);
    if (slave >= 0) close(slave);
  }
  RawPty(const RawPty&) = delete;
  RawPty& operator=(const RawPty&) = delete;
};

}  // namespace aquaservo::test
