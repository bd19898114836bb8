// The keystore as a participant will use it: what init + create-enclave write
// verifies, and each way an enclave can go bad is reported against the right file.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rover/security/keystore.hpp"

namespace rover::security {
namespace {
namespace fs = std::filesystem;

constexpr int64_t kDayS = 86400;

class Keystore : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("roverlink_keystore_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    now_ = static_cast<int64_t>(std::time(nullptr));
    ASSERT_TRUE(Init(dir_.string()).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  Status Init(const std::string& where) {
    InitOptions o;
    o.ca_validity = {now_ - 60, now_ + 10 * kDayS};
    return InitKeystore(where, o);
  }
  Status Create(const std::string& where, const std::string& name, const std::string& role, Validity v) {
    EnclaveOptions o;
    const auto rules = RoleRules(role);
    EXPECT_TRUE(rules.ok()) << rules.status().message();
    if (rules.ok()) o.rules = *rules;
    o.validity = v;
    return CreateEnclave(where, name, o);
  }
  Validity Valid() const { return {now_ - 60, now_ + kDayS}; }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static bool Mentions(const std::vector<Problem>& problems, const std::string& file,
                       const std::string& words) {
    for (const auto& p : problems) {
      if (p.file == file && p.reason.find(words) != std::string::npos) return true;
    }
    return false;
  }

  fs::path dir_;
  int64_t now_ = 0;
};

// A keystore without its CAs: the error names the file, why it cannot be read, and
// what to do; nothing is created.
TEST_F(Keystore, MissingCaFilesNameTheFileAndTheCure) {
  const fs::path empty = dir_ / "not_initialised";
  fs::create_directories(empty);
  const Status no_cert = Create(empty.string(), "operator", "operator", Valid());
  ASSERT_FALSE(no_cert.ok());
  EXPECT_EQ(no_cert.code(), StatusCode::kNotFound);
  EXPECT_EQ(no_cert.message(), (empty / "public" / "identity_ca.cert.pem").string() +
                                   ": missing (No such file or directory) (run rover-keystore init)");
  EXPECT_FALSE(fs::exists(empty / "enclaves"));
  // The certificate present, its key gone.
  fs::remove(dir_ / "private" / "permissions_ca.key.pem");
  const Status no_key = ResignGovernance(dir_.string());
  ASSERT_FALSE(no_key.ok());
  EXPECT_EQ(no_key.code(), StatusCode::kNotFound);
  EXPECT_EQ(no_key.message(),
            (dir_ / "private" / "permissions_ca.key.pem").string() + ": missing (No such file or directory)");
}

TEST_F(Keystore, CreatedEnclaveVerifiesAndHasTheSros2Layout) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "/operator");
  for (const auto& p : {f.identity_ca, f.cert, f.key, f.permissions_ca, f.governance, f.permissions}) {
    EXPECT_TRUE(fs::exists(p)) << p;
  }
  const auto problems = VerifyEnclave(f, now_);
  for (const auto& p : problems) ADD_FAILURE() << p.file << ": " << p.reason;
  EXPECT_EQ(ListEnclaves(dir_.string()), std::vector<std::string>{"operator"});
}

TEST_F(Keystore, PrivateKeysAreOwnerOnly) {
  ASSERT_TRUE(Create(dir_.string(), "vehicle", "vehicle", Valid()).ok());
  for (const auto& p :
       {EnclavePaths(dir_.string(), "vehicle").key, (dir_ / "private/identity_ca.key.pem").string(),
        (dir_ / "private/permissions_ca.key.pem").string()}) {
    struct stat st {};
    ASSERT_EQ(::stat(p.c_str(), &st), 0) << p;
    EXPECT_EQ(st.st_mode & 0777, 0600u) << p;
  }
}

TEST_F(Keystore, EveryDirectoryLevelGetsItsModeWhateverTheUmask) {
  const mode_t old_umask = ::umask(002);  // a group-sharing desktop's default
  const fs::path fresh = dir_ / "shared" / "ks";
  const Status init = Init(fresh.string());
  const Status created = Create(fresh.string(), "rover1/vehicle", "vehicle", Valid());
  ::umask(old_umask);
  ASSERT_TRUE(init.ok()) << init.message();
  ASSERT_TRUE(created.ok()) << created.message();
  for (const fs::path& d : {dir_ / "shared", fresh, fresh / "enclaves", fresh / "enclaves/rover1",
                            fresh / "enclaves/rover1/vehicle", fresh / "private", fresh / "public"}) {
    struct stat st {};
    ASSERT_EQ(::stat(d.c_str(), &st), 0) << d;
    EXPECT_EQ(st.st_mode & 022, 0u) << d << " is writable by group or others";
  }
  struct stat key {};
  ASSERT_EQ(::stat(EnclavePaths(fresh.string(), "rover1/vehicle").key.c_str(), &key), 0);
  EXPECT_EQ(key.st_mode & 0777, 0600u);
}

TEST_F(Keystore, AKeyOthersCanReadOrAnEnclaveOthersCanWriteIsRefused) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "operator");
  ASSERT_TRUE(VerifyEnclave(f, now_).empty());
  ASSERT_EQ(::chmod(f.key.c_str(), 0644), 0);
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.key, "readable by group or others (mode 644)"));
  ASSERT_EQ(::chmod(f.key.c_str(), 0600), 0);
  ASSERT_EQ(::chmod(f.dir.c_str(), 0777), 0);
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.dir, "writable by group or others"));
  ASSERT_EQ(::chmod(f.dir.c_str(), 0755), 0);
  EXPECT_TRUE(VerifyEnclave(f, now_).empty());
}

