#include "rover/dds/security.hpp"

#include <chrono>
#include <csignal>
#include <cstring>
#include <memory>

#include "rover/common/log.hpp"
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

Result<CredentialsLifetime> ReadCredentialsLifetime(const SecurityOptions& options, int64_t now_unix_s) {
  CredentialsLifetime out;
  if (!options.enabled()) return out;
  const auto status =
      security::DescribeEnclave(security::EnclavePaths(options.keystore, options.enclave), now_unix_s);
  if (!status.ok()) return Status(StatusCode::kInvalidArgument, status.status().message());
  out.enclave = options.enclave;
  out.expires_unix_s = status->expires_unix_s;
  out.what = status->expires_what;
  return out;
}

Result<TopicAccess> ReadTopicAccess(const SecurityOptions& options, int64_t now_unix_s) {
  TopicAccess out;
  if (!options.enabled()) return out;
  auto grant = security::ReadGrant(security::EnclavePaths(options.keystore, options.enclave), now_unix_s);
  if (!grant.ok()) return Status(StatusCode::kInvalidArgument, grant.status().message());
  auto shared = std::make_shared<const security::Grant>(std::move(grant).value());
  out.may_publish = [shared](const std::string& topic) { return shared->MayPublish(topic); };
  out.may_subscribe = [shared](const std::string& topic) { return shared->MaySubscribe(topic); };
  return out;
}

CredentialsWatch::CredentialsWatch(CredentialsLifetime lifetime, std::function<void()> on_expiry)
    : lifetime_(std::move(lifetime)), on_expiry_(std::move(on_expiry)) {
  if (!on_expiry_) on_expiry_ = [] { std::raise(SIGTERM); };
  if (lifetime_.expires_unix_s > 0) thread_ = std::thread([this] { Run(); });
}

CredentialsWatch::~CredentialsWatch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool CredentialsWatch::expired() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return expired_;
}

void CredentialsWatch::Run() {
  using Clock = std::chrono::system_clock;
  const auto at = [](int64_t unix_s) { return Clock::time_point(std::chrono::seconds(unix_s)); };
  const int64_t warn_unix_s = lifetime_.expires_unix_s - int64_t{security::kExpiryWarningDays} * 86400;
  std::unique_lock<std::mutex> lock(mutex_);
  if (wake_.wait_until(lock, at(warn_unix_s), [this] { return stopping_; })) return;
  const double days_left =
      std::chrono::duration<double>(at(lifetime_.expires_unix_s) - Clock::now()).count() / 86400.0;
  ROVER_LOG_WARN(
      "security: the {} of enclave '{}' expires on {} UTC ({:.1f} days left): renew it "
      "(rover-keystore create-enclave) before then, the process stops when it does",
      lifetime_.what, lifetime_.enclave, security::FormatUtc(lifetime_.expires_unix_s), days_left);
  if (wake_.wait_until(lock, at(lifetime_.expires_unix_s), [this] { return stopping_; })) return;
  expired_ = true;
  ROVER_LOG_ERROR("security: the {} of enclave '{}' expired at {} UTC: stopping", lifetime_.what,
                  lifetime_.enclave, security::FormatUtc(lifetime_.expires_unix_s));
  lock.unlock();
  on_expiry_();
}

}  // namespace rover::dds
