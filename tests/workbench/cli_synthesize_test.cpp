// `viewaware synthesize` end to end (§4.2): the manifest against the model's own enumeration,
// shards that partition the batch, the histograms, bad input with one line and nothing written.
#include <algorithm>
#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/synthesis.h"
#include "workbench/cli_run.h"

namespace viewaware {
namespace {

using testing::Run;
using testing::RunCli;

// A model trained on eight demo chairs, in the chairs' folder (sources named as files there).
std::string TrainedChairs(const std::string& dir) {
  REQUIRE(RunCli("demo --out " + dir + "/data --category chair --count 8 --seed 4 --no-inspect").exit_code == 0);
  const std::string model = dir + "/data/chair/model.json";
  const Run run = RunCli("train " + dir + "/data/chair --out " + model);
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  return model;
}

nlohmann::json Manifest(const std::string& out) {
  return nlohmann::json::parse(ReadFileToString(out + "/manifest.json"));
}

TEST_CASE("synthesize writes the batch's composites, a manifest of the model's ranked sets and the histograms") {
  const std::string dir = testing::ProcessDir("cli_synthesize");
  const std::string model = TrainedChairs(dir);
  const Run run = RunCli("synthesize " + model + " --out " + dir + "/all --count 6 --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  const nlohmann::json manifest = Manifest(dir + "/all");
  const nlohmann::json& objects = manifest["objects"];
  CHECK(summary["objects"] == objects.size());
  CHECK(manifest["batch"] == 6);
  CHECK(manifest["failed"].empty());
  REQUIRE(objects.size() == 6);

  // The manifest is the model's enumeration: the connected sets, most probable first.
  const BnModelFile file = ReadBnModelFile(model);
  const CategorySpec chair = LoadCategorySpec("chair");
  EnumerationSummary enumerated;
  std::vector<ComponentSet> sets;
  for (const ComponentSet& set : EnumerateComponentSets(EnumerationOptions(), file.model, file.data, &enumerated)) {
    if (ComponentSetConnects(chair, file.data, set)) sets.push_back(set);
  }
  REQUIRE(sets.size() >= 6);
  // synthesize keeps only the head of the ranking it needs (4 x --count, at least 1 000):
  // its connected sets are those of an enumeration keeping as many.
  EnumerationOptions head;
  head.max_sets = manifest["enumerated"].get<int>();
  CHECK(head.max_sets == 1000);  // 4 x 6 is less
  int connected_in_head = 0;
  for (const ComponentSet& set : EnumerateComponentSets(head, file.model, file.data, &enumerated)) {
    connected_in_head += ComponentSetConnects(chair, file.data, set) ? 1 : 0;
  }
  CHECK(manifest["connected"] == connected_in_head);
  CHECK(connected_in_head <= static_cast<int>(sets.size()));
  int fresh = 0;
  std::map<std::string, int> components_tally;
  for (size_t i = 0; i < objects.size(); ++i) {
    const nlohmann::json& o = objects[i];
    const ComponentSet& set = sets[i];
    CHECK(o["file"] == "000" + std::to_string(i + 1) + ".png");
    CHECK(o["probability"].get<double>() == set.probability);
    CHECK(o["viewpoint"] == set.viewpoint);
    CHECK(o["new"] == set.is_new);
    CHECK(o["base"] == file.data.observations[set.sources[0]].source);  // seat is the base type
    CHECK(o["component_count"] == set.components());
    CHECK(o["source_images"] == set.source_images());
    fresh += set.is_new ? 1 : 0;
    ++components_tally[std::to_string(set.components())];
    // Every component named with the image it came from: the set's source of its type.
    std::set<std::string> types;
    for (const nlohmann::json& c : o["components"]) {
      const std::string name = c["component"];
      const std::string type = name.substr(0, name.find('#'));
      types.insert(type);
      const auto l = std::find(file.data.types.begin(), file.data.types.end(), type) - file.data.types.begin();
      REQUIRE(l < static_cast<long>(file.data.types.size()));
      CHECK(c["source"] == file.data.observations[set.sources[l]].source);
    }
    CHECK(static_cast<int>(types.size()) == set.components());
    const Image image = ReadImage(dir + "/all/" + o["file"].get<std::string>(), true);
    CHECK(image.channels == 4);
  }
  CHECK(summary["new"] == fresh);
  for (const auto& [count, n] : components_tally) CHECK(summary["histograms"]["components"][count] == n);
  const Image histograms = ReadImage(dir + "/all/histograms.png");
  CHECK(histograms.width == 960);
  CHECK(histograms.height == 400);

  // Shards: disjoint, and together exactly the whole batch, object for object.
  std::map<std::string, nlohmann::json> union_of_shards;
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string out = dir + "/shard" + std::string(1, shard[0]);
    const Run part = RunCli("synthesize " + model + " --out " + out + " --count 6 --shard " + shard);
    REQUIRE_MESSAGE(part.exit_code == 0, part.err);
    const nlohmann::json m = Manifest(out);
    CHECK(m["objects"].size() == 3);
    for (const nlohmann::json& o : m["objects"]) {
      CHECK(union_of_shards.count(o["file"]) == 0);
      union_of_shards[o["file"]] = o;
      CHECK(std::filesystem::exists(out + "/" + o["file"].get<std::string>()));
    }
  }
  REQUIRE(union_of_shards.size() == objects.size());
  for (const nlohmann::json& o : objects) CHECK(union_of_shards[o["file"]] == o);
}

TEST_CASE("synthesize refuses a missing model, a bad shard, count 0 and an impossible viewpoint, writing nothing") {
  const std::string dir = testing::ProcessDir("cli_synthesize_bad");
  const std::string out = dir + "/out";
  Run run = RunCli("synthesize " + dir + "/missing.json --out " + out);
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/missing.json: no such file\n");
  const std::string model = TrainedChairs(dir);
  run = RunCli("synthesize " + model + " --out " + out + " --shard 3/2");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: --shard: I must be in 1..2, got \"3/2\"\n");
  run = RunCli("synthesize " + model + " --out " + out + " --shard two");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: --shard: expected I/N, the I-th of N parts (e.g. 2/4), got \"two\"\n");
  run = RunCli("synthesize " + model + " --out " + out + " --count 0");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: --count: must be at least 1, got 0\n");
  const int viewpoints = ReadBnModelFile(model).data.viewpoints;
  run = RunCli("synthesize " + model + " --out " + out + " --viewpoint " + std::to_string(viewpoints));
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + model + ": --viewpoint: " + std::to_string(viewpoints) + " is outside 0.." +
                       std::to_string(viewpoints - 1) + " (the model's viewpoint clusters)\n");
  // A model hand-edited into nonsense: one line naming the field.
  std::string text = ReadFileToString(model);
  text.replace(text.find("\"version\": 2"), 12, "\"version\": 7");
  WriteFileAtomically(dir + "/v7.json", text);
  run = RunCli("synthesize " + dir + "/v7.json --out " + out);
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/v7.json: version: 7, this build reads version 2 (train the model again)\n");
  CHECK_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace viewaware
