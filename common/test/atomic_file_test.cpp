#include "rover/common/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace rover {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("atomic_file_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(AtomicFile, ReplacesTheContentAndLeavesNoTemporary) {
  const std::string path = (dir_ / "out.png").string();
  ASSERT_TRUE(WriteFileAtomically(path, {'o', 'l', 'd'}).ok());
  const Status s = WriteFileAtomically(path, {'n', 'e', 'w', '!'});
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(ReadAll(path), "new!");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_F(AtomicFile, AMissingDirectoryIsAnIoErrorNamingTheFile) {
  const std::string path = (dir_ / "no_such_dir" / "out.png").string();
  const Status s = WriteFileAtomically(path, {1, 2, 3});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message(), "cannot write " + path + ".tmp");
}

TEST_F(AtomicFile, AFailedRenameKeepsTheOldFileAndRemovesTheTemporary) {
  // A directory in the way of the target: the temporary is written, the rename fails.
  const std::string path = (dir_ / "taken").string();
  std::filesystem::create_directories(dir_ / "taken" / "child");
  const Status s = WriteFileAtomically(path, {1, 2, 3});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message().rfind("cannot rename " + path + ".tmp: ", 0), 0u) << s.message();
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

}  // namespace
}  // namespace rover