TEST_F(Keystore, PermissionsGrantTheRoleTopicsToTheCertificateSubject) {
  ASSERT_TRUE(Create(dir_.string(), "monitor", "monitor", Valid()).ok());
  const std::string xml = Slurp(EnclavePaths(dir_.string(), "monitor").dir + "/permissions.xml");
  EXPECT_NE(xml.find("<subject_name>CN=monitor,O=roverlink</subject_name>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<topic>rt/rover/state</topic>"), std::string::npos);
  EXPECT_EQ(xml.find("<publish>"), std::string::npos) << "a monitor publishes nothing";
  EXPECT_NE(xml.find("<default>DENY</default>"), std::string::npos);
}

TEST_F(Keystore, SimulatorTruthIsPublishedByTheVehicleAndReadByTheViews) {
  // rt/rover/sim/truth (the simulator's ground truth): the vehicle writes it; operator,
  // monitor, recorder and live read it (the last two read every topic).
  for (const char* role : {"vehicle", "operator", "monitor"}) {
    ASSERT_TRUE(Create(dir_.string(), role, role, Valid()).ok()) << role;
    const std::string xml = Slurp(EnclavePaths(dir_.string(), role).dir + "/permissions.xml");
    const auto truth = xml.find("<topic>rt/rover/sim/truth</topic>");
    ASSERT_NE(truth, std::string::npos) << role;
    const auto subscribe = xml.find("<subscribe>");
    ASSERT_NE(subscribe, std::string::npos) << role;
    // The vehicle's grant lists it under <publish> (before <subscribe>), the views' under <subscribe>.
    if (std::string(role) == "vehicle") {
      EXPECT_LT(truth, subscribe) << xml;
      EXPECT_EQ(xml.find("<topic>rt/rover/sim/truth</topic>", subscribe), std::string::npos) << xml;
    } else {
      EXPECT_GT(truth, subscribe) << xml;
    }
  }
  const auto recorder = RoleRules("recorder");
  ASSERT_TRUE(recorder.ok());
  EXPECT_EQ(recorder->subscribe, std::vector<std::string>{"*"});
  const auto live = RoleRules("live");
  ASSERT_TRUE(live.ok());
  EXPECT_EQ(live->subscribe, std::vector<std::string>{"*"});
  const auto unknown = RoleRules("pilot");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(unknown.status().message(),
            "unknown role 'pilot' (operator, vehicle, plant, recorder, live, player, monitor)");
}

