// `viewaware train` end to end (§4.1): the model file, the traces, --json, bad input.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "test_util.h"
#include "workbench/cli_run.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"
#include "viewaware/synthesis.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using testing::Run;
using testing::RunCli;

std::string Dir(const std::string& name) { return testing::ProcessDir(name); }

// stderr without train's progress lines ("fitting annotations: 3/40", one per tenth).
std::string WithoutProgress(const std::string& err) {
  std::string out;
  for (size_t at = 0; at < err.size();) {
    const size_t end = std::min(err.find('\n', at), err.size());
    const std::string line = err.substr(at, end - at + 1);
    if (line.rfind("fitting annotations: ", 0) != 0) out += line;
    at = end + 1;
  }
  return out;
}

// `count` demo images of `category` generated under DIR/data; returns their folder.
std::string DemoFolder(const std::string& dir, const std::string& category, int count, int seed) {
  const Run demo = RunCli("demo --out " + dir + "/data --category " + category + " --count " +
                          std::to_string(count) + " --seed " + std::to_string(seed));
  REQUIRE_MESSAGE(demo.exit_code == 0, demo.err);
  return dir + "/data/" + category;
}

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
  CHECK(model["version"] == kBnModelFileVersion);
  CHECK(model["structure"]["R"] == out["chosen"]["R"]);
  CHECK(model["training"].size() == 6);
  const std::vector<Trace> traces = ReadTraces(trace_path);
  CHECK(traces.size() == out["candidates"].size());
  for (const Trace& trace : traces) {
    CHECK(trace.header.stage == "em");
    CHECK_FALSE(trace.iterations.empty());
  }
}

TEST_CASE("train --json compares the learnt styles with the truth files beside the annotations") {
  const std::string dir = Dir("cli_train_ari");
  const std::string data = DemoFolder(dir, "toy_plane", 8, 2);
  const Run run = RunCli("train " + data + " --out " + dir + "/model.json --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json out = nlohmann::json::parse(run.out);
  REQUIRE(out.contains("ari_family"));
  const double ari_family = out["ari_family"].get<double>();
  CHECK(ari_family >= -1.0);
  CHECK(ari_family <= 1.0);
  // One entry per type present, over exactly the images whose annotation has that type.
  const nlohmann::json& per_type = out["ari_style_per_type"];
  std::map<std::string, int> images_with;
  std::map<std::string, std::set<std::string>> true_styles;
  for (const auto& entry : std::filesystem::directory_iterator(data)) {
    const std::string path = entry.path().string();
    if (path.size() < 11 || path.compare(path.size() - 11, 11, ".truth.json") != 0) continue;
    const nlohmann::json truth = nlohmann::json::parse(ReadFileToString(path));
    std::set<std::string> types;
    for (const nlohmann::json& part : truth["components"]) {
      types.insert(part["component"].get<std::string>());
      true_styles[part["component"]].insert(part["style"].get<std::string>());
    }
    for (const std::string& type : types) ++images_with[type];
  }
  CHECK(per_type.size() == images_with.size());
  std::vector<double> informative;
  for (const auto& [type, images] : images_with) {
    INFO(type);
    REQUIRE(per_type.contains(type));
    CHECK(per_type[type]["images"] == images);
    CHECK(per_type[type]["styles"] == true_styles[type].size());
    CHECK(per_type[type]["learnt"].get<int>() <= out["chosen"]["S"][type].get<int>());
    if (true_styles[type].size() >= 2) informative.push_back(per_type[type]["ari"].get<double>());
  }
  REQUIRE_FALSE(informative.empty());
  std::sort(informative.begin(), informative.end());
  const size_t n = informative.size();
  const double median = n % 2 ? informative[n / 2] : 0.5 * (informative[n / 2 - 1] + informative[n / 2]);
  CHECK(out["ari_style"].get<double>() == doctest::Approx(median));

  // Without the truth files: no ARI fields.
  for (const auto& entry : std::filesystem::directory_iterator(data)) {
    const std::string path = entry.path().string();
    if (path.find(".truth.json") != std::string::npos) std::filesystem::remove(path);
  }
  const Run without = RunCli("train " + data + " --out " + dir + "/model2.json --json");
  REQUIRE_MESSAGE(without.exit_code == 0, without.err);
  const nlohmann::json plain = nlohmann::json::parse(without.out);
  CHECK_FALSE(plain.contains("ari_family"));
  CHECK_FALSE(plain.contains("ari_style"));
  CHECK_FALSE(plain.contains("ari_style_per_type"));
}

TEST_CASE("train refuses too few images and mixed categories with one line, writing nothing") {
  const std::string dir = Dir("cli_train_bad");
  REQUIRE(RunCli("demo --out " + dir + "/data --category chair --count 2 --seed 4").exit_code == 0);
  const std::string chairs = dir + "/data/chair";
  Run run = RunCli("train " + chairs + " --out " + dir + "/m.json");
  CHECK(run.exit_code == 2);
  CHECK(WithoutProgress(run.err) == "error: " + chairs + ": annotations: 2 usable of 2, the structure search needs at least 4\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/m.json"));
  REQUIRE(RunCli("demo --out " + dir + "/data --category cup --count 2 --seed 4").exit_code == 0);
  run = RunCli("train " + dir + "/data --out " + dir + "/m.json");
  CHECK(run.exit_code == 2);
  CHECK(WithoutProgress(run.err) == "error: " + dir + "/data/cup/cup_01.json: category: 'cup', the first annotation's is 'chair'\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/m.json"));
}

