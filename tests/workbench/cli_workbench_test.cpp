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

// Runs the workbench binary (after `environment`, an `env ...` prefix); its exit code, stderr
// in `err`. `timeout 60`: a hang fails the test (124) instead of hanging ctest.
int RunWorkbench(const std::string& arguments, std::string* err, const std::string& environment = "") {
  const std::string dir = ProcessDir("cli_workbench_err");
  const std::string command = "LP_NUM_THREADS=2 timeout 60 " + environment + " '" WORKBENCH_BIN "' " +
                              arguments + " >/dev/null 2>" + dir + "/err.txt";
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
      {"x,0,0,0,0", "--distortion: coefficient 1 (k1) is not a finite number: 'x'"},
      {"19,0,0,0,0", "--distortion: coefficient 1 (k1) is 19, outside [-2, 2] (no lens of this model)"},
      {"0,0,0,0.5,0", "--distortion: coefficient 4 (p2) is 0.5, outside [-0.2, 0.2] (no lens of this model)"}};
  for (const auto& [value, message] : bad) {
    CAPTURE(value);
    CHECK(RunWorkbench(std::string("--distortion=") + value, &err) == 2);
    CHECK(err.rfind(message, 0) == 0);  // CLI11's own line, as `viewaware` prints after its name
    const testing::Run cli = testing::RunCli("calibrate x.json --distortion=" + std::string(value));
    CHECK(cli.err == std::string("viewaware: ") + message + "\n");
  }
}

// Issue 30 item 15: no X server, no silent hang or silent success.
TEST_CASE("workbench without a display says it cannot open a window and exits non-zero") {
  const std::string dir = ProcessDir("cli_workbench_nodisplay");
  REQUIRE(testing::RunCli("demo --out " + dir + "/demo --category chair --count 1").exit_code == 0);
  const std::string file = dir + "/demo/chair/chair_01.json";
  for (const std::string& environment : {std::string("env -u DISPLAY"), std::string("env DISPLAY=:98765")}) {
    for (const std::string& arguments : {std::string(), "--frames 5 '" + file + "'"}) {
      CAPTURE(environment);
      CAPTURE(arguments);
      std::string err;
      CHECK(RunWorkbench(arguments, &err, environment) == 1);
      CHECK(err.rfind("workbench: cannot open a window (glfw: glfwInit failed: ", 0) == 0);
      CHECK(err.find("run with --headless --script S.json --out DIR") != std::string::npos);
    }
  }
  std::string err;
  CHECK(RunWorkbench("--backend osmesa '" + file + "'", &err) == 2);
  CHECK(err == "workbench: --backend osmesa draws offscreen: add --headless (with --script S.json or --tour, and --out DIR)\n");
}

}  // namespace
}  // namespace viewaware
