#pragma once
// The command-line prologue every roverlink executable shares (target rover::cli_config):
//
//   MyConfig config;                          // the defaults
//   std::string config_path;
//   if (auto code = rover::cli::LoadConfigFile("rover-x", argc, argv, &config_path,
//           [&](const std::string& path) { return LoadMyConfigFile(path, &config); }))
//     return *code;                           // 2: the file did not load (message printed)
//   CLI::App app{"rover-x: ..."};
//   app.add_option("--config", config_path, "TOML config file");
//   app.add_option("--rate", config.rate_hz, "...");   // flags bind to the loaded values
//   if (auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;  // 0 help, 2 usage
//
// So a flag always overrides the file, the file overrides the defaults, and every
// usage or configuration error exits 2 with a message naming the culprit
// (docs/ERRORS.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "rover/common/exit_code.hpp"
#include "rover/common/log.hpp"
#include "rover/common/status.hpp"

namespace rover::cli {

/// The value of --config on the command line, before the real parse (so that the file
/// is loaded first and every flag, parsed afterwards into the same variables, overrides
/// it). Empty when absent; a malformed command line is left to the real parse.
inline std::string PreParseConfigPath(int argc, char** argv) {
  CLI::App pre;
  pre.allow_extras();
  pre.set_help_flag();
  std::string path;
  pre.add_option("--config", path);
  try {
    pre.parse(argc, argv);
  } catch (const CLI::ParseError&) {
    // Reported by the real parse.
  }
  return path;
}

/// Pass 1: when --config is on the command line, sets *path and calls `load(path)`,
/// which returns a rover::Status. On an error prints "<program>: <message>" to stderr
/// and returns kExitUsage; otherwise nullopt (go on to the flags).
template <class Load>
[[nodiscard]] std::optional<int> LoadConfigFile(std::string_view program, int argc, char** argv,
                                                std::string* path, Load&& load) {
  *path = PreParseConfigPath(argc, argv);
  if (path->empty()) return std::nullopt;
  const Status status = std::forward<Load>(load)(*path);
  if (!status.ok()) {
    std::fprintf(stderr, "%.*s: %s\n", static_cast<int>(program.size()), program.data(),
                 status.message().c_str());
    return kExitUsage;
  }
  return std::nullopt;
}

/// Pass 2: CLI11's parse with the project's exit codes: --help (and --help-all,
/// --version) print to stdout and give kExitOk; a usage error prints the message and a
/// hint to stderr and gives kExitUsage; nullopt = go on.
[[nodiscard]] inline std::optional<int> ParseFlags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    std::cout << app.version() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n"
              << "Run with --help for more information.\n";
    return kExitUsage;
  }
  return std::nullopt;
}

/// --log-level's value into *level; kExitUsage with a message naming the value when it
/// is not one of trace, debug, info, warn, error, off.
[[nodiscard]] inline std::optional<int> ParseLogLevel(std::string_view program, const std::string& text,
                                                      log::Level* level) {
  if (log::ParseLevel(text, level)) return std::nullopt;
  std::fprintf(stderr, "%.*s: unknown log level '%s' (trace, debug, info, warn, error, off)\n",
               static_cast<int>(program.size()), program.data(), text.c_str());
  return kExitUsage;
}

}  // namespace rover::cli
