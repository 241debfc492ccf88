// The workbench as a daily tool (issue 14), headless: the image panel follows the window,
// the 3D view frames the scene, messages stay, typed values clamp, a missing file says so.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "app/commands.h"
#include "app/panels.h"
#include "app/script.h"
#include "app/tour.h"
#include "app_test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"
#include "viewaware/trace.h"

namespace viewaware::app {
namespace {

namespace fs = std::filesystem;

// The real cookie-tin photo's folder (realdata beside the checkout, else /work/shared), or "".
std::string RealDataDir() {
  for (const fs::path& dir : {fs::path(testing::SourcePath("../shared/realdata")),
                              fs::path("/work/shared/realdata")}) {
    if (fs::exists(dir / "cookie_tin" / "resized_IMG_3875.JPG")) return dir.string();
  }
  return "";
}

// The hand-annotated cookie tin, copied with its image path made absolute ("" when the
// photo is absent).
std::string CookieTinAnnotation() {
  const std::string realdata = RealDataDir();
  if (realdata.empty()) return "";
  const std::string dir = testing::FreshDir("app_view_tin");
  const std::string source = testing::SourcePath("tests/data/cookie_tin");
  fs::copy_file(source + "/category.json", dir + "/category.json");
  std::ifstream in(source + "/cookie_tin_hand.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string fixed = std::regex_replace(
      text.str(), std::regex("\"imagePath\": *\"[^\"]*\""),
      "\"imagePath\": \"" + realdata + "/cookie_tin/resized_IMG_3875.JPG\"");
  WriteFileAtomically(dir + "/cookie_tin_hand.json", fixed);
  return dir + "/cookie_tin_hand.json";
}

// The photo's rectangle on screen under the image panel's view.
Rect ImageOnScreen(const AppState& state) {
  const viz::ImageView& view = state.image_view.view;
  const Eigen::Vector2d a = view.ScreenFromImage(Eigen::Vector2d::Zero());
  const Eigen::Vector2d b = view.ScreenFromImage(
      Eigen::Vector2d(state.object->image.width, state.object->image.height));
  return Rect{static_cast<float>(a.x()), static_cast<float>(a.y()),
              static_cast<float>(b.x() - a.x()), static_cast<float>(b.y() - a.y())};
}

// The photo is inside the panel and fills it along one axis (the toggles' row above it and
// the window padding aside).
void CheckFitted(const AppState& state) {
  const Rect panel = state.panels.at("image").rect;
  const Rect image = ImageOnScreen(state);
  INFO("panel " << panel.x << "," << panel.y << " " << panel.w << "x" << panel.h << "; image "
                << image.x << "," << image.y << " " << image.w << "x" << image.h);
  CHECK(image.x >= panel.x);
  CHECK(image.y >= panel.y);
  CHECK(image.x + image.w <= panel.x + panel.w + 0.5f);
  CHECK(image.y + image.h <= panel.y + panel.h + 0.5f);
  const bool fills_width = image.w >= panel.w - 20.0f;
  const bool fills_height = image.h >= panel.h - 80.0f;
  CHECK((fills_width || fills_height));
}

TEST_CASE("the image panel fits its photo to the panel after every resize until zoomed") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemo(&state);
  REQUIRE(SelectEntry(&state, 0));
  FinishStages(&state);
  workbench->Frame();
  CheckFitted(state);
  for (const auto& [w, h] : {std::pair{1600, 1000}, std::pair{5000, 3500}, std::pair{640, 400}}) {
    CAPTURE(w);
    workbench->context().Resize(w, h);
    workbench->Frame();
    workbench->Frame();
    CheckFitted(state);
  }
  // Zoomed: the user's view stays through a resize; fit view (F) fits again.
  state.image_view.ZoomAt(Eigen::Vector2d(300, 300), 2.0);
  const double zoom = state.image_view.view.zoom;
  workbench->context().Resize(1280, 800);
  workbench->Frame();
  CHECK(state.image_view.view.zoom == doctest::Approx(zoom));
  state.image_view.FitView();
  workbench->Frame();
  CheckFitted(state);
}

TEST_CASE("the 3D view opens framed on the real cookie tin, from outside the box") {
  const std::string tin = CookieTinAnnotation();
  if (tin.empty()) {
    MESSAGE("skipped: the cookie-tin photo is not in ../shared/realdata or /work/shared");
    return;
  }
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  REQUIRE(OpenAnnotation(&state, tin));
  FinishStages(&state);
  workbench->Frame();
  CHECK_FALSE(state.fit_scene_view);
  const std::vector<Cuboid> cuboids = DisplayCuboids(state);
  REQUIRE(cuboids.size() == 1);
  const Cuboid& box = cuboids[0];
  const Eigen::Vector3d eye = state.orbit.eye();
  const bool inside = (eye.array() >= box.min_corner().array()).all() &&
                      (eye.array() <= box.max_corner().array()).all();
  CHECK_FALSE(inside);
  // Every corner is on screen, the box is not a speck: it spans over a third of the view.
  const Rect view = state.panels.at("scene3d").rect;
  const int w = static_cast<int>(view.w), h = static_cast<int>(view.h);
  Eigen::AlignedBox2d extent;
  for (const Eigen::Vector3d& corner : box.Corners()) {
    const Eigen::Vector2d p = state.orbit.PixelFromWorld(corner, w, h);
    CHECK(p.x() >= 0.0);
    CHECK(p.y() >= 0.0);
    CHECK(p.x() <= w);
    CHECK(p.y() <= h);
    extent.extend(p);
  }
  CHECK(extent.sizes().x() > w / 3.0);
  // The default camera (before framing) leaves corners off screen: the test can fail.
  const viz::OrbitCamera start;
  int off_screen = 0;
  for (const Eigen::Vector3d& corner : box.Corners()) {
    const Eigen::Vector2d p = start.PixelFromWorld(corner, w, h);
    off_screen += !(p.x() >= 0 && p.y() >= 0 && p.x() <= w && p.y() <= h);
  }
  CHECK(off_screen > 0);
}

TEST_CASE("a missing file says no such file and leaves nothing of the previous image shown") {
  AppState state;
  testing::OpenTestDemoImage(&state);
  REQUIRE(state.object);
  REQUIRE(!state.status.empty());
  const std::string missing = testing::AppDemoDir() + "/chair/no_such_chair.json";
  CHECK_FALSE(OpenPath(&state, missing));
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == missing + ": no such file");
  CHECK_FALSE(state.object);
  CHECK_FALSE(state.camera);
  CHECK(state.status.empty());
  CHECK(state.annotation_path.empty());
  for (const auto& slot : state.stages) CHECK(slot->trace.iterations.empty());
}

