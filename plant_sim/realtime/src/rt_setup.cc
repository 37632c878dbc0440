#include "aquaservo/realtime/rt_setup.h"

#include <cerrno>
#include <cstring>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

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
  return st;
}

int online_cpus() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace aquaservo::realtime
