#include "bridge_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <csignal>
#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "rover/mcap/reader.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::bridge_test {

using namespace std::chrono_literals;

RunResult RunCommand(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  RunResult result;
  rover::testing::ProcessOptions options;
  options.log_path = TempPath("run.log");
  auto process = rover::testing::Process::Start(argv, options);
  if (!process) {
    result.log = "cannot start " + argv.front();
    return result;
  }
  result.exit_code = process->Wait(timeout);
  if (!result.exit_code) process->Stop();
  result.log = rover::testing::ReadFile(process->log_path());
  return result;
}

std::string TempPath(const std::string& name) {
  static std::atomic<int> counter{0};
  return ::testing::TempDir() + "bridge-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
         "-" + name;
}

bool RecordPublisherRun(const PublisherRun& run, RecordingResult* out) {
  out->domain = rover::testing::FreshDomainId();
  out->path = TempPath("recording.mcap");
  const std::string domain = std::to_string(out->domain);
  std::vector<std::string> publisher_argv = {
      ROVER_BRIDGE_PUBLISHER,     "--domain", domain, "--count", std::to_string(run.count), "--rate",
      std::to_string(run.rate_hz)};
  if (run.reliable) publisher_argv.push_back("--reliable");
  if (run.keep_all) publisher_argv.push_back("--keep-all");
  if (run.estop) publisher_argv.push_back("--estop");
  if (run.unknown) publisher_argv.push_back("--unknown");
  std::vector<std::string> recorder_argv = {
      ROVER_BRIDGE_EXE, "record", "--domain", domain, "-o", out->path, "--progress-interval", "1"};
  recorder_argv.insert(recorder_argv.end(), run.recorder_args.begin(), run.recorder_args.end());

  std::unique_ptr<rover::testing::Process> publisher;
  std::unique_ptr<rover::testing::Process> recorder;
  rover::testing::ProcessOptions publisher_options;
  publisher_options.log_path = TempPath("publisher.log");
  rover::testing::ProcessOptions recorder_options;
  recorder_options.log_path = TempPath("recorder.log");
  if (run.estop) {
    // The e-stop is latched before the recorder exists: transient local must bring it.
    publisher = rover::testing::Process::Start(publisher_argv, publisher_options);
    if (!publisher) return ADD_FAILURE() << "cannot start the publisher", false;
    if (!rover::testing::WaitUntil(
            [&] {
              return rover::testing::ReadFile(publisher->log_path()).find("estop published") !=
                     std::string::npos;
            },
            20s)) {
      out->publisher_log = publisher->LogTail();
      return ADD_FAILURE() << "publisher did not publish the e-stop:\n" << out->publisher_log, false;
    }
    recorder = rover::testing::Process::Start(recorder_argv, recorder_options);
  } else {
    recorder = rover::testing::Process::Start(recorder_argv, recorder_options);
    publisher = rover::testing::Process::Start(publisher_argv, publisher_options);
  }
  if (!publisher || !recorder) return ADD_FAILURE() << "cannot start a child process", false;
  const auto publish_time = std::chrono::milliseconds(static_cast<int>(1000.0 * run.count / run.rate_hz));
  // Generous: on a loaded host reliable repairs can stretch the run well past its
  // nominal length (a reader whose history fills behind a missing sample refuses the
  // rest, and the writer sends them again a NACK at a time); the tests check counts,
  // not speed.
  const auto publisher_exit = publisher->Wait(publish_time * 8 + 40s);
  out->publisher_log = rover::testing::ReadFile(publisher->log_path());
  recorder->Signal(SIGINT);
  const auto recorder_exit = recorder->Wait(20s);
  out->recorder_log = rover::testing::ReadFile(recorder->log_path());
  if (publisher_exit != 0) {
    return ADD_FAILURE() << "publisher exit " << publisher_exit.value_or(-1) << ":\n"
                         << out->publisher_log << "\nrecorder:\n"
                         << out->recorder_log,
           false;
  }
  if (recorder_exit != 0) {
    return ADD_FAILURE() << "recorder exit " << recorder_exit.value_or(-1) << ":\n"
                         << out->recorder_log,
           false;
  }
  return true;
}

std::vector<StateMessage> ReadStates(const std::string& path, const std::string& topic) {
  std::vector<StateMessage> out;
  rover::mcap::Reader reader;
  const auto status = reader.Open(path);
  if (!status.ok()) {
    ADD_FAILURE() << path << ": " << status.ToString();
    return {};
  }
  rover::msg::VehicleStatePubSubType support;
  rover::mcap::ReadMessagesOptions options;
  options.topics = {topic};
  bool decode_failed = false;
  const auto read = reader.ReadMessages(options, [&](const rover::mcap::MessageView& view) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(view.message.data_size));
    std::memcpy(payload.data, view.message.data, view.message.data_size);
    payload.length = static_cast<std::uint32_t>(view.message.data_size);
    StateMessage m;
    m.log_time = view.message.log_time;
    m.publish_time = view.message.publish_time;
    if (!support.deserialize(&payload, &m.state)) {
      decode_failed = true;
      return false;
    }
    out.push_back(std::move(m));
    return true;
  });
  if (!read.ok() || decode_failed) {
    ADD_FAILURE() << path << ": "
                  << (decode_failed ? "a VehicleState payload does not decode" : read.ToString());
    return {};
  }
  return out;
}

double MedianSpacing(const std::vector<double>& times) {
  if (times.size() < 2) return 0.0;
  std::vector<double> d;
  for (std::size_t i = 1; i < times.size(); ++i) d.push_back(times[i] - times[i - 1]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

bool HaveNodeReader() {
  return std::filesystem::exists(std::filesystem::path(ROVER_MCAP_NODE_READER_DIR) / "node_modules" /
                                 "@mcap" / "core");
}

void ReadWithNode(const std::string& path, int last, nlohmann::json* json) {
  const std::filesystem::path reader_dir = ROVER_MCAP_NODE_READER_DIR;
  const std::string command = "node '" + (reader_dir / "read_mcap.mjs").string() + "' '" + path +
                              "' --last " + std::to_string(last) + " 2>&1";
  std::string out;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  *json = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(json->is_discarded()) << out;
}

}  // namespace rover::bridge_test
