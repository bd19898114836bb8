#include "rover/common/status.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace rover {
namespace {

Result<int> ParsePositive(int v) {
  if (v <= 0)
    return Status(StatusCode::kInvalidArgument, "expected a positive value, got " + std::to_string(v));
  return v;
}

TEST(Status, OkAndErrorRead) {
  EXPECT_TRUE(Status::Ok().ok());
  EXPECT_EQ(Status::Ok().ToString(), "ok");
  const Status s(StatusCode::kNotFound, "course 'moon' is not built in");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.ToString(), "not found: course 'moon' is not built in");
}

TEST(Result, HoldsAValueOrTheReason) {
  auto good = ParsePositive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  auto bad = ParsePositive(-2);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(bad.status().message(), "expected a positive value, got -2");
}

TEST(Result, MoveOnlyValues) {
  Result<std::unique_ptr<int>> r(std::make_unique<int>(7));
  ASSERT_TRUE(r.ok());
  std::unique_ptr<int> p = std::move(r).value();
  EXPECT_EQ(*p, 7);
}

TEST(Result, AnOkStatusIsNotAValue) {
  Result<int> r{Status::Ok()};
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInternal);
}

TEST(RoverCheckDeathTest, AbortsWithTheCondition) {
  EXPECT_DEATH(ROVER_CHECK(1 + 1 == 3, "arithmetic"), "precondition failed: 1 \\+ 1 == 3: arithmetic");
}

}  // namespace
}  // namespace rover
