// Parameter flash of the microbit image: two 1 KiB pages of the nRF51's
// own flash, erased and programmed through its NVMC (nRF51 RM v3.0, ch. 6:
// CONFIG at 0x504 selects write (1) or erase (2) mode, ERASEPAGE at 0x508
// takes a page address; programming only clears bits). QEMU models the
// NVMC (hw/nvram/nrf51_nvm.c), so store, load and the boot path run as on
// the part, in flash rather than in 2 KiB of the 16 KiB RAM.
#pragma once

#include <cstdint>

#include "cortex_m.h"

namespace aquaservo::hal {

/// The two pages (src/param_pages.cc): erased (all ones) in the image so
/// that a board that never stored a set boots from the defaults.
struct MicrobitParamPages {
  std::uint32_t words[2][256];  ///< page, word
};
extern "C" const MicrobitParamPages aquaservo_param_pages;

/// nRF51 NVMC parameter flash. Main context only.
class MicrobitParamFlash {
 public:
  /// Words per page (the record needs fewer).
  static constexpr std::uint32_t kSectorWords = 256;

  /// Erases page `slot` (0 or 1) to all ones.
  bool erase_slot(std::uint32_t slot) {
    if (slot > 1) return false;
    mode(kConfigErase);
    cortex_m::reg(kNvmc + kErasePage) = page_address(slot);
    wait_ready();
    mode(kConfigRead);
    ++erases_;
    return true;
  }
  /// Programs one word with NOR semantics: bits only go from 1 to 0.
  bool program_word(std::uint32_t slot, std::uint32_t index, std::uint32_t word) {
    if (slot > 1 || index >= kSectorWords) return false;
    mode(kConfigWrite);
    cortex_m::reg(page_address(slot) + 4 * index) = word;
    wait_ready();
    mode(kConfigRead);
    return true;
  }
  /// Reads one word (all ones outside the pages); volatile, since the
  /// compiler must not fold the erased image's constant.
  std::uint32_t read_word(std::uint32_t slot, std::uint32_t index) const {
    return slot > 1 || index >= kSectorWords ? 0xFFFFFFFFu
                                             : cortex_m::reg(page_address(slot) + 4 * index);
  }
  /// Page erases since boot.
  std::uint32_t erases() const { return erases_; }

 private:
  static std::uintptr_t page_address(std::uint32_t slot) {
    return reinterpret_cast<std::uintptr_t>(&aquaservo_param_pages.words[slot][0]);
  }
  static void mode(std::uint32_t m) {
    cortex_m::reg(kNvmc + kConfig) = m;
    wait_ready();
  }
  static void wait_ready() {
    while ((cortex_m::reg(kNvmc + kReady) & 1u) == 0) {
    }
  }
  static constexpr std::uintptr_t kNvmc = 0x4001E000;
  static constexpr std::uintptr_t kReady = 0x400, kConfig = 0x504, kErasePage = 0x508;
  static constexpr std::uint32_t kConfigRead = 0, kConfigWrite = 1, kConfigErase = 2;

  std::uint32_t erases_ = 0;
};

/// The parameter flash driver of this board.
using SelectedParamFlash = MicrobitParamFlash;

}  // namespace aquaservo::hal
