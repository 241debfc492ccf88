#include "viewaware/viz/overlay.h"

#include <doctest/doctest.h>

#include "chair_fixture.h"

#include <algorithm>
#include <cmath>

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
TEST_CASE("ear clipping fills a concave outline exactly, either way round") {
  // An L: area 3 x 1 + 1 x 2 = 5, six vertices, four triangles.
  std::vector<ImVec2> l = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<std::array<int, 3>> triangles = TriangulatePolygon(l);
    REQUIRE(triangles.size() == 4);
    double area = 0.0;
    for (const auto& t : triangles) {
      const ImVec2 &a = l[t[0]], &b = l[t[1]], &c = l[t[2]];
      const double twice = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      area += std::abs(0.5 * twice);
      // No triangle covers the notch: its centroid is inside the L.
      const ImVec2 m((a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3);
      CHECK_FALSE((m.x > 1 && m.y > 1));
    }
    CHECK(area == doctest::Approx(5.0));
    std::reverse(l.begin(), l.end());
  }
  CHECK(TriangulatePolygon({{0, 0}, {1, 0}}).empty());
}

}  // namespace viewaware::viz
