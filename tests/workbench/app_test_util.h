// Helpers for the workbench app tests: a headless workbench on the demo dataset.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/stage_proxy_fit.h"
#include "app/workbench.h"
#include "test_util.h"

namespace viewaware::testing {

// The demo dataset of the tests, generated once into the test output folder.
inline std::string AppDemoDir() {
  return (std::filesystem::path(VIEWAWARE_TEST_OUTPUT_DIR) / "app_demo").string();
}

// The tests' part of the demo: two images of each of the five categories.
inline DemoOptions AppTestDemoOptions() { return app::AppDemoOptions("all", 2); }

// Points `state` at the test demo dataset, generates it when missing (headless) and opens it.
inline void OpenTestDemo(app::AppState* state) {
  state->demo_dir = AppDemoDir();
  state->demo_options = AppTestDemoOptions();
  const bool headless = state->headless;
  state->headless = true;
  app::EnsureDemoDataset(state);
  state->headless = headless;
}

// A headless state on the test demo with image `index` open, calibrated and fitted.
inline void OpenTestDemoImage(app::AppState* state, int index = 0) {
  state->headless = true;
  OpenTestDemo(state);
  REQUIRE(app::SelectEntry(state, index));
  app::FinishStages(state);
}

// A headless workbench (egl, else osmesa) of 1280 x 800 on the test demo dataset.
inline std::unique_ptr<app::Workbench> HeadlessWorkbench(int width = 1280, int height = 800) {
  app::WorkbenchOptions options;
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

}  // namespace viewaware::testing
