// rover-operator: how a person drives the rover and sees what it can push.
// One command source (--mission FILE, --keyboard, --joystick DEV or --idle)
// published on rt/rover/cmd at a steady rate; the vehicle's state, description
// and diagnostics rendered as the traction dashboard (PNG snapshots, optional
// video and JPEG frames on DDS); link health with LINK LOST / restored logs.
// One-shot --estop / --clear-estop send the e-stop message and exit.
//
// Exit codes: 0 ok (mission finished, signal, one-shot acknowledged), 1 runtime
// error (DDS, device, no vehicle, e-stop not acknowledged), 2 usage or
// configuration error (flags, config file, malformed mission file).
#include <CLI/CLI.hpp>

#include <opencv2/videoio.hpp>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "foxglove_msgsPubSubTypes.h"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dashboard/renderer.hpp"
#include "rover/dashboard/snapshot.hpp"
#include "rover/dds/cli.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/input/joystick.hpp"
#include "rover/input/keyboard_teleop.hpp"
#include "rover/input/mission.hpp"
#include "rover/input/raw_terminal.hpp"
#include "rover/operator/commands.hpp"
#include "rover/operator/config.hpp"
#include "rover/operator/convert.hpp"
#include "rover/operator/link_health.hpp"
#include "rover/operator/render_schedule.hpp"
#include "rover_msgsPubSubTypes.h"

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_snapshot_request{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }
extern "C" void OnUsr1(int) { g_snapshot_request.store(true); }

namespace msg = rover::msg;
namespace db = rover::dashboard;
namespace topics = rover::topics;
using rover::NsToS;
using rover::SToNs;
using rover::dds::Reader;
using rover::dds::SampleMeta;
using rover::dds::Writer;

enum class Source { kMission, kKeyboard, kJoystick, kIdle, kEstopOnce, kClearEstopOnce };

const char* SourceName(Source s) {
  switch (s) {
    case Source::kMission: return "mission";
    case Source::kKeyboard: return "keyboard";
    case Source::kJoystick: return "joystick";
    case Source::kIdle: return "idle";
    case Source::kEstopOnce: return "estop";
    case Source::kClearEstopOnce: return "clear-estop";
  }
  return "?";
}

struct Options {
  std::string config_file;
  std::string mission_file;
  std::string joystick_path;
  bool keyboard = false;
  bool idle = false;
  bool estop = false;
  bool clear_estop = false;
  std::string reason;
  rover::dds::DdsCliOptions dds;
};

// What the DDS callbacks (listener threads), the command loop and the render
// thread share. One mutex: every critical section is a few copies.
struct Shared {
  explicit Shared(const rover::op::OperatorConfig& c)
      : history(static_cast<std::size_t>(std::max(1.0, c.dashboard.history_s * 50.0))),
        link(c.link.lost_timeout_s, c.link.rate_window_s),
        command_rate(c.link.rate_window_s) {}
  std::mutex mutex;
  db::VehicleView state;
  db::DescriptionView description;
  db::DiagnosticsView diagnostics;
  db::History history;
  rover::op::LinkMonitor link;
  rover::op::RateMeter command_rate;
  uint64_t commands_sent = 0;
  std::string input_detail;
  bool have_mode = false;
  msg::VehicleMode last_mode = msg::MODE_STARTING;
  std::string last_detail;
  bool last_estop = false;
};

bool WriteFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes,
                         std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      *error = "cannot write " + tmp;
      return false;
    }
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      *error = "write failed: " + tmp;
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    *error = "cannot rename " + tmp + ": " + ec.message();
    return false;
  }
  return true;
}

// Renders on demand (periodic snapshot, video frame, published frame, SIGUSR1)
// on its own thread, so the command loop never waits for a 3-5 ms render or a
// PNG encode.
class DashboardOutput {
 public:
  DashboardOutput(const rover::op::OperatorConfig& config, Shared& shared, Source source,
                  rover::dds::Participant& participant)
      : config_(config),
        shared_(shared),
        source_(source),
        participant_(participant),
        namer_(config.dashboard.output_dir, "dashboard"),
        schedule_(rover::SystemClock::Instance().MonotonicNs(), config.dashboard.snapshot_period_s,
                  config.dashboard.video_file.empty() ? 0.0 : config.dashboard.video_fps,
                  config.dashboard.publish_frames_hz) {}

