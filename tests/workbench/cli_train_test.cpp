// `viewaware train` end to end (§4.1): the model file, the traces, --json, bad input.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "test_util.h"
#include "workbench/cli_run.h"
#include "viewaware/file_io.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using testing::Run;
using testing::RunCli;

std::string Dir(const std::string& name) { return testing::ProcessDir(name); }

TEST_CASE("train writes a versioned model, one em trace per candidate, and the search as JSON") {
  const std::string dir = Dir("cli_train");
  REQUIRE(RunCli("demo --out " + dir + "/data --category chair --count 6 --seed 4").exit_code == 0);
  const std::string model_path = dir + "/chair_model.json", trace_path = dir + "/em.jsonl";
  const Run run = RunCli("train " + dir + "/data/chair --out " + model_path + " --trace " + trace_path + " --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json out = nlohmann::json::parse(run.out);
  CHECK(out["chosen"]["R"].get<int>() >= 1);
  CHECK(out["chosen"]["S"].size() == 6);
  CHECK(out["chosen"]["S"]["seat"].get<int>() >= 1);
  CHECK(out["images"] == 6);
  const nlohmann::json model = nlohmann::json::parse(ReadFileToString(model_path));
  CHECK(model["format"] == "viewaware-bn");
  CHECK(model["version"] == 1);
  CHECK(model["structure"]["R"] == out["chosen"]["R"]);
  CHECK(model["training"].size() == 6);
  const std::vector<Trace> traces = ReadTraces(trace_path);
  CHECK(traces.size() == out["candidates"].size());
  for (const Trace& trace : traces) {
    CHECK(trace.header.stage == "em");
    CHECK_FALSE(trace.iterations.empty());
  }
}

TEST_CASE("train refuses too few images and mixed categories with one line, writing nothing") {
  const std::string dir = Dir("cli_train_bad");
  REQUIRE(RunCli("demo --out " + dir + "/data --category chair --count 2 --seed 4").exit_code == 0);
  const std::string chairs = dir + "/data/chair";
  Run run = RunCli("train " + chairs + " --out " + dir + "/m.json");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + chairs + ": annotations: 2 usable, the structure search needs at least 4\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/m.json"));
  REQUIRE(RunCli("demo --out " + dir + "/data --category cup --count 2 --seed 4").exit_code == 0);
  run = RunCli("train " + dir + "/data --out " + dir + "/m.json");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/data/cup/cup_01.json: category: 'cup', the first annotation's is 'chair'\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/m.json"));
}

}  // namespace
}  // namespace viewaware
