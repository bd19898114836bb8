// rt/rover/sim/truth end to end: the vehicle on the simulated step, on its
// own estimate (joint encoders off), driven forward by a commander while rover-bridge
// records; the test then joins rt/rover/state with rt/rover/sim/truth in the MCAP file
// (on seq, checking the stamps agree), scores gamma per pod with the vehicle's own
// rules (rover::sim::GammaErrorAccumulator: in-contact samples, 0.1 s after a > 20 deg
// truth jump excluded) and compares with the figure the vehicle computed in process
// over every control cycle and logged at shutdown: within 1 deg per pod. With real
// drivers (--plant dds) the topic does not exist.
#include <signal.h>

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <vector>

#include "process.hpp"
#include "rover/common/units.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/sim/gamma_error.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class PubSubT>
bool Decode(const mcap::Message& m, typename PubSubT::type* out) {
  PubSubT support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.data_size));
  std::memcpy(payload.data, m.data, m.data_size);
  payload.length = static_cast<uint32_t>(m.data_size);
  return support.deserialize(&payload, out);
}

struct Recording {
  /// By the sensor frame they name (sensor_seq), the first state of each; a state on the
  /// same frame as the one before it (the shutdown state) adds nothing to score.
  std::map<uint64_t, msg::VehicleState> states;
  std::map<uint64_t, msg::SimTruth> truths;  ///< by seq: the sensor frame's
  std::vector<msg::Diagnostics> diagnostics;
  bool truth_channel = false;
  std::string truth_schema;
  std::size_t undecodable = 0;
};

Recording Read(const std::string& path) {
  Recording r;
  mcap::Reader reader;
  EXPECT_TRUE(reader.Open(path).ok()) << path;
  for (const auto& [id, channel] : reader.channels()) {
    if (channel.topic != topics::kSimTruth.name) continue;
    r.truth_channel = true;
    const auto it = reader.schemas().find(channel.schema_id);
    if (it != reader.schemas().end()) r.truth_schema = it->second.name;
  }
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kState.name), std::string(topics::kSimTruth.name),
                    std::string(topics::kDiagnostics.name)};
  EXPECT_TRUE(reader
                  .ReadMessages(options,
                                [&](const mcap::MessageView& m) {
                                  if (m.channel.topic == topics::kState.name) {
                                    msg::VehicleState s;
                                    if (Decode<msg::VehicleStatePubSubType>(m.message, &s))
                                      r.states.emplace(s.sensor_seq(), s);
                                    else
                                      ++r.undecodable;
                                  } else if (m.channel.topic == topics::kSimTruth.name) {
                                    msg::SimTruth t;
                                    if (Decode<msg::SimTruthPubSubType>(m.message, &t))
                                      r.truths[t.seq()] = t;
                                    else
                                      ++r.undecodable;
                                  } else {
                                    msg::Diagnostics d;
                                    if (Decode<msg::DiagnosticsPubSubType>(m.message, &d))
                                      r.diagnostics.push_back(d);
                                    else
                                      ++r.undecodable;
                                  }
                                  return true;
                                })
                  .ok());
  return r;
}

// The vehicle's shutdown line: "... rms_deg front=F central=C rear=R ... samples=a/b/c ...".
bool ParseVehicleFigure(const std::string& log, std::array<double, 3>* rms_deg,
                        std::array<double, 3>* samples) {
  const std::regex line(
      R"(rms_deg front=([0-9.]+) central=([0-9.]+) rear=([0-9.]+).* samples=([0-9]+)/([0-9]+)/([0-9]+))");
  std::smatch m;
  if (!std::regex_search(log, m, line)) return false;
  for (std::size_t j = 0; j < 3; ++j) {
    (*rms_deg)[j] = std::stod(m[j + 1].str());
    (*samples)[j] = std::stod(m[j + 4].str());
  }
  return true;
}

class SimTruth : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = FreshDomainId();
    out_ = fs::temp_directory_path() /
           ("roverlink_sim_truth_" + std::to_string(::getpid()) + "_" + std::to_string(domain_));
    fs::remove_all(out_);
    fs::create_directories(out_);
  }
  void TearDown() override { fs::remove_all(out_); }
  std::string D() const { return std::to_string(domain_); }

  // Starts the recorder and waits until it records `topic` (reader created).
  std::unique_ptr<Process> StartRecorder(const std::string& file) {
    return Process::Start(
        {ROVER_BRIDGE_BIN, "record", "--domain", D(), "--flush-interval", "0.2", "-o", file});
  }
  static bool Records(const Process& p, const std::string& topic) {
    return Slurp(p.log_path()).find("recording " + topic + " ") != std::string::npos;
  }

  int domain_ = 0;
  fs::path out_;
};

