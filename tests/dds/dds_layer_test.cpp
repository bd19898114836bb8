// The DDS layer between real OS processes, on the default localhost profile.
#include <arpa/inet.h>
#include <dirent.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover {
namespace {

using namespace std::chrono_literals;

TEST(DdsTwoProcess, DeliversOrderedSamplesOverTheDefaultProfile) {
  const int domain = testing::FreshDomainId();
  constexpr int kCount = 500;
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "dds_layer_test";
  auto participant_created = dds::Participant::Create(options);
  ASSERT_TRUE(participant_created.ok()) << participant_created.status().message();
  auto participant = std::move(participant_created).value();

  std::mutex mutex;
  std::vector<uint64_t> seqs;
  topics::TopicSpec spec{"rt/test/ordered",
                         topics::kRoverCmd.type_name,
                         {topics::Reliability::kReliable, topics::Durability::kTransientLocal, kCount, 0}};
  auto reader_created = dds::Reader<msg::BodyTwistCommandPubSubType>::Create(
      *participant, spec, [&](const msg::BodyTwistCommand& cmd, const dds::SampleMeta& meta) {
        EXPECT_GT(meta.reception_timestamp_ns, 0);
        std::lock_guard<std::mutex> lock(mutex);
        seqs.push_back(cmd.seq());
      });
  ASSERT_TRUE(reader_created.ok()) << reader_created.status().message();
  auto reader = std::move(reader_created).value();

  auto peer = testing::Process::Start({ROVER_DDS_TEST_PEER, "--domain", std::to_string(domain), "--count",
                                       std::to_string(kCount), "--go-signal"});
  ASSERT_TRUE(peer);
  // Both sides matched before the burst (the peer's header says why).
  ASSERT_TRUE(reader->WaitForWriters(1, 20s)) << peer->LogTail();
  peer->Signal(SIGUSR1);
  const bool all = testing::WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return seqs.size() >= kCount;
      },
      30s);
  const auto code = peer->Wait(15s);
  ASSERT_TRUE(all) << "received " << seqs.size() << " of " << kCount << "\n" << peer->LogTail();
  ASSERT_TRUE(code.has_value()) << peer->LogTail();
  EXPECT_EQ(*code, 0) << peer->LogTail();
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(seqs.size(), static_cast<std::size_t>(kCount));
  for (int i = 0; i < kCount; ++i) ASSERT_EQ(seqs[static_cast<std::size_t>(i)], static_cast<uint64_t>(i + 1));
  EXPECT_EQ(reader->CallbackErrors(), 0u);
}

// The socket inodes this process holds (from /proc/self/fd).
std::vector<std::string> OwnSocketInodes() {
  std::vector<std::string> inodes;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return inodes;
  while (dirent* e = readdir(dir)) {
    char target[256] = {};
    const std::string path = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
    if (n <= 0) continue;
    const std::string t(target, static_cast<std::size_t>(n));
    if (t.rfind("socket:[", 0) == 0) inodes.push_back(t.substr(8, t.size() - 9));
  }
  closedir(dir);
  return inodes;
}

struct SocketRow {
  std::string table;
  std::string local_address;  // dotted or "v6:<hex>"
  std::string inode;
};

std::vector<SocketRow> SocketTable(const std::string& table) {
  std::vector<SocketRow> rows;
  std::ifstream in("/proc/self/net/" + table);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string sl, local, remote, st, queues, tr, retr, uid, timeout, inode;
    ss >> sl >> local >> remote >> st >> queues >> tr >> retr >> uid >> timeout >> inode;
    const std::string hex_addr = local.substr(0, local.find(':'));
    SocketRow row{table, "", inode};
    if (hex_addr.size() == 8) {
      in_addr addr{};
      addr.s_addr = static_cast<in_addr_t>(std::stoul(hex_addr, nullptr, 16));
      row.local_address = inet_ntoa(addr);
    } else {
      row.local_address = "v6:" + hex_addr;
    }
    rows.push_back(row);
  }
  return rows;
}

