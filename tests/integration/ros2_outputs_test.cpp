// rover-vehicle in the ROS 2 ecosystem, end to end on a private DDS domain:
//  1. A recording of the running vehicle (rover-bridge record) decodes with an
//     independent ROS 2 decoder (tests/interop/mcap_reader/read_ros2_std.mjs: Foxglove's
//     ROS 2 CDR reader with the standard ROS 2 definitions): Odometry, TFMessage (tf and tf_static),
//     JointState, DiagnosticArray, String. The TF tree is complete and its wheel
//     centres are the model's geometry at the published joint angles (1 mm); odometry
//     on `flat` tracks the simulator's truth within 2 % of the distance travelled; the
//     URDF parses (check_urdf) and its moving joints are rt/joint_states' names.
//  2. cmd_vel.stamped: fresh TwistStamped samples drive the vehicle; a stale-stamped
//     stream never moves it, and the rejections are counted in rt/diagnostics.
#include <signal.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "rover/common/clock.hpp"
#include "ros2_msgsPubSubTypes.h"
#include "rover/model/screws.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class Ros2Outputs : public StackTest {};

Eigen::Isometry3d ToIso(const nlohmann::json& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(t["t"][0], t["t"][1], t["t"][2]);
  X.linear() = Eigen::Quaterniond(t["q"][3].get<double>(), t["q"][0].get<double>(), t["q"][1].get<double>(),
                                  t["q"][2].get<double>())
                   .normalized()
                   .toRotationMatrix();
  return X;
}

