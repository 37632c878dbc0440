// Byte links to a target for processor-in-the-loop runs: a serial device
// (a USB-serial adapter to a board, or the pty QEMU exposes its UART on)
// and the QEMU process that provides such a pty. Host-only; the timeouts
// here are host wall time, which bounds how long the harness waits for a
// target that stopped answering.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace aquaservo::plant_sim {

/// True when path opens for reading and writing as a terminal (a serial
/// adapter, or a pty); otherwise false with a one-line reason naming path
/// in why, for a usage error. Opens it non-blocking, not as the
/// controlling terminal, and closes it again.
bool check_serial_device(const std::string& path, std::string& why);

/// A serial device in raw 8N1 mode at 115200 baud. Owns the descriptor.
class SerialLink {
 public:
  SerialLink() = default;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  SerialLink(SerialLink&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  SerialLink& operator=(SerialLink&& o) noexcept;
  ~SerialLink();

  /// Opens path; on failure returns false with a one-line reason in err.
  bool open(const std::string& path, std::string& err);
  /// Writes all n bytes; false on an I/O error.
  bool write_all(const std::uint8_t* data, std::size_t n);
  /// Waits up to timeout_ms for input; returns bytes read (0 on timeout,
  /// -1 at once when the link is closed -- hang-up or end-of-file -- or failed).
  long read_some(std::uint8_t* buf, std::size_t cap, int timeout_ms);
  /// Drops whatever input is pending.
  void discard_input();
  bool is_open() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// A qemu-system-arm process running a target image (machine mps2-an386
/// unless set_machine() says otherwise) with UART0 on a pseudo-terminal. The destructor sends SIGTERM (and SIGCONT, for a
/// stopped QEMU), waits up to kTermWaitMs, then SIGKILLs and reaps it.
class QemuProcess {
 public:
  QemuProcess() = default;
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;
  ~QemuProcess();

  /// Starts qemu (binary, e.g. "qemu-system-arm") on elf_path with the
  /// extra arguments; waits up to timeout_ms for the pty name. False with
  /// a one-line reason in err when QEMU cannot be started or says nothing.
  bool start(const std::string& binary, const std::string& elf_path,
             const std::vector<std::string>& extra_args, int timeout_ms, std::string& err);
  /// The -M machine of the next start(): "mps2-an386" (the default) or
  /// "microbit" (qemu_machine_of() tells which an image needs).
  void set_machine(std::string machine) { machine_ = std::move(machine); }
  /// The pty QEMU connected UART0 to, e.g. /dev/pts/3.
  const std::string& pty() const { return pty_; }
  /// Whatever QEMU printed so far (for error messages).
  const std::string& output() const { return output_; }
  /// True while the process has not exited.
  bool running();
  /// How long the destructor waits after SIGTERM before SIGKILL, ms.
  static constexpr int kTermWaitMs = 1000;

 private:
  std::string machine_ = "mps2-an386";
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string pty_;
  std::string output_;
};

}  // namespace aquaservo::plant_sim
