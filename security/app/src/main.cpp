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
  bool publish_given = false, subscribe_given = false;  // (replace the role's lists)
  double enclave_days = 365.0;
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

  sub.list = app.add_subcommand("list", "list the enclaves");
  sub.list->add_option("keystore", a.keystore, "keystore directory")->required();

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
  options.domain_min = a.domain_min;
  options.domain_max = a.domain_max;
  const auto status = sec::CreateEnclave(a.keystore, a.enclave, options);
  if (!status.ok()) {
    std::fprintf(stderr, "rover-keystore: %s\n", status.message().c_str());
    return kExitFailure;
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
  if (*sub.list) {
    for (const auto& name : sec::ListEnclaves(args.keystore)) std::printf("%s\n", name.c_str());
    return kExitOk;
  }
  if (*sub.verify) return RunVerify(args);
  return kExitUsage;
}
