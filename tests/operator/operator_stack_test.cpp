// rover-operator driving a real rover-vehicle (simulator, flat course): the
// mission moves the rover by about speed x time, snapshots exist and decode as
// PNG, the mission end exits 0; a malformed mission exits 2 naming the line;
// link lost / restored are logged; the one-shot e-stop latches and clears; the
// vehicle's margin prediction reaches the operator.
#include <signal.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include "foxglove_msgsPubSubTypes.h"
#include "process.hpp"
#include "rover/common/clock.hpp"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::vector<std::string> PngFiles(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".png") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class OperatorStack : public StackTest {
 protected:
  void SetUp() override {
    StackTest::SetUp();
    out_dir_ = (out_ / "operator").string();  // the operator makes it
  }
  // $ROVER_TEST_VEHICLE_BIN runs the tests against another rover-vehicle build.
  static std::string VehicleBin() {
    const char* env = std::getenv("ROVER_TEST_VEHICLE_BIN");
    return env != nullptr && *env != '\0' ? env : ROVER_VEHICLE_BIN;
  }
  void StartVehicle() {
    vehicle_ =
        Process::Start(VehicleArgv(VehicleBin(), domain_, {"--vehicle-id", "rover1", "--course", "flat"}));
    ASSERT_TRUE(vehicle_);
    ASSERT_TRUE(WaitUntil([&] { return monitor_->Count() > 0; }, 20s)) << vehicle_->LogTail();
  }
  std::vector<std::string> OperatorArgs(std::vector<std::string> extra) const {
    std::vector<std::string> argv{ROVER_OPERATOR_BIN,
                                  "--config",
                                  ROVER_SOURCE_DIR "/config/operator.toml",
                                  "--domain",
                                  std::to_string(domain_),
                                  "--output-dir",
                                  out_dir_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }

  std::string out_dir_;
  std::unique_ptr<Process> vehicle_;
};

