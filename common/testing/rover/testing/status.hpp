#pragma once
// GoogleTest assertion for the error convention (docs/ERRORS.md): a call that must fail
// fails with the right StatusCode, which the apps' exit status follows
// (rover::cli::ExitCodeFor), and with a message naming what a user has to fix.
//
//   EXPECT_TRUE(rover::testing::FailsWith(LoadConfig(path, &c), StatusCode::kNotFound, path));
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "rover/common/status.hpp"

namespace rover::testing {

[[nodiscard]] inline ::testing::AssertionResult FailsWith(const Status& status, StatusCode code,
                                                          std::string_view what) {
  if (status.ok()) return ::testing::AssertionFailure() << "succeeded, expected " << StatusCodeName(code);
  if (status.code() != code) {
    return ::testing::AssertionFailure()
           << "expected " << StatusCodeName(code) << ", got " << status.ToString();
  }
  if (status.message().find(what) == std::string::npos) {
    return ::testing::AssertionFailure() << "'" << status.message() << "' does not name '" << what << "'";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace rover::testing
