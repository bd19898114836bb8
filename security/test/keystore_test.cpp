// The keystore as a participant will use it: what init + create-enclave write
// verifies, and each way an enclave can go bad is reported against the right file.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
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
  const auto grant = ReadGrant(EnclavePaths(dir_.string(), "monitor"), now_);
  ASSERT_TRUE(grant.ok()) << grant.status().message();
  const auto described = DescribeEnclave(EnclavePaths(dir_.string(), "monitor"), now_);
  ASSERT_TRUE(described.ok());
  EXPECT_EQ(grant->subject, "CN=monitor,OU=" + described->serial_hex + ",O=roverlink");
  EXPECT_TRUE(grant->MaySubscribe("rt/rover/state"));
  EXPECT_FALSE(grant->MaySubscribe("rt/rover/cmd"));
  for (const char* topic : {"rt/rover/state", "rt/rover/cmd", "rt/anything"}) {
    EXPECT_FALSE(grant->MayPublish(topic)) << "a monitor publishes nothing: " << topic;
  }
  EXPECT_FALSE(grant->default_allow);
  // The deny rule comes first and names every guarded topic.
  ASSERT_EQ(grant->rules.size(), 2u);
  EXPECT_FALSE(grant->rules[0].allow);
  EXPECT_EQ(grant->rules[0].publish, GuardedTopics());
  EXPECT_TRUE(grant->rules[1].allow);
}

