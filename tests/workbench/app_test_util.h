// Helpers for the workbench app tests: a headless workbench on the demo dataset.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "app/script.h"
#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/stage_proxy_fit.h"
#include "app/workbench.h"
#include "test_util.h"
#include "viewaware/viz/capture.h"

namespace viewaware::testing {

// The demo dataset of the tests, generated once into the test output folder.
inline std::string AppDemoDir() {
  return (std::filesystem::path(VIEWAWARE_TEST_OUTPUT_DIR) / "app_demo").string();
}

// The tests' part of the demo: two images of each of the five categories.
inline DemoOptions AppTestDemoOptions() { return app::AppDemoOptions("all", 2); }

// Points `state` at the test demo dataset, generates it when missing (headless) and opens it.
// Autosave off: concurrent tests share the folder (an autosave one writes is offered to all).
// The first test process to get here generates it; the others (ctest -j) wait on a lock
// file for it to be done rather than generate it into the same folder at the same time.
inline void OpenTestDemo(app::AppState* state) {
  state->autosave = false;
  state->demo_dir = AppDemoDir();
  state->demo_options = AppTestDemoOptions();
  const bool headless = state->headless;
  state->headless = true;
  std::filesystem::create_directories(VIEWAWARE_TEST_OUTPUT_DIR);
  const std::string lock_path = AppDemoDir() + ".lock";
  const int lock = ::open(lock_path.c_str(), O_CREAT | O_RDWR, 0644);
  REQUIRE_MESSAGE(lock >= 0, "cannot open " << lock_path);
  REQUIRE(::flock(lock, LOCK_EX) == 0);
  app::EnsureDemoDataset(state);
  ::flock(lock, LOCK_UN);
  ::close(lock);
  state->headless = headless;
}

// Generates the test demo dataset (headless) when missing, so that a window session only
// reads it.
inline void EnsureTestDemo() {
  app::AppState state;
  state.headless = true;
  OpenTestDemo(&state);
  REQUIRE(!state.dataset.empty());
}

// A headless state on the test demo with image `index` open, calibrated and fitted.
inline void OpenTestDemoImage(app::AppState* state, int index = 0) {
  state->headless = true;
  OpenTestDemo(state);
  REQUIRE(app::SelectEntry(state, index));
  app::FinishStages(state);
}

// A headless workbench (egl, else osmesa) of 1280 x 800 on the test demo dataset, autosave
// off as in OpenTestDemo (a test on a folder of its own turns it on).
inline std::unique_ptr<app::Workbench> HeadlessWorkbench(int width = 1280, int height = 800) {
  app::WorkbenchOptions options;
  options.autosave = false;
  options.headless = true;
  options.width = width;
  options.height = height;
  options.demo_dir = AppDemoDir();
  std::string why;
  for (const char* backend : {"egl", "osmesa"}) {
    options.backend = backend;
    if (auto workbench = app::Workbench::Create(options, &why)) {
      workbench->state().demo_options = AppTestDemoOptions();
      return workbench;
    }
  }
  FAIL("no offscreen context: " << why);
  return nullptr;
}

// Whether every program of `programs` (separated by spaces) is on PATH.
inline bool HavePrograms(const std::string& programs) {
  std::string command = "true";
  std::string name;
  for (std::istringstream in(programs); in >> name;) command += " && command -v " + name;
  return std::system((command + " > /dev/null 2>&1").c_str()) == 0;
}

// The shell command line running `command` on a fresh Xvfb screen of `size` (WxH) whose
// display number the server picks (tests/workbench/xvfb_run.sh): concurrent runs never share
// a display. DISPLAY is unset around it.
// The workbench's settings (settings.h) go to ./config, the test's folder: never the user's.
inline std::string InXvfb(const std::string& size, const std::string& command) {
  return "env -u DISPLAY LP_NUM_THREADS=2 XDG_CONFIG_HOME=\"$PWD/config\" sh '" +
         SourcePath("tests/workbench/xvfb_run.sh") + "' " + size + " " + command;
}

// Whether `actual` matches `expected` but for at most `max_fraction` of its pixels (channel
// differences above 16).
inline bool SimilarImages(const Image& expected, const Image& actual, double max_fraction) {
  viz::CompareOptions options;
  options.channel_threshold = 16;
  options.max_fraction = max_fraction;
  const viz::CompareResult result = viz::CompareImages(expected, actual, options);
  INFO(result.message);
  return result.passed;
}

// Standard deviation of the grey level inside a rectangle: a drawn panel is not flat.
inline double RegionStddev(const Image& image, int x0, int y0, int x1, int y1) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (int y = std::max(y0, 0); y < y1 && y < image.height; ++y) {
    for (int x = std::max(x0, 0); x < x1 && x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      const double g = (p[0] + p[1] + p[2]) / 3.0;
      sum += g, sum2 += g * g, ++n;
    }
  }
  if (n == 0) return 0.0;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

// The workbench goldens' comparison (captures/workbench): 16 levels per channel on at most
// 0.4 % of the pixels, the outputs beside the test's other files in `out`.
inline viz::SnapshotOptions WorkbenchSnapshotOptions(const std::string& out,
                                                     const std::string& renderer) {
  viz::SnapshotOptions options;
  options.golden_dir = SourcePath("captures/workbench");
  options.output_dir = out;
  options.renderer = renderer;
  options.compare.channel_threshold = 16;
  options.compare.max_fraction = 0.004;
  return options;
}

// Runs `actions` (a JSON array of script actions, `script` its name in messages) on the
// headless workbench, its captures into `out`, and checks each of `goldens` (the captures'
// names without .png) against captures/workbench.
inline void CheckScriptGoldens(app::Workbench* workbench, const std::string& out, const std::string& actions,
                               const std::string& script, const std::vector<std::string>& goldens) {
  app::EnqueueScript(app::ParseScript("{\"actions\": " + actions + "}", script, ""), &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(out, &why) == static_cast<int>(goldens.size()));
  CHECK(workbench->state().errors.empty());
  const viz::SnapshotOptions options = WorkbenchSnapshotOptions(out, workbench->context().RendererString());
  for (const std::string& name : goldens) {
    const viz::CompareResult result = viz::CheckSnapshot(name, ReadImage(out + "/" + name + ".png", true), options);
    INFO(name << ": " << result.message);
    CHECK(result.passed);
  }
}

}  // namespace viewaware::testing