TEST_CASE("--category: an annotation without category.json opens with the category given") {
  AppState state;
  state.headless = true;
  testing::OpenTestDemo(&state);
  const std::string dir = testing::FreshDir("app_view_category");
  const std::string chair = state.dataset[FindEntry(state, "chair_01")].path;
  LabelMeDocument document = ReadLabelMe(chair);
  document.image_path = fs::absolute(document.ResolvedImagePath()).string();
  WriteLabelMe(dir + "/chair.json", document);
  CHECK_FALSE(OpenAnnotation(&state, dir + "/chair.json"));
  REQUIRE(!state.errors.empty());
  CHECK(state.errors.back().find("no category.json beside the file") != std::string::npos);
  state.errors.clear();
  state.category = "chair";
  CHECK(OpenAnnotation(&state, dir + "/chair.json"));
  CHECK(state.errors.empty());
  CHECK(state.spec->name == "chair");
}

TEST_CASE("undo and redo restore a handle drag and a weight edit, and re-solve") {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemo(&state);
  const Script script = ParseScript(R"({"actions": [
      {"action": "select", "image": "chair_01"},
      {"action": "handle", "name": "up", "to": [300, 40]},
      {"action": "weights", "pair": 30}]})", "undo.json", "");
  const Eigen::Vector2d up_before = [&] {
    AppState probe;
    probe.headless = true;
    testing::OpenTestDemo(&probe);
    SelectEntry(&probe, FindEntry(probe, "chair_01"));
    return probe.object->frame.up;
  }();
  EnqueueScript(script, &state);
  std::string why;
  REQUIRE(workbench->RunQueuedActions(testing::FreshDir("app_view_undo"), &why) == 0);
  REQUIRE(state.object->frame.up.isApprox(Eigen::Vector2d(300, 40)));
  REQUIRE(ProxyFitState(state).options.pair_weight == doctest::Approx(30.0));
  REQUIRE(FindCommand("undo") != nullptr);
  const int solves = state.slot(kCalibrationStage).solves_started;
  // The weights action is not an undoable edit (a script sets it); the handle drag is.
  RunCommand(&state, *FindCommand("undo"));
  FinishStages(&state);
  CHECK(state.object->frame.up.isApprox(up_before));
  CHECK(state.slot(kCalibrationStage).solves_started == solves + 1);
  RunCommand(&state, *FindCommand("redo"));
  FinishStages(&state);
  CHECK(state.object->frame.up.isApprox(Eigen::Vector2d(300, 40)));
  // Reset to the paper's weights, then undo it.
  RunCommand(&state, *FindCommand("reset_weights"));
  CHECK(ProxyFitState(state).options.pair_weight == doctest::Approx(3.0));
  CHECK(ProxyFitState(state).options.fit_weight == doctest::Approx(0.03));
  RunCommand(&state, *FindCommand("undo"));
  FinishStages(&state);
  CHECK(ProxyFitState(state).options.pair_weight == doctest::Approx(30.0));
}

