#include "file_tools.hpp"

#include <algorithm>
#include <cstdio>
#include <regex>

#include "rover/common/exit_code.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/rewrite.hpp"
#include "rover/record/ros2_profile.hpp"
#include "rover/record/topic_filter.hpp"

namespace rover::bridge_app {
namespace {

const char* ToolName(FileTool tool) {
  switch (tool) {
    case FileTool::kCut: return "cut";
    case FileTool::kFilter: return "filter";
    case FileTool::kMerge: return "merge";
  }
  return "?";
}

int Usage(FileTool tool, const std::string& message) {
  std::fprintf(stderr, "rover-bridge %s: %s\nRun with --help for more information.\n", ToolName(tool),
               message.c_str());
  return cli::kExitUsage;
}

// The channel selection: --topic or --regex choose (every channel when neither is
// given), --exclude wins. A ros2 recording's channels answer to their DDS names too,
// as in play.
struct ChannelSelection {
  record::TopicFilter wildcards;
  record::TopicFilter excluded;
  std::vector<std::regex> regexes;
  bool choose_all = true;

  [[nodiscard]] bool Matches(const std::string& topic) const {
    const bool chosen = choose_all || wildcards.Accepts(topic) ||
                        std::any_of(regexes.begin(), regexes.end(),
                                    [&](const std::regex& r) { return std::regex_match(topic, r); });
    return chosen && excluded.Accepts(topic);
  }
  [[nodiscard]] bool Keeps(const mcap::Channel& channel) const {
    return Matches(channel.topic) ||
           (channel.topic.rfind('/', 0) == 0 && Matches(record::DdsTopicName(channel.topic)));
  }
};

}  // namespace

CLI::App* AddFileToolCommand(CLI::App& app, FileTool tool, FileToolArgs* a) {
  const char* description = tool == FileTool::kCut      ? "write a time range of a recording to a new file"
                            : tool == FileTool::kFilter ? "write some topics of a recording to a new file"
                                                        : "merge recordings into one file, in log-time order";
  CLI::App* command = app.add_subcommand(ToolName(tool), description);
  // merge takes any number (two or more is checked when it runs, with a plain message).
  command->add_option("files", a->inputs, tool == FileTool::kMerge ? "MCAP files (two or more)" : "MCAP file")
      ->required();
  command->add_option("-o,--output", a->output, "output file (written whole or not at all)")->required();
  command->add_option("--from", a->from_s, "[s] from the first message: start here (default: the start)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--to", a->to_s, "[s] from the first message: end here, inclusive (default: the end)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--topic", a->topics, "keep topics matching (wildcards * ?), repeatable");
  command->add_option("--regex", a->regexes,
                      "keep topics matching this regular expression (whole name), repeatable");
  command->add_option("--exclude", a->exclude, "drop topics matching (wildcards * ?), repeatable; wins");
  command->add_option("--compression", a->compression, "chunk compression of the output")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  command->add_option("--chunk-size", a->chunk_size_kb, "[KiB] uncompressed chunk size of the output")
      ->check(CLI::Range(1.0, 1048576.0));
  command->add_flag("--skip-corrupt-chunks", a->skip_corrupt,
                    "skip input chunks that fail their CRC or decompression (counted) instead of stopping");
  return command;
}

int RunFileTool(FileTool tool, const FileToolArgs& a, const CLI::App& command) {
  // What would make the subcommand do nothing it is named for is a usage error.
  const bool has_range = command.count("--from") > 0 || command.count("--to") > 0;
  const bool has_topics = !a.topics.empty() || !a.regexes.empty() || !a.exclude.empty();
  if (tool == FileTool::kCut && !has_range) return Usage(tool, "give the range: --from and/or --to");
  if (tool == FileTool::kFilter && !has_topics)
    return Usage(tool, "give the topics: --topic, --regex or --exclude");
  if (tool == FileTool::kMerge && a.inputs.size() < 2) return Usage(tool, "give two or more files to merge");
  if (command.count("--to") > 0 && a.to_s < a.from_s) return Usage(tool, "--to is before --from");

  ChannelSelection selection{record::TopicFilter(a.topics, a.exclude),
                             record::TopicFilter({}, a.exclude),
                             {},
                             a.topics.empty() && a.regexes.empty()};
  for (const std::string& pattern : a.regexes) {
    try {
      selection.regexes.emplace_back(pattern, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      return Usage(tool, "--regex '" + pattern + "' is not a regular expression: " + e.what());
    }
  }
  mcap::RewriteOptions options;
  options.times_from_first_message = true;
  options.start_time = static_cast<mcap::Timestamp>(a.from_s * 1e9);
  if (command.count("--to") > 0) options.end_time = static_cast<mcap::Timestamp>(a.to_s * 1e9);
  if (has_topics) options.keep = [&selection](const mcap::Channel& c) { return selection.Keeps(c); };
  // Latched: recorded transient-local (or stronger), as a late-joining reader would get it.
  options.latched = [](const mcap::Channel& c) {
    const auto qos = record::RecordedQos(c.topic, c.metadata);
    return qos.ok() && qos->durability != topics::Durability::kVolatile;
  };
  options.writer.compression = mcap::CompressionFromName(a.compression).value_or(mcap::Compression::kZstd);
  options.writer.chunk_size_bytes = static_cast<std::uint64_t>(a.chunk_size_kb * 1024.0);
  options.skip_corrupt_chunks = a.skip_corrupt;

  const auto report = mcap::Rewrite(a.inputs, a.output, options);
  if (!report.ok()) {
    std::fprintf(stderr, "rover-bridge %s: %s\n", ToolName(tool), report.status().ToString().c_str());
    return cli::ExitCodeFor(report.status());
  }
  std::fprintf(stderr, "%s\n", mcap::FormatRewriteReport(*report, a.output).c_str());
  return cli::kExitOk;
}

}  // namespace rover::bridge_app