TEST_F(Ros2Outputs, RecordingDecodesWithRos2DecodersAndMatchesTheModelAndTheTruth) {
  ROVER_REQUIRE_NODE_READERS();
  const std::string recording = (out_ / "ros2.mcap").string();
  // rt/diagnostics as the bridge records it: the test waits for a stopped-state sample.
  std::mutex diag_mutex;
  std::vector<diagnostic_msgs::msg::dds_::DiagnosticArray_> diags;
  auto diag_reader_created = dds::Reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>::Create(
      *participant_, topics::kRosDiagnostics,
      [&](const diagnostic_msgs::msg::dds_::DiagnosticArray_& d, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(diag_mutex);
        diags.push_back(d);
      });
  ASSERT_TRUE(diag_reader_created.ok()) << diag_reader_created.status().message();
  auto diag_reader = std::move(diag_reader_created).value();
  auto bridge = Process::Start({ROVER_BRIDGE_BIN, "record", "--domain", D(), "-o", recording});
  auto vehicle = Process::Start(Vehicle({"--course", "flat"}));
  ASSERT_TRUE(bridge && vehicle);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle->LogTail();
  // The recorder has a reader on every ROS 2 topic the checks below decode (it creates
  // one per discovered topic and says so), so the drive is recorded from its start.
  ASSERT_TRUE(WaitUntil(
      [&] {
        const std::string log = ReadFile(bridge->log_path());
        for (const char* topic : {"rt/odom ", "rt/tf ", "rt/tf_static ", "rt/joint_states ",
                                  "rt/diagnostics ", "rt/robot_description "}) {
          if (log.find(std::string("recording ") + topic) == std::string::npos) return false;
        }
        return true;
      },
      20s))
      << bridge->LogTail();
  // 4 s forward (the simulator's truth is along the unrolled track), then the watchdog
  // stops the rover.
  auto cmd = Process::Start({ROVER_TEST_COMMANDER_BIN, "--domain", D(), "--vx", "0.5", "--duration", "4"});
  ASSERT_TRUE(cmd);
  ASSERT_TRUE(cmd->Wait(30s).has_value());
  ASSERT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && s.mode() == msg::MODE_STOPPED_NO_COMMAND &&
               std::abs(s.measured_twist().linear_mps().x()) < 1e-3;
      },
      10s))
      << vehicle->LogTail();
  // A diagnostics sample published in the stopped state (the watchdog status warns).
  std::size_t diags_at_stop = 0;
  {
    std::lock_guard<std::mutex> lock(diag_mutex);
    diags_at_stop = diags.size();
  }
  ASSERT_TRUE(WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(diag_mutex);
        return diags.size() > diags_at_stop + 1;
      },
      10s))
      << vehicle->LogTail();
  vehicle->Signal(SIGINT);
  ASSERT_TRUE(vehicle->Wait(10s).has_value());
  bridge->Signal(SIGINT);
  ASSERT_TRUE(bridge->Wait(20s).has_value()) << bridge->LogTail();

  nlohmann::json json;
  const CommandResult read = RunNodeReader("read_ros2_std.mjs", recording, "", &json);
  ASSERT_EQ(read.exit_code, 0) << read.output.substr(0, 3000);
  ASSERT_FALSE(json.is_discarded()) << read.output.substr(0, 2000);
  EXPECT_GT(json["counts"]["rt/odom"].get<int>(), 100);
  EXPECT_GT(json["counts"]["rt/tf"].get<int>(), 100);
  EXPECT_GT(json["counts"]["rt/joint_states"].get<int>(), 100);
  EXPECT_GE(json["counts"]["rt/diagnostics"].get<int>(), 2);

  // Odometry against the simulator's truth (rt/rover/state's pose with the built-in
  // plant), both at rest after the drive; both start at the origin.
  const auto states = monitor_->Snapshot();
  ASSERT_FALSE(states.empty());
  double travelled = 0.0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    const auto& a = states[i - 1].position_w_m();
    const auto& b = states[i].position_w_m();
    travelled += std::hypot(b.x() - a.x(), b.y() - a.y());
  }
  const auto& truth = states.back().position_w_m();
  const auto& odom = json["odom"].back();
  EXPECT_EQ(odom["frame"], "odom");
  EXPECT_EQ(odom["child"], "base_link");
  const double err =
      std::hypot(odom["p"][0].get<double>() - truth.x(), odom["p"][1].get<double>() - truth.y());
  EXPECT_GT(travelled, 1.5);
  EXPECT_LE(err, 0.02 * travelled) << "odometry " << odom["p"] << " truth (" << truth.x() << ", " << truth.y()
                                   << "), travelled " << travelled << " m";
  std::printf("odometry error %.4f m over %.3f m travelled (%.2f %%)\n", err, travelled,
              100.0 * err / travelled);
  if (std::getenv("ROS2_OUTPUTS_DEBUG") != nullptr) {
    for (std::size_t i = 0; i < json["odom"].size(); i += 25)
      std::printf("odom %s\n", json["odom"][i].dump().c_str());
    std::printf("js %s\n", json["joint_states"].back().dump().c_str());
  }
  // The pose covariance grew along the way.
  EXPECT_GT(odom["pose_var"][0].get<double>(), json["odom"][0]["pose_var"][0].get<double>());

  // TF: complete (every frame reaches odom through tf + tf_static) and consistent with
  // the model's geometry at the joint angles published with the same stamp.
  std::map<std::string, nlohmann::json> joints_by_stamp;
  for (const auto& js : json["joint_states"]) joints_by_stamp[js["stamp_ns"].get<std::string>()] = js;
  std::map<int64_t, const msg::VehicleState*> state_by_stamp;
  for (const auto& s : states) state_by_stamp[s.stamp_ns()] = &s;
  const model::Geometry geometry;  // the vehicle runs the default geometry
  int checked = 0;
  for (std::size_t k = json["tf"].size() / 2; k < json["tf"].size() && checked < 20; ++k) {
    const auto& tf = json["tf"][k];
    const auto js_it = joints_by_stamp.find(tf["stamp_ns"].get<std::string>());
    if (js_it == joints_by_stamp.end()) continue;
    std::map<std::string, nlohmann::json> by_child;
    for (const auto& t : tf["transforms"]) by_child[t["child"]] = t;
    for (const auto& t : json["tf_static"]) by_child[t["child"]] = t;
    const auto in_frame = [&](std::string frame, const std::string& root) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int depth = 0; frame != root; ++depth) {
        const auto it = by_child.find(frame);
        if (it == by_child.end() || depth > 10) {
          ADD_FAILURE() << frame << " does not reach " << root;
          return X;
        }
        X = ToIso(it->second) * X;
        frame = it->second["parent"].get<std::string>();
      }
      return X;
    };
    for (const auto& [child, t] : by_child) (void)in_frame(child, "odom");
    const auto& js = js_it->second;
    std::map<std::string, double> q;
    for (std::size_t i = 0; i < js["name"].size(); ++i) q[js["name"][i]] = js["position"][i];
    // The joint angles are the estimate rt/rover/state published with this stamp.
    const auto st = state_by_stamp.find(std::stoll(js["stamp_ns"].get<std::string>()));
    if (st != state_by_stamp.end()) {
      EXPECT_DOUBLE_EQ(q["front_pitch_joint"], st->second->front().alpha_rad());
      EXPECT_DOUBLE_EQ(q["rear_roll_joint"], st->second->rear().beta_rad());
    }
    model::Configuration config;
    config.front.alpha_rad = q["front_pitch_joint"];
    config.front.beta_rad = q["front_roll_joint"];
    config.rear.alpha_rad = q["rear_pitch_joint"];
    config.rear.beta_rad = q["rear_roll_joint"];
    const std::array<std::pair<const char*, int>, 6> wheels{{{"front_right", 1},
                                                             {"front_left", 1},
                                                             {"central_right", 0},
                                                             {"central_left", 0},
                                                             {"rear_right", 2},
                                                             {"rear_left", 2}}};
    for (std::size_t w = 0; w < 6; ++w) {
      const model::PodFrames f = model::ComputePodFrames(geometry, config, wheels[w].second);
      const Eigen::Vector3d expected =
          f.p_OC_B + (w % 2 == 0 ? -1.0 : 1.0) * geometry.half_track_m * f.X_BK.rotation().col(1);
      const Eigen::Vector3d got =
          in_frame(std::string(wheels[w].first) + "_wheel_link", "base_link").translation();
      EXPECT_LT((got - expected).norm(), 1e-3) << wheels[w].first;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);

  // URDF: parses, and its moving joints are exactly rt/joint_states' names.
  const std::string urdf = json["robot_description"];
  const std::string urdf_path = (out_ / "rover.urdf").string();
  std::ofstream(urdf_path) << urdf;
  if (std::system("command -v check_urdf >/dev/null 2>&1") == 0) {
    const CommandResult check = RunCommand("check_urdf '" + urdf_path + "' 2>&1");
    EXPECT_EQ(check.exit_code, 0) << check.output;
    EXPECT_NE(check.output.find("Successfully Parsed XML"), std::string::npos) << check.output;
  } else if (std::getenv("CI") != nullptr) {
    ADD_FAILURE() << "check_urdf missing (liburdfdom-tools: scripts/setup.sh)";
  }
  std::set<std::string> urdf_moving;
  const std::regex joint_re("<joint name=\"([^\"]+)\" type=\"(revolute|continuous)\">");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint_re); it != std::sregex_iterator();
       ++it) {
    urdf_moving.insert((*it)[1]);
  }
  std::set<std::string> js_names;
  for (const auto& n : json["joint_states"].back()["name"]) js_names.insert(n.get<std::string>());
  EXPECT_EQ(urdf_moving, js_names);
  EXPECT_EQ(js_names.size(), 10u);

  // Diagnostics: five statuses; stopped by the watchdog at the end.
  const auto& diag = json["diagnostics"];
  ASSERT_EQ(diag.size(), 5u);
  EXPECT_EQ(diag[0]["name"], "rover-vehicle: control loop");
  EXPECT_EQ(diag[1]["name"], "rover-vehicle: watchdog");
  EXPECT_EQ(diag[1]["level"], 1) << diag[1];
  EXPECT_LT(diag[3]["level"].get<int>(), 2) << diag[3];  // the estimator has an estimate
  EXPECT_EQ(diag[4]["level"], 0) << diag[4];             // plant healthy
}