  bool Open(std::string* error) {
    std::error_code ec;
    std::filesystem::create_directories(config_.dashboard.output_dir, ec);
    if (ec) {
      *error = "cannot create output dir '" + config_.dashboard.output_dir + "': " + ec.message();
      return false;
    }
    if (!config_.dashboard.video_file.empty()) {
      video_.open(config_.dashboard.video_file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                  config_.dashboard.video_fps, cv::Size(1280, 720));
      if (!video_.isOpened()) {
        *error = "cannot open video file '" + config_.dashboard.video_file +
                 "' (OpenCV VideoWriter, MJPG; use an .avi name)";
        return false;
      }
    }
    if (config_.dashboard.publish_frames_hz > 0.0) {
      frame_writer_ = Writer<foxglove::CompressedImagePubSubType>::Create(
          participant_, topics::kDashboardImage, error);
      if (!frame_writer_) return false;
    }
    return true;
  }

  void Start() {
    thread_ = std::thread([this] { Loop(); });
  }

  /// Stops the thread, then renders the exit snapshot (and the last video frame).
  void Finish() {
    {
      std::lock_guard<std::mutex> lock(wake_mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    RenderAndEmit(true, !config_.dashboard.video_file.empty(), false, "exit");
    if (video_.isOpened()) video_.release();
    ROVER_LOG_INFO("dashboard: {} snapshot(s) in {}, {} video frame(s), {} published frame(s)",
                   snapshots_, config_.dashboard.output_dir, video_frames_, published_frames_);
  }

 private:
  void Loop() {
    const auto& clock = rover::SystemClock::Instance();
    std::unique_lock<std::mutex> lock(wake_mutex_);
    while (!stop_) {
      const int64_t now = clock.MonotonicNs();
      // Wake at the next deadline, and at least every 50 ms to see SIGUSR1.
      const int64_t wait_ns = std::clamp<int64_t>(schedule_.NextDueNs() - now, 0, 50'000'000);
      wake_.wait_for(lock, std::chrono::nanoseconds(wait_ns), [this] { return stop_; });
      if (stop_) break;
      const auto due = schedule_.Poll(clock.MonotonicNs());
      const bool usr1 = g_snapshot_request.exchange(false);
      if (!due.any() && !usr1) continue;
      lock.unlock();
      RenderAndEmit(due.snapshot || usr1, due.video, due.frame, usr1 ? "sigusr1" : "");
      lock.lock();
    }
  }

  void RenderAndEmit(bool snapshot, bool video, bool frame, const std::string& tag) {
    const auto& clock = rover::SystemClock::Instance();
    const int64_t now_mono = clock.MonotonicNs();
    const int64_t now_wall = clock.WallNs();
    {
      std::lock_guard<std::mutex> lock(shared_.mutex);
      input_.state = shared_.state;
      input_.description = shared_.description;
      input_.diagnostics = shared_.diagnostics;
      history_ = shared_.history;
      input_.link = rover::op::ToLinkHealth(shared_.link.Snapshot(now_mono),
                                            shared_.command_rate.RateHz(now_mono),
                                            shared_.commands_sent, SourceName(source_),
                                            shared_.input_detail);
    }
    input_.history = &history_;
    input_.wall_ns = now_wall;
    const cv::Mat& image = renderer_.Render(input_);
    std::string error;
    if (snapshot) {
      const auto png = db::EncodePng(image, config_.dashboard.png_compression);
      const std::string path = namer_.Next(now_wall, "png", tag);
      if (png.empty() || !WriteFileAtomically(path, png, &error)) {
        ROVER_LOG_ERROR("snapshot: {}", png.empty() ? "PNG encode failed" : error);
      } else {
        ++snapshots_;
        if (!tag.empty()) ROVER_LOG_INFO("snapshot ({}): {}", tag, path);
      }
    }
    if (video && video_.isOpened()) {
      video_.write(image);
      ++video_frames_;
    }
    if (frame && frame_writer_) {
      const auto jpeg = db::EncodeJpeg(image, config_.dashboard.jpeg_quality);
      if (!jpeg.empty()) {
        rover::op::ToIdl(jpeg, "jpeg", now_wall, "dashboard/" + config_.vehicle_id, &image_msg_);
        frame_writer_->Write(image_msg_);
        ++published_frames_;
      }
    }
  }

  const rover::op::OperatorConfig& config_;
  Shared& shared_;
  Source source_;
  rover::dds::Participant& participant_;
  db::SnapshotNamer namer_;
  rover::op::RenderSchedule schedule_;
  db::DashboardRenderer renderer_;
  db::DashboardInput input_;
  db::History history_{1};
  cv::VideoWriter video_;
  std::unique_ptr<Writer<foxglove::CompressedImagePubSubType>> frame_writer_;
  foxglove::CompressedImage image_msg_;
  std::thread thread_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  uint64_t snapshots_ = 0, video_frames_ = 0, published_frames_ = 0;
};

// The vehicle-side subscriptions: state (link health, history, mode logs),
// description, diagnostics, all filtered by vehicle_id.
struct Subscriptions {
  std::unique_ptr<Reader<msg::VehicleStatePubSubType>> state;
  std::unique_ptr<Reader<msg::VehicleDescriptionPubSubType>> description;
  std::unique_ptr<Reader<msg::DiagnosticsPubSubType>> diagnostics;
};

bool Subscribe(rover::dds::Participant& participant, const rover::op::OperatorConfig& config,
               Shared& shared, Subscriptions* subs, std::string* error) {
  const auto& clock = rover::SystemClock::Instance();
  const std::string id = config.vehicle_id;
  subs->state = Reader<msg::VehicleStatePubSubType>::Create(
      participant, topics::kState,
      [&shared, &clock, id](const msg::VehicleState& s, const SampleMeta&) {
        if (s.vehicle_id() != id) return;
        const int64_t mono = clock.MonotonicNs();
        const int64_t wall = clock.WallNs();
        rover::op::LinkEvent event;
        std::string mode_log;
        bool estop_changed = false;
        {
          std::lock_guard<std::mutex> lock(shared.mutex);
          event = shared.link.OnState(mono, wall, s.stamp_ns(), s.command_age_s());
          shared.state = rover::op::FromIdl(s);
          shared.history.Push(db::HistorySample{NsToS(mono), s.sigma(), s.sigma_c()});
          if (!shared.have_mode || s.mode() != shared.last_mode) {
            mode_log = (shared.have_mode ? rover::op::ModeText(shared.last_mode) + " -> " : "") +
                       rover::op::ModeText(s.mode());
            if (!s.mode_detail().empty()) mode_log += " (" + s.mode_detail() + ")";
            shared.have_mode = true;
            shared.last_mode = s.mode();
          }
          estop_changed = s.estop_latched() != shared.last_estop;
          shared.last_estop = s.estop_latched();
        }
        if (event == rover::op::LinkEvent::kRestored) ROVER_LOG_INFO("link to {} restored", id);
        if (!mode_log.empty()) ROVER_LOG_INFO("vehicle {}: mode {}", id, mode_log);
        if (estop_changed) {
          ROVER_LOG_WARN("vehicle {}: e-stop {}", id, s.estop_latched() ? "LATCHED" : "released");
        }
      },
      error);
  subs->description = Reader<msg::VehicleDescriptionPubSubType>::Create(
      participant, topics::kDescription,
      [&shared, id](const msg::VehicleDescription& d, const SampleMeta&) {
        if (d.vehicle_id() != id) return;
        {
          std::lock_guard<std::mutex> lock(shared.mutex);
          shared.description = rover::op::FromIdl(d);
        }
        ROVER_LOG_INFO("vehicle {}: description '{}' (terrain '{}', {} Hz state)", id,
                       d.model_name(), d.terrain_name(), d.state_rate_hz());
      },
      error);
  subs->diagnostics = Reader<msg::DiagnosticsPubSubType>::Create(
      participant, topics::kDiagnostics,
      [&shared, id](const msg::Diagnostics& d, const SampleMeta&) {
        if (d.vehicle_id() != id) return;
        std::lock_guard<std::mutex> lock(shared.mutex);
        shared.diagnostics = rover::op::FromIdl(d);
      },
      error);
  return subs->state && subs->description && subs->diagnostics;
}

// --estop / --clear-estop: one new sample, then wait until a reader (the
// vehicle) matched and acknowledged it.
int RunEstopOnce(const rover::op::OperatorConfig& config, const Options& options, bool engage) {
  const auto& clock = rover::SystemClock::Instance();
  std::string error;
  auto participant = rover::dds::Participant::Create(
      rover::dds::ToParticipantOptions(options.dds, "rover-operator/" + config.operator_id), &error);
  if (!participant) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }
  auto writer = Writer<msg::EmergencyStopPubSubType>::Create(*participant, topics::kEstop, &error);
  if (!writer) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }
  const auto timeout = std::chrono::milliseconds(SToNs(config.estop.ack_timeout_s) / 1'000'000);
  if (!writer->WaitForReaders(1, timeout)) {
    ROVER_LOG_ERROR("no reader of {} within {} s: is vehicle '{}' running on this domain?",
                    topics::kEstop.name, config.estop.ack_timeout_s, config.vehicle_id);
    return 1;
  }
  rover::op::EstopSequencer sequencer(clock.WallNs(), config.estop.heartbeat_period_s);
  const std::string reason = options.reason.empty()
                                 ? (engage ? "operator --estop" : "operator --clear-estop")
                                 : options.reason;
  const auto e = engage ? sequencer.Engage(clock.WallNs(), clock.MonotonicNs(), reason)
                        : sequencer.Clear(clock.WallNs(), clock.MonotonicNs(), reason);
  msg::EmergencyStop sample;
  rover::op::ToIdl(e, config.vehicle_id, config.operator_id, &sample);
  if (!writer->Write(sample)) {
    ROVER_LOG_ERROR("DDS refused the e-stop sample");
    return 1;
  }
  const auto ack_s = static_cast<int32_t>(std::ceil(config.estop.ack_timeout_s));
  if (writer->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(ack_s, 0)) !=
      ReturnCode_t::RETCODE_OK) {
    ROVER_LOG_ERROR("e-stop {} for '{}' sent but not acknowledged within {} s",
                    engage ? "engage" : "clear", config.vehicle_id, ack_s);
    return 1;
  }
  ROVER_LOG_INFO("e-stop {} for '{}' acknowledged (seq {})", engage ? "ENGAGE" : "clear",
                 config.vehicle_id, e.seq);
  return 0;
}

