#include "core/hexagon.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "solver/proxies/proxy_test_scenes.h"

namespace viewaware {
namespace {

// The rescanning loop ApproximatePolygon replaced (O(n^2)): the reference its heap-driven
// version must reproduce vertex for vertex.
Polygon2d RescanningApproximation(const Polygon2d& polygon, int max_sides) {
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  Polygon2d hull = internal::ConvexHull(polygon);
  while (static_cast<int>(hull.size()) > max_sides) {
    const int n = static_cast<int>(hull.size());
    double best_added = std::numeric_limits<double>::infinity();
    int best_edge = -1;
    Eigen::Vector2d best_point = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& prev = hull[(i + n - 1) % n];
      const Eigen::Vector2d& a = hull[i];
      const Eigen::Vector2d& b = hull[(i + 1) % n];
      const Eigen::Vector2d& next = hull[(i + 2) % n];
      const Eigen::Vector2d r = a - prev, s = b - next;
      const double denom = r.x() * s.y() - r.y() * s.x();
      if (std::abs(denom) < 1e-12 * r.norm() * s.norm()) continue;
      const Eigen::Vector2d qp = next - prev;
      const Eigen::Vector2d x = prev + (qp.x() * s.y() - qp.y() * s.x()) / denom * r;
      if ((x - a).dot(a - prev) < 0.0 || (x - b).dot(b - next) < 0.0) continue;
      const double added = std::abs(cross(a, x, b)) * 0.5;
      if (added < best_added) {
        best_added = added;
        best_edge = i;
        best_point = x;
      }
    }
    double best_lost = std::numeric_limits<double>::infinity();
    int best_vertex = -1;
    for (int i = 0; i < n; ++i) {
      const double lost = std::abs(cross(hull[(i + n - 1) % n], hull[i], hull[(i + 1) % n])) * 0.5;
      if (lost < best_lost) {
        best_lost = lost;
        best_vertex = i;
      }
    }
    if (best_edge >= 0 && best_lost >= 0.25 * best_added) {
      hull[best_edge] = best_point;
      hull.erase(hull.begin() + (best_edge + 1) % n);
    } else {
      hull.erase(hull.begin() + best_vertex);
    }
  }
  return hull;
}

// A closed outline of `count` points: an ellipse with a bump, a flat side and noise, so that
// both kinds of step (edge removal and vertex drop) and ties of collinear stretches occur.
Polygon2d RoughBlob(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, 0.3);
  Polygon2d points;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * M_PI * i / count;
    double r = 60.0 + 15.0 * std::cos(3.0 * a) + noise(random);
    Eigen::Vector2d p(200.0 + 1.6 * r * std::cos(a), 150.0 + r * std::sin(a));
    p.y() = std::min(p.y(), 200.0);  // a straight stretch
    points.push_back(p);
  }
  return points;
}

TEST_CASE("hexagon: the heap-driven approximation equals the rescanning one, vertex for vertex") {
  for (const int count : {7, 40, 500, 3000}) {
    for (const unsigned seed : {1u, 2u, 3u}) {
      const Polygon2d blob = RoughBlob(count, seed);
      for (const int sides : {3, 4, 6, 8}) {
        CAPTURE(count);
        CAPTURE(seed);
        CAPTURE(sides);
        const Polygon2d expected = RescanningApproximation(blob, sides);
        const Polygon2d got = internal::ApproximatePolygon(blob, sides);
        REQUIRE(got.size() == expected.size());
        for (size_t i = 0; i < got.size(); ++i) CHECK(got[i] == expected[i]);
      }
    }
  }
}

TEST_CASE("hexagon: a 200 000-point circle gives about the hexagon of the same circle at 2 000") {
  // The approximation of a dense outline depends on its shape, not on its point count: a
  // regular 12k-gon and a 200k-gon of one circle both reduce to a hexagon circumscribing it.
  auto circle = [](int count) {
    Polygon2d points;
    for (int i = 0; i < count; ++i) {
      const double a = 2.0 * M_PI * i / count;
      points.push_back({320.0 + 100.0 * std::cos(a), 240.0 + 100.0 * std::sin(a)});
    }
    return points;
  };
  const Polygon2d dense = internal::ApproximatePolygon(circle(200000), 6);
  const Polygon2d coarse = internal::ApproximatePolygon(circle(2000), 6);
  REQUIRE(dense.size() == 6);
  REQUIRE(coarse.size() == 6);
  // The smallest hexagon around radius 100 (the regular one) has area 6 * 100^2 / sqrt(3);
  // the greedy one is within 5 % of it, at either density.
  const double regular = 6e4 / std::sqrt(3.0);
  CHECK(SignedArea(dense) >= regular);
  CHECK(SignedArea(dense) < 1.05 * regular);
  CHECK(SignedArea(coarse) == doctest::Approx(SignedArea(dense)).epsilon(0.01));
}

TEST_CASE("hexagon: a dense outline asked again gives its result, another of its size its own") {
  // ApproximatePolygon keeps its last dense results (>= 20 000 points): a hit needs the same
  // points, so an outline moved by 50 px gets a hexagon of its own that encloses it (an
  // ellipse's greedy hexagon is not unique: the moved one need not be the first one moved).
  Polygon2d ellipse;
  for (int i = 0; i < 30000; ++i) {
    const double a = 2.0 * M_PI * i / 30000;
    ellipse.push_back({320.0 + 150.0 * std::cos(a), 240.0 + 90.0 * std::sin(a)});
  }
  Polygon2d moved = ellipse;
  for (Eigen::Vector2d& p : moved) p.x() += 50.0;
  const Polygon2d first = internal::ApproximatePolygon(ellipse, 6);
  const Polygon2d again = internal::ApproximatePolygon(ellipse, 6);
  const Polygon2d other = internal::ApproximatePolygon(moved, 6);
  const Polygon2d four = internal::ApproximatePolygon(ellipse, 4);
  REQUIRE(first.size() == 6);
  REQUIRE(again == first);
  REQUIRE(other.size() == 6);
  REQUIRE(four.size() == 4);
  auto encloses = [](const Polygon2d& convex, const Polygon2d& points) {
    for (size_t i = 0; i < convex.size(); ++i) {
      const Eigen::Vector2d a = convex[i], b = convex[(i + 1) % convex.size()];
      for (const Eigen::Vector2d& p : points) {
        if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < -1e-6) return false;
      }
    }
    return true;
  };
  CHECK(encloses(first, ellipse));
  CHECK(encloses(other, moved));
  CHECK(!encloses(first, moved));
  CHECK(SignedArea(other) == doctest::Approx(SignedArea(first)).epsilon(0.01));
}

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
