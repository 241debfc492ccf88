// The workbench as a daily tool (issue 14), headless: the image panel follows the window,
// the 3D view frames the scene, messages stay, typed values clamp, a missing file says so.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <tuple>
#include <vector>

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

// A failed open (a missing file, a broken one, a dataset entry that no longer reads) leaves
// what is open as it was: the image, its solves, its unsaved edit, its undo, the list's row.
TEST_CASE("a failed open says why and leaves the open annotation, its edits and its undo as they were") {
  AppState state;
  testing::OpenTestDemoImage(&state, 1);
  REQUIRE(state.object);
  REQUIRE(!state.status.empty());
  const int row = state.selected_entry;
  const std::string path = state.annotation_path;
  PushUndo(&state, TakeSnapshot(state));  // a handle dragged and released, as FrameHandles does
  state.object->frame.up += Eigen::Vector2d(0, -4);
  HandleMoved(&state);
  FinishStages(&state);
  REQUIRE(state.annotation->modified());
  const std::vector<LabelMeShape> edited = state.annotation->labelme.shapes;
  const std::string status = state.status;
  const std::string missing = testing::AppDemoDir() + "/chair/no_such_chair.json";
  const std::string broken = testing::FreshDir("app_view_failed_open") + "/broken.json";
  WriteFileAtomically(broken, "{\"shapes\": [");
  for (const std::string& bad : {missing, broken}) {
    INFO(bad);
    state.errors.clear();
    CHECK_FALSE(OpenPath(&state, bad));
    REQUIRE(state.errors.size() == 1);
    CHECK(state.errors[0].rfind(bad + ": ", 0) == 0);
    CHECK(state.object);
    CHECK(state.camera);
    CHECK(state.status == status);
    CHECK(state.annotation_path == path);
    CHECK(SameShapes(state.annotation->labelme.shapes, edited));
    CHECK(state.selected_entry == row);
    CHECK(CanUndo(state));
    for (const char* stage : {kCalibrationStage, kProxyFitStage}) CHECK_FALSE(state.slot(stage).trace.iterations.empty());
  }
  // A dataset row whose file went away: its row is not selected, the open one stays.
  const std::string moved = state.dataset[0].path + ".moved";
  std::filesystem::rename(state.dataset[0].path, moved);
  CHECK_FALSE(SelectEntry(&state, 0));
  std::filesystem::rename(moved, state.dataset[0].path);
  CHECK(state.selected_entry == row);
  CHECK(state.annotation_path == path);
  RunCommand(&state, *FindCommand("undo"));  // the edit is still undoable
  FinishStages(&state);
  CHECK_FALSE(state.annotation->modified());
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
  // A file that is not JSON says so (issue 30 item 9: it said "unknown category" when the
  // folder had no category.json).
  state.category.clear();
  WriteFileAtomically(dir + "/broken.json", "{\"shapes\": [");
  CHECK_FALSE(OpenAnnotation(&state, dir + "/broken.json"));
  REQUIRE(!state.errors.empty());
  CHECK(state.errors.back().rfind(dir + "/broken.json: malformed JSON: parse error at line 1", 0) == 0);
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
  const std::string source = state.annotation_path;
  state.object->frame.up = Eigen::Vector2d(301, 41);  // an edited handle, released
  HandleMoved(&state);
  const std::string dir = testing::FreshDir("app_view_save");
  REQUIRE(SaveAs(&state, "save_annotation", dir + "/chair.fit.json"));
  const LabelMeDocument saved = ReadLabelMe(dir + "/chair.fit.json");
  const LabelMeDocument original = ReadLabelMe(source);
  // Saved as: the document is that file now, and its folder has the category beside it.
  CHECK(state.annotation_path == dir + "/chair.fit.json");
  CHECK(ReadFileToString(dir + "/category.json") == "{\"category\":\"chair\"}\n");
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


// The overlap of two rectangles, in square pixels.
float OverlapArea(const Rect& a, const Rect& b) {
  const float w = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const float h = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  return w > 0.0f && h > 0.0f ? w * h : 0.0f;
}

bool Inside(const Rect& inner, const Rect& outer) {
  return inner.x >= outer.x && inner.y >= outer.y && inner.x + inner.w <= outer.x + outer.w &&
         inner.y + inner.h <= outer.y + outer.h;
}

TEST_CASE("the window stays at least 640 x 400, and there no two panels overlap") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemoImage(&state);
  workbench->SetMinimumSize(kMinimumWidth, kMinimumHeight);
  workbench->context().Resize(300, 200);  // a smaller request is clamped by the next frame
  workbench->Frame();
  workbench->Frame();
  CHECK(workbench->context().width() == kMinimumWidth);
  CHECK(workbench->context().height() == kMinimumHeight);
  const Rect screen{0.0f, 0.0f, static_cast<float>(kMinimumWidth),
                    static_cast<float>(kMinimumHeight)};
  std::vector<std::pair<std::string, Rect>> drawn;
  for (const auto& [name, view] : state.panels) {
    if (view.rect.valid()) drawn.push_back({name, view.rect});
  }
  REQUIRE(drawn.size() == 6);  // dataset, solver, image, energy, 3D view, one inspector tab
  for (size_t i = 0; i < drawn.size(); ++i) {
    CAPTURE(drawn[i].first);
    CHECK(Inside(drawn[i].second, screen));
    for (size_t k = i + 1; k < drawn.size(); ++k) {
      CAPTURE(drawn[k].first);
      CHECK(OverlapArea(drawn[i].second, drawn[k].second) < 1.0f);
    }
  }
}

