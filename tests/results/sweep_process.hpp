#pragma once
// Runs the built `sweep` binary and collects its exit code and output; and a scratch folder
// per test.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "../orchestrator/scratch_dir.hpp"

namespace sweep::results::testing {

// The orchestrator tests' scratch folder: one per test, removed afterwards.
using sweep::orchestrator::testing::ScratchDir;

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct Finished {
  int code = -1;
  std::string out, err;
};

/// `sweep ARGS...` with stdout and stderr in files of `dir`; `path_variable` replaces PATH
/// in the child (to hide gnuplot).
inline Finished run_sweep(const ScratchDir& dir, const std::vector<std::string>& args,
                          const std::optional<std::string>& path_variable = std::nullopt) {
  const std::string out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  std::string binary = SWEEP_BINARY;
  std::vector<std::string> copy = args;
  std::vector<char*> argv = {binary.data()};
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (path_variable) ::setenv("PATH", path_variable->c_str(), 1);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(120);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  Finished f;
  f.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  f.out = slurp(out);
  f.err = slurp(err);
  return f;
}

}  // namespace sweep::results::testing