class StampedCmdVel {
 public:
  explicit StampedCmdVel(dds::Participant& participant) {
    auto writer = dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>::Create(
        participant, topics::kCmdVelStamped);
    if (writer.ok()) writer_ = std::move(writer).value();
  }
  bool ok() const { return writer_ != nullptr; }
  // Sends at 50 Hz for `seconds`, stamped `age_s` in the past.
  void Send(double vx, double age_s, double seconds) {
    geometry_msgs::msg::dds_::TwistStamped_ m;
    m.header().frame_id("base_link");
    m.twist().linear().x(vx);
    const auto& clock = rover::SystemClock::Instance();
    const int64_t end = clock.MonotonicNs() + rover::SToNs(seconds);
    while (clock.MonotonicNs() < end) {
      const int64_t stamp = clock.WallNs() - rover::SToNs(age_s);
      m.header().stamp().sec(static_cast<int32_t>(stamp / 1000000000));
      m.header().stamp().nanosec(static_cast<uint32_t>(stamp % 1000000000));
      writer_->Write(m);
      std::this_thread::sleep_for(20ms);
    }
  }
  dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>& writer() { return *writer_; }

 private:
  std::unique_ptr<dds::Writer<geometry_msgs::msg::dds_::TwistStamped_PubSubType>> writer_;
};

