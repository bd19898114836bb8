// with_fresh_domain <command> [args...]: runs the command with every "@DOMAIN@" in its
// arguments replaced by a DDS domain id from FreshDomainId(), held for the command's
// whole run, and exits with the command's exit code (128 + signal if it was killed).
// For tests that are not C++ (CMake scripts run by ctest): they get their domain from
// the same machine-wide allocator as every other test.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "process.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: with_fresh_domain <command> [args...] (@DOMAIN@ is replaced)\n");
    return 2;
  }
  const std::string domain = std::to_string(rover::testing::FreshDomainId());
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::string& a : args) {
    for (std::size_t at = a.find("@DOMAIN@"); at != std::string::npos; at = a.find("@DOMAIN@", at)) {
      a.replace(at, 8, domain);
    }
  }
  std::vector<char*> exec_argv;
  for (std::string& a : args) exec_argv.push_back(a.data());
  exec_argv.push_back(nullptr);
  // Fork rather than exec: the reservation is a lock this process holds until it exits.
  const pid_t child = ::fork();
  if (child < 0) {
    std::perror("with_fresh_domain: fork");
    return 1;
  }
  if (child == 0) {
    ::execvp(exec_argv[0], exec_argv.data());
    std::fprintf(stderr, "with_fresh_domain: cannot run %s\n", exec_argv[0]);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}
