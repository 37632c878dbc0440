// Puts the calling thread into real-time mode as cyclictest does: locked
// memory, SCHED_FIFO, optional CPU pinning and a zero /dev/cpu_dma_latency
// request that keeps the CPUs out of deep idle states for the run; plus a
// 1 ns timer slack, which matters only at SCHED_OTHER. Each step that the OS refuses leaves one warning
// line and the run goes on without it. Host-only (Linux).
#pragma once

#include <string>
#include <vector>

namespace aquaservo::realtime {

/// What the caller asks for.
struct RtRequest {
  int priority = 80;  ///< SCHED_FIFO priority 1..99; 0 keeps SCHED_OTHER
  int cpu = -1;       ///< CPU to pin the thread to; -1 leaves it free
};

/// What the OS granted.
struct RtStatus {
  bool memory_locked = false;      ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  bool fifo = false;               ///< the thread runs SCHED_FIFO at the priority
  bool pinned = false;             ///< the thread is pinned to the CPU
  bool no_idle = false;            ///< /dev/cpu_dma_latency held at 0 us
  int dma_latency_fd = -1;         ///< open while the request holds
  std::vector<std::string> warnings;  ///< one line per refused step
};

/// Applies req to the calling thread (memory locking is process-wide).
/// Never fails hard: a refusal is a warning. Not real-time itself: call
/// before the paced loop starts.
RtStatus enter_realtime(const RtRequest& req);

/// Drops the idle-state request of enter_realtime (closes its file);
/// the status keeps saying what the run had.
void leave_realtime(RtStatus& st);

/// Online CPU count, for validating a --cpu value.
int online_cpus();

}  // namespace aquaservo::realtime
