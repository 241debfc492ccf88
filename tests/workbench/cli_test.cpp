// The `viewaware` binary end to end: exit codes, one-line errors, --json on stdout only.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util.h"
#include "viewaware/calibration.h"
#include "viewaware/file_io.h"
#include "viewaware/proxies.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

struct Run {
  int exit_code = -1;
  std::string out, err;
};

// ctest runs each TEST_CASE in its own process, several at once: folders carry the pid.
std::string ProcessDir(const std::string& name) {
  return testing::FreshDir(name + "_" + std::to_string(::getpid()));
}

Run RunCli(const std::string& arguments) {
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

// The demo data is made once per test binary run.
const std::string& DemoDir() {
  static const std::string dir = [] {
    const std::string out = ProcessDir("cli_demo");
    const Run run = RunCli("demo --out " + out + " --category chair --count 2 --seed 3");
    REQUIRE_MESSAGE(run.exit_code == 0, run.err);
    return out;
  }();
  return dir;
}

TEST_CASE("demo writes images, annotations and truth, and prints a summary table") {
  const std::string out = ProcessDir("cli_demo_table");
  const Run run = RunCli("demo --out " + out + " --category cup --count 3");
  CHECK(run.exit_code == 0);
  CHECK(run.out.find("category") != std::string::npos);
  CHECK(run.out.find("cup") != std::string::npos);
  for (const char* suffix : {".png", ".json", ".truth.json"}) {
    CHECK(std::filesystem::exists(out + "/cup/cup_01" + suffix));
  }
  CHECK(std::filesystem::exists(out + "/cup/category.json"));
}

TEST_CASE("inspect --json prints exactly one JSON object on stdout") {
  const Run run = RunCli("inspect " + DemoDir() + "/chair/chair_01.json --json");
  CHECK(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);  // throws on anything extra
  CHECK(report["category"] == "chair");
  CHECK(report["components"].size() >= 3);
  CHECK(report["edges"].size() >= 2);
  CHECK(report["frame"]["parallel"]["x"].size() >= 2);
}

TEST_CASE("inspect prints components, edges and the frame as text") {
  const Run run = RunCli("inspect " + DemoDir() + "/chair/chair_01.json");
  CHECK(run.exit_code == 0);
  CHECK(run.out.find("seat#1") != std::string::npos);
  CHECK(run.out.find("edges (") != std::string::npos);
  CHECK(run.out.find("frame: origin") != std::string::npos);
}

std::vector<std::string> Keys(const nlohmann::ordered_json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

const std::vector<std::string> kCameraKeys = {"focal", "euler_zyx", "translation", "width",
                                              "height"};
const std::vector<std::string> kSummaryKeys = {"termination", "message",    "iterations",
                                               "initial_cost", "final_cost", "time_s"};

TEST_CASE("calibrate --json prints the documented keys in order, enums spelled as in traces") {
  const std::string trace = ProcessDir("cli_calibrate") + "/calibration.jsonl";
  const Run run =
      RunCli("calibrate " + DemoDir() + "/chair/chair_01.json --json --trace " + trace);
  CHECK(run.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(run.out);  // throws on anything extra
  CHECK(Keys(out) == std::vector<std::string>{"camera", "focal_source", "focal_determined",
                                              "min_singular_value",
                                              "min_singular_value_no_prior", "residuals",
                                              "summary", "warnings"});
  CHECK(Keys(out["camera"]) == kCameraKeys);
  CHECK(Keys(out["summary"]) == kSummaryKeys);
  CHECK(Keys(out["residuals"]) ==
        std::vector<std::string>{"a1_equations", "a1_relative", "origin_px", "up_px", "axis_px",
                                 "line_rms_px", "circle_rms_px", "rms_px"});
  CHECK(out["summary"]["termination"] == "CONVERGENCE");
  FocalSource source = FocalSource::kFixed;
  CHECK(FocalSourceFromString(out["focal_source"].get<std::string>(), &source));
  CHECK(HasCue(source, FocalSource::kVanishingPoints));
  // The trace's last line is the same summary, in the same spelling.
  const std::vector<Trace> traces = ReadTraces(trace);
  REQUIRE(traces.size() == 1);
  CHECK(traces[0].summary.termination == Termination::kConvergence);
  CHECK(traces[0].summary.iterations == out["summary"]["iterations"].get<int>());
}

TEST_CASE("fit --json prints the camera, cuboids and summary with their documented keys") {
  const Run run = RunCli("fit " + DemoDir() + "/chair/chair_01.json --json");
  CHECK(run.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(run.out);
  CHECK(Keys(out) == std::vector<std::string>{"camera", "category", "cuboids", "energies",
                                              "file", "focal_source", "summary"});
  CHECK(Keys(out["camera"]) ==
        std::vector<std::string>{"euler_zyx", "focal", "height", "translation", "width"});
  CHECK(Keys(out["summary"]) ==
        std::vector<std::string>{"final_cost", "initial_cost", "iterations", "message",
                                 "residual_blocks", "termination", "time_s", "usable"});
  CHECK(out["summary"]["usable"] == true);
  REQUIRE(out["cuboids"].size() >= 3);
  for (const auto& cuboid : out["cuboids"]) {
    InitMethod method = InitMethod::kGiven;
    CHECK(InitMethodFromString(cuboid["init_method"].get<std::string>(), &method));
    CHECK(method != InitMethod::kGiven);
  }
}

TEST_CASE("bad input exits with code 2 and a one-line message naming file and field") {
  const std::string dir = ProcessDir("cli_bad");
  WriteFileAtomically(dir + "/broken.json", "{\"shapes\": [");
  Run run = RunCli("inspect " + dir + "/broken.json");
  CHECK(run.exit_code == 2);
  CHECK(run.err.rfind("error: " + dir + "/broken.json: malformed JSON: parse error", 0) == 0);
  CHECK(run.err.find('\n') == run.err.size() - 1);
  CHECK(run.out.empty());

  run = RunCli("inspect " + dir + "/absent.json");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/absent.json: no such file\n");

  WriteFileAtomically(dir + "/no_image.json",
                      R"({"shapes": [], "imagePath": "gone.png", "imageWidth": 10,
                          "imageHeight": 10})");
  run = RunCli("inspect " + dir + "/no_image.json --category chair");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/no_image.json: imagePath: image 'gone.png': no such file\n");

  run = RunCli("inspect " + DemoDir() + "/chair/chair_01.json --category sofa");
  CHECK(run.exit_code == 2);
  CHECK(run.err.rfind("error: sofa: category: neither a built-in category", 0) == 0);
}

TEST_CASE("bad options and usage exit with code 2") {
  Run run = RunCli("demo --out " + ProcessDir("cli_bad_opts") + " --category sofa");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("category") != std::string::npos);
  run = RunCli("demo --out " + ProcessDir("cli_bad_opts") + " --noise -1");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("noise") != std::string::npos);
  run = RunCli("frobnicate");
  CHECK(run.exit_code == 2);
}

}  // namespace
}  // namespace viewaware
