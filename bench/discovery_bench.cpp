// Discovery through one Fast DDS Discovery Server against simple (multicast,
// peer-to-peer) discovery, on the same layout of hosts (network namespaces,
// tests/support/netns.hpp; root): V idle vehicles (rover-vehicle, built-in simulator)
// spread over H hosts, a recorder (rover-bridge record) on a host of its own, and in
// the server case `fastdds discovery` on another. Per case:
//  - time from each vehicle's start to its first recorded state (p50, max);
//  - the share of each vehicle's states recorded over the window (the last part of the run);
//  - discovery traffic: UDP bytes every namespace sent to a metatraffic port (even DDS
//    ports, and the server's), counted by iptables rules in each namespace; first the
//    whole run, then the rate in the window (the periodic announcements);
//  - idle CPU per vehicle over the window, from /proc/<pid>/stat;
//  - with --restart (server case): the server (with a backup file, -b) killed after the
//    vehicles are recorded and restarted 5 s later; the longest gap in any vehicle's recorded states and the
//    start -> first recorded state of a vehicle started after the restart.
// Every process runs with --no-shm, so that all of its traffic crosses the counted
// interfaces. Prints markdown. Not a test: numbers, no pass/fail. A process that dies
// during the window stops the bench (rover::bench::MeasureCpuPercent exits); its
// namespaces are then removed by the next NetnsHosts made on this machine.
//
//   discovery_bench --bin-dir build/bin [--vehicles 8] [--hosts 4] [--seconds 20]
//                   [--case both|server|simple] [--restart] [--stagger-ms 0]
//                   [--loop-rate 100 --state-rate 50] [--vehicle-arg=--course=stairs ...]
#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "discovery_server.hpp"
#include "harness.hpp"
#include "netns.hpp"
#include "process.hpp"
#include "rover/common/clock.hpp"
#include "vehicle_args.hpp"