TEST_F(Keystore, TamperedPermissionsFailTheSignature) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "operator");
  std::string text = Slurp(f.permissions);
  const auto at = text.find("rt/rover/state");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "rt/rover/cmd__");
  std::ofstream(f.permissions) << text;
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.permissions, "signature does not verify"));
}

TEST_F(Keystore, ExpiredAndNotYetValidCertificatesAreNamed) {
  ASSERT_TRUE(Create(dir_.string(), "old", "operator", {now_ - 3 * kDayS, now_ - 2 * kDayS}).ok());
  const auto old = EnclavePaths(dir_.string(), "old");
  const auto problems = VerifyEnclave(old, now_);
  EXPECT_TRUE(Mentions(problems, old.cert, "expired")) << problems.size();
  EXPECT_TRUE(Mentions(problems, old.permissions, "expired"));
  ASSERT_TRUE(Create(dir_.string(), "future", "operator", {now_ + kDayS, now_ + 2 * kDayS}).ok());
  const auto future = EnclavePaths(dir_.string(), "future");
  EXPECT_TRUE(Mentions(VerifyEnclave(future, now_), future.cert, "not valid before"));
  EXPECT_TRUE(VerifyEnclave(future, now_ + kDayS + 10).empty());
}

TEST_F(Keystore, CertificateFromAnotherCaIsNotAccepted) {
  const fs::path other = dir_.string() + "_other";
  fs::remove_all(other);
  ASSERT_TRUE(Init(other.string()).ok());
  ASSERT_TRUE(Create(other.string(), "operator", "operator", Valid()).ok());
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "operator");
  const auto o = EnclavePaths(other.string(), "operator");
  fs::copy_file(o.cert, f.cert, fs::copy_options::overwrite_existing);
  fs::copy_file(o.key, f.key, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.cert, "not issued by the identity CA"));
  // Permissions signed by the other keystore's permissions CA do not verify either.
  fs::copy_file(o.permissions, f.permissions, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.permissions, "signature does not verify"));
  fs::remove_all(other);
}

TEST_F(Keystore, MissingFilesAndForeignKeysAreNamed) {
  ASSERT_TRUE(Create(dir_.string(), "a", "operator", Valid()).ok());
  ASSERT_TRUE(Create(dir_.string(), "b", "operator", Valid()).ok());
  const auto a = EnclavePaths(dir_.string(), "a");
  fs::copy_file(EnclavePaths(dir_.string(), "b").key, a.key, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(Mentions(VerifyEnclave(a, now_), a.key, "does not belong"));
  fs::remove(a.governance);
  EXPECT_TRUE(Mentions(VerifyEnclave(a, now_), a.governance, "missing"));
  const auto none = EnclavePaths(dir_.string(), "nobody");
  EXPECT_TRUE(Mentions(VerifyEnclave(none, now_), none.dir, "missing enclave directory"));
}

TEST_F(Keystore, InitRefusesToReplaceCas) {
  const auto status = Init(dir_.string());
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("refusing"), std::string::npos) << status.message();
}

TEST(KeystoreTime, UtcRoundTrips) {
  EXPECT_EQ(*ParseUtc("1970-01-01T00:00:00"), 0);
  EXPECT_EQ(FormatUtc(*ParseUtc("2026-12-15T06:40:01")), "2026-12-15T06:40:01");
  // One second before the epoch is a date like any other, not an error value.
  EXPECT_EQ(*ParseUtc("1969-12-31T23:59:59Z"), -1);
  const auto bad = ParseUtc("2026-12-15");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), StatusCode::kParseError);
  EXPECT_EQ(bad.status().message(), "'2026-12-15' is not YYYY-MM-DDTHH:MM:SS (UTC)");
}

}  // namespace
}  // namespace rover::security
