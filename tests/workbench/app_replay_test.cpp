// Trace replay end to end: `viewaware fit CHAIR.json --trace fit.jsonl`, then
// `workbench --headless --script` opening that trace, with its annotation beside it and
// without (a trace moved to another machine).
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "app_test_util.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace {
namespace fs = std::filesystem;

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Writes a script opening `trace` (relative to the script) and capturing the whole UI.
void WriteReplayScript(const std::string& path, const std::string& trace) {
  WriteFileAtomically(path, R"({"actions": [{"action": "open", "path": ")" + trace + R"("},
      {"action": "iteration", "value": "last"}, {"action": "capture", "name": "replay.png"}]})");
}

TEST_CASE("a trace written by viewaware fit replays headless with and without its image") {
  AppState demo;
  demo.headless = true;
  testing::OpenTestDemo(&demo);
  REQUIRE(!demo.dataset.empty());
  const fs::path chair = demo.dataset[0].path;
  const std::string dir = testing::FreshDir("app_replay");
  const fs::path with = fs::path(dir) / "with", without = fs::path(dir) / "without";
  fs::create_directories(with);
  fs::create_directories(without);
  for (const char* ext : {".json", ".png"}) {
    fs::copy_file(chair.parent_path() / (chair.stem().string() + ext),
                  with / (chair.stem().string() + ext));
  }
  fs::copy_file(chair.parent_path() / "category.json", with / "category.json");
  // Relative FILE: the trace header's source is "chair_01.json", found beside the trace only.
  const std::string file = chair.stem().string() + ".json";
  REQUIRE(Shell("cd '" + with.string() + "' && '" VIEWAWARE_CLI "' fit " + file +
                " --trace fit.jsonl 2> fit.log") == 0);
  fs::copy_file(with / "fit.jsonl", without / "fit.jsonl");

  // In process: both traces load; the source opens only where it is.
  AppState replay;
  replay.headless = true;
  REQUIRE(OpenTrace(&replay, (with / "fit.jsonl").string()));
  CHECK(replay.object);
  CHECK(replay.camera);
  CHECK(!replay.slot(kCalibrationStage).trace.iterations.empty());
  const Trace& fit = replay.slot(kProxyFitStage).trace;
  REQUIRE(!fit.iterations.empty());
  CHECK(DisplayCuboids(replay).size() == replay.object->components.size());
  AppState moved;
  moved.headless = true;
  REQUIRE(OpenTrace(&moved, (without / "fit.jsonl").string()));
  CHECK_FALSE(moved.object);
  CHECK(moved.slot(kProxyFitStage).trace.iterations.size() == fit.iterations.size());
  CHECK(moved.errors.empty());

  // The workbench binary, headless.
  for (const fs::path& folder : {with, without}) {
    INFO(folder.string());
    WriteReplayScript((folder / "replay.json").string(), "fit.jsonl");
    const std::string out = (folder / "out").string();
    REQUIRE(Shell("cd '" + folder.string() + "' && LP_NUM_THREADS=2 '" WORKBENCH_BIN
                  "' --headless --script replay.json --out out 2> replay.log") == 0);
    const std::string log = ReadFileToString((folder / "replay.log").string());
    INFO(log);
    CHECK(log.find("wrote 1 capture(s)") != std::string::npos);
    CHECK(log.find("workbench: ") == log.rfind("workbench: "));  // no error line before it
    const Image capture = ReadImage(out + "/replay.png");
    CHECK(capture.width == 1280);
    CHECK(capture.height == 800);
  }
}

}  // namespace
}  // namespace viewaware::app