TEST_CASE("save from the GUI: the annotation as fit --out writes it, the trace, the plot CSV") {
  AppState state;
  testing::OpenTestDemoImage(&state);  // chair_01
  REQUIRE(state.dataset[state.selected_entry].stem == "chair_01");
  state.object->frame.up = Eigen::Vector2d(301, 41);  // an edited handle
  const std::string dir = testing::FreshDir("app_view_save");
  REQUIRE(SaveAs(&state, "save_annotation", dir + "/chair.fit.json"));
  const LabelMeDocument saved = ReadLabelMe(dir + "/chair.fit.json");
  const LabelMeDocument original = ReadLabelMe(state.annotation_path);
  CHECK(saved.extra.contains("viewaware_camera"));
  CHECK(saved.extra["viewaware_cuboids"].size() == state.object->components.size());
  CHECK(saved.extra["version"] == original.extra["version"]);  // unknown fields kept
  CHECK(saved.shapes.size() == original.shapes.size());
  for (const LabelMeShape& shape : saved.shapes) {
    if (shape.label == "up") CHECK(shape.points[0].isApprox(Eigen::Vector2d(301, 41)));
  }
  // The image is found from the new folder.
  CHECK(fs::exists(saved.ResolvedImagePath()));
  CHECK(state.messages.back().text == "saved " + dir + "/chair.fit.json");

  REQUIRE(SaveAs(&state, "save_trace", dir + "/chair.trace.jsonl"));
  const std::vector<Trace> traces = ReadTraces(dir + "/chair.trace.jsonl");
  REQUIRE(traces.size() == 2);
  CHECK(traces[1].iterations.size() == state.slot(kProxyFitStage).trace.iterations.size());

  state.active_stage = kProxyFitStage;
  REQUIRE(SaveAs(&state, "plot_csv", dir + "/energy.csv"));
  std::ifstream csv(dir + "/energy.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  CHECK(header.rfind("iteration,cost,accepted,", 0) == 0);
  const double cost = std::stod(first.substr(first.find(',') + 1));
  CHECK(cost == doctest::Approx(state.slot(kProxyFitStage).trace.iterations[0].cost));
  // A folder that cannot be written: an error, no crash.
  CHECK_FALSE(SaveAs(&state, "plot_csv", "/proc/no/energy.csv"));
  CHECK(!state.errors.empty());
}

TEST_CASE("the tour starts from the paper's weights and End tour leaves nothing highlighted") {
  AppState state;
  testing::OpenTestDemoImage(&state);
  ProxyFitState(&state).options.pair_weight = 100.0;
  StartTour(&state);
  CHECK(ProxyFitState(state).options.pair_weight == doctest::Approx(3.0));
  state.forced_hovered_bar = 2;
  state.selected_component = 1;
  EndTour(&state);
  CHECK_FALSE(state.tour.active);
  CHECK(HighlightedBar(state) == -1);
  CHECK(HighlightedComponents(state).empty());
}

TEST_CASE("re-solving a replayed trace keeps the recorded run beside the new one") {
  AppState state;
  testing::OpenTestDemoImage(&state);
  const std::string trace = testing::FreshDir("app_view_replay") + "/run.jsonl";
  REQUIRE(SaveAs(&state, "save_trace", trace));
  REQUIRE(OpenTrace(&state, trace));
  StageSlot& fit = state.slot(kProxyFitStage);
  REQUIRE(fit.from_file);
  const size_t recorded = fit.trace.iterations.size();
  ProxyFitState(&state).options.pair_weight = 30.0;
  RequestResolve(&state, kProxyFitStage);
  FinishStages(&state);
  REQUIRE(fit.recorded);
  CHECK(fit.recorded->iterations.size() == recorded);
  CHECK_FALSE(fit.from_file);
  CHECK(fit.trace.header.terms[fit.trace.TermIndex("pair")].weight == doctest::Approx(30.0));
  CHECK(state.messages.back().text.find("recorded") != std::string::npos);
}

TEST_CASE("a hidden panel leaves no hole: its neighbours take its place") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  workbench->Frame();
  const Rect image = state.panels.at("image").rect, energy = state.panels.at("energy").rect;
  REQUIRE(image.valid());
  state.set_shown("energy", false);
  state.set_shown("dataset", false);
  workbench->Frame();
  const Rect tall = state.panels.at("image").rect;
  CHECK(tall.y == image.y);
  CHECK(tall.h == doctest::Approx(energy.y + energy.h - image.y));
  CHECK(state.panels.at("solver").rect.y == image.y);  // the solver fills the left column
  CHECK_FALSE(state.panels.at("energy").rect.valid());
}

