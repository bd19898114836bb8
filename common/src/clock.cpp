#include "rover/common/clock.hpp"

#include <sys/resource.h>

#include <cerrno>
#include <ctime>

namespace rover {
namespace {
int64_t Read(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

int64_t SystemClock::MonotonicNs() const { return Read(CLOCK_MONOTONIC); }
int64_t SystemClock::WallNs() const { return Read(CLOCK_REALTIME); }

const SystemClock& SystemClock::Instance() {
  static const SystemClock clock;
  return clock;
}

double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}

void SleepUntilMonotonicNs(int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000);
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

void SleepUntilMonotonicNs(int64_t deadline_ns, int64_t spin_ns) {
  if (spin_ns <= 0) {
    SleepUntilMonotonicNs(deadline_ns);
    return;
  }
  SleepUntilMonotonicNs(deadline_ns - spin_ns);
  while (Read(CLOCK_MONOTONIC) < deadline_ns) {
  }
}

}  // namespace rover
