#include "teleop_run.hpp"

#include <signal.h>

#include <chrono>
#include <memory>
#include <regex>

#include "netns.hpp"
#include "process.hpp"
#include "vehicle_args.hpp"

namespace rover::testing {
namespace {
using namespace std::chrono_literals;
}  // namespace

std::unique_ptr<Process> StartOnLinkHost(const NetnsHosts& hosts, int k, std::vector<std::string> argv,
                                         const std::string& log) {
  for (const std::string& a : {std::string("--network"), std::string("udp"), std::string("--interface"),
                               hosts.Address(k), std::string("--no-shm")}) {
    argv.push_back(a);
  }
  return Process::Start(argv, ProcessOptions{log, {}, hosts.ExecIn(k)});
}

void ParseOperatorLinkSummary(const std::string& log, TeleopRunResult* out) {
  static const std::regex re(
      "link to [^ ]+ at exit: RTT ([0-9]+) ms \\(min [0-9]+\\), one-way ([0-9]+) ms \\(median\\).*state loss "
      "([0-9.]+) %");
  std::smatch m;
  if (!std::regex_search(log, m, re)) return;
  out->operator_rtt_s = std::stod(m[1].str()) * 1e-3;
  out->operator_one_way_s = std::stod(m[2].str()) * 1e-3;
  out->operator_state_loss = std::stod(m[3].str()) * 1e-2;
}

TeleopRunResult RunTeleopOverLink(const TeleopRunOptions& o) {
  TeleopRunResult result;
  NetnsHosts hosts(2);  // 0: the vehicle and the recorder, 1: the operator
  if (!hosts.ok()) {
    result.error = hosts.error();
    return result;
  }
  auto links = EmulateEveryHost(hosts, o.link, &result.error);
  if (links.empty()) return result;
  const std::string d = std::to_string(o.domain);
  const std::string recording = (o.out_dir / "link.mcap").string();
  std::vector<std::string> vehicle = VehicleArgv(o.vehicle_bin, o.domain, o.vehicle_args);
  std::vector<std::string> op{o.operator_bin,
                              "--domain",
                              d,
                              "--mission",
                              o.mission,
                              "--output-dir",
                              (o.out_dir / "op").string(),
                              "--snapshot-period",
                              "0",
                              "--state-stream",
                              "decimated",
                              "--wait-for-vehicle",
                              "30"};
  op.insert(op.end(), o.operator_args.begin(), o.operator_args.end());
  auto v = StartOnLinkHost(hosts, 0, vehicle, (o.out_dir / "vehicle.log").string());
  auto rec = StartOnLinkHost(
      hosts, 0, {o.bridge_bin, "record", "--domain", d, "-o", recording, "--progress-interval", "0"},
      (o.out_dir / "recorder.log").string());
  auto oper = StartOnLinkHost(hosts, 1, op, (o.out_dir / "operator.log").string());
  if (!v || !rec || !oper) {
    result.error = "a process did not start";
    return result;
  }
  const auto code = oper->Wait(std::chrono::milliseconds(static_cast<int64_t>(o.timeout_s * 1000)));
  result.operator_exit = code.value_or(-1);
  rec->Signal(SIGINT);
  (void)rec->Wait(20s);
  ParseOperatorLinkSummary(ReadFile(oper->log_path()), &result);
  result.logs = oper->LogTail() + v->LogTail() + rec->LogTail();
  for (auto& link : links) result.link_counts.push_back(link->Stop());
  result.recording = ReadLinkRecording(recording);
  result.command_to_wheel_s = CommandToWheelS(result.recording);
  return result;
}

}  // namespace rover::testing