TEST_F(OperatorStack, MissionAdvancesTheRoverByAboutSpeedTimesTimeAndSnapshotsArePng) {
  StartVehicle();
  msg::VehicleState first;
  ASSERT_TRUE(monitor_->HasLatest(&first));
  // The published dashboard frames (what the bridge records).
  std::atomic<int> jpeg_frames{0};
  auto frames_created = dds::Reader<foxglove::CompressedImagePubSubType>::Create(
      *participant_, topics::kDashboardImage,
      [&](const foxglove::CompressedImage& img, const dds::SampleMeta&) {
        if (img.format() == "jpeg" && img.data().size() > 2 && img.data()[0] == 0xFF &&
            img.data()[1] == 0xD8 && img.timestamp().sec() > 0) {
          jpeg_frames.fetch_add(1);
        }
      });
  ASSERT_TRUE(frames_created.ok()) << frames_created.status().message();
  auto frames = std::move(frames_created).value();
  const std::string video = out_dir_ + "/dashboard.avi";
  // short_flat.mission: 0.5 s hold, 3.0 s at vx = 0.3 m/s, 0.5 s hold.
  auto op = Process::Start(
      OperatorArgs({"--mission", ROVER_SOURCE_DIR "/missions/short_flat.mission", "--snapshot-period", "1",
                    "--video", video, "--video-fps", "5", "--publish-frames", "2"}));
  ASSERT_TRUE(op);
  const auto code = op->Wait(60s);
  ASSERT_TRUE(code.has_value()) << "operator did not finish\n" << op->LogTail();
  EXPECT_EQ(*code, 0) << op->LogTail();

  const auto states = monitor_->Snapshot();
  ASSERT_FALSE(states.empty());
  const double dx = states.back().position_w_m().x() - first.position_w_m().x();
  // 3.0 s x 0.3 m/s = 0.90 m, less ~0.06 m for the 0.8 m/s^2 ramp up and plus a
  // little for the ramp down; the band also covers slip and 50 Hz timing.
  EXPECT_GT(dx, 0.70) << op->LogTail();
  EXPECT_LT(dx, 1.05) << op->LogTail();
  double max_vx = 0.0;
  bool drove = false, stopped_after = false;
  for (const auto& s : states) {
    max_vx = std::max(max_vx, s.limited_twist().linear_mps().x());
    if (s.mode() == msg::MODE_DRIVING) drove = true;
    if (drove && s.mode() == msg::MODE_STOPPED) stopped_after = true;
  }
  EXPECT_TRUE(drove);
  EXPECT_TRUE(stopped_after) << "the final hold segment / exit stop reaches the vehicle";
  EXPECT_NEAR(max_vx, 0.3, 1e-6) << "the commanded speed, after the vehicle's limits";

  const auto log = ReadFile(op->log_path());
  EXPECT_NE(log.find("mission start"), std::string::npos) << log;
  EXPECT_NE(log.find("segment 2/3 (line 3): drive vx=0.30 m/s for 3.0 s"), std::string::npos) << log;
  EXPECT_NE(log.find("mission finished"), std::string::npos) << log;
  EXPECT_NE(log.find("mode STOPPED -> DRIVING"), std::string::npos) << log;
  // The strip's input: the operator subscribed to the vehicle's margin prediction.
  EXPECT_NE(log.find("vehicle rover1: first margin prediction"), std::string::npos) << log;

  // Periodic snapshots (1 s over a ~4.5 s run) and the exit one, all valid PNGs.
  const auto pngs = PngFiles(out_dir_);
  ASSERT_GE(pngs.size(), 3u) << op->LogTail();
  bool exit_snapshot = false;
  for (const auto& path : pngs) {
    const auto bytes = ReadFile(path);
    ASSERT_GE(bytes.size(), 8u) << path;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << path << " does not decode";
    EXPECT_EQ(image.cols, 1280);
    EXPECT_EQ(image.rows, 720);
    if (path.find("-exit.png") != std::string::npos) exit_snapshot = true;
  }
  EXPECT_TRUE(exit_snapshot);

  // ~4 s at 2 Hz: a few JPEG frames arrived (best effort, so not all 8 need to).
  EXPECT_GE(jpeg_frames.load(), 3);
  // The video holds 1280x720 frames at 5 Hz (~20 over the run, plus the exit frame).
  cv::VideoCapture capture(video);
  ASSERT_TRUE(capture.isOpened()) << video;
  cv::Mat frame;
  ASSERT_TRUE(capture.read(frame));
  EXPECT_EQ(frame.cols, 1280);
  EXPECT_EQ(frame.rows, 720);
  EXPECT_GE(capture.get(cv::CAP_PROP_FRAME_COUNT), 15.0);
}

TEST_F(OperatorStack, MalformedMissionExitsTwoAndNamesTheLine) {
  const std::string path = out_dir_ + ".mission";
  std::ofstream(path) << "1.0 hold\n# comment\n2.0 vx=0.3\n3.0 vq=1\n";
  auto op = Process::Start(OperatorArgs({"--mission", path}));
  ASSERT_TRUE(op);
  const auto code = op->Wait(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2);
  const auto log = ReadFile(op->log_path());
  EXPECT_NE(log.find("line 4: unknown key 'vq'"), std::string::npos) << log;
  EXPECT_TRUE(PngFiles(out_dir_).empty()) << "nothing runs on a bad mission";
}

TEST_F(OperatorStack, MissionWithoutAVehicleGivesUpWithExitOne) {
  auto op = Process::Start(OperatorArgs(
      {"--mission", ROVER_SOURCE_DIR "/missions/short_flat.mission", "--wait-for-vehicle", "1"}));
  ASSERT_TRUE(op);
  const auto code = op->Wait(20s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1) << op->LogTail();
  EXPECT_NE(ReadFile(op->log_path()).find("no state from vehicle 'rover1' within 1 s"), std::string::npos)
      << op->LogTail();
}

