#include "process.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

extern char** environ;

namespace rover::testing {

std::unique_ptr<Process> Process::Start(const std::vector<std::string>& argv_in, ProcessOptions options) {
  if (argv_in.empty()) return nullptr;
  std::vector<std::string> argv = options.netns_exec;
  argv.insert(argv.end(), argv_in.begin(), argv_in.end());

  std::unique_ptr<Process> self(new Process());
  if (options.log_path.empty()) {
    std::string base = argv_in[0].substr(argv_in[0].find_last_of('/') + 1);
    static std::atomic<int> log_counter{0};
    options.log_path =
        "/tmp/" + base + "-" + std::to_string(::getpid()) + "-" + std::to_string(log_counter++) + ".log";
  }
  self->log_path_ = options.log_path;

  // Build everything the child needs before fork: only async-signal-safe calls after.
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) env_storage.emplace_back(*e);
  for (const auto& e : options.extra_env) env_storage.push_back(e);
  std::vector<char*> envp;
  for (auto& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int log_fd = ::open(self->log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) return nullptr;

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    return nullptr;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    // Die with the test: a test process that crashes or is killed (a sanitizer abort,
    // ctest's timeout) runs no destructor, and a vehicle left running keeps publishing
    // on its domain id, which a later test may draw again.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the prctl
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execvpe(args[0], args.data(), envp.data());
    const char msg[] = "exec failed\n";
    [[maybe_unused]] auto n = ::write(STDERR_FILENO, msg, sizeof(msg) - 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so Signal() works right away
  ::close(log_fd);
  self->pid_ = pid;
  return self;
}

Process::~Process() {
  if (pid_ > 0) Stop(std::chrono::milliseconds(2000));
  RemoveStaleSharedMemory();
}

bool Process::Running() {
  if (exit_code_) return false;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    // Take the rest of the group with it (helpers it may have started).
    ::kill(-pid_, SIGKILL);
    return false;
  }
  return true;
}

void Process::Signal(int signal_number) const {
  if (pid_ > 0) ::kill(-pid_, signal_number);
}

std::optional<int> Process::Wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (Running()) {
    if (std::chrono::steady_clock::now() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return exit_code_;
}

int Process::Stop(std::chrono::milliseconds grace) {
  if (!Running()) return *exit_code_;
  Signal(SIGCONT);  // a SIGSTOPped child cannot handle SIGTERM
  Signal(SIGTERM);
  if (auto code = Wait(grace)) return *code;
  Signal(SIGKILL);
  auto code = Wait(std::chrono::milliseconds(5000));
  return code.value_or(-1);
}

std::string Process::LogTail(std::size_t max_bytes) const {
  std::string text = ReadFile(log_path_);
  if (text.size() > max_bytes) text = "..." + text.substr(text.size() - max_bytes);
  return "---- " + log_path_ + " ----\n" + text;
}

double ResidentMiB(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;  // "... kB"
  }
  return 0.0;
}

int FreshDomainId() {
  // Each id is reserved machine-wide by an exclusive flock on a lock file that this
  // process keeps open until it exits (the kernel drops the lock then, even after a
  // SIGKILL). Two test processes, of one ctest run or of two checkouts building side by
  // side, therefore never get the same id while both live.
  constexpr int kFirst = 100;
  constexpr int kCount = 100;
  static std::atomic<unsigned> next{static_cast<unsigned>(::getpid()) * 7u};
  const std::string dir = "/tmp/roverlink-test-domains";
  ::mkdir(dir.c_str(), 01777);
  for (int attempt = 0; attempt < 50; ++attempt) {
    for (int i = 0; i < kCount; ++i) {
      const int id = kFirst + static_cast<int>(next++ % kCount);
      const std::string path = dir + "/" + std::to_string(id) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return id;  // fd stays open: the reservation
      ::close(fd);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::fprintf(stderr, "FreshDomainId: all %d test domain ids are in use\n", kCount);
  std::abort();
}

int RemoveStaleSharedMemory() {
  const std::string dir = "/dev/shm/";
  std::vector<std::string> locks;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      if (name.rfind("fastrtps_", 0) == 0 && name.size() > 3 &&
          name.compare(name.size() - 3, 3, "_el") == 0) {
        locks.push_back(name);
      }
    }
    ::closedir(d);
  }
  int removed = 0;
  for (const auto& lock_name : locks) {
    const std::string lock_path = dir + lock_name;
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) continue;
    const bool stale = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (stale) {
      const std::string segment = lock_path.substr(0, lock_path.size() - 3);
      ::unlink(segment.c_str());
      ::unlink(lock_path.c_str());
      ++removed;
    }
    ::close(fd);  // releases the flock if we took it
  }
  return removed;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::optional<std::string> WaitForLogMatch(const Process& process, const std::string& pattern,
                                           std::chrono::milliseconds timeout) {
  const std::regex re(pattern);
  std::optional<std::string> found;
  WaitUntil(
      [&] {
        std::smatch m;
        const std::string log = ReadFile(process.log_path());
        if (!std::regex_search(log, m, re)) return false;
        found = m.size() > 1 ? m[1].str() : m[0].str();
        return true;
      },
      timeout);
  return found;
}

}  // namespace rover::testing
