#pragma once
// What record, play and live select before they start: the DDS domain and transport
// (rover/dds/cli.hpp) and the topics, as --topic / --exclude patterns. One struct and
// one option table for the three subcommands, so their flags cannot drift apart.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "rover/dds/cli.hpp"
#include "rover/record/topic_filter.hpp"

namespace rover::bridge_app {

struct TopicSelection {
  dds::DdsCliOptions dds;
  std::vector<std::string> topics;   ///< --topic PATTERN... (empty = every topic)
  std::vector<std::string> exclude;  ///< --exclude PATTERN... (wins over --topic)

  [[nodiscard]] record::TopicFilter Filter() const { return record::TopicFilter(topics, exclude); }
};

/// The DDS options and --topic / --exclude (in their own help group); `verb` reads in
/// the help text: "record only topics matching ...".
inline void AddTopicSelection(CLI::App* app, TopicSelection* selection, const std::string& verb) {
  dds::AddDdsOptions(*app, &selection->dds);
  const std::string group = "Topics";
  app->add_option("--topic", selection->topics, verb + " only topics matching (wildcards * ?), repeatable")
      ->group(group);
  app->add_option("--exclude", selection->exclude,
                  "never " + verb + " topics matching, repeatable; wins over --topic")
      ->group(group);
}

}  // namespace rover::bridge_app
