// Which samples the raw reader counts as lost when Fast DDS rejects them at the reader's
// resource limits (rover/dds/raw_reader.hpp): the recorder's loss record must not
// count a sample the reliable protocol delivers after all.
#include "rover/dds/raw_reader.hpp"

#include <gtest/gtest.h>

namespace rover::dds {
namespace {
namespace fdds = eprosima::fastdds::dds;

TEST(RawReaderRejection, AReliableReaderGetsASampleRefusedForWantOfRoomAgain) {
  EXPECT_FALSE(RejectionLosesTheSample(fdds::RELIABLE_RELIABILITY_QOS, fdds::REJECTED_BY_SAMPLES_LIMIT));
  EXPECT_FALSE(
      RejectionLosesTheSample(fdds::RELIABLE_RELIABILITY_QOS, fdds::REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT));
}

TEST(RawReaderRejection, TheInstancesLimitLosesTheSampleOnEitherReliability) {
  EXPECT_TRUE(RejectionLosesTheSample(fdds::RELIABLE_RELIABILITY_QOS, fdds::REJECTED_BY_INSTANCES_LIMIT));
  EXPECT_TRUE(RejectionLosesTheSample(fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::REJECTED_BY_INSTANCES_LIMIT));
}

TEST(RawReaderRejection, ABestEffortReaderLosesEveryRefusedSample) {
  EXPECT_TRUE(RejectionLosesTheSample(fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::REJECTED_BY_SAMPLES_LIMIT));
  EXPECT_TRUE(RejectionLosesTheSample(fdds::BEST_EFFORT_RELIABILITY_QOS,
                                      fdds::REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT));
}

TEST(RawReaderRejection, NotRejectedIsNoLoss) {
  EXPECT_FALSE(RejectionLosesTheSample(fdds::RELIABLE_RELIABILITY_QOS, fdds::NOT_REJECTED));
  EXPECT_FALSE(RejectionLosesTheSample(fdds::BEST_EFFORT_RELIABILITY_QOS, fdds::NOT_REJECTED));
}

}  // namespace
}  // namespace rover::dds
