#pragma once
// rover-bridge record (continuous, snapshot mode, or both; with --live) and rover-bridge
// snapshot (a request to the recorders in snapshot mode).
#include <CLI/CLI.hpp>

#include <atomic>
#include <cstdint>
#include <string>

#include "live.hpp"
#include "topic_selection.hpp"

namespace rover::bridge_app {

struct RecordArgs {
  TopicSelection selection;
  std::string output;  // "" = a dated name, or no continuous file in snapshot mode
  std::string compression = "zstd";
  double flush_interval_s = 1.0;
  double split_size_mb = 0.0;
  double split_duration_s = 0.0;
  double duration_s = 0.0;
  double progress_interval_s = 5.0;
  double chunk_size_kb = 1024.0;
  std::string profile = "dds";
  bool live = false;  // --live: serve Foxglove while recording (live.hpp)
  LiveArgs live_args;
  // Snapshot mode (--snapshot-duration > 0).
  double snapshot_duration_s = 0.0;
  double snapshot_after_s = 2.0;
  std::uint64_t snapshot_max_bytes = std::uint64_t{256} * 1024 * 1024;
  std::string snapshot_dir;  // "" = the directory of -o, else the working directory
  std::string snapshot_prefix = "snapshot";
  std::string snapshot_on = "estop,stop,diagnostics";
};

CLI::App* AddRecordCommand(CLI::App& app, RecordArgs* args);

/// Records until `stop`; each increment of `snapshot_signals` (SIGUSR1) fires a snapshot.
int RunRecord(const RecordArgs& args, const std::atomic<bool>& stop, std::atomic<int>& snapshot_signals);

struct SnapshotRequestArgs {
  dds::DdsCliOptions dds;
  std::string reason = "requested";
  std::string requester;  // "" = user@host
  double timeout_s = 10.0;
};

CLI::App* AddSnapshotCommand(CLI::App& app, SnapshotRequestArgs* args);

/// Publishes one rover::msg::SnapshotRequest once a recorder matched and waits until it
/// acknowledged it. 0 delivered, 1 no recorder within the timeout or DDS refused.
int RunSnapshotRequest(const SnapshotRequestArgs& args);

}  // namespace rover::bridge_app
