#pragma once
// rover-bridge live / record --live: the Foxglove WebSocket server, its DDS publish
// sink and the 3D scene publisher (all bridge/live), wired to the recorder through
// record::SampleObserver. Kept apart from main.cpp so the record/play/info/recover
// code stays as it is.
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/common/status.hpp"
#include "rover/dds/cli.hpp"
#include "rover/record/recorder.hpp"
#include "topic_selection.hpp"

namespace rover::bridge_app {

struct LiveArgs {
  std::string address = "127.0.0.1";
  int port = 8765;
  std::string tls_cert;
  std::string tls_key;
  std::string tls_client_ca;  ///< "" = no client certificate asked (live::ServerOptions)
  int max_clients = 8;
  double send_buffer_kib = 4096.0;
  double max_client_message_kib = 64.0;
  std::vector<std::string> allow_publish;
  bool scene = true;
  double scene_rate_hz = 10.0;
  double status_interval_s = 1.0;
  /// "" = no token; else a random token per start is written here (mode 0600) and
  /// every client must give it (live::AccessPolicy).
  std::string token_file;
  std::vector<std::string> allow_origins;  ///< browser origins beyond loopback ("*" = any)
};

/// The server and scene options of `live` (live_flag null), or of `record` behind its
/// --live flag (each needs it; the scene is off by default there).
void AddLiveOptions(CLI::App* app, LiveArgs* args, CLI::Option* live_flag);

class LiveSession {
 public:
  /// Starts the scene publisher (if enabled) and the server. Errors: kInvalidArgument
  /// for a bad option (exit code 2), kUnavailable for a DDS or socket failure (exit 1).
  [[nodiscard]] static Result<std::unique_ptr<LiveSession>> Start(const LiveArgs& args,
                                                                  const dds::DdsCliOptions& dds);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  /// The hook for RecorderOptions::observer.
  [[nodiscard]] record::SampleObserver* observer();
  /// Call often from the main loop: publishes the status topic at its interval.
  void Tick();
  /// One line for --progress output: clients, per-client sent / dropped / buffered.
  [[nodiscard]] std::string ProgressLine() const;
  /// The server's address (ws://127.0.0.1:8765), as the status topic names it.
  [[nodiscard]] std::string Url() const;
  /// What a client opens: the address with the token (printed on the terminal only).
  [[nodiscard]] std::string ConnectUrl() const;
  void Stop();

  struct Impl;

 private:
  explicit LiveSession(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// rover-bridge live: serve every selected topic (the same selection as `record`) until Ctrl-C.
int RunLive(const LiveArgs& args, const TopicSelection& selection, double duration_s,
            double progress_interval_s, const std::atomic<bool>& stop);

}  // namespace rover::bridge_app
