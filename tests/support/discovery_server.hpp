#pragma once
// What the discovery-server tests and benchmark share: the Fast DDS server tool
// (`fastdds discovery`, Debian's fastdds-tools), and which vehicles a recording heard
// and when: every recorded rt/rover/state by vehicle_id, with its log time.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rover/dds/cdr.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/reader.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {

/// The `fastdds` tool on PATH, "" when it is not installed (scripts/setup.sh installs it).
inline std::string FastddsTool() {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path tool = std::filesystem::path(dir) / "fastdds";
    if (!dir.empty() && std::filesystem::exists(tool)) return tool.string();
  }
  return "";
}

/// `fastdds discovery -i <id> -l <address> -p <port>`: server `id` of a list. With a
/// `backup_dir`, `-b` run there: the server keeps a backup file in it, from which a
/// restarted server takes up where it stopped (docs/DEPLOYMENT.md).
inline std::vector<std::string> DiscoveryServerArgv(const std::string& tool, const std::string& address,
                                                    int port, int id = 0,
                                                    const std::string& backup_dir = "") {
  std::vector<std::string> argv{tool, "discovery", "-i", std::to_string(id),
                                "-l", address,     "-p", std::to_string(port)};
  if (backup_dir.empty()) return argv;
  std::string command = "cd '" + backup_dir + "' && exec";
  for (const auto& arg : argv) command += " " + arg;
  return {"/bin/sh", "-c", command + " -b"};
}

/// The log times [ns, wall clock] of every recorded state, by vehicle_id; empty when the
/// file does not open.
inline std::map<std::string, std::vector<std::int64_t>> RecordedStates(const std::string& path) {
  std::map<std::string, std::vector<std::int64_t>> states;
  mcap::Reader reader;
  if (!reader.Open(path).ok()) return states;
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kState.name)};
  (void)reader.ReadMessages(options, [&](const mcap::MessageView& m) {
    const auto state = dds::FromCdr<msg::VehicleState>(m.message.data, m.message.data_size);
    if (state.ok()) states[state->vehicle_id()].push_back(static_cast<std::int64_t>(m.message.log_time));
    return true;
  });
  return states;
}

/// The longest gap between two successive log times [s] (0 for fewer than two).
inline double LongestGapS(const std::vector<std::int64_t>& times) {
  std::int64_t gap = 0;
  for (std::size_t i = 1; i < times.size(); ++i) gap = std::max(gap, times[i] - times[i - 1]);
  return static_cast<double>(gap) * 1e-9;
}

}  // namespace rover::testing
