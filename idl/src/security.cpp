#include "rover/dds/security.hpp"

#include <cstring>

#include "rover/security/keystore.hpp"

namespace rover::dds {

Status ResolveSecurityOptions(const std::string& keystore_flag, const std::string& enclave_flag,
                              const EnvLookup& env, SecurityOptions* out) {
  const auto get = [&](const char* name) -> std::string {
    const char* v = env(name);
    return v == nullptr ? std::string() : std::string(v);
  };
  *out = SecurityOptions{};
  const std::string enable = get("ROS_SECURITY_ENABLE");
  if (!enable.empty() && enable != "true" && enable != "false") {
    return Status(StatusCode::kInvalidArgument,
                  "ROS_SECURITY_ENABLE='" + enable + "' (expected true or false)");
  }
  // Security is on when a flag asks for it or ROS 2's switch is on; flags win.
  const bool requested = !keystore_flag.empty() || !enclave_flag.empty() || enable == "true";
  if (!requested) return Status::Ok();
  const std::string strategy = get("ROS_SECURITY_STRATEGY");
  if (!strategy.empty() && strategy != "Enforce") {
    return Status(
        StatusCode::kInvalidArgument,
        "ROS_SECURITY_STRATEGY='" + strategy +
            "': roverlink only enforces (a participant without its credentials never starts unsecured); "
            "unset it or set Enforce");
  }
  out->keystore = !keystore_flag.empty() ? keystore_flag : get("ROS_SECURITY_KEYSTORE");
  out->enclave = !enclave_flag.empty() ? enclave_flag : get("ROS_SECURITY_ENCLAVE_OVERRIDE");
  if (out->keystore.empty()) {
    return Status(StatusCode::kInvalidArgument,
                  "security requested (" +
                      std::string(!enclave_flag.empty() ? "--security-enclave" : "ROS_SECURITY_ENABLE=true") +
                      ") but no keystore: give --security-keystore DIR or set ROS_SECURITY_KEYSTORE");
  }
  if (out->enclave.empty()) {
    return Status(StatusCode::kInvalidArgument,
                  "security requested with keystore '" + out->keystore +
                      "' but no enclave: give --security-enclave NAME or set ROS_SECURITY_ENCLAVE_OVERRIDE");
  }
  return Status::Ok();
}

std::string UnusedSecurityEnvironment(const SecurityOptions& resolved, const EnvLookup& env) {
  if (resolved.enabled()) return "";
  std::string set;
  for (const char* name : {"ROS_SECURITY_KEYSTORE", "ROS_SECURITY_ENCLAVE_OVERRIDE"}) {
    const char* value = env(name);
    if (value != nullptr && *value != '\0') set += std::string(set.empty() ? "" : " and ") + name;
  }
  if (set.empty()) return "";
  return set +
         " set but ROS_SECURITY_ENABLE is not true: DDS Security is OFF (set ROS_SECURITY_ENABLE=true, "
         "or give --security-keystore)";
}

Status CheckProfileHasNoSecurity(const std::string& xml, const std::string& path) {
  if (xml.find("dds.sec.") == std::string::npos) return Status::Ok();
  return Status(
      StatusCode::kInvalidArgument,
      "--dds-profile " + path +
          " sets dds.sec.* properties: DDS Security comes only from --security-keystore / "
          "--security-enclave (or ROS_SECURITY_*), whose files are checked before start; remove them");
}

Status CheckEnclave(const SecurityOptions& options, int64_t now_unix_s) {
  const auto problems =
      security::VerifyEnclave(security::EnclavePaths(options.keystore, options.enclave), now_unix_s);
  if (problems.empty()) return Status::Ok();
  std::string text = "enclave '" + options.enclave + "' in keystore '" + options.keystore + "' is unusable:";
  for (const auto& p : problems) text += "\n  " + p.file + ": " + p.reason;
  return Status(StatusCode::kInvalidArgument, text);
}

}  // namespace rover::dds
