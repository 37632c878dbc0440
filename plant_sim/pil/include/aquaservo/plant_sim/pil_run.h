// Processor-in-the-loop run: the firmware runs on a target (QEMU
// mps2-an386, or a board on a serial line) while the plant stays here.
// Same shape and same trace as run_sil(): at tick k the host samples
// y(t_k) into the ADC code the board's converter would produce, the target
// computes u_k from it, and the plant holds u_k over [t_k, t_k + Ts).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aquaservo/plant_sim/pil_link.h"
#include "aquaservo/plant_sim/pil_session.h"
#include "aquaservo/plant_sim/scenario.h"
#include "aquaservo/plant_sim/trace.h"

namespace aquaservo::plant_sim {

/// Where the target is.
struct PilLink {
  enum class Kind : std::uint8_t {
    kQemu,    ///< path is a QEMU image (mps2-an386 or microbit); QEMU is started on it
    kSerial,  ///< path is a serial device (a board, or an existing pty)
  };
  Kind kind = Kind::kQemu;
  std::string path;
  std::string qemu_binary = "qemu-system-arm";
  /// QEMU -M machine; empty: the one the image was built for (qemu_machine_of()).
  std::string qemu_machine = "";
  int reply_timeout_ms = 2000;  ///< per reply; a silent target fails after this
  int connect_timeout_ms = 5000;  ///< first hello (QEMU start-up, board reset)
};

/// Link monitor timeout run_pil() configures on the target: 10 s, beyond
/// the reply timeout, since the plant it protects is simulated on a host
/// that may pause. A bench master keeps the 50 ms default.
inline constexpr std::uint16_t kPilLinkTimeoutTicks = 10000;

/// A connected target: QEMU (when started here), the link and the session.
class PilTarget {
 public:
  /// Connects and exchanges hello; false with a one-line reason in err.
  /// icount: run QEMU with -icount shift=0 (one instruction per virtual ns).
  bool open(const PilLink& link, bool icount, std::string& err);
  PilSession& session() { return *session_; }
  const protocol::HelloReply& hello() const { return hello_; }
  /// err, plus " (QEMU exited)" when this target's QEMU is gone.
  std::string annotate(std::string err);

 private:
  std::unique_ptr<QemuProcess> qemu_;
  SerialLink serial_;
  std::unique_ptr<PilSession> session_;
  protocol::HelloReply hello_{};
};

/// Outcome of run_pil: the trace, or why there is none.
struct PilResult {
  bool ok = false;
  std::string error;  ///< one line, set when !ok
  bool refused = false;  ///< the request does not fit the target (usage error, exit 2); nothing ran
  int slowest_reply_ms = 0;  ///< supervised runs: the longest wait for a tick reply, ms
  /// Supervised runs: each tick's compute time as the target reported it,
  /// in its timestamp units (timestamp_hz); under -icount shift=0 one
  /// count is 1e9 / timestamp_hz instructions (aquabench target's census).
  std::vector<std::uint32_t> compute_stamps;
  std::uint32_t timestamp_hz = 0;  ///< the target's timestamp clock (hello), Hz
  Trace trace;
};

/// Runs spec against the target. spec.controller must validate (the CLI
/// checks it; the target checks it again). The run's converter options
/// must match the converters the board reports.
PilResult run_pil(const RunSpec& spec, const PilLink& link);

}  // namespace aquaservo::plant_sim
