#include "rover/common/file.hpp"

#include <sys/stat.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace rover {
namespace {

class File : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("file_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(File, ReplacesTheContentAndLeavesNoTemporary) {
  const std::string path = (dir_ / "out.png").string();
  ASSERT_TRUE(WriteFileAtomically(path, {'o', 'l', 'd'}).ok());
  const Status s = WriteFileAtomically(path, {'n', 'e', 'w', '!'});
  ASSERT_TRUE(s.ok()) << s.ToString();
  const auto read = ReadFile(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(*read, "new!");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_F(File, AMissingDirectoryIsAnIoErrorNamingTheFile) {
  const std::string path = (dir_ / "no_such_dir" / "out.png").string();
  const Status s = WriteFileAtomically(path, {1, 2, 3});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message(), path + ".tmp: cannot create (No such file or directory)");
}

TEST_F(File, AFailedRenameKeepsTheOldFileAndRemovesTheTemporary) {
  // A directory in the way of the target: the temporary is written, the rename fails.
  const std::string path = (dir_ / "taken").string();
  std::filesystem::create_directories(dir_ / "taken" / "child");
  const Status s = WriteFileAtomically(path, {1, 2, 3});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_EQ(s.message().rfind("cannot rename " + path + ".tmp to " + path + " (", 0), 0u) << s.message();
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST_F(File, TheModeIsAppliedWhateverTheUmask) {
  const std::string path = (dir_ / "key.pem").string();
  const mode_t old_umask = ::umask(0);  // the most permissive umask: the mode alone decides
  const Status s = WriteFileAtomically(path, std::string_view("secret"), 0600);
  ::umask(old_umask);
  ASSERT_TRUE(s.ok()) << s.message();
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
}

TEST_F(File, APlantedSymlinkAtTheTemporaryIsNeverFollowed) {
  const std::string path = (dir_ / "key.pem").string();
  const std::string victim = (dir_ / "victim").string();
  std::ofstream(victim) << "untouched";
  std::filesystem::create_symlink(victim, path + ".tmp");
  const Status s = WriteFileAtomically(path, std::string_view("secret"), 0600);
  ASSERT_TRUE(s.ok()) << s.message();
  std::ifstream in(victim);
  std::stringstream victim_text;
  victim_text << in.rdbuf();
  EXPECT_EQ(victim_text.str(), "untouched");
  EXPECT_FALSE(std::filesystem::is_symlink(path));
  std::ifstream written(path);
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_EQ(text.str(), "secret");
}

TEST_F(File, ReadsBinaryBytesWhole) {
  const std::string path = (dir_ / "bytes").string();
  const std::string bytes("a\0b\nc", 5);
  ASSERT_TRUE(WriteFileAtomically(path, bytes).ok());
  const auto read = ReadFile(path);
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(*read, bytes);
}

TEST_F(File, AMissingFileIsNotFoundNamingIt) {
  const std::string path = (dir_ / "absent.toml").string();
  const auto read = ReadFile(path);
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(read.status().message(), path + ": missing (No such file or directory)");
}

TEST_F(File, ADirectoryIsUnreadable) {
  const auto read = ReadFile(dir_.string());
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.status().code(), StatusCode::kIoError);
  EXPECT_EQ(read.status().message(), dir_.string() + ": unreadable (Is a directory)");
}

}  // namespace
}  // namespace rover