namespace {

using namespace std::chrono_literals;
using rover::testing::NetnsHosts;
using rover::testing::Process;
using rover::testing::ProcessOptions;

constexpr int kServerPort = 11811;

struct Args {
  std::string bin_dir = "build/bin";
  int vehicles = 8;
  int hosts = 4;
  double seconds = 20.0;   // the run, from the vehicles' start
  double window_s = 10.0;  // its last part: state share, traffic rate, CPU
  std::string which = "both";
  bool restart = false;
  int domain = 230;
  double loop_rate_hz = rover::testing::kLoopRateHz;
  double state_rate_hz = rover::testing::kStateRateHz;
  int stagger_ms = 0;  // between two vehicles' starts
  std::vector<std::string> vehicle_args;
  std::string out_dir = "/tmp/discovery_bench";
};

struct Result {
  std::string name;
  rover::bench::Percentiles first_state_s;
  int seen = 0;
  double min_share = 0, median_share = 0;
  double run_bytes = 0, window_bytes_per_s = 0, total_udp_bytes = 0;
  double cpu_percent_median = 0, cpu_percent_max = 0;
  double server_cpu_percent = 0, recorder_cpu_percent = 0;
  double longest_gap_s = 0;
  double late_first_state_s = -1;
};

// Counting rules in a namespace's OUTPUT chain: the server's port, then every even
// DDS port (metatraffic: 7400 + 250 d + 10 + 2 p unicast, 7400 + 250 d multicast;
// user data takes the odd ones), then all other UDP.
bool AddCounters(const NetnsHosts& hosts, int k) {
  const std::string rules = "iptables -A OUTPUT -p udp --dport " + std::to_string(kServerPort) +
                            " -j ACCEPT && iptables -A OUTPUT -p udp --dport 7400:65535 -m u32 --u32 "
                            "\"0>>22&0x3C@0&0x1=0\" -j ACCEPT "
                            "&& iptables -A OUTPUT -p udp -j ACCEPT";
  return hosts.Run(k, rules).first == 0;
}

// {metatraffic bytes, all UDP bytes} a namespace has sent so far.
std::pair<double, double> Counted(const NetnsHosts& hosts, int k) {
  const auto [code, out] = hosts.Run(k, "iptables -L OUTPUT -v -n -x");
  std::istringstream lines(out);
  std::string line;
  std::vector<double> bytes;
  while (std::getline(lines, line)) {
    std::istringstream fields(line);
    double packets = 0, b = 0;
    std::string target;
    if (fields >> packets >> b >> target && target == "ACCEPT") bytes.push_back(b);
  }
  if (code != 0 || bytes.size() != 3) return {0, 0};
  return {bytes[0] + bytes[1], bytes[0] + bytes[1] + bytes[2]};
}

std::pair<double, double> CountedAll(const NetnsHosts& hosts) {
  std::pair<double, double> sum{0, 0};
  for (int k = 0; k < hosts.size(); ++k) {
    const auto c = Counted(hosts, k);
    sum.first += c.first;
    sum.second += c.second;
  }
  return sum;
}

std::vector<std::string> VehicleArgv(const Args& a, const NetnsHosts& hosts, int host, const std::string& id,
                                     bool server) {
  std::vector<std::string> extra{"--vehicle-id",     id,          "--course", "flat",
                                 "--no-shm",         "--network", "udp",      "--interface",
                                 hosts.Address(host)};
  if (server) {
    extra.push_back("--discovery-server");
    extra.push_back(hosts.Address(0) + ":" + std::to_string(kServerPort));
  }
  extra.insert(extra.end(), a.vehicle_args.begin(), a.vehicle_args.end());
  // The tests' command line (vehicle_args.hpp) at this run's rates.
  std::vector<std::string> argv{a.bin_dir + "/rover-vehicle",
                                "--domain",
                                std::to_string(a.domain),
                                "--rate",
                                std::to_string(a.loop_rate_hz),
                                "--state-rate",
                                std::to_string(a.state_rate_hz),
                                "--cmd-timeout",
                                std::to_string(rover::testing::kCmdTimeoutS)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// Records until stopped (SIGTERM finalises the file).
std::vector<std::string> RecorderArgv(const Args& a, const NetnsHosts& hosts, bool server,
                                      const std::string& file) {
  const int host = hosts.size() - 1;
  std::vector<std::string> argv{a.bin_dir + "/rover-bridge",
                                "record",
                                "--domain",
                                std::to_string(a.domain),
                                "-o",
                                file,
                                "--progress-interval",
                                "0",
                                "--no-shm",
                                "--network",
                                "udp",
                                "--interface",
                                hosts.Address(host),
                                "--topic",
                                "rt/rover/state"};
  if (server) {
    argv.push_back("--discovery-server");
    argv.push_back(hosts.Address(0) + ":" + std::to_string(kServerPort));
  }
  return argv;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The recorded states: first state after each start, share in the window, gaps.
void Score(const Args& a, const std::string& file, const std::map<std::string, std::int64_t>& started_ns,
           std::int64_t window_start_ns, std::int64_t window_end_ns, Result* r) {
  const auto states = rover::testing::RecordedStates(file);
  std::vector<double> first, share;
  for (const auto& [id, start_ns] : started_ns) {
    const auto it = states.find(id);
    if (it == states.end() || it->second.empty()) {
      share.push_back(0);
      continue;
    }
    ++r->seen;
    const auto& times = it->second;
    const double first_s = static_cast<double>(times.front() - start_ns) * 1e-9;
    if (id == "late") {
      r->late_first_state_s = first_s;
    } else {
      first.push_back(first_s);
    }
    const auto in_window = std::count_if(times.begin(), times.end(), [&](std::int64_t t) {
      return t >= window_start_ns && t < window_end_ns;
    });
    if (id != "late") {
      share.push_back(static_cast<double>(in_window) /
                      (a.state_rate_hz * static_cast<double>(window_end_ns - window_start_ns) * 1e-9));
    }
    r->longest_gap_s = std::max(r->longest_gap_s, rover::testing::LongestGapS(times));
  }
  r->first_state_s = rover::bench::Summarise(first);
  r->min_share = share.empty() ? 0 : *std::min_element(share.begin(), share.end());
  r->median_share = Median(share);
}

struct Run {
  std::unique_ptr<Process> server, recorder;
  std::vector<std::unique_ptr<Process>> vehicles;
  std::map<std::string, std::int64_t> started_ns;
};

// Kills the server once every vehicle has been up a while, restarts it 5 s later and
// starts one more vehicle ("late") on the first vehicle host.
void RestartServer(const Args& a, const NetnsHosts& hosts, const std::string& tool, const std::string& backup,
                   Run* run) {
  std::this_thread::sleep_for(6s);
  run->server->Signal(SIGKILL);
  (void)run->server->Wait(5s);
  std::this_thread::sleep_for(5s);
  run->server =
      Process::Start(rover::testing::DiscoveryServerArgv(tool, hosts.Address(0), kServerPort, 0, backup),
                     ProcessOptions{"", {}, hosts.ExecIn(0)});
  run->started_ns["late"] = rover::SystemClock::Instance().WallNs();
  run->vehicles.push_back(
      Process::Start(VehicleArgv(a, hosts, 1, "late", true), ProcessOptions{"", {}, hosts.ExecIn(1)}));
}

// `fastdds discovery` is a Python wrapper that runs fast-discovery-server as its child:
// the server's CPU is the child's.
pid_t ServerPid(const Process& server) {
  std::ifstream children("/proc/" + std::to_string(server.pid()) + "/task/" + std::to_string(server.pid()) +
                         "/children");
  pid_t child = 0;
  return children >> child ? child : server.pid();
}

// CPU [% of one core] of each process over the window, and the run's traffic.
void MeasureWindow(const Args& a, const NetnsHosts& hosts, Run* run, Result* r) {
  std::vector<Process*> measured;
  for (auto& v : run->vehicles) measured.push_back(v.get());
  measured.push_back(run->recorder.get());
  const pid_t server = run->server ? ServerPid(*run->server) : 0;
  const double server_cpu_s = server != 0 ? rover::bench::CpuSeconds(server) : 0.0;
  const auto before = CountedAll(hosts);
  const auto cpu = rover::bench::MeasureCpuPercent("discovery_bench", measured, 0ms, a.window_s);
  const auto after = CountedAll(hosts);
  if (server != 0)
    r->server_cpu_percent = 100.0 * (rover::bench::CpuSeconds(server) - server_cpu_s) / a.window_s;
  r->run_bytes = after.first;
  r->total_udp_bytes = after.second;
  r->window_bytes_per_s = (after.first - before.first) / a.window_s;
  const std::vector<double> vehicles(cpu.begin(), cpu.begin() + static_cast<long>(run->vehicles.size()));
  r->cpu_percent_median = Median(vehicles);
  r->cpu_percent_max = vehicles.empty() ? 0 : *std::max_element(vehicles.begin(), vehicles.end());
  r->recorder_cpu_percent = cpu[run->vehicles.size()];
}

Result RunCase(const Args& a, bool server, const std::string& tool) {
  Result r;
  r.name = server ? (a.restart ? "discovery server, restarted" : "discovery server") : "simple (multicast)";
  NetnsHosts hosts(a.hosts + 2);  // 0: the server, 1..H: vehicles, H+1: the recorder
  if (!hosts.ok()) {
    std::fprintf(stderr, "discovery_bench: %s\n", hosts.error().c_str());
    std::exit(1);
  }
  for (int k = 0; k < hosts.size(); ++k) {
    if (!AddCounters(hosts, k)) {
      std::fprintf(stderr, "discovery_bench: iptables counters failed in %s\n", hosts.Name(k).c_str());
      std::exit(1);
    }
  }
  const std::string file = a.out_dir + "/" + (server ? "server" : "simple") + ".mcap";
  Run run;
  // A backup file when it will be restarted (docs/DEPLOYMENT.md), never one of an earlier run.
  const std::string backup = a.restart ? a.out_dir + "/backup" : "";
  if (!backup.empty()) {
    std::filesystem::remove_all(backup);
    std::filesystem::create_directories(backup);
  }
  if (server) {
    run.server =
        Process::Start(rover::testing::DiscoveryServerArgv(tool, hosts.Address(0), kServerPort, 0, backup),
                       ProcessOptions{"", {}, hosts.ExecIn(0)});
  }
  run.recorder = Process::Start(RecorderArgv(a, hosts, server, file),
                                ProcessOptions{"", {}, hosts.ExecIn(hosts.size() - 1)});
  std::this_thread::sleep_for(2s);  // the recorder up before the first vehicle
  const std::int64_t start_ns = rover::SystemClock::Instance().WallNs();
  for (int i = 0; i < a.vehicles; ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(a.stagger_ms));
    const int host = 1 + i % a.hosts;
    const std::string id = "rover" + std::to_string(i + 1);
    run.started_ns[id] = rover::SystemClock::Instance().WallNs();
    run.vehicles.push_back(
        Process::Start(VehicleArgv(a, hosts, host, id, server), ProcessOptions{"", {}, hosts.ExecIn(host)}));
  }
  if (server && a.restart) RestartServer(a, hosts, tool, backup, &run);
  const double elapsed = static_cast<double>(rover::SystemClock::Instance().WallNs() - start_ns) * 1e-9;
  std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, a.seconds - a.window_s - elapsed)));
  const std::int64_t window_start = rover::SystemClock::Instance().WallNs();
  MeasureWindow(a, hosts, &run, &r);
  const std::int64_t window_end = rover::SystemClock::Instance().WallNs();
  if (run.recorder->Stop(10s) != 0) {
    std::fprintf(stderr, "discovery_bench: the recorder failed\n%s", run.recorder->LogTail().c_str());
  }
  Score(a, file, run.started_ns, window_start, window_end, &r);
  return r;
}

