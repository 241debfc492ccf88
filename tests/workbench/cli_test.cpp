// The `viewaware` binary end to end: exit codes, one-line errors, --json on stdout only.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.h"
#include "viewaware/file_io.h"

namespace viewaware {
namespace {

struct Run {
  int exit_code = -1;
  std::string out, err;
};

Run RunCli(const std::string& arguments) {
  const std::string err_path = testing::FreshDir("cli_stderr") + "/stderr.txt";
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
    const std::string out = testing::FreshDir("cli_demo");
    const Run run = RunCli("demo --out " + out + " --category chair --count 2 --seed 3");
    REQUIRE_MESSAGE(run.exit_code == 0, run.err);
    return out;
  }();
  return dir;
}

TEST_CASE("demo writes images, annotations and truth, and prints a summary table") {
  const std::string out = testing::FreshDir("cli_demo_table");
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

TEST_CASE("bad input exits with code 2 and a one-line message naming file and field") {
  const std::string dir = testing::FreshDir("cli_bad");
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
  Run run = RunCli("demo --out " + testing::FreshDir("cli_bad_opts") + " --category sofa");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("category") != std::string::npos);
  run = RunCli("demo --out " + testing::FreshDir("cli_bad_opts") + " --noise -1");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("noise") != std::string::npos);
  run = RunCli("frobnicate");
  CHECK(run.exit_code == 2);
}

}  // namespace
}  // namespace viewaware
