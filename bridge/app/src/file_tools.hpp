#pragma once
// rover-bridge cut / filter / merge: one rewrite of recordings (rover/mcap/rewrite.hpp)
// behind three subcommands, each named for what users reach for: a time range of one
// file, some of its topics, several files in one. Each takes the others' options too
// (a cut of some topics is one command).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace rover::bridge_app {

enum class FileTool { kCut, kFilter, kMerge };

struct FileToolArgs {
  std::vector<std::string> inputs;
  std::string output;
  double from_s = 0.0;               ///< [s] from the inputs' first message
  double to_s = 0.0;                 ///< [s] from the inputs' first message (0 with --to unset: the end)
  std::vector<std::string> topics;   ///< wildcard patterns (* ?)
  std::vector<std::string> regexes;  ///< ECMAScript regular expressions, whole topic
  std::vector<std::string> exclude;  ///< wildcard patterns; win over the two above
  std::string compression = "zstd";
  double chunk_size_kb = 1024.0;
  bool skip_corrupt = false;
};

/// The subcommand `tool` with its options filling *args.
CLI::App* AddFileToolCommand(CLI::App& app, FileTool tool, FileToolArgs* args);

/// Runs it; the exit code (0, 1 for a runtime failure, 2 for a usage error).
[[nodiscard]] int RunFileTool(FileTool tool, const FileToolArgs& args, const CLI::App& command);

}  // namespace rover::bridge_app