// Runs `actions` (a JSON array's text) on `workbench` and renders two more frames.
void RunActions(Workbench* workbench, const std::string& actions, const std::string& out) {
  EnqueueScript(ParseScript("{\"actions\": " + actions + "}", "test.json", ""),
                &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(out, &why) >= 0);
  workbench->Frame();
  workbench->Frame();
}

// The test demo's chair_01 with `stage` active at its last iteration and inspector tab `tab`.
const AppState& ShowStageTab(Workbench* workbench, const std::string& stage, const std::string& tab) {
  AppState& state = workbench->state();
  testing::OpenTestDemo(&state);
  RunActions(workbench, R"([{"action": "select", "image": "chair_01"}, {"action": "stage", "name": ")" + stage +
                            R"("}, {"action": "iteration", "value": "last"}, {"action": "show", "panels": [")" + tab +
                            R"("]}])",
             testing::FreshDir("app_view_" + tab));
  return state;
}

TEST_CASE("every cell of the calibration table is readable, from the minimum window up") {
  // Window size, and the cells: one column per equation (a label and seven equations, for
  // the solution and the cursor) where the inspector is wide enough, else one row per
  // equation (its name, solution, cursor).
  for (const auto& [w, h, cells] : {std::tuple{1280, 800, 16}, std::tuple{1600, 1000, 16},
                                    std::tuple{640, 400, 21}, std::tuple{1024, 640, 21}}) {
    CAPTURE(w);
    auto workbench = testing::HeadlessWorkbench(w, h);
    REQUIRE(workbench);
    const AppState& state = ShowStageTab(workbench.get(), "calibration", "calibration");
    CHECK(state.table_cells == cells);
    CHECK(state.clipped_cells == 0);
  }
}

TEST_CASE("the cuboid table fits the inspector from 1280 x 800 up, every cell readable") {
  // Window size, and whether the table scrolls sideways (only below its columns' widest words).
  for (const auto& [w, h, scrolls] : {std::tuple{1280, 800, false}, std::tuple{1600, 1000, false},
                                      std::tuple{640, 400, true}}) {
    CAPTURE(w);
    auto workbench = testing::HeadlessWorkbench(w, h);
    REQUIRE(workbench);
    const AppState& state = ShowStageTab(workbench.get(), "proxy_fit", "parameters");
    const size_t rows = state.object->components.size();
    CHECK(ProxyFitState(state).cuboid_table_scrolls == scrolls);
    CHECK(state.table_cells == static_cast<int>(8 * rows));
    if (!scrolls) CHECK(state.clipped_cells == 0);
  }
}

