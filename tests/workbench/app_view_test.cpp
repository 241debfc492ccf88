// The workbench as a daily tool (issue 14), headless: the image panel follows the window,
// the 3D view frames the scene, messages stay, typed values clamp, a missing file says so.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "app/panels.h"
#include "app_test_util.h"
#include "viewaware/file_io.h"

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

}  // namespace
}  // namespace viewaware::app
