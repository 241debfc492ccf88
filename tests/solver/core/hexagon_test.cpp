#include "core/hexagon.h"

#include <doctest/doctest.h>

#include <cmath>

#include "solver/proxies/proxy_test_scenes.h"

namespace viewaware {
namespace {

TEST_CASE("hexagon: the hull of a box's projected corners is a hexagon, kept exactly") {
  const Camera camera = testing::ChairCamera();
  const Cuboid box = testing::Box(0.0, 0.0, 0.48, 0.5, 0.5, 0.06);
  const Polygon2d hull = testing::ProjectedHull(camera, box);
  REQUIRE(hull.size() == 6);
  CHECK(SignedArea(hull) > 0.0);
  const Polygon2d approx = internal::ApproximatePolygon(hull, 6);
  REQUIRE(approx.size() == 6);
  CHECK(std::abs(SignedArea(approx) - SignedArea(hull)) < 1e-9);
}

TEST_CASE("hexagon: the approximation of a dense round silhouette encloses it") {
  Polygon2d circle;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * M_PI * i / 64;
    circle.push_back({100.0 + 40.0 * std::cos(a), 80.0 + 20.0 * std::sin(a)});
  }
  const Polygon2d approx = internal::ApproximatePolygon(circle, 6);
  CHECK(approx.size() == 6);
  for (const auto& p : circle) {
    // Inside or on the boundary: every edge's outward offset bounds the point.
    for (size_t i = 0; i < approx.size(); ++i) {
      const Eigen::Vector2d d = approx[(i + 1) % approx.size()] - approx[i];
      const Eigen::Vector2d normal = Eigen::Vector2d(d.y(), -d.x()).normalized();
      CHECK(normal.dot(p - approx[i]) <= 1e-6);
    }
  }
  CHECK(SignedArea(approx) < 1.15 * SignedArea(internal::ConvexHull(circle)));
}

TEST_CASE("hexagon: each edge of a box's outline is grouped with the right vanishing point") {
  const Camera camera = testing::ChairCamera();
  const Polygon2d hull =
      testing::ProjectedHull(camera, testing::Box(0.0, 0.0, 0.48, 0.5, 0.5, 0.3));
  const auto edges = internal::GroupEdgesByVanishingPoint(hull, camera, 0.02);
  REQUIRE(edges.size() == 6);
  int per_axis[3] = {0, 0, 0};
  for (const auto& edge : edges) {
    REQUIRE(edge.axis >= 0);
    CHECK(edge.angle_error_rad < 1e-6);
    ++per_axis[edge.axis];
  }
  CHECK(per_axis[0] == 2);
  CHECK(per_axis[1] == 2);
  CHECK(per_axis[2] == 2);
}

TEST_CASE("hexagon: the principal axis of a thin vertical strip is vertical and elongated") {
  const Polygon2d strip = {{0, 0}, {4, 0}, {4, 100}, {0, 100}};
  Eigen::Vector2d axis;
  double elongation = 0.0;
  internal::PrincipalAxis(strip, &axis, &elongation);
  CHECK(std::abs(axis.y()) == doctest::Approx(1.0));
  CHECK(elongation == doctest::Approx(25.0));
}

}  // namespace
}  // namespace viewaware
