#include "core/vanishing_points.h"

#include <doctest/doctest.h>

#include <vector>

namespace viewaware {
namespace {

TEST_CASE("vanishing points: weights scale each line's say, zero leaves a line out") {
  // Three lines through (400, 300) and one through (0, 0) only.
  const std::vector<Segment2d> lines = {{{0, 300}, {100, 300}},
                                        {{400, 0}, {400, 100}},
                                        {{100, 0}, {200, 100}},
                                        {{0, 0}, {50, 90}}};
  const Eigen::Vector2d center(320, 240);
  internal::VanishingPoint weighted, unweighted;
  REQUIRE(internal::EstimateVanishingPoint(lines, {1, 1, 1, 0}, center, 640, &weighted));
  REQUIRE(weighted.finite);
  CHECK((weighted.point - Eigen::Vector2d(400, 300)).norm() < 1e-6);
  CHECK(weighted.rms_distance_px < 1e-6);
  REQUIRE(internal::EstimateVanishingPoint(lines, center, 640, &unweighted));
  CHECK((unweighted.point - Eigen::Vector2d(400, 300)).norm() > 1.0);  // pulled by the fourth
  // Fewer than two lines of positive weight: no point.
  CHECK_FALSE(internal::EstimateVanishingPoint(lines, {1, 0, 0, 0}, center, 640, &weighted));
}

}  // namespace
}  // namespace viewaware
