#include "run.hpp"

#include <chrono>

#include "command_sources.hpp"
#include "dashboard_output.hpp"
#include "rover/common/exit_code.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/idl/topics.hpp"
#include "rover/operator/commands.hpp"
#include "rover/operator/convert.hpp"
#include "rover/operator/estop_output.hpp"
#include "rover_msgsPubSubTypes.h"
#include "subscriptions.hpp"

namespace rover::op::app {
namespace {

using rover::dds::Writer;
using CmdWriter = Writer<msg::BodyTwistCommandPubSubType>;
using EstopWriter = Writer<msg::EmergencyStopPubSubType>;

/// The operator's outgoing topics; both null when monitoring only.
struct CommandEndpoints {
  std::unique_ptr<CmdWriter> cmd;
  std::unique_ptr<EstopWriter> estop;
};

/// The link's figures in one log line (docs/DEPLOYMENT.md "Teleop over a radio link").
void LogLink(const OperatorConfig& config, Shared& shared, const char* when) {
  const auto& clock = rover::SystemClock::Instance();
  LinkSnapshot link;
  {
    std::lock_guard<std::mutex> lock(shared.mutex);
    link = shared.link.Snapshot(clock.MonotonicNs(), clock.WallNs());
  }
  ROVER_LOG_INFO("link to {}{}: {}", config.vehicle_id, when, FormatLinkSummary(link));
}

/// The sources' e-stop requests, stamped with this machine's clocks, and the
/// heartbeat that re-sends the current sample. Does nothing without a writer
/// (monitor only).
class EstopRequests final : public EstopSender {
 public:
  EstopRequests(const OperatorConfig& config, EstopWriter* writer, int64_t start_wall_ns)
      : writer_(writer),
        output_(config.vehicle_id, config.operator_id, start_wall_ns, config.estop.heartbeat_period_s,
                [writer](const msg::EmergencyStop& m) { return writer->Write(m); }) {}

  Status Send(rover::input::EstopAction action, const std::string& why) override {
    if (writer_ == nullptr) return Status::Ok();
    const auto& clock = rover::SystemClock::Instance();
    return output_.Send(action, why, clock.WallNs(), clock.MonotonicNs());
  }

  /// A failed heartbeat is logged by EstopOutput; the next one retries.
  void Heartbeat(int64_t now_mono_ns) {
    if (writer_ != nullptr) (void)output_.Heartbeat(now_mono_ns);
  }

 private:
  EstopWriter* writer_;
  EstopOutput output_;
};

/// Sends the disabled zero command when it goes out of scope, however the
/// command loop ends (source quit, signal, exception), so the vehicle stops
/// now and not at its watchdog. Waits for the acknowledgement (at most 0.5 s).
class StopOnExit {
 public:
  StopOnExit(const OperatorConfig& config, CmdWriter* writer, CommandSequencer& commands,
             const PeriodicDeadline& deadline)
      : config_(config), writer_(writer), commands_(commands), deadline_(deadline) {}
  StopOnExit(const StopOnExit&) = delete;
  StopOnExit& operator=(const StopOnExit&) = delete;
  ~StopOnExit() {
    if (writer_ == nullptr) return;
    msg::BodyTwistCommand cmd;
    ToIdl(commands_.Next(rover::input::Command{}, rover::SystemClock::Instance().WallNs()),
          config_.vehicle_id, config_.operator_id, &cmd);
    if (!writer_->Write(cmd)) {
      ROVER_LOG_ERROR("DDS refused the final stop command to '{}': the vehicle stops at its command timeout",
                      config_.vehicle_id);
      return;
    }
    if (!writer_->WaitForAcknowledgments(std::chrono::milliseconds(500))) {
      ROVER_LOG_WARN("final stop command to '{}' not acknowledged within 0.5 s", config_.vehicle_id);
    }
    ROVER_LOG_INFO("stop sent to '{}' (seq {}); {} command(s) sent, {} missed deadline(s)",
                   config_.vehicle_id, cmd.seq(), commands_.sent(), deadline_.missed());
  }

 private:
  const OperatorConfig& config_;
  CmdWriter* writer_;
  CommandSequencer& commands_;
  const PeriodicDeadline& deadline_;
};

/// One command period: link health, the source's poll, the command (and the
/// e-stop heartbeat) on the wire, the shared counters.
class CommandLoop {
 public:
  CommandLoop(const OperatorConfig& config, Shared& shared, CommandSource& source, EstopRequests& estops,
              CmdWriter* cmd_writer, CommandSequencer& commands)
      : config_(config),
        shared_(shared),
        source_(source),
        estops_(estops),
        cmd_writer_(cmd_writer),
        commands_(commands) {}

  /// False when the source quits (then exit_code() says how).
  bool Step(int64_t now) {
    CheckLink(now);
    const SourcePoll poll = source_.Poll(now);
    if (poll.quit) {
      exit_code_ = poll.exit_code;
      return false;
    }
    const auto& clock = rover::SystemClock::Instance();
    if (cmd_writer_ != nullptr) {
      estops_.Heartbeat(now);
      OutgoingCommand command = commands_.Next(poll.command, clock.WallNs());
      command.assist_override = config_.assist_override && command.enable;
      ToIdl(command, config_.vehicle_id, config_.operator_id, &cmd_msg_);
      cmd_writer_->Write(cmd_msg_);
    }
    std::lock_guard<std::mutex> lock(shared_.mutex);
    if (cmd_writer_ != nullptr) {
      shared_.command_rate.Add(now);
      shared_.link.OnCommandSent(cmd_msg_.seq(), cmd_msg_.stamp_ns());
    }
    shared_.commands_sent = commands_.sent();
    shared_.input_detail = source_.detail();
    return true;
  }
  [[nodiscard]] int exit_code() const { return exit_code_; }