// Every role publishes only what it names, and a topic that moves the rover or feeds
// its estimate only when it names that topic exactly.
TEST_F(Keystore, RolesGetLeastPrivilegeAndWildcardsNeverGrantAGuardedTopic) {
  const std::vector<std::string> guarded = GuardedTopics();
  const std::map<std::string, std::set<std::string>> may_publish_guarded = {
      {"operator", {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop"}},
      {"vehicle", {"rt/rover/wheel_cmd"}},
      {"plant", {"rt/rover/sensors"}},
      {"sim", {"rt/rover/sensors"}},
      {"recorder", {}},
      {"live", {}},
      {"player", {}},
      {"monitor", {}}};
  for (const auto& [role, allowed] : may_publish_guarded) {
    ASSERT_TRUE(Create(dir_.string(), role, role, Valid()).ok()) << role;
    const auto grant = ReadGrant(EnclavePaths(dir_.string(), role), now_);
    ASSERT_TRUE(grant.ok()) << role << ": " << grant.status().message();
    for (const auto& topic : guarded) {
      EXPECT_EQ(grant->MayPublish(topic), allowed.count(topic) > 0) << role << " publishing " << topic;
    }
  }
  // The live server reads the views, not the commands or the plant's topics.
  const auto live = ReadGrant(EnclavePaths(dir_.string(), "live"), now_);
  ASSERT_TRUE(live.ok());
  EXPECT_TRUE(live->MaySubscribe("rt/rover/state"));
  EXPECT_TRUE(live->MaySubscribe("rt/rover/dashboard/compressed"));
  EXPECT_TRUE(live->MayPublish("rt/rover/scene/update"));
  for (const auto& topic : guarded) EXPECT_FALSE(live->MaySubscribe(topic)) << topic;
  // The player replays the views.
  const auto player = ReadGrant(EnclavePaths(dir_.string(), "player"), now_);
  ASSERT_TRUE(player.ok());
  EXPECT_TRUE(player->MayPublish("rt/rover/state"));
  EXPECT_FALSE(player->MaySubscribe("rt/rover/state"));

  EnclaveOptions wide;
  wide.validity = Valid();
  wide.rules.publish = {"rt/rover/*", "*"};
  ASSERT_TRUE(CreateEnclave(dir_.string(), "wide", wide).ok());
  const auto w = ReadGrant(EnclavePaths(dir_.string(), "wide"), now_);
  ASSERT_TRUE(w.ok());
  EXPECT_TRUE(w->MayPublish("rt/rover/state"));
  EXPECT_TRUE(w->MayPublish("rt/odom"));
  for (const auto& topic : guarded) EXPECT_FALSE(w->MayPublish(topic)) << "a wildcard granted " << topic;
  wide.rules.publish.push_back("rt/rover/estop");
  ASSERT_TRUE(CreateEnclave(dir_.string(), "wide", wide).ok());
  const auto named = ReadGrant(EnclavePaths(dir_.string(), "wide"), now_);
  ASSERT_TRUE(named.ok());
  EXPECT_TRUE(named->MayPublish("rt/rover/estop")) << "named exactly";
  EXPECT_FALSE(named->MayPublish("rt/rover/cmd"));
}

// Revocation: the identity CA's CRL gains the serial, every enclave gets the CRL, the
// revoked enclave fails its own check and the others still pass.
TEST_F(Keystore, ARevokedCertificateIsRefusedAndTheCrlReachesEveryEnclave) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  ASSERT_TRUE(Create(dir_.string(), "vehicle", "vehicle", Valid()).ok());
  const auto op = EnclavePaths(dir_.string(), "operator");
  const auto vehicle = EnclavePaths(dir_.string(), "vehicle");
  ASSERT_TRUE(fs::exists(op.crl)) << "init issues an empty CRL";
  ASSERT_TRUE(ListRevocations(dir_.string()).ok());
  EXPECT_TRUE(ListRevocations(dir_.string())->empty());

  Revocation revoked;
  ASSERT_TRUE(RevokeEnclave(dir_.string(), "operator", now_, &revoked).ok());
  const auto described = DescribeEnclave(op, now_);
  ASSERT_TRUE(described.ok());
  EXPECT_EQ(revoked.serial_hex, described->serial_hex);
  EXPECT_TRUE(described->revoked);
  EXPECT_TRUE(
      Mentions(VerifyEnclave(op, now_), op.cert, "certificate revoked (serial " + revoked.serial_hex));
  EXPECT_TRUE(VerifyEnclave(vehicle, now_).empty());
  EXPECT_EQ(Slurp(vehicle.crl), Slurp(op.crl));
  const auto listed = ListRevocations(dir_.string());
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ(listed->front().serial_hex, revoked.serial_hex);
  // Revoking again adds nothing.
  ASSERT_TRUE(RevokeEnclave(dir_.string(), "operator", now_).ok());
  EXPECT_EQ(ListRevocations(dir_.string())->size(), 1u);
}

// Rotation: a new serial, and the certificate it replaces (with its grant) revoked:
// a stolen copy of the old enclave fails as soon as it holds the new CRL.
TEST_F(Keystore, RotationChangesTheSerialAndRevokesTheOldCertificate) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "operator");
  const std::string old_serial = DescribeEnclave(f, now_)->serial_hex;
  const fs::path stolen_root = dir_ / "stolen";
  fs::create_directories(stolen_root / "enclaves");
  fs::copy(f.dir, stolen_root / "enclaves" / "operator", fs::copy_options::recursive);
  const auto stolen = EnclavePaths(stolen_root.string(), "operator");
  ASSERT_TRUE(VerifyEnclave(stolen, now_).empty());

  EnclaveOptions narrower;
  narrower.validity = Valid();
  narrower.now_unix_s = now_;
  narrower.rules.publish = {"rt/rover/estop"};
  narrower.rules.subscribe = {"rt/rover/state"};
  ASSERT_TRUE(CreateEnclave(dir_.string(), "operator", narrower).ok());
  const auto rotated = DescribeEnclave(f, now_);
  ASSERT_TRUE(rotated.ok());
  EXPECT_NE(rotated->serial_hex, old_serial);
  EXPECT_FALSE(rotated->revoked);
  EXPECT_FALSE(rotated->grant.MayPublish("rt/rover/cmd")) << "the grant narrowed";
  EXPECT_TRUE(VerifyEnclave(f, now_).empty());
  const auto listed = ListRevocations(dir_.string());
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ(listed->front().serial_hex, old_serial);
  fs::copy_file(f.crl, stolen.crl, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(Mentions(VerifyEnclave(stolen, now_), stolen.cert, "certificate revoked"));
}

// The grant of a replaced certificate names that certificate's subject (its serial is
// in it): kept beside the new key, it grants nothing.
TEST_F(Keystore, AnOlderGrantMatchesNoLaterCertificate) {
  ASSERT_TRUE(Create(dir_.string(), "live", "live", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "live");
  const std::string wider = Slurp(f.permissions);
  ASSERT_TRUE(Create(dir_.string(), "live", "monitor", Valid()).ok());  // rotated, narrower
  ASSERT_TRUE(VerifyEnclave(f, now_).empty());
  std::ofstream(f.permissions) << wider;
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.permissions, "no grant for the certificate's subject"));
}