TEST_F(SimTruth, RecordedGammaErrorMatchesTheVehiclesInProcessFigure) {
  const std::string file = (out_ / "run.mcap").string();
  auto bridge = StartRecorder(file);
  ASSERT_TRUE(bridge);
  auto vehicle = Process::Start({ROVER_VEHICLE_BIN, "--domain", D(), "--course", "step40", "--seed", "3",
                                 "--no-joint-encoders", "--estimator", "estimator"});
  ASSERT_TRUE(vehicle);
  ASSERT_TRUE(WaitUntil(
      [&] { return Records(*bridge, "rt/rover/state") && Records(*bridge, "rt/rover/sim/truth"); }, 30s))
      << bridge->LogTail() << vehicle->LogTail();
  std::this_thread::sleep_for(1s);  // the readers match; the vehicle stands meanwhile
  // Forward at 0.3 m/s until all three pods have climbed the 0.40 m step (the front
  // wheels meet it 2.5 m ahead of the body's start less 0.31 m, the rear ones leave it
  // ~3.3 m from the start), watched on the truth itself: on a loaded machine the loop
  // misses deadlines and simulated time runs slower than the wall clock. A rover that
  // does not get up the step still gives a run to compare (the front pod met the riser).
  dds::ParticipantOptions po;
  po.domain_id = domain_;
  po.name = "sim_truth_test";
  auto participant_created = dds::Participant::Create(po);
  ASSERT_TRUE(participant_created.ok()) << participant_created.status().message();
  auto participant = std::move(participant_created).value();
  std::mutex mutex;
  double x_start = std::nan("");
  double x_now = std::nan("");
  auto truth_reader_created = dds::Reader<msg::SimTruthPubSubType>::Create(
      *participant, topics::kSimTruth, [&](const msg::SimTruth& t, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        if (std::isnan(x_start)) x_start = t.course_x_m();
        x_now = t.course_x_m();
      });
  ASSERT_TRUE(truth_reader_created.ok()) << truth_reader_created.status().message();
  auto truth_reader = std::move(truth_reader_created).value();
  auto commander = Process::Start({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.3"});
  ASSERT_TRUE(commander);
  const bool crossed = WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return x_now - x_start > 3.6;
      },
      90s, 50ms);
  commander->Signal(SIGINT);
  EXPECT_EQ(commander->Wait(20s).value_or(-1), 0) << commander->LogTail();
  truth_reader.reset();
  std::this_thread::sleep_for(1s);  // the vehicle stops (watchdog) and stands a little
  vehicle->Signal(SIGINT);
  ASSERT_EQ(vehicle->Wait(20s).value_or(-1), 0) << vehicle->LogTail();
  std::this_thread::sleep_for(500ms);  // the last truth and state reach the recorder
  bridge->Signal(SIGINT);
  ASSERT_EQ(bridge->Wait(20s).value_or(-1), 0) << bridge->LogTail();

  std::array<double, 3> vehicle_rms{};
  std::array<double, 3> vehicle_samples{};
  const std::string vehicle_log = Slurp(vehicle->log_path());
  ASSERT_TRUE(ParseVehicleFigure(vehicle_log, &vehicle_rms, &vehicle_samples)) << vehicle->LogTail();

  const Recording rec = Read(file);
  EXPECT_EQ(rec.undecodable, 0u);
  ASSERT_TRUE(rec.truth_channel);
  EXPECT_EQ(rec.truth_schema, "rover::msg::SimTruth");
  ASSERT_GT(rec.truths.size(), 300u);
  // Reliable truth: every recorded state (after the truth stream began) has its truth.
  const uint64_t first_truth = rec.truths.begin()->first;
  std::size_t states_after = 0;
  std::size_t joined = 0;
  std::vector<uint64_t> missing;
  for (const auto& [seq, s] : rec.states) {
    if (seq < first_truth) continue;
    ++states_after;
    const auto it = rec.truths.find(seq);
    if (it == rec.truths.end()) {
      missing.push_back(seq);
      continue;
    }
    ++joined;
    EXPECT_EQ(it->second.stamp_ns(), s.sensor_stamp_ns()) << "seq " << seq;
  }
  EXPECT_EQ(joined, states_after) << "states without their truth: " << ::testing::PrintToString(missing)
                                  << "; truths " << first_truth << ".." << rec.truths.rbegin()->first << " ("
                                  << rec.truths.size() << "), states " << rec.states.begin()->first << ".."
                                  << rec.states.rbegin()->first << " (" << rec.states.size() << ")";
  EXPECT_GT(joined, 300u);

  // Score the recording as the vehicle scores itself, in simulator time order.
  sim::GammaErrorAccumulator acc;
  double last_time = -1.0;
  struct Worst {
    double error_deg = 0.0;
    double sim_time_s = 0.0;
    uint64_t seq = 0;
    double truth_rad = 0.0;
    double estimate_rad = 0.0;
  };
  std::array<Worst, 3> worst{};
  double max_x = -1e9;
  double min_x = 1e9;
  for (const auto& [seq, t] : rec.truths) {
    const auto it = rec.states.find(seq);
    if (it == rec.states.end()) continue;
    if (t.sim_time_s() <= last_time) continue;  // the shutdown state repeats the last instant
    last_time = t.sim_time_s();
    const msg::VehicleState& s = it->second;
    const std::array<double, 3> truth_rad{t.front().gamma_rad(), t.gamma0_rad(), t.rear().gamma_rad()};
    const std::array<double, 3> estimate_rad{s.front().gamma_rad(), s.gamma0_rad(), s.rear().gamma_rad()};
    acc.Add(t.sim_time_s(), truth_rad, estimate_rad,
            {t.in_contact()[0], t.in_contact()[1], t.in_contact()[2]});
    for (std::size_t j = 0; j < 3; ++j) {
      const double error_deg = std::abs(RadToDeg(std::remainder(estimate_rad[j] - truth_rad[j], 2.0 * kPi)));
      if (t.in_contact()[j] && error_deg > worst[j].error_deg) {
        worst[j] = {error_deg, t.sim_time_s(), seq, truth_rad[j], estimate_rad[j]};
      }
    }
    max_x = std::max(max_x, t.course_x_m());
    min_x = std::min(min_x, t.course_x_m());
  }
  const sim::GammaErrorSummary recorded = acc.Summary();
  // The front pod met the riser (a truth jump); over the step, the rear one too.
  std::printf("travelled %.2f m on the course (%s the step)\n", max_x - min_x,
              crossed ? "crossed" : "did not cross");
  EXPECT_GE(recorded.jumps[0], 1u);
  if (crossed) {
    EXPECT_GE(recorded.jumps[2], 1u);
  }
  for (std::size_t j = 0; j < 3; ++j) {
    std::printf(
        "pod %zu (front, central, rear): gamma RMS in process %.3f deg (%.0f cycles), "
        "recording %.3f deg (%llu samples, %llu excluded, %llu jumps)\n",
        j, vehicle_rms[j], vehicle_samples[j], recorded.rms_deg[j],
        static_cast<unsigned long long>(recorded.samples[j]),
        static_cast<unsigned long long>(recorded.excluded[j]),
        static_cast<unsigned long long>(recorded.jumps[j]));
    std::printf(
        "  worst in-contact sample: %.2f deg at t=%.2f s (seq %llu, truth %.2f deg, estimate %.2f deg)\n",
        worst[j].error_deg, worst[j].sim_time_s, static_cast<unsigned long long>(worst[j].seq),
        RadToDeg(worst[j].truth_rad), RadToDeg(worst[j].estimate_rad));
    EXPECT_GT(recorded.samples[j], 200u);
    EXPECT_NEAR(recorded.rms_deg[j], vehicle_rms[j], 1.0) << "pod " << j;
  }
  // The vehicle reports the same figure in its diagnostics values as it goes.
  ASSERT_FALSE(rec.diagnostics.empty());
  std::map<std::string, std::string> values;
  for (const auto& kv : rec.diagnostics.back().values()) values[kv.key()] = kv.value();
  EXPECT_EQ(values.count("sim_gamma_rms_deg_front"), 1u);
  EXPECT_EQ(values.count("sim_gamma_rms_deg_central"), 1u);
  EXPECT_EQ(values.count("sim_gamma_rms_deg_rear"), 1u);
  EXPECT_EQ(values.count("sim_gamma_samples"), 1u);
}