int Run(const rover::op::OperatorConfig& config, const Options& options, Source source,
        std::optional<rover::input::Mission> mission) {
  const auto& clock = rover::SystemClock::Instance();
  std::string error;
  auto participant = rover::dds::Participant::Create(
      rover::dds::ToParticipantOptions(options.dds, "rover-operator/" + config.operator_id), &error);
  if (!participant) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }
  Shared shared(config);
  Subscriptions subs;
  if (!Subscribe(*participant, config, shared, &subs, &error)) {
    ROVER_LOG_ERROR("DDS: {}", error);
    return 1;
  }
  const bool commanding = source != Source::kIdle;
  std::unique_ptr<Writer<msg::BodyTwistCommandPubSubType>> cmd_writer;
  std::unique_ptr<Writer<msg::EmergencyStopPubSubType>> estop_writer;
  if (commanding) {
    cmd_writer = Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, topics::kRoverCmd,
                                                                 &error);
    estop_writer =
        Writer<msg::EmergencyStopPubSubType>::Create(*participant, topics::kEstop, &error);
    if (!cmd_writer || !estop_writer) {
      ROVER_LOG_ERROR("DDS: {}", error);
      return 1;
    }
  }

  // Sources.
  std::optional<rover::input::MissionPlayer> player;
  if (mission) player.emplace(std::move(*mission));
  std::unique_ptr<rover::input::RawTerminal> terminal;
  rover::input::KeyboardTeleop keyboard(config.keyboard);
  std::unique_ptr<rover::input::JoystickDevice> joystick_device;
  rover::input::JoystickTeleop joystick(config.joystick);
  if (source == Source::kKeyboard) {
    terminal = std::make_unique<rover::input::RawTerminal>(0);
    if (!terminal->ok()) {
      ROVER_LOG_ERROR("--keyboard needs a terminal on stdin: {}", terminal->error());
      return 2;
    }
    std::fprintf(stderr, "%s\r\n%s\r\n", rover::input::KeyboardTeleop::HelpText(),
                 keyboard.StatusLine().c_str());
  } else if (source == Source::kJoystick) {
    joystick_device = std::make_unique<rover::input::JoystickDevice>(options.joystick_path.c_str());
    if (!joystick_device->ok()) {
      ROVER_LOG_ERROR("joystick: {}", joystick_device->error());
      return 1;
    }
    ROVER_LOG_INFO("joystick {}: hold button {} (deadman) to drive", options.joystick_path,
                   config.joystick.deadman_button);
  }

  DashboardOutput dashboard(config, shared, source, *participant);
  if (!dashboard.Open(&error)) {
    ROVER_LOG_ERROR("dashboard: {}", error);
    return 1;
  }
  dashboard.Start();

  const int64_t start_mono = clock.MonotonicNs();
  const int64_t start_wall = clock.WallNs();
  rover::op::CommandSequencer commands(start_wall);
  rover::op::EstopSequencer estops(start_wall, config.estop.heartbeat_period_s);
  rover::op::PeriodicDeadline deadline(start_mono, SToNs(1.0 / config.command_rate_hz));
  msg::BodyTwistCommand cmd_msg;
  msg::EmergencyStop estop_msg;
  ROVER_LOG_INFO("operator '{}' -> vehicle '{}': domain {}, source {}, {} Hz, output {}",
                 config.operator_id, config.vehicle_id, participant->domain_id(),
                 SourceName(source), config.command_rate_hz, config.dashboard.output_dir);

  auto send_estop = [&](rover::input::EstopAction action, const std::string& why) {
    if (action == rover::input::EstopAction::kNone || !estop_writer) return;
    const auto e = action == rover::input::EstopAction::kEngage
                       ? estops.Engage(clock.WallNs(), clock.MonotonicNs(), why)
                       : estops.Clear(clock.WallNs(), clock.MonotonicNs(), why);
    rover::op::ToIdl(e, config.vehicle_id, config.operator_id, &estop_msg);
    estop_writer->Write(estop_msg);
    ROVER_LOG_WARN("e-stop {} sent to '{}' (seq {}): {}", e.engaged ? "ENGAGE" : "CLEAR",
                   config.vehicle_id, e.seq, why);
  };

  int exit_code = 0;
  bool mission_started = false;
  int64_t mission_start_mono = 0;
  std::optional<std::size_t> last_segment;
  bool mission_done_logged = false;
  bool joystick_failed_logged = false;
  int64_t joystick_retry_ns = 0;
  std::string detail;

  while (!g_stop.load()) {
    rover::SleepUntilMonotonicNs(deadline.deadline_ns());
    if (g_stop.load()) break;
    const int64_t now = clock.MonotonicNs();
    const double t_s = NsToS(now - start_mono);

    bool lost = false, ever = false;
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      const auto event = shared.link.Update(now);
      lost = event == rover::op::LinkEvent::kLost;
      ever = shared.link.ever_received();
    }
    if (lost) {
      ROVER_LOG_WARN("link to {} lost (no state for more than {} s)", config.vehicle_id,
                     config.link.lost_timeout_s);
    }

    rover::input::Command command;  // disabled zero unless a source says otherwise
    bool quit = false;
    switch (source) {
      case Source::kMission: {
        if (!mission_started) {
          if (ever || config.mission.wait_for_vehicle_s <= 0.0) {
            mission_started = true;
            mission_start_mono = now;
            ROVER_LOG_INFO("mission start: {} segment(s), {:.1f} s",
                           player->mission().segments.size(), player->TotalDurationS());
          } else if (t_s > config.mission.wait_for_vehicle_s) {
            ROVER_LOG_ERROR("no state from vehicle '{}' within {} s; mission not started",
                            config.vehicle_id, config.mission.wait_for_vehicle_s);
            exit_code = 1;
            quit = true;
          }
          detail = "waiting for the vehicle";
          break;
        }
        const auto out = player->Update(NsToS(now - mission_start_mono));
        for (const auto action : out.estop_actions) send_estop(action, "mission segment");
        if (out.segment_index != last_segment) {
          last_segment = out.segment_index;
          if (out.segment_index) {
            db::Vec3 p;
            {
              std::lock_guard<std::mutex> lock(shared.mutex);
              p = shared.state.position_w_m;
            }
            ROVER_LOG_INFO("mission {} (vehicle at x={:.2f} z={:.2f} m)",
                           rover::op::DescribeSegment(player->mission(), *out.segment_index), p.x,
                           p.z);
          }
        }
        command = out.command;
        if (out.finished) {
          if (!mission_done_logged) {
            db::Vec3 p;
            {
              std::lock_guard<std::mutex> lock(shared.mutex);
              p = shared.state.position_w_m;
            }
            ROVER_LOG_INFO("mission finished after {:.1f} s (vehicle at x={:.2f} z={:.2f} m): stop sent{}",
                           NsToS(now - mission_start_mono), p.x, p.z,
                           config.mission.hold ? "; holding (stop until a signal)" : "");
            mission_done_logged = true;
          }
          if (!config.mission.hold) quit = true;
          detail = "finished";
        } else {
          detail = out.segment_index ? fmt::format("segment {}/{}", *out.segment_index + 1,
                                                   player->mission().segments.size())
                                     : "";
        }
        break;
      }
      case Source::kKeyboard: {
        while (const auto key = terminal->ReadKey()) {
          const auto effect = keyboard.OnKey(*key, t_s);
          if (effect == rover::input::KeyEffect::kSpeedChange) {
            std::fprintf(stderr, "%s\r\n", keyboard.StatusLine().c_str());
          }
        }
        send_estop(keyboard.TakeEstopAction(), "keyboard");
        command = keyboard.CommandAt(t_s);
        quit = keyboard.quit_requested();
        detail = keyboard.StatusLine();
        break;
      }
      case Source::kJoystick: {
        if (joystick.stream_failed()) {
          if (!joystick_failed_logged) {
            ROVER_LOG_ERROR("joystick {}: device failed; stopped, retrying every second",
                            options.joystick_path);
            joystick_failed_logged = true;
          }
          if (now >= joystick_retry_ns) {
            joystick_retry_ns = now + 1'000'000'000;
            auto reopened = std::make_unique<rover::input::JoystickDevice>(options.joystick_path.c_str());
            if (reopened->ok()) {
              joystick_device = std::move(reopened);
              joystick.Reset();
              joystick_failed_logged = false;
              ROVER_LOG_INFO("joystick {} reopened; press the deadman to drive", options.joystick_path);
            }
          }
        } else {
          joystick.Poll(*joystick_device);
        }
        send_estop(joystick.TakeEstopAction(), "joystick");
        command = joystick.CurrentCommand();
        detail = joystick.deadman_held() ? "deadman held" : "deadman released";
        break;
      }
      default:
        detail = "monitor only";
        break;
    }
    if (quit) break;

    if (commanding) {
      if (const auto hb = estops.Heartbeat(now)) {
        rover::op::ToIdl(*hb, config.vehicle_id, config.operator_id, &estop_msg);
        estop_writer->Write(estop_msg);
      }
      rover::op::ToIdl(commands.Next(command, clock.WallNs()), config.vehicle_id,
                       config.operator_id, &cmd_msg);
      cmd_writer->Write(cmd_msg);
    }
    {
      std::lock_guard<std::mutex> lock(shared.mutex);
      if (commanding) shared.command_rate.Add(now);
      shared.commands_sent = commands.sent();
      shared.input_detail = detail;
    }
    deadline.Advance(clock.MonotonicNs());
  }

  // Shutdown: the zero command first (the vehicle stops now, not at its
  // watchdog), then the exit snapshot.
  if (commanding) {
    rover::op::ToIdl(commands.Next(rover::input::Command{}, clock.WallNs()), config.vehicle_id,
                     config.operator_id, &cmd_msg);
    cmd_writer->Write(cmd_msg);
    cmd_writer->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 500'000'000));
    ROVER_LOG_INFO("stop sent to '{}' (seq {}); {} command(s) sent, {} missed deadline(s)",
                   config.vehicle_id, cmd_msg.seq(), commands.sent(), deadline.missed());
  }
  terminal.reset();  // restore the terminal before the last log lines
  dashboard.Finish();
  return exit_code;
}

