#include "emulator.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>
#include <vector>

#include "egress_hooks.hpp"
#include "nf_queue.hpp"
#include "release_scheduler.hpp"

namespace rover::link {
namespace {

// Messages read per wake-up before the releases due are looked at again: a burst of
// arrivals does not hold up the packets whose time has come.
constexpr int kDrainBatch = 64;
// The kernel may wake the loop this much after the release time it asked for (the
// default timer slack is 50 us): 1 us keeps the released packets on time.
constexpr unsigned long kTimerSlackNs = 1000;

sigset_t RunSignals() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2}) sigaddset(&set, s);
  return set;
}

void Line(const std::string& text) {
  std::printf("link: %s\n", text.c_str());
  std::fflush(stdout);
}

int Fail(const Status& status) {
  std::fprintf(stderr, "rover-link-emulator: %s\n", status.message().c_str());
  return status.code() == StatusCode::kNotFound ? 2 : 1;
}

// A file descriptor closed on every way out.
struct OwnedFd {
  int fd = -1;
  ~OwnedFd() {
    if (fd >= 0) ::close(fd);
  }
};

double Ms(std::chrono::nanoseconds d) { return static_cast<double>(d.count()) / 1e6; }

class Loop {
 public:
  explicit Loop(const EmulatorOptions& options)
      : scheduler_(options.profile, options.seed), cut_(options.profile.cut) {}

  void Attach(NfQueue* queue) { queue_ = queue; }
  // The queue's callback: each packet's fate as it arrives; a dropped one is dropped now.
  void OnPacket(std::uint32_t id) {
    if (scheduler_.Admit(id, Clock::now()) != Fate::kQueued) Drop(id);
  }
  Status Run(int signal_fd);
  // After the rules are gone: what is still in flight is dropped, and the counters.
  std::string Finish();

 private:
  void Drop(std::uint32_t id) {
    if (Status s = queue_->Verdict(id, false); !s.ok() && error_.ok()) error_ = s;
  }
  void SetCut(bool cut, const char* why);
  void ReleaseDue();
  void FollowSchedule();
  bool StopRequested(int signal_fd);
  [[nodiscard]] std::optional<TimePoint> NextWake() const;

  ReleaseScheduler scheduler_;
  std::optional<CutSchedule> cut_;
  std::optional<TimePoint> cut_on_at_, cut_off_at_;
  NfQueue* queue_ = nullptr;
  Status error_;
  std::vector<InFlight> due_;
  std::vector<std::uint32_t> dropped_;
  std::chrono::nanoseconds late_sum_{}, late_max_{};
};

Status Loop::Run(int signal_fd) {
  const TimePoint ready = Clock::now();
  if (cut_) {
    cut_on_at_ = ready + std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::duration<double>(cut_->after_s));
    cut_off_at_ = *cut_on_at_ + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::duration<double>(cut_->for_s));
  }
  for (;;) {
    FollowSchedule();
    ReleaseDue();
    if (!error_.ok()) return error_;
    timespec timeout{};
    const std::optional<TimePoint> wake = NextWake();
    if (wake) {
      const auto wait = std::max(std::chrono::nanoseconds(0), *wake - Clock::now());
      timeout.tv_sec = static_cast<time_t>(wait.count() / 1000000000);
      timeout.tv_nsec = static_cast<long>(wait.count() % 1000000000);
    }
    pollfd fds[2] = {{queue_->fd(), POLLIN, 0}, {signal_fd, POLLIN, 0}};
    if (::ppoll(fds, 2, wake ? &timeout : nullptr, nullptr) < 0 && errno != EINTR) {
      return {StatusCode::kIoError, std::string("ppoll: ") + std::strerror(errno)};
    }
    if ((fds[1].revents & POLLIN) != 0 && StopRequested(signal_fd)) return error_;
    if ((fds[0].revents & POLLIN) != 0) {
      if (Status s = queue_->Drain(kDrainBatch); !s.ok()) return s;
    }
  }
}

void Loop::ReleaseDue() {
  due_.clear();
  const TimePoint now = Clock::now();
  scheduler_.TakeDue(now, &due_);
  for (const InFlight& p : due_) {
    if (Status s = queue_->Verdict(p.id, true); !s.ok() && error_.ok()) error_ = s;
    const auto late = std::chrono::duration_cast<std::chrono::nanoseconds>(now - p.release);
    late_sum_ += late;
    late_max_ = std::max(late_max_, late);
  }
}

void Loop::SetCut(bool cut, const char* why) {
  dropped_.clear();
  if (!scheduler_.SetCut(cut, &dropped_)) return;
  for (std::uint32_t id : dropped_) Drop(id);
  Line(std::string(cut ? "cut" : "restored") + " (" + why + ")");
}

