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

TEST(SecurityOptions, OffWhenNothingAsksForIt) {
  Env env{{{"ROS_SECURITY_KEYSTORE", "/ks"}}};  // a keystore alone does not enable it (ROS 2 semantics)
  SecurityOptions out;
  std::string error;
  ASSERT_TRUE(ResolveSecurityOptions("", "", env.lookup(), &out, &error)) << error;
  EXPECT_FALSE(out.enabled());
}

TEST(SecurityOptions, FlagsWinOverTheEnvironment) {
  Env env{{{"ROS_SECURITY_ENABLE", "true"}, {"ROS_SECURITY_KEYSTORE", "/env"},
           {"ROS_SECURITY_ENCLAVE_OVERRIDE", "env_enclave"}}};
  SecurityOptions out;
  std::string error;
  ASSERT_TRUE(ResolveSecurityOptions("/flag", "flag_enclave", env.lookup(), &out, &error)) << error;
  EXPECT_EQ(out.keystore, "/flag");
  EXPECT_EQ(out.enclave, "flag_enclave");
  ASSERT_TRUE(ResolveSecurityOptions("", "", env.lookup(), &out, &error)) << error;
  EXPECT_EQ(out.keystore, "/env");
  EXPECT_EQ(out.enclave, "env_enclave");
}

TEST(SecurityOptions, RequestedButIncompleteIsAnError) {
  SecurityOptions out;
  std::string error;
  Env enabled_only{{{"ROS_SECURITY_ENABLE", "true"}}};
  EXPECT_FALSE(ResolveSecurityOptions("", "", enabled_only.lookup(), &out, &error));
  EXPECT_NE(error.find("no keystore"), std::string::npos) << error;
  EXPECT_FALSE(ResolveSecurityOptions("/ks", "", Env{}.lookup(), &out, &error));
  EXPECT_NE(error.find("no enclave"), std::string::npos) << error;
  EXPECT_FALSE(ResolveSecurityOptions("", "vehicle", Env{}.lookup(), &out, &error));
  EXPECT_NE(error.find("--security-enclave"), std::string::npos) << error;
}

TEST(SecurityOptions, OnlyEnforceIsAccepted) {
  SecurityOptions out;
  std::string error;
  Env permissive{{{"ROS_SECURITY_STRATEGY", "Permissive"}}};
  EXPECT_FALSE(ResolveSecurityOptions("/ks", "vehicle", permissive.lookup(), &out, &error));
  EXPECT_NE(error.find("Permissive"), std::string::npos) << error;
  Env enforce{{{"ROS_SECURITY_STRATEGY", "Enforce"}}};
  EXPECT_TRUE(ResolveSecurityOptions("/ks", "vehicle", enforce.lookup(), &out, &error)) << error;
  Env typo{{{"ROS_SECURITY_ENABLE", "yes"}}};
  EXPECT_FALSE(ResolveSecurityOptions("", "", typo.lookup(), &out, &error));
}

TEST(SecurityOptions, MissingEnclaveIsNamed) {
  std::string error;
  EXPECT_FALSE(CheckEnclave({"/nonexistent-keystore", "vehicle"}, 0, &error));
  EXPECT_NE(error.find("/nonexistent-keystore/enclaves/vehicle: missing enclave directory"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace rover::dds