TEST_F(OperatorStack, MissionEstopLatchesAndClearThenAFreshEnableDrivesAgain) {
  StartVehicle();
  const std::string path = out_dir_ + "-estop.mission";
  std::ofstream(path) << "0.5 hold\n1.0 vx=0.3\n0.5 estop\n0.5 clear_estop\n0.5 hold\n"
                         "1.0 vx=0.2\n0.3 hold\n";
  auto op = Process::Start(OperatorArgs({"--mission", path, "--snapshot-period", "0"}));
  ASSERT_TRUE(op);
  const auto code = op->Wait(40s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << op->LogTail();
  // The state stream shows DRIVING -> ESTOP -> (cleared) -> DRIVING again, and
  // the heartbeats (same seq) never re-latched or re-cleared it.
  int phase = 0;  // 0 before the first drive, 1 driving, 2 e-stop, 3 cleared, 4 driving again
  for (const auto& s : monitor_->Snapshot()) {
    if (phase == 0 && s.mode() == msg::MODE_DRIVING) phase = 1;
    if (phase == 1 && s.mode() == msg::MODE_ESTOP && s.estop_latched()) phase = 2;
    if (phase == 2 && !s.estop_latched()) phase = 3;
    if (phase == 3 && s.mode() == msg::MODE_DRIVING) phase = 4;
    if (phase == 4) {
      EXPECT_FALSE(s.estop_latched());
    }
  }
  EXPECT_EQ(phase, 4) << op->LogTail() << vehicle_->LogTail();
  // Latched once in the published state: the heartbeats did not re-latch it.
  std::size_t engaged = 0;
  bool latched = false;
  for (const auto& s : monitor_->Snapshot()) {
    if (s.estop_latched() && !latched) ++engaged;
    latched = s.estop_latched();
  }
  EXPECT_EQ(engaged, 1u) << vehicle_->LogTail();
}

TEST_F(OperatorStack, SigtermWhileDrivingSendsTheStopFirstThenExitsZero) {
  StartVehicle();
  const std::string path = out_dir_ + "-long.mission";
  std::ofstream(path) << "0.3 hold\n60 vx=0.3\n";
  auto op = Process::Start(OperatorArgs({"--mission", path, "--snapshot-period", "0"}));
  ASSERT_TRUE(op);
  ASSERT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && s.mode() == msg::MODE_DRIVING;
      },
      20s))
      << op->LogTail();
  const std::size_t before = monitor_->Count();
  op->Signal(SIGTERM);
  const auto code = op->Wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << op->LogTail();
  // The vehicle stops on the operator's disabled command (MODE_STOPPED), not
  // on its watchdog (MODE_STOPPED_NO_COMMAND) a cmd_timeout later.
  ASSERT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && s.mode() != msg::MODE_DRIVING;
      },
      5s));
  const auto states = monitor_->Snapshot();
  for (std::size_t i = before; i < states.size(); ++i) {
    if (states[i].mode() == msg::MODE_DRIVING) continue;
    EXPECT_EQ(states[i].mode(), msg::MODE_STOPPED) << states[i].mode_detail();
    break;
  }
  const auto pngs = PngFiles(out_dir_);
  ASSERT_EQ(pngs.size(), 1u) << "the exit snapshot";
  EXPECT_NE(pngs[0].find("-exit.png"), std::string::npos);
}