TEST_CASE("the tour's Back / Next / End tour stay in view at 1280 x 800, in one place") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemo(&state);
  // The §4 steps open 8 demo chairs: not into the shared test demo (the goldens' 10 images).
  state.demo_dir = testing::FreshDir("app_view_tour_demo");
  StartTour(&state);
  const int steps = static_cast<int>(state.tour.steps.size());
  REQUIRE(steps >= 5);
  const Rect screen{0.0f, 0.0f, 1280.0f, 800.0f};
  std::map<std::string, Rect> first;
  const std::string out = testing::FreshDir("app_view_tour");
  for (int step = 0; step < steps; ++step) {
    CAPTURE(step);
    std::string actions = R"([{"action": "tour_step", "index": )" + std::to_string(step) + "}";
    for (const std::string& action : state.tour.steps[step].actions_json) actions += ", " + action;
    RunActions(workbench.get(), actions + "]", out);
    REQUIRE(state.tour.step == step);
    const Rect panel = state.panels.at("tour").rect;
    REQUIRE(panel.valid());
    CHECK(state.clipped_cells == 0);  // e.g. the calibration table the first step shows
    for (const char* name : {"tour_back", "tour_next", "tour_end"}) {
      CAPTURE(name);
      REQUIRE(state.item_rects.count(name) == 1);
      const Rect button = state.item_rects.at(name);
      CHECK(button.valid());
      CHECK(Inside(button, screen));
      CHECK(Inside(button, panel));  // not below the panel's fold
      if (step == 0) first[name] = button;
      CHECK(button.x == first[name].x);
      CHECK(button.y == first[name].y);
      CHECK(button.w == first[name].w);
    }
  }
}

TEST_CASE("File > Save capture and Save energy plot as PNG write whole PNGs, a bad path says why") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemoImage(&state);
  state.active_stage = kProxyFitStage;
  workbench->Frame();
  workbench->Frame();
  const std::string dir = testing::FreshDir("app_view_save_png");
  // An older file at the path is replaced whole.
  WriteFileAtomically(dir + "/capture.png", "not a png");
  REQUIRE(SaveAs(&state, "capture", dir + "/capture.png"));
  workbench->Frame();
  const Image capture = ReadImage(dir + "/capture.png");
  CHECK(capture.width == 1280);
  CHECK(capture.height == 800);
  CHECK(testing::RegionStddev(capture, 0, 0, 1280, 800) > 8.0);
  CHECK(state.messages.back().text == "saved " + dir + "/capture.png");

  REQUIRE(SaveAs(&state, "plot_png", dir + "/energy.png"));
  workbench->Frame();
  const Rect energy = state.panels.at("energy").rect;
  const Image plot = ReadImage(dir + "/energy.png");
  CHECK(plot.width == static_cast<int>(energy.w));
  CHECK(plot.height == static_cast<int>(energy.h));
  CHECK(testing::RegionStddev(plot, 0, 0, plot.width, plot.height) > 8.0);
  // The energy panel's pixels: the same as that part of the whole capture.
  const Image crop = workbench->CropToPanel(capture, std::string("energy"));
  CHECK(testing::SimilarImages(crop, plot, 0.01));
  CHECK(state.messages.back().text == "saved " + dir + "/energy.png");
  // Written to a temporary file, then renamed: nothing else is left in the folder.
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    files.push_back(entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  CHECK(files == std::vector<std::string>{"capture.png", "energy.png"});

  // A folder that is a file: one line naming the path and the reason, and no file.
  const std::string bad = dir + "/capture.png/inside.png";
  REQUIRE(SaveAs(&state, "capture", bad));  // the frame loop writes (or fails) next frame
  workbench->Frame();
  REQUIRE(!state.errors.empty());
  CHECK(state.errors.back().rfind(bad + ": cannot create its folder: ", 0) == 0);
  CHECK(state.errors.back().find('\n') == std::string::npos);
  CHECK_FALSE(fs::exists(bad));
  CHECK(ReadImage(dir + "/capture.png").width == 1280);  // the file in the way is untouched
  // The plot hidden: an error, not the whole window in its place.
  state.set_shown("energy", false);
  workbench->Frame();
  REQUIRE(SaveAs(&state, "plot_png", dir + "/hidden.png"));
  workbench->Frame();
  CHECK(state.errors.back() == dir + "/hidden.png: the energy panel is not shown");
  CHECK_FALSE(fs::exists(dir + "/hidden.png"));
}

}  // namespace
}  // namespace viewaware::app
