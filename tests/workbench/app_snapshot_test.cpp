// Snapshot goldens of the workbench UI, rendered headless (captures/workbench/*.png).
// UPDATE_SNAPSHOTS=1 regenerates them.
#include <doctest/doctest.h>

#include <filesystem>

#include "app/script.h"
#include "app_test_util.h"
#include "viewaware/viz/capture.h"

namespace viewaware::app {
namespace {

// Runs `actions` (JSON) headless and checks each named capture against its golden.
void CheckScript(const std::string& actions, const std::vector<std::string>& captures,
                 const std::string& out_name) {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  {
    AppState demo;
    testing::OpenTestDemo(&demo);  // the script opens its folder
  }
  const std::string out = testing::FreshDir(out_name);
  const Script script = ParseScript("{\"actions\": " + actions + "}", "snapshot.json", "");
  EnqueueScript(script, &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(out, &why) == static_cast<int>(captures.size()));
  const viz::SnapshotOptions options =
      testing::WorkbenchSnapshotOptions(out, workbench->context().RendererString());
  for (const std::string& name : captures) {
    const Image actual = ReadImage(out + "/" + name + ".png", true);
    const viz::CompareResult result = viz::CheckSnapshot(name, actual, options);
    INFO(name << ": " << result.message);
    CHECK(result.passed);
  }
}

std::string OpenChair() {
  return R"({"action": "open", "path": ")" + testing::AppDemoDir() +
         R"("}, {"action": "select", "image": 0}, {"action": "stage", "name": "proxy_fit"})";
}

TEST_CASE("whole UI on a demo chair at iteration 0 and at convergence") {
  CheckScript("[" + OpenChair() + R"(,
      {"action": "iteration", "value": "first"}, {"action": "capture", "name": "ui_iteration0.png"},
      {"action": "iteration", "value": "last"}, {"action": "capture", "name": "ui_converged.png"}])",
              {"ui_iteration0", "ui_converged"}, "app_snapshot_ui");
}

TEST_CASE("the calibration panel with its focal valley") {
  CheckScript("[" + OpenChair() + R"(,
      {"action": "stage", "name": "calibration"}, {"action": "iteration", "value": "last"},
      {"action": "show", "panels": ["calibration"]},
      {"action": "capture", "name": "calibration_panel.png", "view": "calibration"}])",
              {"calibration_panel"}, "app_snapshot_calibration");
}

TEST_CASE("the residual bar chart with one bar hovered") {
  CheckScript("[" + OpenChair() + R"(,
      {"action": "iteration", "value": "first"}, {"action": "show", "panels": ["residuals"]},
      {"action": "hover", "constraint": "On", "involving": "front_leg#1"},
      {"action": "capture", "name": "residuals_hovered.png", "view": "residuals"}])",
              {"residuals_hovered"}, "app_snapshot_residuals");
}

TEST_CASE("a trace opened without its image") {
  // Record a fit, write it with a source that does not exist, open the file.
  AppState state;
  state.headless = true;
  testing::OpenTestDemo(&state);
  REQUIRE(SelectEntry(&state, 0));
  FinishStages(&state);
  Trace trace = state.slot(kProxyFitStage).trace;
  trace.header.source = "server/data/chair_01.json";
  const std::string dir = testing::FreshDir("app_snapshot_trace_input");
  WriteTraces(dir + "/fit.jsonl", {trace});
  CheckScript(R"([{"action": "open", "path": ")" + dir + R"(/fit.jsonl"},
      {"action": "iteration", "value": 1},
      {"action": "capture", "name": "trace_without_image.png"}])",
              {"trace_without_image"}, "app_snapshot_trace");
}

// Runs `actions` headless and returns its captures (named by `captures`).
std::vector<Image> RunCaptures(const std::string& actions, const std::vector<std::string>& captures,
                               const std::string& out_name) {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  const std::string out = testing::FreshDir(out_name);
  EnqueueScript(ParseScript("{\"actions\": " + actions + "}", "texture.json", ""),
                &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(out, &why) == static_cast<int>(captures.size()));
  std::vector<Image> images;
  for (const std::string& name : captures) images.push_back(ReadImage(out + "/" + name, true));
  return images;
}

TEST_CASE("the 3D view shows the photo of the image selected last, not of a same-sized one") {
  {
    AppState demo;
    testing::OpenTestDemo(&demo);
  }
  const std::string open = R"({"action": "open", "path": ")" + testing::AppDemoDir() + R"("})";
  // chair_01 then cup_01: both 640 x 480, so an address-and-size key would keep the chair.
  const std::vector<Image> switched = RunCaptures("[" + open + R"(,
      {"action": "select", "image": "chair_01"},
      {"action": "capture", "name": "chair.png", "view": "scene3d"},
      {"action": "select", "image": "cup_01"},
      {"action": "capture", "name": "cup.png", "view": "scene3d"}])",
                                                  {"chair.png", "cup.png"}, "app_texture_switch");
  // Opening a folder selects its first image (the chair): open the cup's file alone.
  const std::vector<Image> fresh = RunCaptures(R"([{"action": "open", "path": ")" +
                                                   testing::AppDemoDir() + R"(/cup/cup_01.json"},
      {"action": "capture", "name": "cup.png", "view": "scene3d"}])",
                                               {"cup.png"}, "app_texture_fresh");
  viz::CompareOptions options;
  options.channel_threshold = 16;
  options.max_fraction = 0.001;
  const viz::CompareResult same = viz::CompareImages(fresh[0], switched[1], options);
  INFO(same.message);
  CHECK(same.passed);
  // The test can fail: the chair's view differs from the cup's.
  CHECK_FALSE(viz::CompareImages(fresh[0], switched[0], options).passed);
}

}  // namespace
}  // namespace viewaware::app
