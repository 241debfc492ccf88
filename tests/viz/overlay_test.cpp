#include "viewaware/viz/overlay.h"

#include <doctest/doctest.h>

#include "chair_fixture.h"

namespace viewaware::viz {
namespace {

OverlayPolygon Square(double x, double y, double size, const std::string& type) {
  return {{{x, y}, {x + size, y}, {x + size, y + size}, {x, y + size}}, type, type};
}

TEST_CASE("2D picking returns the top-most polygon under the point") {
  const std::vector<OverlayPolygon> polygons = {Square(0, 0, 10, "seat"), Square(5, 5, 10, "back")};
  CHECK(PickPolygon(polygons, {7.0, 7.0}) == 1);  // both contain it: the later one is on top
  CHECK(PickPolygon(polygons, {2.0, 2.0}) == 0);
  CHECK(PickPolygon(polygons, {20.0, 2.0}) == -1);
}

TEST_CASE("2D picking on the chair's silhouettes finds the seat") {
  const Camera camera = testing::ChairCamera();
  const auto polygons = testing::ChairPolygons(camera, nullptr);
  const int picked = PickPolygon(polygons, camera.Project({0.1, -0.1, 0.475}));
  REQUIRE(picked >= 0);
  CHECK(polygons[picked].label == "seat#1");
}

TEST_CASE("the palette is stable per name and tells the chair's types apart") {
  CHECK(ColorForName("seat") == ColorForName(std::string("seat")));
  CHECK(ColorForName("seat") != ColorForName("back"));
  CHECK((ColorForName("seat", 128) >> IM_COL32_A_SHIFT) == 128);
}

TEST_CASE("the edges hidden from a camera in a corner octant are the three at the far corner") {
  const Cuboid cube = testing::Box(0, 0, 0, 1, 1, 1);
  const Camera camera = LookAtCamera({4, 5, 6}, {0, 0, 0}, 500, 640, 480);
  const auto hidden = HiddenCuboidEdges(camera, cube);
  int count = 0;
  for (int e = 0; e < 12; ++e) {
    if (!hidden[e]) continue;
    ++count;
    const auto& edge = Cuboid::Edges()[e];
    CHECK((edge[0] == 0 || edge[1] == 0));  // corner 0 is the min corner, away from the eye
  }
  CHECK(count == 3);
}

TEST_CASE("a camera in front of and above a cube sees the edges of two faces") {
  const Cuboid cube = testing::Box(0, 0, 0, 1, 1, 1);
  const Camera camera = LookAtCamera({0.01, -5, 2}, {0, 0, 0}, 500, 640, 480);
  const auto hidden = HiddenCuboidEdges(camera, cube);
  int count = 0;
  for (bool h : hidden) count += h;
  // Visible faces: -y and +z (the eye is above the top); hidden: the 5 edges on
  // neither: 12 - 4 (-y face) - 3 (the rest of the +z face).
  CHECK(count == 5);
}

}  // namespace
}  // namespace viewaware::viz
