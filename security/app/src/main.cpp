// rover-keystore: creates and checks the DDS Security keystore that every roverlink
// executable takes with --security-keystore DIR --security-enclave NAME
// (docs/SECURITY.md). Private keys are written 0600 and never printed.
#include <CLI/CLI.hpp>
#include <sys/stat.h>

#include <cstdio>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "rover/common/cli_config.hpp"
#include "rover/security/keystore.hpp"

namespace sec = rover::security;

namespace {

using rover::Status;
using rover::StatusCode;

using rover::cli::kExitOk;
constexpr int kExitFailure = rover::cli::kExitRuntime;
using rover::cli::kExitUsage;
constexpr int64_t kDayS = 86400;

/// The validity window from --not-before/--not-after (UTC) or now + --days;
/// kInvalidArgument / kParseError naming the flag otherwise.
Status ResolveValidity(const std::string& not_before, const std::string& not_after, double days,
                       sec::Validity* v) {
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  // Start a minute early: clocks of the machines sharing a domain differ a little.
  v->not_before_unix_s = now - 60;
  if (!not_before.empty()) {
    const auto parsed = sec::ParseUtc(not_before);
    if (!parsed.ok()) return rover::Annotate(parsed.status(), "--not-before");
    v->not_before_unix_s = *parsed;
  }
  if (!not_after.empty()) {
    const auto parsed = sec::ParseUtc(not_after);
    if (!parsed.ok()) return rover::Annotate(parsed.status(), "--not-after");
    v->not_after_unix_s = *parsed;
  } else {
    v->not_after_unix_s = v->not_before_unix_s + static_cast<int64_t>(days * static_cast<double>(kDayS));
  }
  if (v->not_after_unix_s <= v->not_before_unix_s) {
    return Status(StatusCode::kInvalidArgument, "the validity ends before it starts");
  }
  return Status::Ok();
}

/// A usage error on stderr; kExitUsage.
int Usage(const Status& status) {
  std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
  return kExitUsage;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// Every subcommand's arguments (the option tables below fill them).
struct Args {
  std::string keystore;
  std::string not_before, not_after;
  int domain_min = 0, domain_max = 232;
  double ca_days = 3650.0;  // init
  // create-enclave
  std::string enclave, role;
  std::vector<std::string> publish, subscribe;
  bool publish_given = false, subscribe_given = false;    // (replace the role's lists)
  std::vector<std::string> also_publish, also_subscribe;  // (added to them)
  double enclave_days = 90.0;
  // verify
  std::vector<std::string> names;
  std::string at;
};

struct Subcommands {
  CLI::App* init = nullptr;
  CLI::App* create = nullptr;
  CLI::App* resign = nullptr;
  CLI::App* list = nullptr;
  CLI::App* verify = nullptr;
  CLI::App* status = nullptr;
  CLI::App* revoke = nullptr;
  CLI::App* refresh_crl = nullptr;
};

// The option tables of every subcommand.
Subcommands AddSubcommands(CLI::App& app, Args& a) {
  Subcommands sub;
  sub.init =
      app.add_subcommand("init", "create the identity CA, the permissions CA and the signed governance");
  sub.init->add_option("keystore", a.keystore, "keystore directory")->required();
  sub.init->add_option("--days", a.ca_days, "CA validity [days]")->check(CLI::PositiveNumber);
  sub.init->add_option("--domain-min", a.domain_min, "governance applies from this domain id")
      ->check(CLI::Range(0, 232));
  sub.init->add_option("--domain-max", a.domain_max, "... up to this one")->check(CLI::Range(0, 232));

  auto* create = sub.create = app.add_subcommand("create-enclave",
                                                 "create (or rotate) one participant's key, certificate and "
                                                 "signed permissions");
  create->add_option("keystore", a.keystore, "keystore directory")->required();
  create->add_option("name", a.enclave, "enclave name, e.g. operator or rover1/vehicle")->required();
  create->add_option("--role", a.role,
                     "default permissions of a role: " + Join(sec::RoleNames()) +
                         " (default: the enclave's last name part when it is a role)");
  create->add_option("--publish", a.publish,
                     "topic the enclave may publish (DDS name, wildcards; repeatable; "
                     "replaces the role's list)");
  create->add_option("--subscribe", a.subscribe,
                     "topic the enclave may subscribe (repeatable; replaces the role's list)");
  create->add_option("--also-publish", a.also_publish,
                     "topic added to the role's publish list (repeatable; a guarded topic such as "
                     "rt/rover/cmd must be named, a wildcard never grants it)");
  create->add_option("--also-subscribe", a.also_subscribe, "topic added to the role's subscribe list");
  create->add_option("--days", a.enclave_days, "validity of certificate and permissions [days]")
      ->check(CLI::PositiveNumber);
  create->add_option("--not-before", a.not_before, "validity start, YYYY-MM-DDTHH:MM:SS UTC (default now)");
  create->add_option("--not-after", a.not_after,
                     "validity end, YYYY-MM-DDTHH:MM:SS UTC (default start + --days)");
  create->add_option("--domain-min", a.domain_min, "permissions apply from this domain id")
      ->check(CLI::Range(0, 232));
  create->add_option("--domain-max", a.domain_max, "... up to this one")->check(CLI::Range(0, 232));

  sub.resign = app.add_subcommand("resign-governance",
                                  "sign enclaves/governance.xml again after an edit and "
                                  "copy it into every enclave");
  sub.resign->add_option("keystore", a.keystore, "keystore directory")->required();

  sub.list = app.add_subcommand("list", "list the enclaves and what each one's grant allows");
  sub.list->add_option("keystore", a.keystore, "keystore directory")->required();

  sub.status = app.add_subcommand("status",
                                  "each enclave's certificate serial, validity, days left and "
                                  "revocation (all when none is named)");
  sub.status->add_option("keystore", a.keystore, "keystore directory")->required();
  sub.status->add_option("names", a.names, "enclaves to show");
  sub.status->add_option("--at", a.at, "as of this time, YYYY-MM-DDTHH:MM:SS UTC (default now)");

  sub.revoke = app.add_subcommand("revoke",
                                  "revoke an enclave's certificate: the identity CA's CRL gains its serial "
                                  "and is copied into every enclave");
  sub.revoke->add_option("keystore", a.keystore, "keystore directory")->required();
  sub.revoke->add_option("name", a.enclave, "enclave to revoke")->required();

  sub.refresh_crl =
      app.add_subcommand("refresh-crl",
                         "sign the CRL again (issuing one when the keystore has none) and copy it "
                         "into every enclave");
  sub.refresh_crl->add_option("keystore", a.keystore, "keystore directory")->required();

  sub.verify = app.add_subcommand("verify",
                                  "check chains, signatures and validity dates of enclaves "
                                  "(all when none is named)");
  sub.verify->add_option("keystore", a.keystore, "keystore directory")->required();
  sub.verify->add_option("names", a.names, "enclaves to check");
  sub.verify->add_option("--at", a.at, "check as of this time, YYYY-MM-DDTHH:MM:SS UTC (default now)");
  return sub;
}

int RunInit(const Args& a) {
  if (a.domain_min > a.domain_max) {
    std::fprintf(stderr, "rover-keystore: --domain-min > --domain-max\n");
    return kExitUsage;
  }
  sec::InitOptions options;
  if (const Status s = ResolveValidity("", "", a.ca_days, &options.ca_validity); !s.ok()) return Usage(s);
  options.domain_min = a.domain_min;
  options.domain_max = a.domain_max;
  const auto status = sec::InitKeystore(a.keystore, options);
  if (!status.ok()) {
    std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
    return kExitFailure;
  }
  std::printf("keystore %s: identity CA, permissions CA and governance created (CAs valid until %s UTC)\n",
              a.keystore.c_str(), sec::FormatUtc(options.ca_validity.not_after_unix_s).c_str());
  return kExitOk;
}

/// The permissions of a new enclave: its role's (--role, else the last part of its
/// name when that is a role), with --publish / --subscribe replacing the role's lists.
/// kInvalidArgument for an unknown role or no rules at all.
Status ResolveRules(const Args& a, sec::Rules* rules) {
  bool have_role = false;
  if (!a.role.empty()) {
    ROVER_ASSIGN_OR_RETURN(*rules, sec::RoleRules(a.role));
    have_role = true;
  } else {
    const auto slash = a.enclave.find_last_of('/');
    const auto named = sec::RoleRules(slash == std::string::npos ? a.enclave : a.enclave.substr(slash + 1));
    if (named.ok()) *rules = *named;
    have_role = named.ok();
  }
  if (a.publish_given) rules->publish = a.publish;
  if (a.subscribe_given) rules->subscribe = a.subscribe;
  rules->publish.insert(rules->publish.end(), a.also_publish.begin(), a.also_publish.end());
  rules->subscribe.insert(rules->subscribe.end(), a.also_subscribe.begin(), a.also_subscribe.end());
  if (!have_role && !a.publish_given && !a.subscribe_given) {
    return Status(StatusCode::kInvalidArgument, "'" + a.enclave + "' is not a role name: give --role (" +
                                                    Join(sec::RoleNames()) + ") or --publish/--subscribe");
  }
  return Status::Ok();
}

int RunCreateEnclave(const Args& a) {
  sec::EnclaveOptions options;
  if (const Status s = ResolveValidity(a.not_before, a.not_after, a.enclave_days, &options.validity);
      !s.ok()) {
    return Usage(s);
  }
  if (const Status s = ResolveRules(a, &options.rules); !s.ok()) return Usage(s);
  options.now_unix_s = static_cast<int64_t>(std::time(nullptr));
  options.domain_min = a.domain_min;
  options.domain_max = a.domain_max;
  const auto before = sec::DescribeEnclave(sec::EnclavePaths(a.keystore, a.enclave), options.now_unix_s);
  const auto status = sec::CreateEnclave(a.keystore, a.enclave, options);
  if (!status.ok()) {
    std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
    return kExitFailure;
  }
  if (before.ok()) {
    std::printf("enclave %s: rotated; the certificate it replaces (serial %s) is revoked\n",
                a.enclave.c_str(), before->serial_hex.c_str());
  }
  std::printf("enclave %s: %s (valid %s .. %s UTC; publish [%s], subscribe [%s])\n", a.enclave.c_str(),
              sec::EnclavePaths(a.keystore, a.enclave).dir.c_str(),
              sec::FormatUtc(options.validity.not_before_unix_s).c_str(),
              sec::FormatUtc(options.validity.not_after_unix_s).c_str(), Join(options.rules.publish).c_str(),
              Join(options.rules.subscribe).c_str());
  return kExitOk;
}

int RunResign(const Args& a) {
  const auto status = sec::ResignGovernance(a.keystore);
  if (!status.ok()) {
    std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
    return kExitFailure;
  }
  std::printf("governance re-signed and copied into %zu enclaves\n", sec::ListEnclaves(a.keystore).size());
  return kExitOk;
}

int RunVerify(const Args& a) {
  int64_t now = static_cast<int64_t>(std::time(nullptr));
  if (!a.at.empty()) {
    const auto at = sec::ParseUtc(a.at);
    if (!at.ok()) return Usage(rover::Annotate(at.status(), "--at"));
    now = *at;
  }
  const std::vector<std::string> names = a.names.empty() ? sec::ListEnclaves(a.keystore) : a.names;
  if (names.empty()) {
    std::fprintf(stderr, "rover-keystore: %s holds no enclaves\n", a.keystore.c_str());
    return kExitFailure;
  }
  int bad = 0;
  for (const auto& name : names) {
    const auto problems = sec::VerifyEnclave(sec::EnclavePaths(a.keystore, name), now);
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

int64_t NowOr(const std::string& at, Status* status) {
  if (at.empty()) return static_cast<int64_t>(std::time(nullptr));
  const auto parsed = sec::ParseUtc(at);
  if (!parsed.ok()) {
    *status = rover::Annotate(parsed.status(), "--at");
    return 0;
  }
  return *parsed;
}

int RunList(const Args& a) {
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  for (const auto& name : sec::ListEnclaves(a.keystore)) {
    std::printf("%s\n", name.c_str());
    const auto grant = sec::ReadGrant(sec::EnclavePaths(a.keystore, name), now);
    if (!grant.ok()) {
      std::printf("  (grant unreadable: %s)\n", grant.status().message().c_str());
      continue;
    }
    for (const auto& rule : grant->rules) {
      const char* verb = rule.allow ? "allows" : "denies";
      if (!rule.publish.empty()) std::printf("  %s publish:   %s\n", verb, Join(rule.publish).c_str());
      if (!rule.subscribe.empty()) std::printf("  %s subscribe: %s\n", verb, Join(rule.subscribe).c_str());
    }
    std::printf("  otherwise:        %s\n", grant->default_allow ? "ALLOW" : "DENY");
  }
  return kExitOk;
}

// One enclave's status line; false when it is unusable (revoked, expired, unreadable).
bool PrintStatus(const std::string& keystore, const std::string& name, int64_t now) {
  const auto st = sec::DescribeEnclave(sec::EnclavePaths(keystore, name), now);
  if (!st.ok()) {
    std::printf("%s: UNREADABLE: %s\n", name.c_str(), st.status().message().c_str());
    return false;
  }
  const double days_left = static_cast<double>(st->expires_unix_s - now) / static_cast<double>(kDayS);
  std::string verdict = "ok";
  if (st->revoked) {
    verdict = "REVOKED";
  } else if (now > st->expires_unix_s) {
    verdict = "EXPIRED";
  } else if (!st->problems.empty()) {
    verdict = "UNUSABLE (" + st->problems.front().file + ": " + st->problems.front().reason + ")";
  } else if (days_left < sec::kExpiryWarningDays) {
    verdict = "expires soon";
  }
  std::printf(
      "%s: %s, serial %s, certificate %s .. %s UTC, grant until %s UTC, %.1f days left (%s ends first)\n",
      name.c_str(), verdict.c_str(), st->serial_hex.c_str(),
      sec::FormatUtc(st->certificate.not_before_unix_s).c_str(),
      sec::FormatUtc(st->certificate.not_after_unix_s).c_str(),
      sec::FormatUtc(st->grant.validity.not_after_unix_s).c_str(), days_left, st->expires_what.c_str());
  return st->problems.empty();
}

int RunStatus(const Args& a) {
  Status bad_at = Status::Ok();
  const int64_t now = NowOr(a.at, &bad_at);
  if (!bad_at.ok()) return Usage(bad_at);
  const std::vector<std::string> names = a.names.empty() ? sec::ListEnclaves(a.keystore) : a.names;
  if (names.empty()) {
    std::fprintf(stderr, "rover-keystore: %s holds no enclaves\n", a.keystore.c_str());
    return kExitFailure;
  }
  bool all_usable = true;
  for (const auto& name : names) all_usable = PrintStatus(a.keystore, name, now) && all_usable;
  const auto revoked = sec::ListRevocations(a.keystore);
  if (!revoked.ok()) {
    std::printf("CRL: %s\n", revoked.status().message().c_str());
    return kExitFailure;
  }
  std::printf("CRL: %zu revoked certificate(s)\n", revoked->size());
  for (const auto& r : *revoked)
    std::printf("  serial %s on %s UTC\n", r.serial_hex.c_str(), sec::FormatUtc(r.revoked_unix_s).c_str());
  return all_usable ? kExitOk : kExitFailure;
}

int RunRevoke(const Args& a) {
  sec::Revocation revoked;
  const auto status =
      sec::RevokeEnclave(a.keystore, a.enclave, static_cast<int64_t>(std::time(nullptr)), &revoked);
  if (!status.ok()) {
    std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
    return kExitFailure;
  }
  std::printf(
      "enclave %s: certificate serial %s revoked; the CRL (public/crl.pem) is copied into %zu enclaves: "
      "copy it to every machine that runs one (peers read it when their participant starts)\n",
      a.enclave.c_str(), revoked.serial_hex.c_str(), sec::ListEnclaves(a.keystore).size());
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  // Nothing the tool creates is for others unless it says so (each file and directory
  // then gets its explicit mode).
  ::umask(077);
  CLI::App app{
      "rover-keystore: DDS Security keystore (identity CA, permissions CA, signed governance and "
      "per-enclave permissions) for roverlink, laid out like an SROS2 keystore"};
  app.require_subcommand(1);
  Args args;
  const Subcommands sub = AddSubcommands(app, args);
  if (const auto code = rover::cli::ParseFlags(app, argc, argv)) return *code;
  args.publish_given = sub.create->count("--publish") > 0;
  args.subscribe_given = sub.create->count("--subscribe") > 0;

  if (*sub.init) return RunInit(args);
  if (*sub.create) return RunCreateEnclave(args);
  if (*sub.resign) return RunResign(args);
  if (*sub.list) return RunList(args);
  if (*sub.verify) return RunVerify(args);
  if (*sub.status) return RunStatus(args);
  if (*sub.revoke) return RunRevoke(args);
  if (*sub.refresh_crl) {
    if (const auto status = sec::RefreshCrl(args.keystore); !status.ok()) {
      std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
      return kExitFailure;
    }
    std::printf("CRL signed again and copied into %zu enclaves\n", sec::ListEnclaves(args.keystore).size());
    return kExitOk;
  }
  return kExitUsage;
}
