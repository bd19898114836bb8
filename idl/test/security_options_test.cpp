// Which keystore and enclave a process uses: flags over the ROS 2 variables, and
// every contradiction refused (security is never silently off when it was asked for).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <map>
#include <string>
#include <thread>

#include "rover/dds/security.hpp"

namespace rover::dds {
namespace {

struct Env {
  std::map<std::string, std::string> vars;
  EnvLookup lookup() const {
    return [this](const char* name) -> const char* {
      const auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  }
};

// The message of a failed call, "" when it succeeded.
std::string Error(const Status& status) { return status.ok() ? "" : status.message(); }

TEST(SecurityOptions, OffWhenNothingAsksForIt) {
  Env env{{{"ROS_SECURITY_KEYSTORE", "/ks"}}};  // a keystore alone does not enable it (ROS 2 semantics)
  SecurityOptions out;
  std::string error;
  ASSERT_EQ(Error(ResolveSecurityOptions("", "", env.lookup(), &out)), "");
  EXPECT_FALSE(out.enabled());
}

TEST(SecurityOptions, FlagsWinOverTheEnvironment) {
  Env env{{{"ROS_SECURITY_ENABLE", "true"},
           {"ROS_SECURITY_KEYSTORE", "/env"},
           {"ROS_SECURITY_ENCLAVE_OVERRIDE", "env_enclave"}}};
  SecurityOptions out;
  std::string error;
  ASSERT_EQ(Error(ResolveSecurityOptions("/flag", "flag_enclave", env.lookup(), &out)), "");
  EXPECT_EQ(out.keystore, "/flag");
  EXPECT_EQ(out.enclave, "flag_enclave");
  ASSERT_EQ(Error(ResolveSecurityOptions("", "", env.lookup(), &out)), "");
  EXPECT_EQ(out.keystore, "/env");
  EXPECT_EQ(out.enclave, "env_enclave");
}

TEST(SecurityOptions, RequestedButIncompleteIsAnError) {
  SecurityOptions out;
  std::string error;
  Env enabled_only{{{"ROS_SECURITY_ENABLE", "true"}}};
  error = Error(ResolveSecurityOptions("", "", enabled_only.lookup(), &out));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("no keystore"), std::string::npos) << error;
  error = Error(ResolveSecurityOptions("/ks", "", Env{}.lookup(), &out));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("no enclave"), std::string::npos) << error;
  error = Error(ResolveSecurityOptions("", "vehicle", Env{}.lookup(), &out));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("--security-enclave"), std::string::npos) << error;
}

TEST(SecurityOptions, OnlyEnforceIsAccepted) {
  SecurityOptions out;
  std::string error;
  Env permissive{{{"ROS_SECURITY_STRATEGY", "Permissive"}}};
  error = Error(ResolveSecurityOptions("/ks", "vehicle", permissive.lookup(), &out));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("Permissive"), std::string::npos) << error;
  Env enforce{{{"ROS_SECURITY_STRATEGY", "Enforce"}}};
  EXPECT_EQ(Error(ResolveSecurityOptions("/ks", "vehicle", enforce.lookup(), &out)), "");
  Env typo{{{"ROS_SECURITY_ENABLE", "yes"}}};
  error = Error(ResolveSecurityOptions("", "", typo.lookup(), &out));
  EXPECT_FALSE(error.empty());
}

TEST(SecurityOptions, MissingEnclaveIsNamed) {
  std::string error;
  error = Error(CheckEnclave({"/nonexistent-keystore", "vehicle"}, 0));
  EXPECT_FALSE(error.empty());
  EXPECT_NE(error.find("/nonexistent-keystore/enclaves/vehicle: missing enclave directory"),
            std::string::npos)
      << error;
}

TEST(SecurityOptions, ROS2VariablesThatDoNotTurnSecurityOnAreNamedInAWarning) {
  SecurityOptions off;
  EXPECT_EQ(UnusedSecurityEnvironment(off, Env{}.lookup()), "");
  const Env keystore_only{{{"ROS_SECURITY_KEYSTORE", "/ks"}}};
  const std::string warning = UnusedSecurityEnvironment(off, keystore_only.lookup());
  EXPECT_NE(warning.find("ROS_SECURITY_KEYSTORE set but ROS_SECURITY_ENABLE is not true"), std::string::npos)
      << warning;
  EXPECT_NE(warning.find("DDS Security is OFF"), std::string::npos);
  const Env both{{{"ROS_SECURITY_KEYSTORE", "/ks"}, {"ROS_SECURITY_ENCLAVE_OVERRIDE", "operator"}}};
  EXPECT_NE(UnusedSecurityEnvironment(off, both.lookup())
                .find("ROS_SECURITY_KEYSTORE and ROS_SECURITY_ENCLAVE_OVERRIDE"),
            std::string::npos);
  // Security on: nothing to warn about.
  EXPECT_EQ(UnusedSecurityEnvironment(SecurityOptions{"/ks", "operator"}, both.lookup()), "");
}

TEST(SecurityOptions, AProfileThatSetsSecurityPropertiesIsRefused) {
  EXPECT_TRUE(
      CheckProfileHasNoSecurity("<profiles><participant profile_name=\"p\"/></profiles>", "p.xml").ok());
  const Status refused = CheckProfileHasNoSecurity(
      "<property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>", "secure.xml");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.message().find("--dds-profile secure.xml sets dds.sec.* properties"), std::string::npos)
      << refused.message();
}

// The process's own credentials: the watch acts when they run out, not before, and
// a process that ends first never hears of it.
TEST(CredentialsWatch, ActsAtExpiryAndNotBefore) {
  std::atomic<int> calls{0};
  const auto now = static_cast<int64_t>(std::time(nullptr));
  {
    CredentialsWatch watch({"operator", now + 2, "certificate"}, [&] { calls.fetch_add(1); });
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_FALSE(watch.expired());
    EXPECT_EQ(calls.load(), 0);
    for (int i = 0; i < 60 && calls.load() == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(watch.expired());
    EXPECT_EQ(calls.load(), 1);
  }
  {
    // A long way off: the destructor wakes the thread at once.
    const auto start = std::chrono::steady_clock::now();
    {
      CredentialsWatch watch({"operator", now + 30 * 86400, "grant"}, [&] { calls.fetch_add(1); });
    }
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
    EXPECT_EQ(calls.load(), 1);
  }
  // Unsecured: no thread, never expired.
  const CredentialsWatch none(CredentialsLifetime{}, [&] { calls.fetch_add(1); });
  EXPECT_FALSE(none.expired());
}

TEST(TopicAccess, UnsecuredAllowsEverything) {
  const auto access = ReadTopicAccess(SecurityOptions{}, 0);
  ASSERT_TRUE(access.ok());
  EXPECT_FALSE(access->may_publish);
  EXPECT_FALSE(access->may_subscribe);
  const auto lifetime = ReadCredentialsLifetime(SecurityOptions{}, 0);
  ASSERT_TRUE(lifetime.ok());
  EXPECT_EQ(lifetime->expires_unix_s, 0);
}

}  // namespace
}  // namespace rover::dds
