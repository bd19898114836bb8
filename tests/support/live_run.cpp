#include "live_run.hpp"

#include <csignal>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "process.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/idl/topics.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

bool Records(const Process& p, const std::string& topic) {
  return ReadFile(p.log_path()).find("recording " + topic + " ") != std::string::npos;
}

// The course position of O, as the truth says (any thread).
class TruthWatch {
 public:
  bool Start(int domain) {
    dds::ParticipantOptions po;
    po.domain_id = domain;
    po.name = "live_run";
    auto participant = dds::Participant::Create(po);
    if (!participant.ok()) return false;
    participant_ = std::move(participant).value();
    auto reader = dds::Reader<msg::SimTruthPubSubType>::Create(
        *participant_, topics::kSimTruth, [this](const msg::SimTruth& t, const dds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (std::isnan(x_start_m_)) x_start_m_ = t.course_x_m();
          x_now_m_ = t.course_x_m();
        });
    if (!reader.ok()) return false;
    reader_ = std::move(reader).value();
    return true;
  }
  double travelled_m() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::isnan(x_start_m_) ? 0.0 : x_now_m_ - x_start_m_;
  }
  void Stop() {
    reader_.reset();
    participant_.reset();
  }

 private:
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::SimTruthPubSubType>> reader_;
  std::mutex mutex_;
  double x_start_m_ = std::nan("");
  double x_now_m_ = std::nan("");
};

std::vector<std::string> VehicleArgv(const LiveBinaries& b, const LiveRunOptions& o, const std::string& d) {
  std::vector<std::string> argv{b.vehicle, "--domain", d, "--plant", o.plant, "--estimator", "estimator"};
  if (o.plant == "sim") {
    argv.insert(argv.end(), {"--course", o.course, "--seed", std::to_string(o.seed), "--no-joint-encoders"});
  }
  if (!o.imu_calibration_file.empty()) argv.insert(argv.end(), {"--imu-calibration", o.imu_calibration_file});
  argv.insert(argv.end(), o.vehicle_args.begin(), o.vehicle_args.end());
  return argv;
}

std::string Fail(const std::string& what, const std::vector<const Process*>& processes) {
  std::string text = what;
  for (const Process* p : processes) {
    if (p != nullptr) text += "\n--- " + p->log_path() + ":\n" + p->LogTail(3000);
  }
  return text;
}

}  // namespace

std::string ShippedImuCalibrationFile() {
  return std::string(ROVER_SOURCE_DIR) + "/config/imu-calibration.toml";
}

LiveRunResult RunClosedLoop(const LiveBinaries& b, const LiveRunOptions& o) {
  LiveRunResult r;
  const std::string d = std::to_string(o.domain);
  const std::string tag = o.plant + "_" + o.course + "_" + std::to_string(o.seed);
  std::filesystem::create_directories(o.out_dir);
  r.recording = o.out_dir + "/" + tag + ".mcap";
  const auto log = [&](const char* name) {
    ProcessOptions options;
    options.log_path = o.out_dir + "/" + tag + "_" + name + ".log";
    return options;
  };
  std::vector<std::string> record{
      b.bridge,         "record",  "--domain",           d,         "--flush-interval",   "0.2", "--topic",
      "rt/rover/state", "--topic", "rt/rover/sim/truth", "--topic", "rt/rover/prediction"};
  if (o.record_plant) {
    record.insert(record.end(), {"--topic", "rt/rover/wheel_cmd", "--topic", "rt/rover/sensors", "--topic",
                                 "rt/rover/diagnostics"});
  }
  record.insert(record.end(), {"-o", r.recording});
  auto bridge = Process::Start(record, log("bridge"));
  std::unique_ptr<Process> sim;
  if (o.plant == "dds") {
    std::vector<std::string> argv{
        b.sim, "--domain", d, "--course", o.course, "--seed", std::to_string(o.seed), "--no-joint-encoders"};
    argv.insert(argv.end(), o.sim_args.begin(), o.sim_args.end());
    sim = Process::Start(argv, log("sim"));
    // The vehicle starts once the recorder takes the drivers' frames, so the recording
    // holds the vehicle's whole stream: its estimator begins with an IMU calibration at
    // rest on the first frames, and a replay must see the same ones.
    if (sim && o.record_plant) {
      WaitUntil([&] { return Records(*bridge, "rt/rover/sensors"); }, seconds(30));
    }
  }
  auto vehicle = Process::Start(VehicleArgv(b, o, d), log("vehicle"));
  if (!bridge || !vehicle || (o.plant == "dds" && !sim)) {
    r.error = "a process did not start";
    return r;
  }
  const bool recording =
      WaitUntil([&] { return Records(*bridge, "rt/rover/state") && Records(*bridge, "rt/rover/sim/truth"); },
                seconds(30));
  TruthWatch watch;
  if (!recording || !watch.Start(o.domain)) {
    r.error = Fail("the recorder never saw rt/rover/state and rt/rover/sim/truth",
                   {bridge.get(), vehicle.get(), sim.get()});
    return r;
  }
  std::this_thread::sleep_for(seconds(1));  // the readers match; the vehicle stands meanwhile
  const auto start = std::chrono::steady_clock::now();
  auto commander =
      Process::Start({b.commander, "--domain", d, "--vx", std::to_string(o.vx_mps)}, log("commander"));
  const auto drive_for = [&](double seconds_to_drive, double distance_m) {
    WaitUntil([&] { return watch.travelled_m() >= distance_m; },
              milliseconds(static_cast<int64_t>(seconds_to_drive * 1000)), milliseconds(50));
  };
  if (o.during_drive) {
    drive_for(o.during_drive_after_s, 1e9);
    o.during_drive(sim.get(), vehicle.get());
    drive_for(o.timeout_s - o.during_drive_after_s, o.distance_m);
  } else {
    drive_for(o.timeout_s, o.distance_m);
  }
  r.driving_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (commander) commander->Signal(SIGINT);
  if (commander) commander->Wait(seconds(20));
  watch.Stop();
  std::this_thread::sleep_for(seconds(1));  // the vehicle stops on its watchdog and stands
  vehicle->Signal(SIGINT);
  const auto vehicle_exit = vehicle->Wait(seconds(20));
  if (sim && sim->Running()) {
    sim->Signal(SIGINT);
    sim->Wait(seconds(20));
  }
  std::this_thread::sleep_for(milliseconds(500));  // the last truth and state reach the recorder
  bridge->Signal(SIGINT);
  const auto bridge_exit = bridge->Wait(seconds(20));
  r.vehicle_log = ReadFile(vehicle->log_path());
  if (sim) r.sim_log = ReadFile(sim->log_path());
  if (vehicle_exit.value_or(-1) != 0 || bridge_exit.value_or(-1) != 0) {
    r.error = Fail("rover-vehicle or rover-bridge did not exit 0", {bridge.get(), vehicle.get(), sim.get()});
    return r;
  }
  r.score = ScoreRecording(r.recording);
  r.ok = true;
  return r;
}

}  // namespace rover::testing