TEST(DdsLocalhostProfile, OpensNoSocketOnANonLoopbackAddress) {
  dds::ParticipantOptions options;
  options.domain_id = testing::FreshDomainId();
  auto participant_created = dds::Participant::Create(options);
  ASSERT_TRUE(participant_created.ok()) << participant_created.status().message();
  auto participant = std::move(participant_created).value();
  auto writer_created = dds::Writer<msg::VehicleStatePubSubType>::Create(*participant, topics::kState);
  ASSERT_TRUE(writer_created.ok()) << writer_created.status().message();
  auto writer = std::move(writer_created).value();
  auto reader_created = dds::Reader<msg::VehicleStatePubSubType>::Create(
      *participant, topics::kState, [](const msg::VehicleState&, const dds::SampleMeta&) {});
  ASSERT_TRUE(reader_created.ok()) << reader_created.status().message();
  auto reader = std::move(reader_created).value();
  std::this_thread::sleep_for(500ms);  // let discovery open whatever it opens

  const auto inodes = OwnSocketInodes();
  int inet_sockets = 0;
  for (const char* table : {"udp", "udp6", "tcp", "tcp6"}) {
    for (const auto& row : SocketTable(table)) {
      if (std::find(inodes.begin(), inodes.end(), row.inode) == inodes.end()) continue;
      ++inet_sockets;
      EXPECT_EQ(row.local_address, "127.0.0.1")
          << table << " socket (inode " << row.inode << ") bound to " << row.local_address;
    }
  }
  // The profile must actually use UDP on loopback (else this test proves nothing).
  EXPECT_GT(inet_sockets, 0);
}

TEST(DdsParticipant, RejectsBadNetworkOptionsWithAClearError) {
  dds::ParticipantOptions options;
  options.domain_id = testing::FreshDomainId();
  options.mode = dds::NetworkMode::kNetwork;
  options.peers = {"not-an-address"};
  const auto bad_peer = dds::Participant::Create(options);
  ASSERT_FALSE(bad_peer.ok());
  EXPECT_EQ(bad_peer.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_peer.status().message().find("not-an-address"), std::string::npos)
      << bad_peer.status().message();

  options.mode = dds::NetworkMode::kProfile;
  options.profile_file = "/nonexistent/profile.xml";
  const auto bad_profile = dds::Participant::Create(options);
  ASSERT_FALSE(bad_profile.ok());
  EXPECT_EQ(bad_profile.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_profile.status().message().find("/nonexistent/profile.xml"), std::string::npos)
      << bad_profile.status().message();
}

TEST(DdsReader, AThrowingCallbackIsCountedAndNeverEscapes) {
  dds::ParticipantOptions options;
  options.domain_id = testing::FreshDomainId();
  auto participant_created = dds::Participant::Create(options);
  ASSERT_TRUE(participant_created.ok()) << participant_created.status().message();
  auto participant = std::move(participant_created).value();
  topics::TopicSpec spec{"rt/test/throwing",
                         topics::kRoverCmd.type_name,
                         {topics::Reliability::kReliable, topics::Durability::kVolatile, 10, 0}};
  auto reader_created = dds::Reader<msg::BodyTwistCommandPubSubType>::Create(
      *participant, spec,
      [](const msg::BodyTwistCommand&, const dds::SampleMeta&) { throw std::runtime_error("boom"); });
  ASSERT_TRUE(reader_created.ok()) << reader_created.status().message();
  auto reader = std::move(reader_created).value();
  auto writer_created = dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, spec);
  ASSERT_TRUE(writer_created.ok()) << writer_created.status().message();
  auto writer = std::move(writer_created).value();
  ASSERT_TRUE(writer->WaitForReaders(1, 10s));
  msg::BodyTwistCommand cmd;
  for (int i = 0; i < 3; ++i) writer->Write(cmd);
  EXPECT_TRUE(testing::WaitUntil([&] { return reader->CallbackErrors() == 3; }, 10s));
}

}  // namespace
}  // namespace rover
