// Parameter flash of the STM32F407: sectors 1 and 2 (16 KiB each, at
// 0x08004000 and 0x08008000), programmed and erased through the flash
// controller's registers (RM0090 section 3). The linker script keeps the
// vector table alone in sector 0 and the image from sector 3 on
// (toolchain/ld/stm32f407.ld), so these two sectors hold nothing else.
//
//   unlock   FLASH_KEYR <- 0x45670123, then 0xCDEF89AB (CR.LOCK clears)
//   erase    wait SR.BSY = 0; CR = PSIZE x32 | SER | SNB(sector); CR |= STRT; wait BSY
//   program  wait BSY; CR = PSIZE x32 | PG; write the word; wait BSY
//   errors   SR.WRPERR/PGAERR/PGPERR/PGSERR/OPERR -> false (cleared by writing 1)
//   lock     CR.LOCK <- 1 after each operation
//   cache    after an erase, reset the data cache (ACR DCEN off, DCRST, DCEN on)
//
// Times (DS8626, "Flash memory programming", x32 parallelism, VDD 2.7-3.6 V;
// the constants are in stm32f4_flash_times.h):
// 16 KiB sector erase 250 ms typical, 500 ms max; word program 16 us
// typical, 100 us max. A store (one erase, kRecordWords programs) therefore
// takes at most 0.5 s + 63 x 100 us = 0.506 s. PSIZE x32 needs VDD >= 2.7 V:
// the backend sets the brown-out reset to level 3 (2.7 V) at boot.
//
// The flash is single-bank: while it erases or programs, every fetch from
// flash stalls - the main loop's code, and the vector fetch of any
// interrupt. So the start-and-wait of each operation runs from RAM
// (AQUASERVO_RAMFUNC) and reloads the IWDG on every poll of BSY: a started
// watchdog (it cannot be stopped) never sees the erase. The application
// stores only with the valve off and the tick masked for the store's
// duration (firmware_app.h, on_param), so no tick is due while the flash
// is busy; the tick handler is not in RAM. Main context only.
#pragma once

#include <cstdint>

#include "aquaservo/hal/stm32f4_mmio.h"

namespace aquaservo::hal {

/// STM32F4 flash controller driver for the two parameter sectors.
class Stm32ParamFlash {
 public:
  static constexpr std::uint32_t kFlashBase = 0x40023C00u;  ///< FLASH interface registers
  static constexpr std::uint32_t kAcr = kFlashBase + 0x00u;
  static constexpr std::uint32_t kAcrDcen = 1u << 10;
  static constexpr std::uint32_t kAcrDcrst = 1u << 12;
  static constexpr std::uint32_t kKeyr = kFlashBase + 0x04u;
  static constexpr std::uint32_t kSr = kFlashBase + 0x0Cu;
  static constexpr std::uint32_t kCr = kFlashBase + 0x10u;
  static constexpr std::uint32_t kKey1 = 0x45670123u;
  static constexpr std::uint32_t kKey2 = 0xCDEF89ABu;
  static constexpr std::uint32_t kCrPg = 1u << 0;
  static constexpr std::uint32_t kCrSer = 1u << 1;
  static constexpr std::uint32_t kCrSnbShift = 3;        ///< SNB[3:0] at bits 6:3
  static constexpr std::uint32_t kCrPsizeX32 = 2u << 8;  ///< PSIZE = 0b10: 32-bit parallelism
  static constexpr std::uint32_t kCrStrt = 1u << 16;
  static constexpr std::uint32_t kCrLock = 1u << 31;
  static constexpr std::uint32_t kSrBsy = 1u << 16;
  /// OPERR | WRPERR | PGAERR | PGPERR | PGSERR.
  static constexpr std::uint32_t kSrErrors = (1u << 1) | (1u << 4) | (1u << 5) | (1u << 6) | (1u << 7);
  /// IWDG key register and its reload key (RM0090 19.4.1).
  static constexpr std::uint32_t kIwdgKr = 0x40003000u;
  static constexpr std::uint32_t kIwdgReload = 0xAAAAu;
  /// The parameter sectors and their addresses.
  static constexpr std::uint32_t kSector[2] = {1u, 2u};
  static constexpr std::uint32_t kSectorBase[2] = {0x08004000u, 0x08008000u};
  static constexpr std::uint32_t kSectorWords = 16u * 1024u / 4u;

  /// Erases the slot's sector; false on a controller error.
  bool erase_slot(std::uint32_t slot) {
    if (slot > 1) return false;
    unlock();
    const std::uint32_t errors = start_and_wait(kCrPsizeX32 | kCrSer | (kSector[slot] << kCrSnbShift), 0, 0);
    const bool ok = finish(errors);
    // The flash data cache may still hold the sector's old lines: reset it
    // (DCEN off, DCRST pulse, DCEN back) so read_word() sees the erase.
    const std::uint32_t acr = mmio::reg(kAcr);
    mmio::reg(kAcr) = acr & ~kAcrDcen;
    mmio::reg(kAcr) = (acr & ~kAcrDcen) | kAcrDcrst;
    mmio::reg(kAcr) = acr & ~kAcrDcrst;
    return ok;
  }

  /// Programs one 32-bit word of the slot; false on a controller error.
  bool program_word(std::uint32_t slot, std::uint32_t index, std::uint32_t word) {
    if (slot > 1 || index >= kSectorWords) return false;
    unlock();
    return finish(start_and_wait(kCrPsizeX32 | kCrPg, kSectorBase[slot] + 4u * index, word));
  }

  /// Reads one word through the memory map.
  std::uint32_t read_word(std::uint32_t slot, std::uint32_t index) const {
    if (slot > 1 || index >= kSectorWords) return 0xFFFFFFFFu;
    return mmio::reg(kSectorBase[slot] + 4u * index);
  }

 private:
  // From RAM, with every operand in registers (nothing read from flash
  // while it is busy): waits for a previous operation, clears stale error
  // flags, writes CR, then starts the erase (STRT) or writes the word
  // (address != 0), and polls BSY, reloading the IWDG on every poll.
  // Returns the error flags.
  AQUASERVO_RAMFUNC static std::uint32_t start_and_wait(std::uint32_t cr, std::uint32_t address,
                                                        std::uint32_t word) {
    [[maybe_unused]] mmio::RamCode ram;
    while (mmio::reg(kSr) & kSrBsy) mmio::reg(kIwdgKr) = kIwdgReload;
    mmio::reg(kSr) = kSrErrors;  // write 1 to clear
    mmio::reg(kCr) = cr;
    if (address != 0) mmio::reg(address) = word;
    else mmio::reg(kCr) = cr | kCrStrt;
    while (mmio::reg(kSr) & kSrBsy) mmio::reg(kIwdgKr) = kIwdgReload;
    return mmio::reg(kSr) & kSrErrors;
  }
  static void unlock() {
    if (mmio::reg(kCr) & kCrLock) {
      mmio::reg(kKeyr) = kKey1;
      mmio::reg(kKeyr) = kKey2;
    }
  }
  // Clears PG/SER, relocks, clears the error flags; true when there were none.
  static bool finish(std::uint32_t errors) {
    mmio::reg(kSr) = errors;
    mmio::reg(kCr) = kCrLock;
    return errors == 0;
  }
};

/// The parameter flash driver of this board.
using SelectedParamFlash = Stm32ParamFlash;

}  // namespace aquaservo::hal