 private:
  void CheckLink(int64_t now) {
    bool lost = false;
    {
      std::lock_guard<std::mutex> lock(shared_.mutex);
      lost = shared_.link.Update(now) == LinkEvent::kLost;
    }
    if (lost) {
      ROVER_LOG_WARN("link to {} lost (no state for more than {} s)", config_.vehicle_id,
                     config_.link.lost_timeout_s);
    }
    const int64_t period_ns = rover::SToNs(config_.link.log_period_s);
    if (period_ns > 0 && now - last_link_log_ns_ >= period_ns) {
      if (last_link_log_ns_ != 0) LogLink(config_, shared_, "");
      last_link_log_ns_ = now;
    }
  }

  const OperatorConfig& config_;
  Shared& shared_;
  CommandSource& source_;
  EstopRequests& estops_;
  CmdWriter* cmd_writer_;
  CommandSequencer& commands_;
  msg::BodyTwistCommand cmd_msg_;
  int exit_code_ = 0;
  int64_t last_link_log_ns_ = 0;
};

Status CreateCommandEndpoints(rover::dds::Participant& participant, CommandEndpoints* out) {
  ROVER_ASSIGN_OR_RETURN(out->cmd, CmdWriter::Create(participant, topics::kRoverCmd));
  ROVER_ASSIGN_OR_RETURN(out->estop, EstopWriter::Create(participant, topics::kEstop));
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<rover::dds::Participant>> CreateOperatorParticipant(const OperatorConfig& config,
                                                                           const Options& options) {
  rover::dds::ParticipantOptions participant_options =
      rover::dds::ToParticipantOptions(options.dds, "rover-operator/" + config.operator_id);
  participant_options.bulk_limit_bytes_per_s = config.link.bulk_limit_kbit_s * 1000.0 / 8.0;
  return rover::dds::Participant::Create(participant_options);
}

int Run(const OperatorConfig& config, const Options& options, std::optional<rover::input::Mission> mission) {
  const auto& clock = rover::SystemClock::Instance();
  auto created = CreateOperatorParticipant(config, options);
  if (!created.ok()) {
    ROVER_LOG_ERROR("DDS: {}", created.status().message());
    return 1;
  }
  const std::unique_ptr<rover::dds::Participant> participant = std::move(created).value();
  const rover::dds::CredentialsWatch credentials(participant->credentials());
  Shared shared(config);
  Subscriptions subs;
  CommandEndpoints out;
  const bool commanding = options.source != Source::kIdle;
  Status endpoints = Subscribe(*participant, config, shared, &subs);
  if (endpoints.ok() && commanding) endpoints = CreateCommandEndpoints(*participant, &out);
  if (!endpoints.ok()) {
    ROVER_LOG_ERROR("DDS: {}", endpoints.message());
    return 1;
  }

  // Destruction order is the shutdown order: the stop command (StopOnExit),
  // then the source (the keyboard restores the terminal), then the dashboard's
  // exit snapshot.
  DashboardOutput dashboard(config, shared, SourceName(options.source), *participant);
  EstopRequests estops(config, out.estop.get(), clock.WallNs());
  int exit_code = 0;
  auto source = MakeCommandSource(config, options, std::move(mission), shared, estops, &exit_code);
  if (!source) return exit_code;
  if (const Status opened = dashboard.Open(); !opened.ok()) {
    ROVER_LOG_ERROR("dashboard: {}", opened.message());
    return 1;
  }
  dashboard.Start();

  const int64_t start_mono = clock.MonotonicNs();
  CommandSequencer commands(clock.WallNs());
  PeriodicDeadline deadline(start_mono, rover::SToNs(1.0 / config.command_rate_hz));
  ROVER_LOG_INFO("operator '{}' -> vehicle '{}': domain {}, source {}, {} Hz, output {}", config.operator_id,
                 config.vehicle_id, participant->domain_id(), SourceName(options.source),
                 config.command_rate_hz, config.dashboard.output_dir);
  source->Start(start_mono);
  CommandLoop loop(config, shared, *source, estops, out.cmd.get(), commands);
  StopOnExit stop(config, out.cmd.get(), commands, deadline);
  while (!g_stop.load()) {
    rover::SleepUntilMonotonicNs(deadline.deadline_ns());
    if (g_stop.load()) break;
    if (!loop.Step(clock.MonotonicNs())) break;
    deadline.Advance(clock.MonotonicNs());
  }
  LogLink(config, shared, " at exit");
  if (loop.exit_code() != 0 && !participant->discovery_server_answered()) {
    ROVER_LOG_ERROR("no discovery server answered during the run ({}): no vehicle could be discovered",
                    participant->discovery_servers());
  }
  return credentials.expired() ? rover::cli::kExitRuntime : loop.exit_code();
}

}  // namespace rover::op::app
