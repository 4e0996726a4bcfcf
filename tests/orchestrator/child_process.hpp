#pragma once
// The built `sweep` (or any program) as a child process of a test: started with its stdout
// and stderr in files of a scratch folder, waited for, polled without reaping.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "scratch_dir.hpp"

namespace sweep::orchestrator::testing {

struct Finished {
  int code = -1;  ///< exit status, or 128 + the signal that ended it
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct SpawnOptions {
  rlim_t file_size_limit = 0;      ///< > 0: RLIMIT_FSIZE of the child (a "full disk")
  bool own_process_group = false;  ///< so that signals to its group miss the test runner
};

/// Starts `command` (command[0]: the program's path), stdout and stderr to files in `dir`.
inline pid_t spawn_command(const ScratchDir& dir, const std::vector<std::string>& command,
                           SpawnOptions options = {}) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  const pid_t pid = fork();
  if (pid == 0) {
    if (options.own_process_group) setpgid(0, 0);
    if (options.file_size_limit > 0) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{options.file_size_limit, options.file_size_limit};
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(121);
    }
    std::vector<std::string> copy = command;
    std::vector<char*> argv;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(120);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Starts the built `sweep ARGS...`.
inline pid_t spawn(const ScratchDir& dir, const std::vector<std::string>& args,
                   rlim_t file_size_limit = 0) {
  std::vector<std::string> command = {SWEEP_BINARY};
  command.insert(command.end(), args.begin(), args.end());
  return spawn_command(dir, command, {file_size_limit, false});
}

inline Finished wait_for(const ScratchDir& dir, pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  Finished f;
  f.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  f.out = slurp(dir.file("stdout.txt"));
  f.err = slurp(dir.file("stderr.txt"));
  return f;
}

inline Finished sweep(const ScratchDir& dir, const std::vector<std::string>& args) {
  return wait_for(dir, spawn(dir, args));
}

/// Whether `pid` is still running (without reaping it): polling loops wait on a child's
/// progress until it is there or the child has ended, never for a fixed number of sleeps.
inline bool still_running(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == 0;
}

}  // namespace sweep::orchestrator::testing