void Print(const Args& a, const std::vector<Result>& results) {
  std::printf(
      "%d vehicles on %d hosts (started %d ms apart), a recorder host%s; %.0f s run, window the last "
      "%.0f s; domain %d\n\n",
      a.vehicles, a.hosts, a.stagger_ms, a.which == "simple" ? "" : " and a server host", a.seconds,
      a.window_s, a.domain);
  std::printf(
      "| discovery | vehicles recorded | start -> first recorded state p50 / max [s] | states recorded in "
      "the "
      "window, min / median | metatraffic sent, whole run [kB] | metatraffic in the window [kB/s] | all UDP "
      "sent [kB] | idle CPU per vehicle, median / max [%% of a core] | recorder / server CPU [%%] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : results) {
    std::printf(
        "| %s | %d / %d | %.2f / %.2f | %.1f %% / %.1f %% | %.0f | %.1f | %.0f | %.1f / %.1f | %.1f / %.1f "
        "|\n",
        r.name.c_str(), r.seen - (r.late_first_state_s >= 0 ? 1 : 0), a.vehicles, r.first_state_s.p50,
        r.first_state_s.max, 100 * r.min_share, 100 * r.median_share, r.run_bytes / 1e3,
        r.window_bytes_per_s / 1e3, r.total_udp_bytes / 1e3, r.cpu_percent_median, r.cpu_percent_max,
        r.recorder_cpu_percent, r.server_cpu_percent);
  }
  for (const auto& r : results) {
    if (a.restart && r.name.find("restarted") != std::string::npos) {
      std::printf(
          "\nserver killed and restarted 5 s later: longest gap in any vehicle's recorded states %.2f s; "
          "a vehicle started after the restart: first recorded state after %.2f s%s\n",
          r.longest_gap_s, r.late_first_state_s, r.late_first_state_s < 0 ? " (never)" : "");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app{"discovery_bench: a Fast DDS Discovery Server against simple discovery on namespace hosts"};
  app.add_option("--bin-dir", a.bin_dir, "where rover-vehicle and rover-bridge are");
  app.add_option("--vehicles", a.vehicles, "vehicles")->check(CLI::Range(1, 200));
  app.add_option("--hosts", a.hosts, "hosts the vehicles are spread over")->check(CLI::Range(1, 60));
  app.add_option("--seconds", a.seconds, "[s] the run, from the vehicles' start")
      ->check(CLI::Range(15.0, 600.0));
  app.add_option("--window", a.window_s, "[s] the run's last part that is measured")
      ->check(CLI::Range(2.0, 300.0));
  app.add_option("--case", a.which, "both, server or simple")
      ->check(CLI::IsMember({"both", "server", "simple"}));
  app.add_flag("--restart", a.restart,
               "server case: kill and restart the server, then start one more vehicle");
  app.add_option("--domain", a.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--loop-rate", a.loop_rate_hz, "[Hz] the vehicles' control loop")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--state-rate", a.state_rate_hz, "[Hz] the vehicles' state rate")
      ->check(CLI::Range(1.0, 500.0));
  app.add_option("--vehicle-arg", a.vehicle_args, "extra rover-vehicle argument (repeatable)");
  app.add_option("--stagger-ms", a.stagger_ms, "[ms] between two vehicles' starts (0: all at once)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--out-dir", a.out_dir, "where the recordings go");
  CLI11_PARSE(app, argc, argv);
  if (const std::string why = NetnsHosts::Unavailable(); !why.empty()) {
    std::fprintf(stderr, "discovery_bench: %s\n", why.c_str());
    return 1;
  }
  const std::string tool = rover::testing::FastddsTool();
  if (tool.empty() && a.which != "simple") {
    std::fprintf(stderr, "discovery_bench: fastdds not found (fastdds-tools; scripts/setup.sh)\n");
    return 1;
  }
  if (a.restart && a.seconds < a.window_s + 16.0) a.seconds = a.window_s + 16.0;  // the restart takes ~12 s
  std::filesystem::create_directories(a.out_dir);
  std::vector<Result> results;
  if (a.which != "server") results.push_back(RunCase(a, false, tool));
  if (a.which != "simple") results.push_back(RunCase(a, true, tool));
  Print(a, results);
  return 0;
}
