#include "viewaware/viz/image_view.h"

#include <doctest/doctest.h>

#include "chair_fixture.h"
#include "viewaware/viz/overlay.h"

namespace viewaware::viz {
namespace {

TEST_CASE("image and screen coordinates round-trip through an ImageView") {
  ImageView view;
  view.offset = {13.5, -7.0};
  view.zoom = 2.5;
  const Eigen::Vector2d screen = view.ScreenFromImage({10.0, 20.0});
  CHECK(screen.x() == doctest::Approx(38.5));
  CHECK(screen.y() == doctest::Approx(43.0));
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d::Random() * 500.0;
    CHECK((view.ImageFromScreen(view.ScreenFromImage(p)) - p).norm() < 1e-9);
  }
}

TEST_CASE("fitting centres the image and keeps its aspect") {
  const ImageView view = ImageView::Fit(640, 480, {0.0, 0.0}, {320.0, 320.0});
  CHECK(view.zoom == doctest::Approx(0.5));
  CHECK(view.offset.x() == doctest::Approx(0.0));
  CHECK(view.offset.y() == doctest::Approx(40.0));
}

TEST_CASE("zooming keeps the image point under the pivot fixed, panning moves it") {
  ImageView view = ImageView::Fit(640, 480, {10.0, 10.0}, {640.0, 480.0});
  const Eigen::Vector2d pivot(200.0, 150.0);
  const Eigen::Vector2d under = view.ImageFromScreen(pivot);
  view.ZoomAt(pivot, 3.0);
  CHECK((view.ImageFromScreen(pivot) - under).norm() < 1e-9);
  CHECK(view.zoom == doctest::Approx(3.0));
  view.Pan({5.0, -2.0});
  CHECK((view.ScreenFromImage(under) - (pivot + Eigen::Vector2d(5.0, -2.0))).norm() < 1e-9);
}

}  // namespace
}  // namespace viewaware::viz

namespace viewaware::viz {
namespace {

TEST_CASE("an image panel fits, then zooms about the mouse and keeps the picked part under it") {
  testing::Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 400, 300, &why), why);
  const Camera camera = testing::ChairCamera();
  const auto polygons = testing::ChairPolygons(camera, nullptr);
  ImageTexture texture;
  texture.Upload(testing::ChairPhoto(camera));
  ImageViewState state;
  InputState input;
  // The mouse rests on the seat: find where that is once the panel has fitted the image.
  Eigen::Vector2d under;
  rig.RenderWindow(1, input, [&] { ImagePanel("image", texture, ImVec2(-1, -1), &state); });
  REQUIRE_FALSE(state.zoomed);  // fitted to the panel every frame until zoomed
  CHECK(state.view.zoom == doctest::Approx(284.0 / 480.0));  // 300 - 2 * 8 high
  const Eigen::Vector2d seat = state.view.ScreenFromImage(camera.Project({0.1, -0.1, 0.475}));
  input.mouse_x = static_cast<float>(seat.x());
  input.mouse_y = static_cast<float>(seat.y());
  rig.RenderWindow(2, input, [&] { ImagePanel("image", texture, ImVec2(-1, -1), &state); });
  const double before = state.view.zoom;
  input.wheel = 2.0f;
  rig.RenderWindow(1, input, [&] { ImagePanel("image", texture, ImVec2(-1, -1), &state, &under); });
  CHECK(state.view.zoom == doctest::Approx(before * 1.15 * 1.15));
  REQUIRE(PickPolygon(polygons, under) >= 0);
  CHECK(polygons[PickPolygon(polygons, under)].label == "seat#1");
}

}  // namespace
}  // namespace viewaware::viz
