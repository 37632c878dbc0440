// Parameter flash of the QEMU image: an emulated NOR region in RAM with
// the same driver interface as the STM32F4's flash controller (two
// sectors; erase sets all ones, programming only clears bits). QEMU's
// mps2-an386 has no programmable flash, so the region lives in RAM and
// lasts as long as the QEMU process: enough to exercise store, load and
// the boot path (ParamOp::kLoad) over the link.
#pragma once

#include <cstdint>

namespace aquaservo::hal {

/// Emulated parameter flash. Not interrupt-safe; main context only.
class QemuParamFlash {
 public:
  /// Words per emulated sector (the record needs fewer).
  static constexpr std::uint32_t kSectorWords = 256;

  /// Power-on state: both sectors erased (a board that never stored a set).
  QemuParamFlash() {
    for (auto& sector : cells_)
      for (auto& w : sector) w = 0xFFFFFFFFu;
  }

  /// Erases sector `slot` (0 or 1) to all ones.
  bool erase_slot(std::uint32_t slot) {
    if (slot > 1) return false;
    for (std::uint32_t i = 0; i < kSectorWords; ++i) cells_[slot][i] = 0xFFFFFFFFu;
    ++erases_;
    return true;
  }
  /// Programs one word with NOR semantics: bits only go from 1 to 0.
  bool program_word(std::uint32_t slot, std::uint32_t index, std::uint32_t word) {
    if (slot > 1 || index >= kSectorWords) return false;
    cells_[slot][index] &= word;
    return true;
  }
  /// Reads one word (all ones outside the region).
  std::uint32_t read_word(std::uint32_t slot, std::uint32_t index) const {
    return slot > 1 || index >= kSectorWords ? 0xFFFFFFFFu : cells_[slot][index];
  }
  /// Sector erases since boot.
  std::uint32_t erases() const { return erases_; }

 private:
  std::uint32_t cells_[2][kSectorWords];
  std::uint32_t erases_ = 0;
};

/// The parameter flash driver of this board.
using SelectedParamFlash = QemuParamFlash;

}  // namespace aquaservo::hal
