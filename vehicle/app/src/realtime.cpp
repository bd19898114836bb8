#include "realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstring>

#include "rover/common/log.hpp"

namespace rover::vehicle {

void ConfigureRealtimeLoopThread(const VehicleConfig& config) {
  // Timer slack (50 us by default for normal threads) would be added to every wake-up.
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (config.loop_cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(config.loop_cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      ROVER_LOG_WARN("cannot pin the loop thread to CPU {} ({}); running unpinned", config.loop_cpu,
                     std::strerror(errno));
    } else {
      ROVER_LOG_INFO("loop thread: pinned to CPU {}", config.loop_cpu);
    }
  }
  if (config.realtime_priority > 0) {
    sched_param param{};
    param.sched_priority = config.realtime_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      ROVER_LOG_WARN("cannot use SCHED_FIFO priority {} ({}); running with normal scheduling",
                     config.realtime_priority, std::strerror(errno));
    } else {
      if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        ROVER_LOG_WARN("mlockall failed ({}); page faults may add jitter", std::strerror(errno));
      }
      ROVER_LOG_INFO("loop thread: SCHED_FIFO priority {}", config.realtime_priority);
    }
  }
}

}  // namespace rover::vehicle
