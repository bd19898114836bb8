// rover-keystore: creates and checks the DDS Security keystore that every roverlink
// executable takes with --security-keystore DIR --security-enclave NAME
// (docs/SECURITY.md). Private keys are written 0600 and never printed.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "rover/common/cli_config.hpp"
#include "rover/security/keystore.hpp"

namespace sec = rover::security;

namespace {

using rover::cli::kExitOk;
constexpr int kExitFailure = rover::cli::kExitRuntime;
using rover::cli::kExitUsage;
constexpr int64_t kDayS = 86400;

/// The validity window from --not-before/--not-after (UTC) or now + --days.
bool ResolveValidity(const std::string& not_before, const std::string& not_after, double days,
                     sec::Validity* v) {
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  // Start a minute early: clocks of the machines sharing a domain differ a little.
  v->not_before_unix_s = not_before.empty() ? now - 60 : sec::ParseUtc(not_before);
  if (v->not_before_unix_s < 0) {
    std::fprintf(stderr, "rover-keystore: --not-before '%s' is not YYYY-MM-DDTHH:MM:SS (UTC)\n",
                 not_before.c_str());
    return false;
  }
  if (!not_after.empty()) {
    v->not_after_unix_s = sec::ParseUtc(not_after);
    if (v->not_after_unix_s < 0) {
      std::fprintf(stderr, "rover-keystore: --not-after '%s' is not YYYY-MM-DDTHH:MM:SS (UTC)\n",
                   not_after.c_str());
      return false;
    }
  } else {
    v->not_after_unix_s = v->not_before_unix_s + static_cast<int64_t>(days * static_cast<double>(kDayS));
  }
  if (v->not_after_unix_s <= v->not_before_unix_s) {
    std::fprintf(stderr, "rover-keystore: the validity ends before it starts\n");
    return false;
  }
  return true;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rover-keystore: DDS Security keystore (identity CA, permissions CA, signed governance and "
      "per-enclave permissions) for roverlink, laid out like an SROS2 keystore"};
  app.require_subcommand(1);

  std::string keystore;
  std::string not_before, not_after;
  int domain_min = 0, domain_max = 232;

  auto* init =
      app.add_subcommand("init", "create the identity CA, the permissions CA and the signed governance");
  init->add_option("keystore", keystore, "keystore directory")->required();
  double ca_days = 3650.0;
  init->add_option("--days", ca_days, "CA validity [days]")->check(CLI::PositiveNumber);
  init->add_option("--domain-min", domain_min, "governance applies from this domain id")
      ->check(CLI::Range(0, 232));
  init->add_option("--domain-max", domain_max, "... up to this one")->check(CLI::Range(0, 232));

  std::string enclave, role;
  std::vector<std::string> publish, subscribe;
  double enclave_days = 365.0;
  auto* create = app.add_subcommand("create-enclave",
                                    "create (or rotate) one participant's key, certificate and "
                                    "signed permissions");
  create->add_option("keystore", keystore, "keystore directory")->required();
  create->add_option("name", enclave, "enclave name, e.g. operator or rover1/vehicle")->required();
  create->add_option("--role", role,
                     "default permissions of a role: " + Join(sec::RoleNames()) +
                         " (default: the enclave's last name part when it is a role)");
  create->add_option("--publish", publish,
                     "topic the enclave may publish (DDS name, wildcards; repeatable; "
                     "replaces the role's list)");
  create->add_option("--subscribe", subscribe,
                     "topic the enclave may subscribe (repeatable; replaces the role's list)");
  create->add_option("--days", enclave_days, "validity of certificate and permissions [days]")
      ->check(CLI::PositiveNumber);
  create->add_option("--not-before", not_before, "validity start, YYYY-MM-DDTHH:MM:SS UTC (default now)");
  create->add_option("--not-after", not_after,
                     "validity end, YYYY-MM-DDTHH:MM:SS UTC (default start + --days)");
  create->add_option("--domain-min", domain_min, "permissions apply from this domain id")
      ->check(CLI::Range(0, 232));
  create->add_option("--domain-max", domain_max, "... up to this one")->check(CLI::Range(0, 232));

  auto* resign = app.add_subcommand("resign-governance",
                                    "sign enclaves/governance.xml again after an edit and "
                                    "copy it into every enclave");
  resign->add_option("keystore", keystore, "keystore directory")->required();

  auto* list = app.add_subcommand("list", "list the enclaves");
  list->add_option("keystore", keystore, "keystore directory")->required();

  std::vector<std::string> names;
  std::string at;
  auto* verify = app.add_subcommand("verify",
                                    "check chains, signatures and validity dates of enclaves "
                                    "(all when none is named)");
  verify->add_option("keystore", keystore, "keystore directory")->required();
  verify->add_option("names", names, "enclaves to check");
  verify->add_option("--at", at, "check as of this time, YYYY-MM-DDTHH:MM:SS UTC (default now)");

  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;

  if (*init) {
    if (domain_min > domain_max) {
      std::fprintf(stderr, "rover-keystore: --domain-min > --domain-max\n");
      return kExitUsage;
    }
    sec::InitOptions options;
    if (!ResolveValidity("", "", ca_days, &options.ca_validity)) return kExitUsage;
    options.domain_min = domain_min;
    options.domain_max = domain_max;
    const auto status = sec::InitKeystore(keystore, options);
    if (!status.ok()) {
      std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
      return kExitFailure;
    }
    std::printf("keystore %s: identity CA, permissions CA and governance created (CAs valid until %s UTC)\n",
                keystore.c_str(), sec::FormatUtc(options.ca_validity.not_after_unix_s).c_str());
    return kExitOk;
  }
  if (*create) {
    sec::EnclaveOptions options;
    if (!ResolveValidity(not_before, not_after, enclave_days, &options.validity)) return kExitUsage;
    std::string r = role;
    if (r.empty()) {
      const auto slash = enclave.find_last_of('/');
      r = slash == std::string::npos ? enclave : enclave.substr(slash + 1);
      if (!sec::RoleRules(r, &options.rules)) r.clear();
    }
    if (!r.empty() && !sec::RoleRules(r, &options.rules)) {
      std::fprintf(stderr, "rover-keystore: unknown role '%s' (%s)\n", r.c_str(),
                   Join(sec::RoleNames()).c_str());
      return kExitUsage;
    }
    if (create->count("--publish") > 0) options.rules.publish = publish;
    if (create->count("--subscribe") > 0) options.rules.subscribe = subscribe;
    if (r.empty() && create->count("--publish") == 0 && create->count("--subscribe") == 0) {
      std::fprintf(stderr,
                   "rover-keystore: '%s' is not a role name: give --role (%s) or --publish/--subscribe\n",
                   enclave.c_str(), Join(sec::RoleNames()).c_str());
      return kExitUsage;
    }
    options.domain_min = domain_min;
    options.domain_max = domain_max;
    const auto status = sec::CreateEnclave(keystore, enclave, options);
    if (!status.ok()) {
      std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
      return kExitFailure;
    }
    std::printf("enclave %s: %s (valid %s .. %s UTC; publish [%s], subscribe [%s])\n", enclave.c_str(),
                sec::EnclavePaths(keystore, enclave).dir.c_str(),
                sec::FormatUtc(options.validity.not_before_unix_s).c_str(),
                sec::FormatUtc(options.validity.not_after_unix_s).c_str(),
                Join(options.rules.publish).c_str(), Join(options.rules.subscribe).c_str());
    return kExitOk;
  }
  if (*resign) {
    const auto status = sec::ResignGovernance(keystore);
    if (!status.ok()) {
      std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
      return kExitFailure;
    }
    std::printf("governance re-signed and copied into %zu enclaves\n", sec::ListEnclaves(keystore).size());
    return kExitOk;
  }
  if (*list) {
    for (const auto& name : sec::ListEnclaves(keystore)) std::printf("%s\n", name.c_str());
    return kExitOk;
  }
  if (*verify) {
    int64_t now = static_cast<int64_t>(std::time(nullptr));
    if (!at.empty() && (now = sec::ParseUtc(at)) < 0) {
      std::fprintf(stderr, "rover-keystore: --at '%s' is not YYYY-MM-DDTHH:MM:SS (UTC)\n", at.c_str());
      return kExitUsage;
    }
    if (names.empty()) names = sec::ListEnclaves(keystore);
    if (names.empty()) {
      std::fprintf(stderr, "rover-keystore: %s holds no enclaves\n", keystore.c_str());
      return kExitFailure;
    }
    int bad = 0;
    for (const auto& name : names) {
      const auto problems = sec::VerifyEnclave(sec::EnclavePaths(keystore, name), now);
      if (problems.empty()) {
        std::printf("%s: ok\n", name.c_str());
        continue;
      }
      ++bad;
      for (const auto& p : problems)
        std::printf("%s: FAILED: %s: %s\n", name.c_str(), p.file.c_str(), p.reason.c_str());
    }
    return bad == 0 ? kExitOk : kExitFailure;
  }
  return kExitUsage;
}