TEST_F(SimTruth, AbsentWithRealDrivers) {
  const std::string file = (out_ / "dds.mcap").string();
  auto bridge = StartRecorder(file);
  ASSERT_TRUE(bridge);
  auto vehicle = Process::Start({ROVER_VEHICLE_BIN, "--domain", D(), "--plant", "dds"});
  ASSERT_TRUE(vehicle);
  ASSERT_TRUE(WaitUntil([&] { return Records(*bridge, "rt/rover/state"); }, 30s)) << bridge->LogTail();
  std::this_thread::sleep_for(2s);
  EXPECT_TRUE(vehicle->Running()) << vehicle->LogTail();
  vehicle->Signal(SIGINT);
  EXPECT_EQ(vehicle->Wait(20s).value_or(-1), 0) << vehicle->LogTail();
  bridge->Signal(SIGINT);
  ASSERT_EQ(bridge->Wait(20s).value_or(-1), 0) << bridge->LogTail();
  const Recording rec = Read(file);
  EXPECT_FALSE(rec.states.empty());
  EXPECT_FALSE(rec.truth_channel) << "rt/rover/sim/truth exists with --plant dds";
  EXPECT_TRUE(rec.truths.empty());
  EXPECT_FALSE(Records(*bridge, "rt/rover/sim/truth"));
  EXPECT_EQ(Slurp(vehicle->log_path()).find("gamma error vs simulator truth"), std::string::npos);
}

}  // namespace
}  // namespace rover::testing
