// Parameter flash of the virtual axis: the board's two sectors (A/B
// slots, storage.h) kept in a file, so a stored set outlives the process
// as it outlives a power cycle on a board.
//
// The file is the flash's image: 2 x kSectorWords little-endian 32-bit
// words, slot 0 first; a new file starts erased (all ones). Every erase
// and every programmed word is written through to the file at once
// (pwrite of that sector or that word), in the order storage.h issues
// them, so a process killed at any point (kill -9) leaves the file as a
// power cut leaves a NOR flash: the commit word (the magic, programmed
// last) decides whether the new record exists, and the other slot still
// holds the previous one. Optional model times (erase, per word) make
// that window wide enough for a test to hit.
//
// FirmwareApp default-constructs its flash driver, so the file is opened
// once by the shell (attach()) before the application is made; the
// driver's instances share it.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <string>

namespace aquaservo::hal {

/// Flash driver over a file (params::FlashDriver). Main context only.
class FileParamFlash {
 public:
  /// Words per sector (the record needs fewer), as the QEMU region.
  static constexpr std::uint32_t kSectorWords = 256;
  /// Size of the file: both sectors.
  static constexpr std::size_t kFileBytes = 2u * kSectorWords * 4u;

  /// Opens (or creates, erased) the flash file at path; false with a
  /// one-line reason in err (a file of another size is not a flash image).
  /// Without attach() the flash lives in memory and is lost at exit.
  static bool attach(const std::string& path, std::string& err) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return fail(err, "cannot open '" + path + "': " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) return close_fail(fd, err, "cannot stat '" + path + "'");
    if (st.st_size == 0) {
      erase_cells(0);
      erase_cells(1);
      if (::pwrite(fd, cells_, kFileBytes, 0) != static_cast<ssize_t>(kFileBytes))
        return close_fail(fd, err, "cannot write '" + path + "'");
    } else if (st.st_size != static_cast<off_t>(kFileBytes)) {
      return close_fail(fd, err, "'" + path + "' is " + std::to_string(st.st_size) + " bytes, not a flash image (" +
                                     std::to_string(kFileBytes) + " bytes: two slots of " +
                                     std::to_string(kSectorWords) + " words)");
    } else {
      std::uint8_t raw[kFileBytes];
      if (::pread(fd, raw, kFileBytes, 0) != static_cast<ssize_t>(kFileBytes))
        return close_fail(fd, err, "cannot read '" + path + "'");
      for (std::uint32_t s = 0; s < 2; ++s)
        for (std::uint32_t i = 0; i < kSectorWords; ++i) {
          const std::uint8_t* b = raw + 4u * (s * kSectorWords + i);
          cells_[s][i] = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
        }
    }
    fd_ = fd;
    return true;
  }
  /// Flushes and closes the file (at shutdown; the writes are already in it).
  static void detach() {
    if (fd_ < 0) return;
    ::fsync(fd_);
    ::close(fd_);
    fd_ = -1;
  }
  /// Model times: a sector erase takes erase_ms, a word program word_us
  /// (0, the default: instantaneous). The tick is masked meanwhile, as on
  /// a board.
  static void set_times(std::uint32_t erase_ms, std::uint32_t word_us) {
    erase_ms_ = erase_ms;
    word_us_ = word_us;
  }

  /// Erases sector `slot` (0 or 1) to all ones, in memory and in the file.
  bool erase_slot(std::uint32_t slot) {
    if (slot > 1) return false;
    pause_us(erase_ms_ * 1000u);
    erase_cells(slot);
    return write_through(slot, 0, kSectorWords);
  }
  /// Programs one word with NOR semantics: bits only go from 1 to 0.
  bool program_word(std::uint32_t slot, std::uint32_t index, std::uint32_t word) {
    if (slot > 1 || index >= kSectorWords) return false;
    pause_us(word_us_);
    cells_[slot][index] &= word;
    return write_through(slot, index, 1);
  }
  /// Reads one word (all ones outside the region).
  std::uint32_t read_word(std::uint32_t slot, std::uint32_t index) const {
    return slot > 1 || index >= kSectorWords ? 0xFFFFFFFFu : cells_[slot][index];
  }

 private:
  static bool fail(std::string& err, const std::string& why) {
    err = why;
    return false;
  }
  static bool close_fail(int fd, std::string& err, const std::string& why) {
    ::close(fd);
    return fail(err, why);
  }
  static void erase_cells(std::uint32_t slot) {
    for (std::uint32_t i = 0; i < kSectorWords; ++i) cells_[slot][i] = 0xFFFFFFFFu;
  }
  static void pause_us(std::uint32_t us) {
    if (us == 0) return;
    const timespec t{static_cast<time_t>(us / 1000000u), static_cast<long>(us % 1000000u) * 1000L};
    ::nanosleep(&t, nullptr);
  }
  // Words [index, index + n) of slot, little-endian, in one pwrite.
  static bool write_through(std::uint32_t slot, std::uint32_t index, std::uint32_t n) {
    if (fd_ < 0) return true;
    std::uint8_t raw[kSectorWords * 4];
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t w = cells_[slot][index + i];
      for (int b = 0; b < 4; ++b) raw[4 * i + b] = static_cast<std::uint8_t>(w >> (8 * b));
    }
    const off_t at = static_cast<off_t>(4u * (slot * kSectorWords + index));
    return ::pwrite(fd_, raw, 4u * n, at) == static_cast<ssize_t>(4u * n);
  }

  static inline std::uint32_t cells_[2][kSectorWords] = {};
  static inline int fd_ = -1;
  static inline std::uint32_t erase_ms_ = 0, word_us_ = 0;
  // Memory-only until attach(): erased at start as a new chip.
  static inline const bool erased_ = [] {
    erase_cells(0);
    erase_cells(1);
    return true;
  }();
};

}  // namespace aquaservo::hal