// Issue 30 item 11: one bad annotation does not stop a folder.
TEST_CASE("train skips an annotation it cannot use, naming it and why, and --strict refuses it") {
  const std::string dir = Dir("cli_train_skip");
  const std::string chairs = DemoFolder(dir, "chair", 6, 3);
  // chair_03: axis_z drawn along axis_y (a degenerate frame); chair_05: not JSON.
  LabelMeDocument degenerate = ReadLabelMe(chairs + "/chair_03.json");
  const auto shape = [&](const std::string& label) -> LabelMeShape& {
    return *std::find_if(degenerate.shapes.begin(), degenerate.shapes.end(),
                         [&](const LabelMeShape& s) { return s.label == label; });
  };
  shape("axis_z").points = shape("axis_y").points;
  shape("axis_z").points[1] += Eigen::Vector2d(0.01, 0.01);
  WriteFileAtomically(chairs + "/chair_03.json", LabelMeToJson(degenerate));
  WriteFileAtomically(chairs + "/chair_05.json", "{\"shapes\": [");
  Run run = RunCli("train " + chairs + " --out " + dir + "/m.json --no-cache --json");
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::string err = WithoutProgress(run.err);
  CHECK(err.find("warning: " + chairs + "/chair_03.json: axis_z: nearly parallel to axis_y") != std::string::npos);
  CHECK(err.find("the coordinate frame is degenerate; skipped\n") != std::string::npos);
  CHECK(err.find("warning: " + chairs + "/chair_05.json: ") != std::string::npos);
  CHECK(err.find(chairs + ": 4 of 6 annotations used, 2 skipped\n") != std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  CHECK(summary["annotations"] == nlohmann::json({{"found", 6}, {"used", 4}, {"skipped", 2}}));
  CHECK(summary["images"] == 4);
  CHECK(summary["warnings"].size() == 2);
  CHECK(std::filesystem::exists(dir + "/m.json"));
  // --strict: the first bad one is the error, exit 2, nothing written.
  run = RunCli("train " + chairs + " --out " + dir + "/strict.json --no-cache --strict");
  CHECK(run.exit_code == 2);
  CHECK(WithoutProgress(run.err).rfind("error: " + chairs + "/chair_03.json: axis_z: nearly parallel to axis_y", 0) == 0);
  CHECK_FALSE(std::filesystem::exists(dir + "/strict.json"));
}

TEST_CASE("train --dirichlet-ess and --style-pooling set the CPTs' prior, and bad values are refused with one line") {
  const std::string dir = Dir("cli_train_prior");
  const std::string data = DemoFolder(dir, "chair", 6, 4);
  const Run run = RunCli("train " + data + " --out " + dir + "/m.json --dirichlet-ess 4.5 --style-pooling 0");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json model = nlohmann::json::parse(ReadFileToString(dir + "/m.json"));
  CHECK(model["prior"]["dirichlet_ess"].get<double>() == 4.5);
  CHECK(model["prior"]["style_pooling"].get<double>() == 0.0);
  for (const char* bad : {"0", "-1", "nan", "x"}) {
    const Run refused = RunCli("train " + data + " --out " + dir + "/bad.json --dirichlet-ess " + bad);
    CHECK(refused.exit_code == 2);
    CHECK(refused.err == std::string("viewaware: --dirichlet-ess: expected a finite equivalent sample size >= 1e-6, got ") + bad + "\n");
    CHECK_FALSE(std::filesystem::exists(dir + "/bad.json"));
  }
  const Run refused = RunCli("train " + data + " --out " + dir + "/bad.json --style-pooling -0.5");
  CHECK(refused.exit_code == 2);
  CHECK(refused.err == "viewaware: --style-pooling: expected a finite weight >= 0, got -0.5\n");
}

TEST_CASE("train fits each annotation once: a second train and synthesize read the fit cache") {
  const std::string dir = Dir("cli_train_cache");
  const std::string cache = dir + "/cache", data = DemoFolder(dir, "chair", 6, 4);
  std::filesystem::remove_all(cache);
  const Run first = RunCli("train " + data + " --out " + dir + "/first.json --cache-dir " + cache);
  REQUIRE_MESSAGE(first.exit_code == 0, first.err);
  CHECK(first.err.find("fit cache " + cache + ": 0 read, 6 written\n") != std::string::npos);
  const Run second = RunCli("train " + data + " --out " + dir + "/second.json --cache-dir " + cache);
  REQUIRE_MESSAGE(second.exit_code == 0, second.err);
  CHECK(second.err.find("fit cache " + cache + ": 6 read, 0 written\n") != std::string::npos);
  // The same model, whether fitted or read (the JSON's doubles round-trip exactly).
  const Run fresh = RunCli("train " + data + " --out " + dir + "/fresh.json --no-cache");
  REQUIRE_MESSAGE(fresh.exit_code == 0, fresh.err);
  CHECK(fresh.err.find("fit cache") == std::string::npos);
  CHECK(ReadFileToString(dir + "/second.json") == ReadFileToString(dir + "/first.json"));
  CHECK(ReadFileToString(dir + "/fresh.json") == ReadFileToString(dir + "/first.json"));
  // synthesize's sources are training images: read, not fitted again; it writes their
  // entries again with the textures compositing needs (train's have none) and the 6 images'
  // colour themes.
  const Run synthesized = RunCli("synthesize " + dir + "/first.json --out " + dir + "/objects --count 3 --cache-dir " + cache);
  REQUIRE_MESSAGE(synthesized.exit_code == 0, synthesized.err);
  const size_t at = synthesized.err.find("fit cache " + cache + ": ");
  REQUIRE_MESSAGE(at != std::string::npos, synthesized.err);
  int read = -1, written = -1, sources = -1;
  CHECK(std::sscanf(synthesized.err.c_str() + at + cache.size() + 12, "%d read, %d written", &read, &written) == 2);
  const size_t fitting = synthesized.err.rfind("fitting sources: ");
  REQUIRE(fitting != std::string::npos);
  CHECK(std::sscanf(synthesized.err.c_str() + fitting, "fitting sources: %*d/%d", &sources) == 1);
  CHECK(sources >= 1);
  CHECK(read == sources);
  CHECK(written == sources + 6);
}

// Ctrl-C is sent when train says it has begun fitting (its first progress line on stderr, read
// through a pipe), not after a sleep: the outcome does not depend on the machine's speed.
TEST_CASE("Ctrl-C while train fits the folder stops it: exit 1, the reason on stderr, nothing written") {
  const std::string dir = Dir("cli_train_interrupt");
  REQUIRE(RunCli("demo --out " + dir + "/data --category chair --count 40 --seed 4").exit_code == 0);
  const std::string model = dir + "/m.json";
  int err[2];
  REQUIRE(::pipe(err) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(err[1], STDERR_FILENO);
    ::close(err[0]);
    ::close(err[1]);
    std::freopen("/dev/null", "w", stdout);
    // --no-cache: an earlier run of this build may have cached these very annotations.
    ::execl(VIEWAWARE_CLI, VIEWAWARE_CLI, "train", (dir + "/data/chair").c_str(), "--out", model.c_str(),
            "--no-cache", nullptr);
    std::_Exit(127);
  }
  ::close(err[1]);
  // Reads the child's stderr until `until` appears in it or the pipe closes.
  std::string text;
  auto read_until = [&](const std::string& until) {
    char buffer[4096];
    while (until.empty() || text.find(until) == std::string::npos) {
      const ssize_t n = ::read(err[0], buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      text.append(buffer, static_cast<size_t>(n));
    }
    return true;
  };
  // The first line: the handler is in place and none of the 40 annotations is fitted yet.
  const bool began = read_until("fitting annotations: 0/40\n");
  ::kill(pid, SIGINT);
  read_until("");  // the rest, to the end
  ::close(err[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE_MESSAGE(began, text);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  const std::string prefix = dir + "/data/chair: cancelled after ";
  const size_t at = text.find(prefix);
  REQUIRE_MESSAGE(at != std::string::npos, text);
  const int done = std::atoi(text.c_str() + at + prefix.size());
  CHECK(done >= 0);
  CHECK(done <= 40);
  CHECK(text.substr(at) == prefix + std::to_string(done) + " of 40 annotations; nothing written\n");
  CHECK_FALSE(std::filesystem::exists(model));
}

}  // namespace
}  // namespace viewaware