void Loop::FollowSchedule() {
  const TimePoint now = Clock::now();
  if (cut_on_at_ && now >= *cut_on_at_) {
    cut_on_at_.reset();
    SetCut(true, "scheduled");
  }
  if (cut_off_at_ && !cut_on_at_ && now >= *cut_off_at_) {
    cut_off_at_.reset();
    SetCut(false, "scheduled");
  }
}

std::optional<TimePoint> Loop::NextWake() const {
  std::optional<TimePoint> wake = scheduler_.NextRelease();
  for (const std::optional<TimePoint>& t : {cut_on_at_, cut_off_at_}) {
    if (t && (!wake || *t < *wake)) wake = t;
  }
  return wake;
}

bool Loop::StopRequested(int signal_fd) {
  signalfd_siginfo info{};
  while (::read(signal_fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
    const int signo = static_cast<int>(info.ssi_signo);
    if (signo == SIGUSR1) {
      SetCut(true, "SIGUSR1");
    } else if (signo == SIGUSR2) {
      SetCut(false, "SIGUSR2");
    } else {
      return true;
    }
  }
  return false;
}

std::string Loop::Finish() {
  const std::vector<InFlight> rest = scheduler_.TakeAll();
  for (const InFlight& p : rest) Drop(p.id);
  const LinkCounters& c = scheduler_.counters();
  const double passed = static_cast<double>(std::max<std::uint64_t>(c.passed, 1));
  char text[512];
  std::snprintf(text, sizeof text,
                "stopped: passed %llu, lost %llu, cut %llu, mean delay %.3f ms (released late by %.3f ms on "
                "average, %.3f ms at most), kernel overflows %llu, dropped in flight at exit %zu",
                static_cast<unsigned long long>(c.passed), static_cast<unsigned long long>(c.lost),
                static_cast<unsigned long long>(c.cut), Ms(c.delay + late_sum_) / passed,
                Ms(late_sum_) / passed, Ms(late_max_), static_cast<unsigned long long>(queue_->overflows()),
                rest.size());
  return text;
}

}  // namespace

void BlockRunSignals() {
  const sigset_t set = RunSignals();
  ::sigprocmask(SIG_BLOCK, &set, nullptr);
}

int RunEmulator(const EmulatorOptions& o) {
  if (::geteuid() != 0) {
    return Fail({StatusCode::kPermissionDenied, "needs root (tc, iptables and NFQUEUE need CAP_NET_ADMIN)"});
  }
  const Result<int> mtu = InterfaceMtu(o.interface);
  if (!mtu.ok()) return Fail(mtu.status());
  const sigset_t signals = RunSignals();
  const OwnedFd signal_fd{::signalfd(-1, &signals, SFD_CLOEXEC | SFD_NONBLOCK)};
  if (signal_fd.fd < 0) return Fail({StatusCode::kIoError, std::string("signalfd: ") + std::strerror(errno)});
  ::prctl(PR_SET_TIMERSLACK, kTimerSlackNs);
  Loop loop(o);
  Result<std::unique_ptr<NfQueue>> queue =
      NfQueue::Open(o.queue_num, [&loop](std::uint32_t id) { loop.OnPacket(id); });
  if (!queue.ok()) return Fail(queue.status());
  loop.Attach(queue->get());
  const TbfSettings tbf = TbfFor(o.profile, *mtu);
  Result<std::unique_ptr<EgressHooks>> hooks = EgressHooks::Install(o.interface, tbf, o.queue_num);
  if (!hooks.ok()) return Fail(hooks.status());
  char ready[512];
  std::snprintf(ready, sizeof ready,
                "ready: %s (%s) on %s: tbf rate %llu bit/s burst %u B limit %u B, NFQUEUE %u, seed %llu",
                o.profile.name.c_str(), Describe(o.profile).c_str(), o.interface.c_str(),
                static_cast<unsigned long long>(tbf.rate_bit_s), tbf.burst_bytes, tbf.limit_bytes,
                static_cast<unsigned>(o.queue_num), static_cast<unsigned long long>(o.seed));
  Line(ready);
  const Status run = loop.Run(signal_fd.fd);
  // The rules and the qdisc first: from here on packets pass unemulated, none is queued.
  const std::vector<std::string> errors = (*hooks)->Remove();
  for (const std::string& e : errors) std::fprintf(stderr, "rover-link-emulator: teardown: %s\n", e.c_str());
  Line(loop.Finish());
  if (!run.ok()) return Fail(run);
  return errors.empty() ? 0 : 1;
}

}  // namespace rover::link
