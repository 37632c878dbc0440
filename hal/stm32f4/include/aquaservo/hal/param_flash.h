// Parameter flash of the STM32F407: sectors 10 and 11 (128 KiB each, at
// 0x080C0000 and 0x080E0000), programmed and erased through the flash
// controller's registers (RM0090 section 3): the linker script keeps the
// image below 0x080C0000 so these two sectors hold nothing else.
//
//   unlock   FLASH_KEYR <- 0x45670123, then 0xCDEF89AB (CR.LOCK clears)
//   erase    wait SR.BSY = 0; CR = PSIZE x32 | SER | SNB(sector); CR |= STRT; wait BSY
//   program  wait BSY; CR = PSIZE x32 | PG; write the word; wait BSY
//   errors   SR.WRPERR/PGAERR/PGPERR/PGSERR/OPERR -> false (cleared by writing 1)
//   lock     CR.LOCK <- 1 after each operation
//   cache    after an erase, reset the data cache (ACR DCEN off, DCRST, DCEN on)
//
// PSIZE x32 needs a 2.7-3.6 V supply. While a sector erases, code fetched
// from flash stalls (single bank): a 128 KiB erase takes on the order of a
// second (datasheet tERASE128KB), longer than the control period, which is
// why storing is allowed in DISABLED only, and within the link-mode IWDG
// timeout (22 s at the fastest LSI, docs/target.md). Main context only.
#pragma once

#include <cstdint>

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
  /// The parameter sectors and their addresses.
  static constexpr std::uint32_t kSector[2] = {10u, 11u};
  static constexpr std::uint32_t kSectorBase[2] = {0x080C0000u, 0x080E0000u};
  static constexpr std::uint32_t kSectorWords = 128u * 1024u / 4u;

  /// Erases the slot's sector; false on a controller error.
  bool erase_slot(std::uint32_t slot) {
    if (slot > 1) return false;
    unlock();
    wait_idle();
    reg(kSr) = kSrErrors;  // clear stale error flags (write 1 to clear)
    reg(kCr) = kCrPsizeX32 | kCrSer | (kSector[slot] << kCrSnbShift);
    reg(kCr) = reg(kCr) | kCrStrt;
    wait_idle();
    const bool ok = finish();
    // The flash data cache may still hold the sector's old lines: reset it
    // (DCEN off, DCRST pulse, DCEN back) so read_word() sees the erase.
    const std::uint32_t acr = reg(kAcr);
    reg(kAcr) = acr & ~kAcrDcen;
    reg(kAcr) = (acr & ~kAcrDcen) | kAcrDcrst;
    reg(kAcr) = acr & ~kAcrDcrst;
    return ok;
  }

  /// Programs one 32-bit word of the slot; false on a controller error.
  bool program_word(std::uint32_t slot, std::uint32_t index, std::uint32_t word) {
    if (slot > 1 || index >= kSectorWords) return false;
    unlock();
    wait_idle();
    reg(kSr) = kSrErrors;
    reg(kCr) = kCrPsizeX32 | kCrPg;
    cell(slot, index) = word;
    wait_idle();
    return finish();
  }

  /// Reads one word through the memory map.
  std::uint32_t read_word(std::uint32_t slot, std::uint32_t index) const {
    if (slot > 1 || index >= kSectorWords) return 0xFFFFFFFFu;
    return cell(slot, index);
  }

 private:
  static volatile std::uint32_t& reg(std::uint32_t addr) {
    return *reinterpret_cast<volatile std::uint32_t*>(addr);
  }
  static volatile std::uint32_t& cell(std::uint32_t slot, std::uint32_t index) {
    return *reinterpret_cast<volatile std::uint32_t*>(kSectorBase[slot] + 4u * index);
  }
  static void unlock() {
    if (reg(kCr) & kCrLock) {
      reg(kKeyr) = kKey1;
      reg(kKeyr) = kKey2;
    }
  }
  static void wait_idle() {
    while (reg(kSr) & kSrBsy) {
    }
  }
  // Clears PG/SER, relocks, reports and clears any error flag.
  static bool finish() {
    const std::uint32_t errors = reg(kSr) & kSrErrors;
    reg(kSr) = errors;
    reg(kCr) = kCrLock;
    return errors == 0;
  }
};

/// The parameter flash driver of this board.
using SelectedParamFlash = Stm32ParamFlash;

}  // namespace aquaservo::hal