TEST_F(OperatorStack, LinkLostAndRestoredAreLoggedAndSigtermExitsCleanly) {
  StartVehicle();
  auto op = Process::Start(OperatorArgs({"--idle", "--snapshot-period", "0"}));
  ASSERT_TRUE(op);
  ASSERT_TRUE(WaitUntil([&] { return ReadFile(op->log_path()).find("mode ") != std::string::npos; }, 20s))
      << op->LogTail();
  vehicle_->Signal(SIGSTOP);  // freeze the vehicle: no state for > 0.5 s
  ASSERT_TRUE(WaitUntil(
      [&] { return ReadFile(op->log_path()).find("link to rover1 lost") != std::string::npos; }, 10s))
      << op->LogTail();
  vehicle_->Signal(SIGCONT);
  ASSERT_TRUE(WaitUntil(
      [&] { return ReadFile(op->log_path()).find("link to rover1 restored") != std::string::npos; }, 10s))
      << op->LogTail();
  op->Signal(SIGUSR1);
  ASSERT_TRUE(WaitUntil([&] { return PngFiles(out_dir_).size() == 1; }, 10s)) << op->LogTail();
  op->Signal(SIGTERM);
  const auto code = op->Wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << op->LogTail();
  const auto pngs = PngFiles(out_dir_);
  ASSERT_EQ(pngs.size(), 2u) << "one on SIGUSR1, one at exit";
  EXPECT_TRUE(std::any_of(pngs.begin(), pngs.end(),
                          [](const std::string& p) { return p.find("-sigusr1.png") != std::string::npos; }));
  EXPECT_TRUE(std::any_of(pngs.begin(), pngs.end(),
                          [](const std::string& p) { return p.find("-exit.png") != std::string::npos; }));
}

TEST_F(OperatorStack, OneShotEstopLatchesAndClearReleasesAndNoVehicleFails) {
  StartVehicle();
  auto engage = Process::Start(OperatorArgs({"--estop", "--reason", "test"}));
  ASSERT_TRUE(engage);
  auto code = engage->Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << engage->LogTail();
  EXPECT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && s.estop_latched() && s.mode() == msg::MODE_ESTOP;
      },
      5s));
  auto clear = Process::Start(OperatorArgs({"--clear-estop"}));
  ASSERT_TRUE(clear);
  code = clear->Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << clear->LogTail();
  EXPECT_TRUE(WaitUntil(
      [&] {
        msg::VehicleState s;
        return monitor_->HasLatest(&s) && !s.estop_latched();
      },
      5s))
      << vehicle_->LogTail();

  // No vehicle (a fresh domain): nobody acknowledges -> exit 1.
  auto lonely = Process::Start(
      {ROVER_OPERATOR_BIN, "--domain", std::to_string(FreshDomainId()), "--estop", "--estop-timeout", "1"});
  ASSERT_TRUE(lonely);
  code = lonely->Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1) << lonely->LogTail();
}

TEST_F(OperatorStack, ListShowsEveryVehicleAndTheDecimatedStreamCarriesATenthOfTheStates) {
  StartVehicle();
  auto rover2 = Process::Start(
      VehicleArgv(VehicleBin(), domain_,
                  {"--vehicle-id", "rover2", "--course", "step40", "--decimated-state-rate", "10"}));
  ASSERT_TRUE(rover2);
  auto list = Process::Start(OperatorArgs({"--list", "--list-duration", "3"}));
  ASSERT_TRUE(list);
  const auto code = list->Wait(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << list->LogTail();
  const std::string out = ReadFile(list->log_path());
  EXPECT_NE(out.find("ID      MODE"), std::string::npos) << out;
  EXPECT_TRUE(std::regex_search(
      out, std::regex("rover1  STARTING  0\\.[0-9]{2} s    (49|50)\\.[0-9] Hz  sim    flat")))
      << out;
  EXPECT_NE(out.find("step40"), std::string::npos) << out;

  // Monitoring rover2 on the decimated stream: every 5th state (seq step 5), 10 Hz.
  auto op = Process::Start(OperatorArgs({"--idle", "--vehicle-id", "rover2", "--state-stream", "decimated",
                                         "--snapshot-period", "0", "--link-log-period", "1"}));
  ASSERT_TRUE(op);
  ASSERT_TRUE(WaitForLogMatch(
      *op, "link to rover2: no round trip yet .* state loss 0\\.0 % at (9|10)\\.[0-9] Hz", 20s))
      << op->LogTail();
  op->Signal(SIGTERM);
  ASSERT_TRUE(op->Wait(10s).has_value());
}

}  // namespace
}  // namespace rover::testing