TEST_CASE("the cookie tin: only its category's constraint, and converged to round-off") {
  const std::string tin = CookieTinAnnotation();
  if (tin.empty()) {
    MESSAGE("skipped: the cookie-tin photo is not in ../shared/realdata or /work/shared");
    return;
  }
  AppState state;
  state.headless = true;
  REQUIRE(OpenAnnotation(&state, tin));
  FinishStages(&state);
  state.active_stage = kProxyFitStage;
  PollStages(&state, 0.0);
  INFO(state.status);
  CHECK(state.status.rfind("converged to round-off", 0) == 0);
  REQUIRE(state.spec);
  CHECK(state.spec->pairwise.empty());  // no Symmetry / On / Side toggles to show
}

TEST_CASE("a message stays in the status bar for five seconds and in the log after") {
  AppState state;
  state.clock_s = 10.0;
  PostMessage(&state, "saved x.png");
  REQUIRE(RecentMessage(state) != nullptr);
  CHECK(NextTimedChange(state) == doctest::Approx(kMessageSeconds + 0.05));
  state.clock_s = 10.0 + kMessageSeconds - 0.1;
  CHECK(RecentMessage(state) != nullptr);
  state.clock_s = 10.0 + kMessageSeconds + 0.1;
  CHECK(RecentMessage(state) == nullptr);
  CHECK(state.messages.size() == 1);  // the log keeps it
  CHECK(NextTimedChange(state) == doctest::Approx(10.0));
}

}  // namespace
}  // namespace viewaware::app
