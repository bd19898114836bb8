#pragma once
// Child processes for multi-process tests: each child runs in its own process
// group, its stdout+stderr go to a log file, and the destructor kills the whole
// group (SIGTERM, then SIGKILL) and reaps it, so a failing test leaves nothing
// running. Logs are kept and can be printed on failure.
#include <sys/types.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rover::testing {

struct ProcessOptions {
  std::string log_path;                 ///< stdout+stderr; empty = /tmp/<name>-<pid>.log
  std::vector<std::string> extra_env;   ///< "KEY=VALUE" entries added to the environment
  std::vector<std::string> netns_exec;  ///< prefix, e.g. {"ip", "netns", "exec", "hostA"}
};

class Process {
 public:
  /// Starts argv[0] (a path) with its arguments. nullptr if fork/exec failed.
  [[nodiscard]] static std::unique_ptr<Process> Start(const std::vector<std::string>& argv,
                                                      ProcessOptions options = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& log_path() const { return log_path_; }
  /// True while the child has not exited (reaps it if it has).
  [[nodiscard]] bool Running();
  /// Sends a signal to the child's process group.
  void Signal(int signal_number) const;
  /// Waits for exit; the exit code (128 + signal when killed), nullopt on timeout.
  std::optional<int> Wait(std::chrono::milliseconds timeout);
  /// SIGTERM, wait up to `grace`, then SIGKILL; returns the exit code.
  int Stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  /// The last `max_bytes` of the log, for failure messages.
  [[nodiscard]] std::string LogTail(std::size_t max_bytes = 4000) const;

 private:
  Process() = default;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string log_path_;
};

/// A DDS domain id for one test run, in 100..199: reserved machine-wide (a lock file
/// held until this process exits), so no two live test processes share one, whether
/// they belong to one ctest run or to two builds running side by side.
int FreshDomainId();

/// Waits until `predicate()` is true or the timeout passes; returns the predicate.
template <class Predicate>
bool WaitUntil(Predicate predicate, std::chrono::milliseconds timeout,
               std::chrono::milliseconds poll = std::chrono::milliseconds(10));

/// Removes Fast DDS shared-memory files in /dev/shm whose owner is gone (a process
/// killed with SIGKILL cannot remove its segments). A segment "fastrtps_X" is
/// stale when nobody holds the flock on its "fastrtps_X_el" companion. Live
/// segments of other processes are never touched. Returns how many were removed.
int RemoveStaleSharedMemory();

/// Reads a whole file; empty if missing.
std::string ReadFile(const std::string& path);

/// A process's resident set size [MiB] (VmRSS); 0 when it is gone.
double ResidentMiB(pid_t pid);

/// Waits until the process's log matches `pattern` (ECMAScript) and returns the match's
/// first group (the whole match if it has none); nullopt on timeout. For what a process
/// prints once and a test needs, e.g. the URL of a server started on port 0.
std::optional<std::string> WaitForLogMatch(const Process& process, const std::string& pattern,
                                           std::chrono::milliseconds timeout);

}  // namespace rover::testing

#include <thread>

template <class Predicate>
bool rover::testing::WaitUntil(Predicate predicate, std::chrono::milliseconds timeout,
                               std::chrono::milliseconds poll) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!predicate()) {
    if (std::chrono::steady_clock::now() > end) return predicate();
    std::this_thread::sleep_for(poll);
  }
  return true;
}
