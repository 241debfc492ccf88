// The workbench's command line shares --distortion with `viewaware` (workbench/src/cli/
// distortion.cpp): the same values, the same messages, and the calibration panel starts with it.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "test_util.h"
#include "workbench/cli_run.h"
#include "viewaware/file_io.h"

namespace viewaware {
namespace {

using testing::ProcessDir;

// Runs the workbench binary; its exit code, stderr in `err`.
int RunWorkbench(const std::string& arguments, std::string* err) {
  const std::string dir = ProcessDir("cli_workbench_err");
  const std::string command =
      "LP_NUM_THREADS=2 '" WORKBENCH_BIN "' " + arguments + " >/dev/null 2>" + dir + "/err.txt";
  const int status = std::system(command.c_str());
  *err = ReadFileToString(dir + "/err.txt");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_CASE("workbench --distortion reaches the calibration, and bad values read as in viewaware") {
  const std::string dir = ProcessDir("cli_workbench_distortion");
  REQUIRE(testing::RunCli("demo --out " + dir + "/demo --category chair --count 1").exit_code == 0);
  WriteFileAtomically(dir + "/script.json", R"({"actions": [{"action": "frames", "count": 1}]})");
  std::string err;
  const int code = RunWorkbench("--headless --script " + dir + "/script.json --out " + dir +
                                    "/out --state-out " + dir + "/state.json " +
                                    "--distortion=-0.09,0.01,0,0,0.002 " + dir +
                                    "/demo/chair/chair_01.json",
                                &err);
  INFO(err);
  REQUIRE(code == 0);
  const nlohmann::json state = nlohmann::json::parse(ReadFileToString(dir + "/state.json"));
  CHECK(state["distortion"] == nlohmann::json({-0.09, 0.01, 0.0, 0.0, 0.002}));
  CHECK(state["errors"].empty());

  const std::pair<const char*, const char*> bad[] = {
      {"1,2", "--distortion: expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got 2: 1,2"},
      {"x,0,0,0,0", "--distortion: coefficient 1 (k1) is not a finite number: 'x'"}};
  for (const auto& [value, message] : bad) {
    CAPTURE(value);
    CHECK(RunWorkbench(std::string("--distortion=") + value, &err) == 2);
    CHECK(err.rfind(message, 0) == 0);  // CLI11's own line, as `viewaware` prints after its name
    const testing::Run cli = testing::RunCli("calibrate x.json --distortion=" + std::string(value));
    CHECK(cli.err == std::string("viewaware: ") + message + "\n");
  }
}

}  // namespace
}  // namespace viewaware