// Every enclave needs its CRL (without one Fast DDS would accept revoked peers);
// refresh-crl gives it back, and never re-signs a CRL the CA did not sign.
TEST_F(Keystore, AMissingCrlIsRefusedAndRefreshRestoresIt) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "operator");
  fs::remove(f.crl);
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.crl, "missing"));
  const auto st = DescribeEnclave(f, now_);
  ASSERT_TRUE(st.ok());
  EXPECT_FALSE(st->problems.empty()) << "status must not say ok";
  EXPECT_FALSE(st->revoked);
  ASSERT_TRUE(RefreshCrl(dir_.string()).ok());
  EXPECT_TRUE(VerifyEnclave(f, now_).empty());

  const fs::path other = dir_.string() + "_other_refresh";
  fs::remove_all(other);
  ASSERT_TRUE(Init(other.string()).ok());
  fs::copy_file(other / "public" / "crl.pem", dir_ / "public" / "crl.pem",
                fs::copy_options::overwrite_existing);
  const Status refused = RevokeEnclave(dir_.string(), "operator", now_);
  EXPECT_EQ(refused.code(), StatusCode::kPermissionDenied) << refused.message();
  EXPECT_NE(refused.message().find("not signed by this keystore's identity CA"), std::string::npos);
  fs::remove_all(other);
}

TEST_F(Keystore, ACrlFromAnotherCaOrTamperedIsNamed) {
  ASSERT_TRUE(Create(dir_.string(), "operator", "operator", Valid()).ok());
  const auto f = EnclavePaths(dir_.string(), "operator");
  const fs::path other = dir_.string() + "_other_crl";
  fs::remove_all(other);
  ASSERT_TRUE(Init(other.string()).ok());
  fs::copy_file(other / "public" / "crl.pem", f.crl, fs::copy_options::overwrite_existing);
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.crl, "not signed by the identity CA"));
  fs::remove_all(other);
  std::ofstream(f.crl) << "-----BEGIN X509 CRL-----\nAAAA\n-----END X509 CRL-----\n";
  EXPECT_TRUE(Mentions(VerifyEnclave(f, now_), f.crl, "not a PEM certificate revocation list"));
}

// What a running participant watches: the first end among certificate, grant and CAs.
TEST_F(Keystore, DescribeNamesWhatExpiresFirst) {
  ASSERT_TRUE(Create(dir_.string(), "short", "operator", Valid()).ok());
  const auto shortlived = DescribeEnclave(EnclavePaths(dir_.string(), "short"), now_);
  ASSERT_TRUE(shortlived.ok());
  EXPECT_EQ(shortlived->expires_unix_s, Valid().not_after_unix_s);
  EXPECT_EQ(shortlived->expires_what, "certificate");
  // Longer than the CAs (10 days here): the identity CA ends first.
  ASSERT_TRUE(Create(dir_.string(), "long", "operator", {now_ - 60, now_ + 20 * kDayS}).ok());
  const auto longlived = DescribeEnclave(EnclavePaths(dir_.string(), "long"), now_);
  ASSERT_TRUE(longlived.ok());
  EXPECT_EQ(longlived->expires_unix_s, now_ + 10 * kDayS);
  EXPECT_EQ(longlived->expires_what, "identity CA");
}

TEST_F(Keystore, SimulatorTruthIsPublishedByTheVehicleAndReadByTheViews) {
  // rt/rover/sim/truth (the simulator's ground truth): the vehicle writes it; operator,
  // monitor, recorder and live read it (the recorder reads every topic).
  for (const char* role : {"vehicle", "operator", "monitor", "live", "recorder"}) {
    ASSERT_TRUE(Create(dir_.string(), role, role, Valid()).ok()) << role;
    const auto grant = ReadGrant(EnclavePaths(dir_.string(), role), now_);
    ASSERT_TRUE(grant.ok()) << role;
    const bool vehicle = std::string(role) == "vehicle";
    EXPECT_EQ(grant->MayPublish("rt/rover/sim/truth"), vehicle) << role;
    EXPECT_EQ(grant->MaySubscribe("rt/rover/sim/truth"), !vehicle) << role;
  }
  const auto recorder = RoleRules("recorder");
  ASSERT_TRUE(recorder.ok());
  EXPECT_EQ(recorder->subscribe, std::vector<std::string>{"*"});
  const auto unknown = RoleRules("pilot");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(unknown.status().message(),
            "unknown role 'pilot' (operator, vehicle, plant, sim, recorder, live, player, monitor)");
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
