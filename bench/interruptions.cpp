// The machine's own interruption floor for a real-time loop: a SCHED_FIFO thread pinned
// to one CPU spins on CLOCK_MONOTONIC and counts the gaps between consecutive reads
// (time it did not run: timer ticks, interrupts, on a VM the hypervisor). A loop whose
// compute takes W us sees one of those gaps in about W * rate of its cycles, which is
// what bounds its compute p99 from below (docs/BENCHMARKS.md, "Whole stack").
// Not a test: numbers, no pass/fail. Needs root (or CAP_SYS_NICE) for SCHED_FIFO;
// without it the numbers are for normal scheduling and say so.
//
//   interruptions [--seconds 0.9] [--cpu N ...] [--rt-priority 40]
//
// Keep --seconds short: a thread spinning at SCHED_FIFO is throttled by the kernel
// after 0.95 s of every second (sched_rt_runtime_us) and that 50 ms shows as a gap.
#include <CLI/CLI.hpp>
#include <sched.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>

namespace {

int64_t NowNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

constexpr std::array<int64_t, 6> kThresholdsNs{5'000, 10'000, 20'000, 50'000, 100'000, 1'000'000};

struct Gaps {
  std::array<int64_t, kThresholdsNs.size()> above{};  ///< count of gaps > threshold
  int64_t reads = 0;
  int64_t max_ns = 0;
};

Gaps Spin(double seconds) {
  Gaps g;
  const int64_t end = NowNs() + static_cast<int64_t>(seconds * 1e9);
  int64_t prev = NowNs();
  for (int64_t t = prev; t < end; t = NowNs()) {
    const int64_t d = t - prev;
    prev = t;
    ++g.reads;
    if (d > g.max_ns) g.max_ns = d;
    for (std::size_t i = 0; i < kThresholdsNs.size(); ++i) {
      if (d > kThresholdsNs[i]) ++g.above[i];
    }
  }
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"interruptions: how often a spinning real-time thread loses the CPU, and for how long"};
  double seconds = 0.9;
  std::vector<int> cpus;  // default: every CPU this process may run on
  int rt_priority = 40;
  app.add_option("--seconds", seconds, "spin this long per CPU [s]")->check(CLI::Range(0.01, 10.0));
  app.add_option("--cpu", cpus, "CPUs to measure (repeatable; default: all allowed)");
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority (0 = normal scheduling)")
      ->check(CLI::Range(0, 99));
  CLI11_PARSE(app, argc, argv);
  if (cpus.empty()) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    sched_getaffinity(0, sizeof allowed, &allowed);
    for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
      if (CPU_ISSET(cpu, &allowed)) cpus.push_back(cpu);
    }
  }

  bool fifo = false;
  if (rt_priority > 0) {
    sched_param p{};
    p.sched_priority = rt_priority;
    fifo = sched_setscheduler(0, SCHED_FIFO, &p) == 0;
    if (!fifo)
      std::fprintf(stderr, "interruptions: no SCHED_FIFO (%s); normal scheduling\n", std::strerror(errno));
  }
  std::printf(
      "| CPU | scheduling | reads | gaps > 5 us /s | > 10 us /s | > 20 us /s | > 50 us /s | > 100 us /s | > "
      "1 ms /s | max gap |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int cpu : cpus) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      std::fprintf(stderr, "interruptions: cannot run on CPU %d (%s)\n", cpu, std::strerror(errno));
      return 1;
    }
    const Gaps g = Spin(seconds);
    std::printf("| %d | %s | %lld (%.0f ns each) |", cpu, fifo ? "SCHED_FIFO" : "normal",
                static_cast<long long>(g.reads), seconds * 1e9 / static_cast<double>(g.reads));
    for (int64_t n : g.above) std::printf(" %.1f |", static_cast<double>(n) / seconds);
    std::printf(" %.1f us |\n", static_cast<double>(g.max_ns) / 1e3);
  }
  return 0;
}