TEST_F(Ros2Outputs, StampedTwistsDriveAndAStaleStreamDoesNotMove) {
  std::mutex m;
  std::vector<diagnostic_msgs::msg::dds_::DiagnosticArray_> diags;
  auto diag_reader_created2 = dds::Reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>::Create(
      *participant_, topics::kRosDiagnostics,
      [&](const diagnostic_msgs::msg::dds_::DiagnosticArray_& d, const dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(m);
        diags.push_back(d);
      });
  ASSERT_TRUE(diag_reader_created2.ok()) << diag_reader_created2.status().message();
  auto diag_reader = std::move(diag_reader_created2).value();
  StampedCmdVel cmd(*participant_);
  ASSERT_TRUE(cmd.ok());
  auto vehicle = Process::Start(Vehicle({"--course", "flat", "--cmd-vel-stamped", "--estimator", "truth"}));
  ASSERT_TRUE(vehicle);
  ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle->LogTail();
  ASSERT_TRUE(cmd.writer().WaitForReaders(1, 20s));

  // A stale stream first (0.5 s old, cmd_vel_timeout 0.25 s): the rover never moves.
  const std::size_t before_stale = monitor_->Count();
  cmd.Send(0.5, 0.5, 2.0);
  auto states = monitor_->Snapshot();
  ASSERT_GT(states.size(), before_stale + 50);
  for (std::size_t i = before_stale; i < states.size(); ++i) {
    ASSERT_EQ(MaxAbsWheelCommand(states[i]), 0.0) << "state " << i << " mode " << states[i].mode();
    ASSERT_NE(states[i].mode(), msg::MODE_DRIVING);
  }
  EXPECT_LT(std::abs(states.back().position_w_m().x()), 1e-3);
  // ... and the rejections are counted in rt/diagnostics' command-source status.
  ASSERT_TRUE(WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        for (const auto& d : diags) {
          for (const auto& s : d.status()) {
            if (s.name() != "rover-vehicle: command source") continue;
            for (const auto& kv : s.values()) {
              if (kv.key() == "rejected_stale_cmd_vel_last_period" && kv.value() != "0" && s.level() == 1) {
                return true;
              }
            }
          }
        }
        return false;
      },
      5s));

  // Fresh stamps drive it.
  cmd.Send(0.5, 0.0, 2.0);
  msg::VehicleState s;
  ASSERT_TRUE(monitor_->HasLatest(&s));
  EXPECT_EQ(s.mode(), msg::MODE_DRIVING) << s.mode_detail();
  EXPECT_GT(s.position_w_m().x(), 0.3);
  EXPECT_EQ(s.command_source(), "cmd_vel");

  // Stale again: stops (the source commands zero), not just at the watchdog.
  cmd.Send(0.5, 0.5, 1.0);
  ASSERT_TRUE(monitor_->HasLatest(&s));
  EXPECT_EQ(MaxAbsWheelCommand(s), 0.0);
  EXPECT_EQ(s.mode(), msg::MODE_STOPPED) << s.mode_detail();
  vehicle->Signal(SIGINT);
  EXPECT_TRUE(vehicle->Wait(10s).has_value());
}

}  // namespace
}  // namespace rover::testing
