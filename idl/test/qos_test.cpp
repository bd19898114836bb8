#include "rover/dds/qos.hpp"

#include <gtest/gtest.h>

namespace rover {
namespace {
namespace fdds = eprosima::fastdds::dds;

TEST(DdsQos, KindsMapBothWays) {
  for (const auto r : {topics::Reliability::kReliable, topics::Reliability::kBestEffort}) {
    EXPECT_EQ(dds::FromFastDds(dds::ToFastDds(r)), r);
  }
  for (const auto d : {topics::Durability::kVolatile, topics::Durability::kTransientLocal,
                       topics::Durability::kTransient, topics::Durability::kPersistent}) {
    EXPECT_EQ(dds::FromFastDds(dds::ToFastDds(d)), d);
  }
  EXPECT_EQ(dds::ToFastDds(topics::Reliability::kBestEffort), fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(dds::ToFastDds(topics::Durability::kTransientLocal), fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(dds::ToFastDds(topics::Durability::kPersistent), fdds::PERSISTENT_DURABILITY_QOS);
}

TEST(DdsQos, SpecsBecomeEndpointQos) {
  const fdds::DataWriterQos truth = dds::WriterQos(topics::kSimTruth.qos);
  EXPECT_EQ(truth.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(truth.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(truth.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(truth.history().depth, topics::kSimTruth.qos.history_depth);
  EXPECT_EQ(truth.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0.1));

  const fdds::DataReaderQos estop = dds::ReaderQos(topics::kEstop.qos);
  EXPECT_EQ(estop.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(estop.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(estop.history().depth, 1);

  const fdds::DataReaderQos cmd = dds::ReaderQos(topics::kRoverCmd.qos);
  EXPECT_EQ(cmd.deadline().period, eprosima::fastrtps::Duration_t(topics::kRoverCmd.qos.deadline_s));
  EXPECT_EQ(dds::ReaderQos(topics::kState.qos).reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
}

}  // namespace
}  // namespace rover
