// The workbench in a real GLFW window under Xvfb, driven by random input
// (app_random_input.sh: clicks, drags, wheel, keys and resizes on every panel, aimed clicks
// that start, re-start and cancel solves), from a fixed seed. The process must stay alive,
// its resident size must level off, every panel must still be drawn afterwards and File >
// Quit must end it with status 0. VIEWAWARE_RANDOM_EVENTS sets the number of events
// (default 1000, about a minute; the 10 000 take a few minutes),
// VIEWAWARE_RANDOM_SEED the seed (default 13).
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "app_test_util.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace {

int EnvInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::atoi(value) : fallback;
}

std::map<std::string, std::string> ReadResult(const std::string& path) {
  std::map<std::string, std::string> result;
  std::ifstream in(path);
  std::string key, value;
  while (in >> key >> value) result[key] = value;
  return result;
}

TEST_CASE("random input in a real window: no crash, no hang, bounded memory, panels drawn") {
  if (!testing::HavePrograms("Xvfb xdotool import")) {
    MESSAGE("Xvfb, xdotool or ImageMagick missing: skipped");
    return;
  }
  testing::EnsureTestDemo();
  const int events = EnvInt("VIEWAWARE_RANDOM_EVENTS", 1000);
  const int seed = EnvInt("VIEWAWARE_RANDOM_SEED", 13);
  const std::string dir = testing::FreshDir("app_random_input");
  // A copy of the demo: a random click on Save in the unsaved-edits question writes the
  // annotation, and the shared demo must stay as generated for the other tests.
  std::filesystem::copy(testing::AppDemoDir(), dir + "/demo", std::filesystem::copy_options::recursive);
  const std::string command =
      "cd '" + dir + "' && " +
      testing::InXvfb("1280x800", "bash '" +
                                      testing::SourcePath("tests/workbench/app_random_input.sh") +
                                      "' '" WORKBENCH_BIN "' '" + dir + "/demo' '" +
                                      dir + "' " + std::to_string(events) + " " +
                                      std::to_string(seed));
  const int status = std::system(command.c_str());
  std::map<std::string, std::string> result = ReadResult(dir + "/result.txt");
  INFO("driver status " << status << "; see " << dir << " (result.txt, workbench.log)");
  CHECK(result["exit_status"] == "0");  // no crash, no hang (a hung UI is killed: "hung")
  // The workbench must not quit by itself part-way (it did in about one run in five on a
  // loaded machine: a key pressed while Ctrl+ presses still replayed was read as Ctrl+Q;
  // app_window_test's replay session reproduces it). Its log says which way a quit came.
  if (result["alive"] == "0") {
    const std::string log = ReadFileToString(dir + "/workbench.log");
    const size_t at = log.find("quit: ");
    FAIL_CHECK("the workbench quit by itself after " << result["events_sent"] << " events ("
               << (at == std::string::npos ? std::string("no quit line")
                                           : log.substr(at, log.find('\n', at) - at))
               << ")");
    return;
  }
  CHECK(result["events_sent"] == std::to_string(events));
  CHECK(result["alive"] == "1");

  // Memory levels off: the last sample within 200 MB of the one a quarter of the way in.
  const long peak_kb = std::atol(result["peak_rss_kb"].c_str());
  long quarter_kb = 0, last_kb = 0;
  for (int sent = 100; sent <= events; sent += 100) {
    const long kb = std::atol(result["rss_kb_" + std::to_string(sent)].c_str());
    if (sent <= events / 4 || quarter_kb == 0) quarter_kb = kb;
    if (kb > 0) last_kb = kb;
  }
  MESSAGE("random input: " << events << " events, seed " << seed << ", RSS " << quarter_kb / 1024
                           << " MB at a quarter, " << last_kb / 1024 << " MB at the end, peak "
                           << peak_kb / 1024 << " MB");
  CHECK(peak_kb > 0);
  CHECK(last_kb - quarter_kb < 200 * 1024);
  CHECK(peak_kb < 2048 * 1024);

  // Every panel is drawn afterwards: a panel not drawn is flat (standard deviation ~0); a
  // drawn one has at least its title bar and frame (its view may show empty space).
  for (const char* panel : {"dataset", "solver", "image", "energy", "scene3d", "inspector"}) {
    INFO("panel " << panel);
    CHECK(std::atof(result[std::string("panel_stddev_") + panel].c_str()) > 2.0);
  }
}

}  // namespace
}  // namespace viewaware::app
