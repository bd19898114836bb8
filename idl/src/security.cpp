#include "rover/dds/security.hpp"

#include <cstring>

#include "rover/security/keystore.hpp"

namespace rover::dds {

bool ResolveSecurityOptions(const std::string& keystore_flag, const std::string& enclave_flag,
                            const EnvLookup& env, SecurityOptions* out, std::string* error) {
  const auto get = [&](const char* name) -> std::string {
    const char* v = env(name);
    return v == nullptr ? std::string() : std::string(v);
  };
  *out = SecurityOptions{};
  const std::string enable = get("ROS_SECURITY_ENABLE");
  if (!enable.empty() && enable != "true" && enable != "false") {
    *error = "ROS_SECURITY_ENABLE='" + enable + "' (expected true or false)";
    return false;
  }
  // Security is on when a flag asks for it or ROS 2's switch is on; flags win.
  const bool requested = !keystore_flag.empty() || !enclave_flag.empty() || enable == "true";
  if (!requested) return true;
  const std::string strategy = get("ROS_SECURITY_STRATEGY");
  if (!strategy.empty() && strategy != "Enforce") {
    *error = "ROS_SECURITY_STRATEGY='" + strategy +
             "': roverlink only enforces (a participant without its credentials never starts unsecured); "
             "unset it or set Enforce";
    return false;
  }
  out->keystore = !keystore_flag.empty() ? keystore_flag : get("ROS_SECURITY_KEYSTORE");
  out->enclave = !enclave_flag.empty() ? enclave_flag : get("ROS_SECURITY_ENCLAVE_OVERRIDE");
  if (out->keystore.empty()) {
    *error = "security requested (" +
             std::string(!enclave_flag.empty() ? "--security-enclave" : "ROS_SECURITY_ENABLE=true") +
             ") but no keystore: give --security-keystore DIR or set ROS_SECURITY_KEYSTORE";
    return false;
  }
  if (out->enclave.empty()) {
    *error = "security requested with keystore '" + out->keystore +
             "' but no enclave: give --security-enclave NAME or set ROS_SECURITY_ENCLAVE_OVERRIDE";
    return false;
  }
  return true;
}

bool CheckEnclave(const SecurityOptions& options, int64_t now_unix_s, std::string* error) {
  const auto problems =
      security::VerifyEnclave(security::EnclavePaths(options.keystore, options.enclave), now_unix_s);
  if (problems.empty()) return true;
  std::string text = "enclave '" + options.enclave + "' in keystore '" + options.keystore + "' is unusable:";
  for (const auto& p : problems) text += "\n  " + p.file + ": " + p.reason;
  *error = text;
  return false;
}

}  // namespace rover::dds
