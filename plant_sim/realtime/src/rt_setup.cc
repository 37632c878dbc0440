#include "aquaservo/realtime/rt_setup.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cstdint>

namespace aquaservo::realtime {

RtStatus enter_realtime(const RtRequest& req) {
  RtStatus st;
  // Locked pages mean no page fault (and no disk) inside the loop.
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    st.memory_locked = true;
  } else {
    st.warnings.push_back(std::string("mlockall refused (") + std::strerror(errno) +
                          "); pages may fault during the run");
  }
  if (req.priority > 0) {
    sched_param sp{};
    sp.sched_priority = req.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (err == 0) {
      st.fifo = true;
    } else {
      st.warnings.push_back("SCHED_FIFO priority " + std::to_string(req.priority) +
                            " refused (" + std::strerror(err) +
                            "); running at normal priority");
    }
  }
  if (req.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(req.cpu), &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (err == 0) {
      st.pinned = true;
    } else {
      st.warnings.push_back("pinning to CPU " + std::to_string(req.cpu) + " refused (" +
                            std::strerror(err) + "); the thread may migrate");
    }
  }
  // A SCHED_OTHER thread's sleeps may be stretched by up to 50 us of slack.
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) != 0)
    st.warnings.push_back(std::string("timer slack not reduced (") + std::strerror(errno) + ")");
  // Waking from a deep idle state (on a VM: a halted vCPU) adds latency
  // that is the idle governor's, not the loop's; cyclictest asks the same.
  st.dma_latency_fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  const std::int32_t zero_us = 0;
  if (st.dma_latency_fd >= 0 &&
      write(st.dma_latency_fd, &zero_us, sizeof zero_us) == static_cast<ssize_t>(sizeof zero_us)) {
    st.no_idle = true;
  } else {
    st.warnings.push_back(std::string("/dev/cpu_dma_latency not set (") + std::strerror(errno) +
                          "); idle-state exits add to the latency");
    leave_realtime(st);
    st.no_idle = false;
  }
  return st;
}

void leave_realtime(RtStatus& st) {
  if (st.dma_latency_fd >= 0) close(st.dma_latency_fd);
  st.dma_latency_fd = -1;
}

int online_cpus() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace aquaservo::realtime
