// Target entry point, identical for every board: the board comes from
// <aquaservo/hal/backend.h>, which the CMake backend selection provides.

#include "aquaservo/app/firmware_app.h"
#include "aquaservo/hal/backend.h"
#include "aquaservo/hal/param_flash.h"

namespace {

using Board = aquaservo::hal::SelectedBackend;
// The board's parameter flash: STM32F4 sectors 1/2 (16 KiB), or QEMU's emulated region.
using App = aquaservo::app::FirmwareApp<Board, aquaservo::hal::SelectedParamFlash>;

// Set once in main() before any tick source starts; read by the tick path.
App* g_app = nullptr;

}  // namespace

extern "C" [[gnu::noinline]] void aquaservo_on_tick() {
  if (g_app != nullptr) g_app->tick();
}

int main() {
  static Board board;
  board.init();
  static App app(board);
  g_app = &app;
  app.start();
  for (;;) app.poll();
}
