// A second OS process for the DDS layer tests: publishes N ordered commands on a
// test topic over the default (localhost) profile, then waits for the reader to
// acknowledge them all before it exits. Discovery is not symmetric: the writer can
// match the reader before the reader has matched the writer. With --go-signal the
// peer publishes only once the reader's process says its side has matched too
// (SIGUSR1): a burst written inside that window can be left undelivered by Fast DDS
// 2.9 even on a transient-local reader (docs/TOPICS.md "Writing right after a match").
#include <signal.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <thread>

#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

int main(int argc, char** argv) {
  CLI::App app{"DDS layer test peer: publishes N ordered samples"};
  int domain = -1;
  int count = 100;
  std::string topic = "rt/test/ordered";
  double match_timeout_s = 20.0;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--count", count, "samples to publish")->check(CLI::PositiveNumber);
  app.add_option("--topic", topic, "topic name");
  bool go_signal = false;
  app.add_option("--match-timeout", match_timeout_s,
                 "seconds to wait for the reader (and for the go signal)");
  app.add_flag("--go-signal", go_signal,
               "after the match, publish only on SIGUSR1 (the reader has matched too)");
  CLI11_PARSE(app, argc, argv);
  rover::log::Init("dds_test_peer");
  // Blocked before Fast DDS starts its threads, so that they inherit the mask and the
  // signal stays pending for sigtimedwait, however early it comes.
  sigset_t go;
  sigemptyset(&go);
  sigaddset(&go, SIGUSR1);
  if (go_signal) pthread_sigmask(SIG_BLOCK, &go, nullptr);

  ROVER_LOG_INFO("starting");
  rover::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "dds_test_peer";
  auto participant_created = rover::dds::Participant::Create(options);
  if (!participant_created.ok()) {
    ROVER_LOG_ERROR("{}", participant_created.status().message());
    return 1;
  }
  auto participant = std::move(participant_created).value();
  rover::topics::TopicSpec spec{
      "",
      rover::topics::kRoverCmd.type_name,
      {rover::topics::Reliability::kReliable, rover::topics::Durability::kTransientLocal, count, 0.0}};
  spec.name = topic;
  auto writer_created =
      rover::dds::Writer<rover::msg::BodyTwistCommandPubSubType>::Create(*participant, spec);
  if (!writer_created.ok()) {
    ROVER_LOG_ERROR("{}", writer_created.status().message());
    return 1;
  }
  auto writer = std::move(writer_created).value();
  const auto timeout = std::chrono::milliseconds(static_cast<int>(match_timeout_s * 1000));
  if (!writer->WaitForReaders(1, timeout)) {
    ROVER_LOG_ERROR("no reader matched within {} s", match_timeout_s);
    return 3;
  }
  ROVER_LOG_INFO("reader matched");
  if (go_signal) {
    const auto whole_s = static_cast<time_t>(match_timeout_s);
    const timespec wait{whole_s, static_cast<long>((match_timeout_s - static_cast<double>(whole_s)) * 1e9)};
    if (sigtimedwait(&go, nullptr, &wait) != SIGUSR1) {
      ROVER_LOG_ERROR("no go signal within {} s", match_timeout_s);
      return 3;
    }
  }
  for (int i = 1; i <= count; ++i) {
    rover::msg::BodyTwistCommand cmd;
    cmd.vehicle_id("test");
    cmd.seq(static_cast<uint64_t>(i));
    cmd.stamp_ns(i);
    cmd.twist().linear_mps().x(0.001 * i);
    cmd.enable(true);
    if (!writer->Write(cmd)) {
      ROVER_LOG_ERROR("write {} failed", i);
      return 4;
    }
  }
  // Reliable delivery: wait until every sample is acknowledged before leaving.
  if (writer->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(20, 0)) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    ROVER_LOG_ERROR("the reader did not acknowledge all {} samples within 20 s", count);
    return 5;
  }
  ROVER_LOG_INFO("published {} samples", count);
  return 0;
}