bool ReadWholeFile(const std::string& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  rover::op::OperatorConfig config;
  Options options;

  // Pass 1: the config file, so that flags (pass 2) override what it says.
  options.config_file = rover::dds::PreParseConfigPath(argc, argv);
  if (!options.config_file.empty()) {
    if (const rover::Status status = rover::op::LoadOperatorConfigFile(options.config_file, &config);
        !status.ok()) {
      std::fprintf(stderr, "rover-operator: %s\n", status.message().c_str());
      return 2;
    }
  }

  CLI::App app{
      "rover-operator: drive the rover and see what it can push. Exactly one command\n"
      "source: --mission FILE, --keyboard, --joystick DEV or --idle (monitor only); or a\n"
      "one-shot --estop / --clear-estop. Publishes rt/rover/cmd at a steady rate, renders\n"
      "the traction dashboard to PNG snapshots (periodic, SIGUSR1, exit), optional video\n"
      "and JPEG frames on rt/rover/dashboard/compressed. Exit: 0 ok, 1 runtime error,\n"
      "2 usage/config error.",
      "rover-operator"};
  app.add_option("--config", options.config_file, "TOML config file (see config/operator.toml)");
  auto* mission_opt = app.add_option("--mission", options.mission_file,
                                     "play a mission script (operator/input/MISSION.md), then stop "
                                     "and exit 0");
  auto* keyboard_opt = app.add_flag("--keyboard", options.keyboard,
                                    "keyboard teleop in this terminal (works in tmux/ssh)");
  auto* joystick_opt = app.add_option("--joystick", options.joystick_path,
                                      "Linux joystick device, e.g. /dev/input/js0 (deadman button)");
  auto* idle_opt = app.add_flag("--idle", options.idle, "send no commands: dashboard/monitor only");
  auto* estop_opt = app.add_flag("--estop", options.estop,
                                 "send one e-stop ENGAGE and exit (0 = acknowledged)");
  auto* clear_opt = app.add_flag("--clear-estop", options.clear_estop,
                                 "send one e-stop clear and exit (0 = acknowledged)");
  app.add_option("--reason", options.reason, "reason text of --estop/--clear-estop");
  app.add_option("--estop-timeout", config.estop.ack_timeout_s,
                 "--estop/--clear-estop: wait this long for a reader and its ack [s]")
      ->check(CLI::Range(0.1, 120.0));
  app.add_flag("--hold", config.mission.hold, "after the mission keep sending stop until a signal");
  app.add_option("--vehicle-id", config.vehicle_id, "vehicle to command and monitor");
  app.add_option("--operator-id", config.operator_id, "operator_id of every command");
  app.add_option("--rate", config.command_rate_hz, "rt/rover/cmd rate [Hz]")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--link-timeout", config.link.lost_timeout_s,
                 "LINK LOST after no state for this long [s]")
      ->check(CLI::Range(0.01, 60.0));
  app.add_option("--wait-for-vehicle", config.mission.wait_for_vehicle_s,
                 "mission: wait this long for the first state before giving up [s] (0 = start at once)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--output-dir", config.dashboard.output_dir, "snapshot folder");
  app.add_option("--snapshot-period", config.dashboard.snapshot_period_s,
                 "PNG snapshot period [s] (0 = off; SIGUSR1 and exit still snap)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--video", config.dashboard.video_file, "also write a video (MJPG .avi)");
  app.add_option("--video-fps", config.dashboard.video_fps, "video frame rate [Hz]")
      ->check(CLI::Range(0.1, 60.0));
  app.add_option("--publish-frames", config.dashboard.publish_frames_hz,
                 "JPEG frames on rt/rover/dashboard/compressed at this rate [Hz] (0 = off)")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--log-level", config.log_level, "trace, debug, info, warn, error, off");
  rover::dds::AddDdsOptions(app, &options.dds);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;

  const int sources = static_cast<int>(mission_opt->count() > 0) +
                      static_cast<int>(keyboard_opt->count() > 0) +
                      static_cast<int>(joystick_opt->count() > 0) +
                      static_cast<int>(idle_opt->count() > 0) +
                      static_cast<int>(estop_opt->count() > 0) +
                      static_cast<int>(clear_opt->count() > 0);
  if (sources != 1) {
    std::fprintf(stderr,
                 "rover-operator: choose exactly one of --mission FILE, --keyboard, --joystick DEV, "
                 "--idle, --estop, --clear-estop (got %d)\nRun with --help for more information.\n",
                 sources);
    return 2;
  }
  Source source = Source::kIdle;
  if (mission_opt->count() > 0) source = Source::kMission;
  if (keyboard_opt->count() > 0) source = Source::kKeyboard;
  if (joystick_opt->count() > 0) source = Source::kJoystick;
  if (estop_opt->count() > 0) source = Source::kEstopOnce;
  if (clear_opt->count() > 0) source = Source::kClearEstopOnce;

  rover::log::Level level{};
  if (!rover::log::ParseLevel(config.log_level, &level)) {
    std::fprintf(stderr, "rover-operator: unknown log level '%s'\n", config.log_level.c_str());
    return 2;
  }
  std::string error;
  if (const rover::Status status = rover::op::ValidateOperatorConfig(config); !status.ok()) {
    std::fprintf(stderr, "rover-operator: %s\n", status.message().c_str());
    return 2;
  }
  std::optional<rover::input::Mission> mission;
  if (source == Source::kMission) {
    std::string text;
    if (!ReadWholeFile(options.mission_file, &text)) {
      std::fprintf(stderr, "rover-operator: cannot read mission file '%s'\n",
                   options.mission_file.c_str());
      return 2;
    }
    auto parsed = rover::input::ParseMission(text);
    if (!parsed.ok()) {
      std::fprintf(stderr, "rover-operator: %s: malformed mission:\n", options.mission_file.c_str());
      for (const auto& e : parsed.errors) {
        std::fprintf(stderr, "%s: %s\n", options.mission_file.c_str(), e.ToString().c_str());
      }
      return 2;
    }
    mission = std::move(parsed.mission);
  }

  rover::log::Init("rover-operator", level);
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  std::signal(SIGUSR1, OnUsr1);
  try {
    if (source == Source::kEstopOnce || source == Source::kClearEstopOnce) {
      return RunEstopOnce(config, options, source == Source::kEstopOnce);
    }
    return Run(config, options, source, std::move(mission));
  } catch (const std::exception& e) {
    ROVER_LOG_ERROR("fatal: {}", e.what());
    return 1;
  }
}
