// Running the magnav binary as a user would (tests/cli only: they need the program built).
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "tests/support/test_support.hpp"

namespace magnav::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs a command line through the shell, stdin empty, stdout and stderr kept.
inline CommandResult run_command(const std::string& command) {
  TempDir tmp;
  const std::string cmd = command + " >'" + tmp.file("out") + "' 2>'" + tmp.file("err") + "' </dev/null";
  int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(tmp.file("out"));
  r.err = slurp(tmp.file("err"));
  return r;
}

// Runs `magnav ARGS` through the shell; ARGS are passed verbatim (quote them yourself).
inline CommandResult run_magnav(const std::string& args, const std::string& env = "") {
  return run_command(env + (env.empty() ? "" : " ") + std::string("'") + MAGNAV_BINARY + "' " + args);
}

// Starts `magnav ARGS` in the background (no shell between: signals reach it directly).
inline pid_t spawn_magnav(const std::vector<std::string>& args, const std::string& err_file) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* err = std::freopen(err_file.c_str(), "w", stderr);
    (void)err;
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    (void)out;
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(MAGNAV_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(MAGNAV_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

inline int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace magnav::test
