#include "live.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "rover/common/cli_config.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/file.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/idl/topics.hpp"
#include "rover/live/dds_publish_sink.hpp"
#include "rover/live/recorder_feed.hpp"
#include "rover/live/scene_publisher.hpp"
#include "rover/live/server.hpp"
#include "rover_msgsPubSubTypes.h"
#include "run_support.hpp"

namespace rover::bridge_app {

void AddLiveOptions(CLI::App* app, LiveArgs* a, CLI::Option* live_flag) {
  const bool for_record = live_flag != nullptr;
  const std::string group = for_record ? "live serving (with --live)" : "server";
  std::vector<CLI::Option*> options;
  options.push_back(
      app->add_option("--address", a->address,
                      "bind address (default 127.0.0.1; anything else is reachable from the network)"));
  options.push_back(app->add_option("--port", a->port, "TCP port (0 = any free port, printed at start)")
                        ->check(CLI::Range(0, 65535)));
  options.push_back(
      app->add_option("--tls-cert", a->tls_cert, "PEM certificate chain: serve wss:// (with --tls-key)")
          ->check(CLI::ExistingFile));
  options.push_back(
      app->add_option("--tls-key", a->tls_key, "PEM private key for --tls-cert")->check(CLI::ExistingFile));
  options.push_back(app->add_option("--tls-client-ca", a->tls_client_ca,
                                    "PEM CA certificate(s): every client must present a certificate signed "
                                    "by one (mutual TLS; needs --tls-cert)")
                        ->check(CLI::ExistingFile));
  options.push_back(app->add_option("--token-file", a->token_file,
                                    "ask every client for a random token made at start, written to this file "
                                    "(mode 0600); the URL to open is printed (…/?token=…)"));
  options.push_back(app->add_option("--allow-origin", a->allow_origins,
                                    "a browser origin that may connect besides loopback pages (e.g. "
                                    "https://app.foxglove.dev; * = any), repeatable"));
  options.push_back(app->add_option("--max-clients", a->max_clients, "connections beyond this are refused")
                        ->check(CLI::Range(1, 1000)));
  options.push_back(
      app->add_option("--send-buffer", a->send_buffer_kib,
                      "[KiB] per-client unsent data limit; messages beyond it are dropped for that client")
          ->check(CLI::Range(16.0, 1048576.0)));
  options.push_back(app->add_option("--max-client-message", a->max_client_message_kib,
                                    "[KiB] larger client messages are refused with a status")
                        ->check(CLI::Range(1.0, 65536.0)));
  options.push_back(
      app->add_option("--allow-publish", a->allow_publish,
                      "let clients publish on TOPIC (rt/cmd_vel, rt/rover/cmd or rt/rover/estop), "
                      "repeatable; default: clients cannot publish"));
  CLI::Option* scene = nullptr;
  if (for_record) {
    a->scene = false;
    scene = app->add_flag("--scene", a->scene,
                          "also publish the 3D scene topics (rt/rover/scene/*) so they are recorded");
  } else {
    scene = app->add_flag("--scene,!--no-scene", a->scene,
                          "publish the 3D scene topics rt/rover/scene/* (default on)");
  }
  options.push_back(scene);
  CLI::Option* scene_rate =
      app->add_option("--scene-rate", a->scene_rate_hz,
                      "[Hz] SceneUpdate rate (transforms follow every state sample); 0 = every state")
          ->check(CLI::Range(0.0, 1000.0));
  options.push_back(scene_rate);
  // An option that would do nothing is a usage error: in record, every server option
  // without --live, and the scene rate without --scene; in live, the rate with --no-scene.
  for (CLI::Option* option : options) {
    option->group(group);
    if (for_record) option->needs(live_flag);
  }
  if (for_record) {
    scene_rate->needs(scene);
  } else {
    app->final_callback([a, scene_rate] {
      if (!a->scene && scene_rate->count() > 0) {
        throw CLI::ValidationError("--scene-rate", "applies only with the scene on (not with --no-scene)");
      }
    });
  }
}

struct LiveSession::Impl {
  LiveArgs args;
  std::unique_ptr<dds::Participant> participant;  // scene, status, client publishes
  std::unique_ptr<live::DdsPublishSink> sink;
  std::unique_ptr<live::ScenePublisher> scene;
  std::unique_ptr<dds::Writer<rover::msg::DiagnosticsPubSubType>> status;
  live::RecorderFeed feed;
  std::unique_ptr<live::Server> server;
  std::chrono::steady_clock::time_point next_status;
  std::uint64_t status_seq = 0;
  std::string token;  // "" = none
};

LiveSession::LiveSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LiveSession::~LiveSession() { Stop(); }

namespace {

// The option combinations LiveSession::Start refuses before anything exists
// (kInvalidArgument: exit code 2).
Status CheckOptions(const LiveArgs& args, const dds::DdsCliOptions& dds_options) {
  for (const auto& topic : args.allow_publish) {
    if (!live::IsPublishable(topic)) {
      return Status(StatusCode::kInvalidArgument,
                    "--allow-publish " + topic +
                        ": clients may only publish on rt/cmd_vel, rt/rover/cmd, rt/rover/estop");
    }
  }
  if (args.tls_cert.empty() != args.tls_key.empty()) {
    return Status(StatusCode::kInvalidArgument, "TLS needs both --tls-cert and --tls-key");
  }
  if (!args.tls_client_ca.empty() && args.tls_cert.empty()) {
    return Status(StatusCode::kInvalidArgument, "--tls-client-ca needs TLS: give --tls-cert and --tls-key");
  }
  // On a secured domain the server must not be an unauthenticated door into it: a
  // token, a client certificate, or both.
  if (dds_options.security.enabled() && args.token_file.empty() && args.tls_client_ca.empty()) {
    if (!args.allow_publish.empty()) {
      return Status(StatusCode::kInvalidArgument,
                    "--allow-publish on a secured domain needs client authentication: give --token-file "
                    "and/or --tls-client-ca");
    }
    if (!live::IsLoopbackAddress(args.address)) {
      return Status(StatusCode::kInvalidArgument,
                    "--address " + args.address +
                        " on a secured domain needs client authentication: give --token-file and/or "
                        "--tls-client-ca");
    }
  }
  return Status::Ok();
}

// What clients may publish must be what the enclave may: said now, not when access
// control refuses a writer.
Status CheckGrantedPublish(const LiveArgs& args, const dds::DdsCliOptions& dds_options) {
  ROVER_ASSIGN_OR_RETURN(const dds::TopicAccess granted, GrantedTopics(dds_options));
  for (const auto& topic : args.allow_publish) {
    if (granted.may_publish && !granted.may_publish(topic)) {
      std::string message = "--allow-publish " + topic;
      message += ": the enclave '" + dds_options.security.enclave + "' may not publish it (make it with ";
      message += "rover-keystore create-enclave ... --also-publish " + topic + ")";
      return Status(StatusCode::kInvalidArgument, message);
    }
  }
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<LiveSession>> LiveSession::Start(const LiveArgs& args,
                                                        const dds::DdsCliOptions& dds_options) {
  ROVER_RETURN_IF_ERROR(CheckOptions(args, dds_options));
  // DDS and socket failures below are runtime errors (kUnavailable: exit code 1).
  const auto runtime = [](const Status& status) {
    return Status(StatusCode::kUnavailable, status.message());
  };
  auto impl = std::make_unique<Impl>();
  impl->args = args;
  // A participant of its own: the recorder ignores its own participant's writers, and
  // the scene and status topics must be served like any other.
  auto participant =
      dds::Participant::Create(dds::ToParticipantOptions(dds_options, "rover-bridge-live-publisher"));
  // As it comes: unusable credentials or options are usage errors (exit 2), Fast DDS's
  // own refusal a runtime one (kUnavailable).
  if (!participant.ok()) return participant.status();
  impl->participant = std::move(participant).value();
  ROVER_RETURN_IF_ERROR(CheckGrantedPublish(args, dds_options));
  auto sink = live::DdsPublishSink::Create(*impl->participant, args.allow_publish);
  if (!sink.ok()) return runtime(sink.status());
  impl->sink = std::move(sink).value();
  auto status_writer =
      dds::Writer<rover::msg::DiagnosticsPubSubType>::Create(*impl->participant, topics::kLiveStatus);
  if (!status_writer.ok()) return runtime(status_writer.status());
  impl->status = std::move(status_writer).value();
  if (args.scene) {
    auto scene = live::ScenePublisher::Create(*impl->participant, args.scene_rate_hz);
    if (!scene.ok()) return runtime(scene.status());
    impl->scene = std::move(scene).value();
  }
  live::ServerOptions options;
  options.address = args.address;
  options.port = static_cast<std::uint16_t>(args.port);
  options.tls_cert_path = args.tls_cert;
  options.tls_key_path = args.tls_key;
  options.tls_client_ca_path = args.tls_client_ca;
  options.max_clients = args.max_clients;
  options.send_buffer_limit_bytes = static_cast<std::size_t>(args.send_buffer_kib * 1024.0);
  options.max_client_message_bytes = static_cast<std::size_t>(args.max_client_message_kib * 1024.0);
  options.allow_publish = args.allow_publish;
  options.access.allowed_origins = args.allow_origins;
  if (!args.token_file.empty()) {
    options.access.token = live::NewAccessToken();
    if (options.access.token.empty()) return Status(StatusCode::kInternal, "cannot make a random token");
    const Status written = WriteFileAtomically(args.token_file, options.access.token + "\n", 0600);
    if (!written.ok()) return Status(StatusCode::kInvalidArgument, "--token-file: " + written.message());
    impl->token = options.access.token;
  }
  // Every server failure stays a runtime error (exit 1), as before the Result: the
  // option errors Server::Start also checks were refused above with exit code 2.
  auto server = live::Server::Start(options, impl->sink.get());
  if (!server.ok()) return runtime(server.status());
  impl->server = std::move(server).value();
  impl->feed.Attach(impl->server.get());
  if (!live::IsLoopbackAddress(args.address)) {
    ROVER_LOG_WARN(
        "live: listening on {} — reachable from other machines{}; bind 127.0.0.1 unless you mean it",
        args.address, args.tls_cert.empty() ? " without TLS" : "");
  }
  impl->next_status = std::chrono::steady_clock::now();
  return std::unique_ptr<LiveSession>(new LiveSession(std::move(impl)));
}

record::SampleObserver* LiveSession::observer() { return &impl_->feed; }

std::string LiveSession::Url() const {
  const bool v6 = impl_->args.address.find(':') != std::string::npos;
  return std::string(impl_->server->tls() ? "wss://" : "ws://") + (v6 ? "[" : "") + impl_->args.address +
         (v6 ? "]" : "") + ":" + std::to_string(impl_->server->port());
}

std::string LiveSession::ConnectUrl() const {
  return impl_->token.empty() ? Url() : Url() + "/?token=" + impl_->token;
}

void LiveSession::Tick() {
  const auto now = std::chrono::steady_clock::now();
  if (now < impl_->next_status || impl_->args.status_interval_s <= 0.0) return;
  impl_->next_status = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(impl_->args.status_interval_s));
  const live::ServerStats s = impl_->server->Stats();
  rover::msg::Diagnostics d;
  d.vehicle_id("rover-bridge-live");
  d.stamp_ns(rover::SystemClock::Instance().WallNs());
  d.seq(++impl_->status_seq);
  auto add = [&d](const std::string& key, const std::string& value) {
    rover::msg::DiagnosticValue v;
    v.key(key);
    v.value(value);
    d.values().push_back(std::move(v));
  };
  add("url", Url());
  add("clients", std::to_string(s.clients.size()));
  add("channels", std::to_string(s.channels));
  add("connections", std::to_string(s.connections));
  add("rejected_connections", std::to_string(s.rejected));
  add("inbox_dropped", std::to_string(s.inbox_dropped));
  add("published", std::to_string(s.published));
  add("refused", std::to_string(s.refused));
  for (const auto& c : s.clients) {
    const std::string p = "client." + std::to_string(c.id) + ".";
    add(p + "address", c.address);
    add(p + "subscriptions", std::to_string(c.subscriptions));
    add(p + "sent", std::to_string(c.sent));
    add(p + "dropped", std::to_string(c.dropped));
    add(p + "buffered_bytes", std::to_string(c.buffered_bytes));
    add(p + "published", std::to_string(c.published));
    add(p + "refused", std::to_string(c.refused));
  }
  impl_->status->Write(d);
}

std::string LiveSession::ProgressLine() const {
  const live::ServerStats s = impl_->server->Stats();
  char head[160];
  std::snprintf(head, sizeof(head), "live: %zu clients, %zu channels, %llu published, %llu refused",
                s.clients.size(), s.channels, static_cast<unsigned long long>(s.published),
                static_cast<unsigned long long>(s.refused));
  std::string line = head;
  for (const auto& c : s.clients) {
    char part[200];
    std::snprintf(part, sizeof(part), "; client %u %s: %llu sent, %llu dropped, %zu KiB buffered", c.id,
                  c.address.c_str(), static_cast<unsigned long long>(c.sent),
                  static_cast<unsigned long long>(c.dropped), c.buffered_bytes / 1024);
    line += part;
  }
  return line;
}

void LiveSession::Stop() {
  if (!impl_) return;
  impl_->scene.reset();
  if (impl_->server) impl_->server->Stop();
}

int RunLive(const LiveArgs& args, const TopicSelection& selection, double duration_s,
            double progress_interval_s, const std::atomic<bool>& stop) {
  const dds::DdsCliOptions& dds_options = selection.dds;
  auto started = LiveSession::Start(args, dds_options);
  if (!started.ok()) return FailBeforeRun("rover-bridge live", started.status());
  std::unique_ptr<LiveSession> session = std::move(started).value();
  record::RecorderOptions options;
  options.filter = selection.Filter();
  options.observer = session->observer();
  options.write_file = false;
  auto created_participant = MakeParticipant(dds_options, "rover-bridge-live", /*every_topic=*/true);
  if (!created_participant.ok()) return FailBeforeRun("rover-bridge live", created_participant.status());
  const std::unique_ptr<dds::Participant> participant = std::move(created_participant).value();
  const dds::CredentialsWatch credentials(participant->credentials());
  auto granted = GrantedTopics(dds_options);
  if (!granted.ok()) return FailBeforeRun("rover-bridge live", granted.status());
  options.may_subscribe = granted->may_subscribe;
  auto created_recorder = record::Recorder::Create(*participant, options);
  if (!created_recorder.ok()) return FailBeforeRun("rover-bridge live", created_recorder.status());
  const std::unique_ptr<record::Recorder> recorder = std::move(created_recorder).value();
  std::fprintf(
      stderr,
      "serving domain %d on %s (Foxglove: Open connection -> Foxglove WebSocket); %s; Ctrl-C to stop\n",
      participant->domain_id(), session->ConnectUrl().c_str(),
      args.allow_publish.empty() ? "clients cannot publish" : "clients may publish on the allowed topics");
  std::fflush(stderr);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double cpu_start = rover::ProcessCpuSeconds();
  auto next_progress =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress_interval_s));
  while (!stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    session->Tick();
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    if (duration_s > 0.0 && elapsed >= duration_s) break;
    if (progress_interval_s > 0.0 && now >= next_progress) {
      const auto rs = recorder->Stats();
      std::fprintf(stderr, "[%7.1f s] %llu samples on %zu topics; cpu %.1f%%; %s\n", elapsed,
                   static_cast<unsigned long long>(rs.received), rs.topics,
                   100.0 * (rover::ProcessCpuSeconds() - cpu_start) / std::max(elapsed, 1e-3),
                   session->ProgressLine().c_str());
      std::fflush(stderr);
      next_progress +=
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress_interval_s));
    }
  }
  (void)recorder->Stop();
  const std::string last = session->ProgressLine();
  session->Stop();
  std::fprintf(stderr, "live summary: %s\n", last.c_str());
  return ExitAfterRun(credentials, 0);
}

}  // namespace rover::bridge_app
