#include "egress_hooks.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fcntl.h>
#include <net/if.h>
#include <signal.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

extern char** environ;

namespace rover::link {
namespace {

// The child's stdout and stderr into one pipe, its signal mask cleared (the emulator
// blocks the signals it reads through a signalfd, and a blocked mask is inherited), in a
// process group of its own (a signal sent to the emulator's group is not for it).
Result<pid_t> Spawn(const std::vector<std::string>& argv, int out_fd) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_fd, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int error = posix_spawnp(&pid, args[0], &actions, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (error == ENOENT) {
    return Status(StatusCode::kUnavailable,
                  fmt::format("{} not found on PATH (scripts/setup.sh installs it)", argv[0]));
  }
  if (error != 0) {
    return Status(StatusCode::kUnavailable, fmt::format("{}: {}", argv[0], std::strerror(error)));
  }
  return pid;
}

std::string ReadAll(int fd) {
  std::string text;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      text.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      return text;
    }
  }
}

std::string Trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

// The commands that add a rule and remove it again: one spec, -I or -D before it.
std::vector<std::string> RuleCommand(const char* tool, const char* action, const std::string& interface,
                                     std::uint16_t queue_num) {
  return {tool,
          "-w",
          action,
          "OUTPUT",
          "-o",
          interface,
          "-j",
          "NFQUEUE",
          "--queue-num",
          std::to_string(queue_num),
          "--queue-bypass"};
}

}  // namespace

Status RunTool(const std::vector<std::string>& argv) {
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return {StatusCode::kIoError, std::strerror(errno)};
  const Result<pid_t> pid = Spawn(argv, pipe_fds[1]);
  ::close(pipe_fds[1]);
  if (!pid.ok()) {
    ::close(pipe_fds[0]);
    return pid.status();
  }
  const std::string output = Trimmed(ReadAll(pipe_fds[0]));
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(*pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return Status::Ok();
  const std::string how = WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status))
                                            : fmt::format("signal {}", WTERMSIG(status));
  return {StatusCode::kUnavailable, fmt::format("`{}` failed ({}): {}", fmt::join(argv, " "), how, output)};
}

Result<int> InterfaceMtu(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ || ::if_nametoindex(interface.c_str()) == 0) {
    return Status(StatusCode::kNotFound, fmt::format("--interface {}: no such interface here", interface));
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Status(StatusCode::kIoError, fmt::format("socket: {}", std::strerror(errno)));
  ifreq request{};
  std::snprintf(request.ifr_name, sizeof request.ifr_name, "%s", interface.c_str());
  const int rc = ::ioctl(fd, SIOCGIFMTU, &request);
  const int error = errno;
  ::close(fd);
  if (rc != 0)
    return Status(StatusCode::kIoError, fmt::format("{}: MTU: {}", interface, std::strerror(error)));
  return request.ifr_mtu;
}

Result<std::unique_ptr<EgressHooks>> EgressHooks::Install(const std::string& interface,
                                                          const TbfSettings& tbf, std::uint16_t queue_num) {
  std::unique_ptr<EgressHooks> hooks(new EgressHooks());
  Status s = RunTool({"tc", "qdisc", "add", "dev", interface, "root", "tbf", "rate",
                      std::to_string(tbf.rate_bit_s) + "bit", "burst", std::to_string(tbf.burst_bytes),
                      "limit", std::to_string(tbf.limit_bytes)});
  if (!s.ok()) {
    if (s.message().find("Exclusivity") != std::string::npos ||
        s.message().find("File exists") != std::string::npos) {
      return Status(
          StatusCode::kUnavailable,
          fmt::format("{} has a root qdisc already (another emulator on it, or one killed by SIGKILL: "
                      "`tc qdisc del dev {} root` removes it): {}",
                      interface, interface, s.message()));
    }
    return s;
  }
  hooks->undo_.push_back({"tc", "qdisc", "del", "dev", interface, "root"});
  for (const char* tool : {"iptables", "ip6tables"}) {
    s = RunTool(RuleCommand(tool, "-I", interface, queue_num));
    if (!s.ok()) {
      return Status(StatusCode::kUnavailable, fmt::format("NFQUEUE unavailable: {}", s.message()));
    }
    hooks->undo_.push_back(RuleCommand(tool, "-D", interface, queue_num));
  }
  return hooks;
}

std::vector<std::string> EgressHooks::Remove() {
  std::vector<std::string> errors;
  while (!undo_.empty()) {
    if (Status s = RunTool(undo_.back()); !s.ok()) errors.push_back(s.message());
    undo_.pop_back();
  }
  return errors;
}

EgressHooks::~EgressHooks() {
  for (const std::string& e : Remove())
    std::fprintf(stderr, "rover-link-emulator: teardown: %s\n", e.c_str());
}

}  // namespace rover::link
