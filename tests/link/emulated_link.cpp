#include "emulated_link.hpp"

#include <signal.h>
#include <unistd.h>

#include <mutex>
#include <regex>

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

// The last "link: cut" or "link: restored" in the log: +1 cut, 0 restored, -1 neither.
int LastState(const std::string& log) {
  const std::size_t cut = log.rfind("link: cut");
  const std::size_t restored = log.rfind("link: restored");
  if (cut == std::string::npos && restored == std::string::npos) return -1;
  if (restored == std::string::npos) return 1;
  if (cut == std::string::npos) return 0;
  return cut > restored ? 1 : 0;
}

std::string LastLine(const std::string& log) {
  std::string text = log;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const std::size_t at = text.rfind('\n');
  return at == std::string::npos ? text : text.substr(at + 1);
}

std::string ProbeUnavailable() {
  if (std::string why = NetnsHosts::Unavailable(); !why.empty()) return why;
  if (::access(ROVER_LINK_EMULATOR_BIN, X_OK) != 0)
    return std::string("not built: ") + ROVER_LINK_EMULATOR_BIN;
  NetnsHosts probe(1);
  if (!probe.ok()) return "network namespaces: " + probe.error();
  std::string error;
  auto link = EmulatedLink::Start(probe, 0, LinkOptions("wifi"), &error);
  if (!link) return "rover-link-emulator cannot run here: " + error;
  const LinkCounts counts = link->Stop();
  if (counts.exit_code != 0) return "rover-link-emulator did not stop cleanly: " + link->LogTail();
  return "";
}

}  // namespace

std::string LinkEmulatorBinary() { return ROVER_LINK_EMULATOR_BIN; }

EmulatedLinkOptions LinkOptions(const std::string& profile, std::vector<std::string> extra_args) {
  EmulatedLinkOptions o;
  o.profile = profile;
  o.extra_args = std::move(extra_args);
  return o;
}

std::string EmulatedLink::Unavailable() {
  static std::once_flag once;
  static std::string why;
  std::call_once(once, [] { why = ProbeUnavailable(); });
  return why;
}

std::unique_ptr<EmulatedLink> EmulatedLink::Start(const NetnsHosts& hosts, int k,
                                                  const EmulatedLinkOptions& o, std::string* error) {
  std::vector<std::string> argv{o.binary.empty() ? std::string(ROVER_LINK_EMULATOR_BIN) : o.binary,
                                "--profile",
                                o.profile,
                                "--interface",
                                o.interface,
                                "--seed",
                                std::to_string(o.seed)};
  argv.insert(argv.end(), o.extra_args.begin(), o.extra_args.end());
  ProcessOptions process_options;
  process_options.netns_exec = hosts.ExecIn(k);
  std::unique_ptr<EmulatedLink> link(new EmulatedLink());
  link->host_ = k;
  link->process_ = Process::Start(argv, process_options);
  if (!link->process_) {
    if (error != nullptr) *error = "could not start " + argv[0];
    return nullptr;
  }
  Process& p = *link->process_;
  const bool ready = WaitUntil(
      [&p] { return ReadFile(p.log_path()).find("link: ready") != std::string::npos || !p.Running(); },
      o.ready_timeout);
  if (!ready || !p.Running()) {
    if (error != nullptr) {
      *error = (ready ? "" : "no \"link: ready\" in time: ") + LastLine(ReadFile(p.log_path()));
    }
    return nullptr;  // the destructor stops it, which removes what it had set up
  }
  return link;
}

EmulatedLink::~EmulatedLink() {
  if (process_) (void)Stop();
}

bool EmulatedLink::IsCut() const { return LastState(ReadFile(process_->log_path())) == 1; }

bool EmulatedLink::Cut(bool cut, std::chrono::milliseconds timeout) {
  const int wanted = cut ? 1 : 0;
  const auto state = [this] { return LastState(ReadFile(process_->log_path())); };
  // Never cut, it is restored: the first restore has nothing to say.
  if (state() == wanted || (!cut && state() == -1)) return true;
  process_->Signal(cut ? SIGUSR1 : SIGUSR2);
  return WaitUntil([&] { return state() == wanted; }, timeout, 1ms);
}

LinkCounts EmulatedLink::Stop() {
  if (!counts_) {
    const int code = process_->Stop(3000ms);
    counts_ = ParseLinkCounts(ReadFile(process_->log_path()));
    counts_->exit_code = code;
  }
  return *counts_;
}

EmulatedLinks EmulateEveryHost(const NetnsHosts& hosts, const EmulatedLinkOptions& options,
                               std::string* error) {
  EmulatedLinks links;
  for (int k = 0; k < hosts.size(); ++k) {
    EmulatedLinkOptions o = options;
    o.seed = options.seed + static_cast<std::uint64_t>(k);
    std::string why;
    auto link = EmulatedLink::Start(hosts, k, o, &why);
    if (!link) {
      if (error != nullptr) *error = "host " + std::to_string(k) + ": " + why;
      return {};
    }
    links.push_back(std::move(link));
  }
  return links;
}

bool CutAll(EmulatedLinks& links, bool cut) {
  bool all = true;
  for (auto& link : links) all = link->Cut(cut) && all;
  return all;
}

LinkCounts ParseLinkCounts(const std::string& log) {
  static const std::regex line(
      R"(link: stopped: passed (\d+), lost (\d+), cut (\d+), mean delay ([0-9.]+) ms \(released late by ([0-9.]+) ms on average, ([0-9.]+) ms at most\), kernel overflows (\d+))");
  LinkCounts c;
  std::smatch m;
  if (!std::regex_search(log, m, line)) return c;
  c.parsed = true;
  c.passed = std::stoull(m[1].str());
  c.lost = std::stoull(m[2].str());
  c.cut = std::stoull(m[3].str());
  c.mean_delay_ms = std::stod(m[4].str());
  c.mean_late_ms = std::stod(m[5].str());
  c.max_late_ms = std::stod(m[6].str());
  c.overflows = std::stoull(m[7].str());
  return c;
}

}  // namespace rover::testing
