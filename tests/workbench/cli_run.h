// Runs the `viewaware` binary (VIEWAWARE_CLI, set by tests/CMakeLists.txt for cli_tests) the way
// a user's shell does: stdout captured, stderr kept apart, the exit status decoded.
#pragma once

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "test_util.h"
#include "viewaware/file_io.h"

namespace viewaware {
namespace testing {

struct Run {
  int exit_code = -1;
  std::string out, err;
};

// ctest runs each TEST_CASE in its own process, several at once: folders carry the pid.
inline std::string ProcessDir(const std::string& name) {
  return FreshDir(name + "_" + std::to_string(::getpid()));
}

inline Run RunCli(const std::string& arguments) {
  static const std::string err_dir = ProcessDir("cli_stderr");
  const std::string err_path = err_dir + "/stderr.txt";
  const std::string command = std::string(VIEWAWARE_CLI) + " " + arguments + " 2>" + err_path;
  Run run;
  FILE* pipe = ::popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) run.out.append(buffer, n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = ReadFileToString(err_path);
  return run;
}

}  // namespace testing
}  // namespace viewaware
