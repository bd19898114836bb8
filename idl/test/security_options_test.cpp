// Which keystore and enclave a process uses: flags over the ROS 2 variables, and
// every contradiction refused (security is never silently off when it was asked for).
#include <gtest/gtest.h>

#include <map>
#include <string>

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

}  // namespace
}  // namespace rover::dds
