#include <cmath>

#include "solver/assist/assist_test_images.h"
#include "test_util.h"
#include <doctest/doctest.h>

#include "viewaware/assist.h"

namespace viewaware {
namespace {

using testing::InputErrorMessage;
using testing::TrueVanishingPoint;
using testing::VanishingAngleDeg;

// Three boxes on the ground seen from above and to the side: their edges along x, y and z
// meet at three finite vanishing points.
struct BoxScene {
  Camera camera = LookAtCamera({3.0, -4.0, 2.5}, {0.0, 0.0, 0.4}, 700.0, 640, 480);
  std::vector<Cuboid> boxes = {
      {{0.0, 0.0, 0.5}, {1.0, 0.6, 1.0}},
      {{1.2, 0.6, 0.3}, {0.4, 0.8, 0.6}},
      {{-1.1, 0.7, 0.4}, {0.6, 0.5, 0.8}},
  };
  Image image = testing::RenderBoxes(camera, boxes);
};

// The group nearest to a true vanishing point, and the angle to it.
int NearestGroup(const VanishingPoints& found, const Camera& camera, int axis, double* angle) {
  int nearest = -1;
  *angle = 90.0;
  for (int g = 0; g < static_cast<int>(found.groups.size()); ++g) {
    const double a =
        VanishingAngleDeg(camera, found.groups[g].point_h, TrueVanishingPoint(camera, axis));
    if (a < *angle) {
      *angle = a;
      nearest = g;
    }
  }
  return nearest;
}

TEST_CASE("lines: the default options are valid, bad ones say which field") {
  std::string why;
  CHECK(LineDetectionOptions().IsValid(&why));
  CHECK(VanishingPointOptions().IsValid(&why));
  VanishingPointOptions options;
  options.max_groups = 4;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "max_groups must be in 1..3");
  CHECK(InputErrorMessage([&] { GroupByVanishingPoint({}, 640, 480, options); }) ==
        "vanishing points: options: max_groups must be in 1..3");
  CHECK(InputErrorMessage([&] { GroupByVanishingPoint({}, 0, 480); }) ==
        "vanishing points: size: the image size must be positive, got 0x480");
  CHECK(InputErrorMessage([&] { DetectLineSegments(Image()); }) ==
        "lines: image: empty or inconsistent image");
  LineDetectionOptions detection;
  detection.min_support = 2.0;
  CHECK(InputErrorMessage([&] { DetectLineSegments(BoxScene().image, detection); }) ==
        "lines: options: min_support must be in [0, 1]");
}

TEST_CASE("lines: a rectangle's four edges, along them, in the camera.h pixel convention") {
  Image image = testing::FlatImage(120, 100, {30, 30, 30});
  testing::Paint(testing::Rectangle(20, 30, 100, 80), {220, 220, 220}, &image);
  const std::vector<LineSegment> segments = DetectLineSegments(image);
  REQUIRE(segments.size() == 4);
  for (const LineSegment& s : segments) {
    CHECK(s.support > 0.95);
    CHECK(s.weight == doctest::Approx(s.length_px * s.support));
    const bool horizontal = std::abs(s.to.y() - s.from.y()) < 0.5;
    // Each edge lies on a pixel boundary (x = 20, 100 or y = 30, 80) within LSD's precision.
    const double across = horizontal ? s.from.y() : s.from.x();
    const double edge = horizontal ? (across < 55 ? 30.0 : 80.0) : (across < 60 ? 20.0 : 100.0);
    CHECK(std::abs(across - edge) < 0.3);
    CHECK(s.length_px > (horizontal ? 75.0 : 45.0));
  }
  CHECK(segments.front().length_px >= segments.back().length_px);
}

TEST_CASE("vanishing points: rendered boxes give the true three and f") {
  const BoxScene scene;
  const std::vector<LineSegment> segments = DetectLineSegments(scene.image);
  const VanishingPoints found = GroupByVanishingPoint(segments, 640, 480);
  INFO(found.message);
  REQUIRE(found.groups.size() == 3);
  CHECK(found.orthogonal_groups == 3);
  std::vector<int> matched;
  for (int axis = 0; axis < 3; ++axis) {
    double angle = 0.0;
    matched.push_back(NearestGroup(found, scene.camera, axis, &angle));
    CAPTURE(axis);
    CHECK(angle < 0.3);
  }
  CHECK(matched[0] != matched[1]);
  CHECK(matched[1] != matched[2]);
  REQUIRE(found.focal_px.has_value());
  CHECK(*found.focal_px == doctest::Approx(700.0).epsilon(0.02));
  CHECK(found.focal_relative_sigma < 0.02);
  // Every group's inliers point at its point, and the groups share no segment.
  std::vector<int> owner(segments.size(), -1);
  for (int g = 0; g < 3; ++g) {
    CHECK(found.groups[g].segments.size() >= 3);
    CHECK(found.groups[g].rms_distance_px <= 1.0);
    CHECK(found.groups[g].point_h.norm() == doctest::Approx(1.0));
    for (int i : found.groups[g].segments) {
      CHECK(owner[i] == -1);
      owner[i] = g;
    }
  }
  // A known f is held: the same points, no estimate.
  VanishingPointOptions known;
  known.focal_px = 700.0;
  const VanishingPoints held = GroupByVanishingPoint(segments, 640, 480, known);
  CHECK_FALSE(held.focal_px.has_value());
  REQUIRE(held.orthogonal_groups == 3);
  for (int axis = 0; axis < 3; ++axis) {
    double angle = 0.0;
    NearestGroup(held, scene.camera, axis, &angle);
    CHECK(angle < 0.3);
  }
}

TEST_CASE("vanishing points: the same seed gives the same groups, without orthogonality too") {
  const BoxScene scene;
  const std::vector<LineSegment> segments = DetectLineSegments(scene.image);
  const VanishingPoints a = GroupByVanishingPoint(segments, 640, 480);
  const VanishingPoints b = GroupByVanishingPoint(segments, 640, 480);
  REQUIRE(a.groups.size() == b.groups.size());
  for (size_t g = 0; g < a.groups.size(); ++g) {
    CHECK(a.groups[g].segments == b.groups[g].segments);
    CHECK((a.groups[g].point_h - b.groups[g].point_h).norm() == 0.0);
  }
  VanishingPointOptions plain;
  plain.prefer_orthogonal = false;
  const VanishingPoints sequential = GroupByVanishingPoint(segments, 640, 480, plain);
  CHECK(sequential.orthogonal_groups == 0);
  CHECK_FALSE(sequential.focal_px.has_value());
  REQUIRE(sequential.groups.size() == 3);
  for (int axis = 0; axis < 3; ++axis) {
    double angle = 0.0;
    NearestGroup(sequential, scene.camera, axis, &angle);
    CHECK(angle < 1.0);  // each point from its own lines alone: looser than the joint fit
  }
}

TEST_CASE("vanishing points: towards a point, finite either side of w, or at infinity") {
  const Eigen::Vector2d origin(100.0, 100.0);
  CHECK((DirectionTowards(origin, {200.0, 100.0, 1.0}) - Eigen::Vector2d(1.0, 0.0)).norm() < 1e-12);
  // (-200, -100, -1) is the same point as (200, 100, 1).
  CHECK((DirectionTowards(origin, {-200.0, -100.0, -1.0}) - Eigen::Vector2d(1.0, 0.0)).norm() <
        1e-12);
  CHECK((DirectionTowards(origin, {0.0, 30.0, 1.0}) - Eigen::Vector2d(-1.0, -0.7).normalized())
            .norm() < 1e-12);
  CHECK((DirectionTowards(origin, {0.0, 2.0, 0.0}) - Eigen::Vector2d(0.0, 1.0)).norm() < 1e-12);
  CHECK(DirectionTowards(origin, {100.0, 100.0, 1.0}).isZero());
}

TEST_CASE("vanishing points: the groups assigned to x, y, z by rough directions or by rule") {
  const BoxScene scene;
  const VanishingPoints found = GroupByVanishingPoint(DetectLineSegments(scene.image), 640, 480);
  REQUIRE(found.groups.size() == 3);
  const Eigen::Vector2d origin = scene.camera.Project(Eigen::Vector3d::Zero());
  std::array<Eigen::Vector2d, 3> truth;  // the true axes' image directions at the origin
  for (int axis = 0; axis < 3; ++axis) {
    truth[axis] = (scene.camera.Project(0.2 * Eigen::Vector3d::Unit(axis)) - origin).normalized();
  }
  const auto check_axis = [&](const AxisAssignment& a, int axis) {
    REQUIRE(a.group[axis] >= 0);
    CHECK(VanishingAngleDeg(scene.camera, found.groups[a.group[axis]].point_h,
                            TrueVanishingPoint(scene.camera, axis)) < 0.3);
    CHECK(a.direction_at_origin[axis].dot(truth[axis]) > 0.99);
  };
  // Rough drawn axes, 20 degrees off: each takes its group, pointing its way.
  std::array<std::optional<Eigen::Vector2d>, 3> rough;
  const Eigen::Rotation2Dd twenty(20.0 * M_PI / 180.0);
  for (int axis = 0; axis < 3; ++axis) rough[axis] = twenty * truth[axis];
  const AxisAssignment drawn = AssignAxes(found.groups, origin, rough);
  for (int axis = 0; axis < 3; ++axis) check_axis(drawn, axis);
  // Only x drawn: z is the most vertical group left, pointing up; y the one left.
  const AxisAssignment ruled =
      AssignAxes(found.groups, origin, {rough[0], std::nullopt, std::nullopt});
  check_axis(ruled, 0);
  check_axis(ruled, 2);
  REQUIRE(ruled.group[1] >= 0);
  CHECK(std::abs(ruled.direction_at_origin[1].dot(truth[1])) > 0.99);  // its sign: towards it
  // A drawn direction more than 45 degrees from every group takes none (x, not drawn, takes
  // the heaviest); with none drawn, x takes the heaviest group and z the most vertical.
  VanishingPointGroup horizontal, vertical;
  horizontal.point_h = Eigen::Vector3d(1.0, 0.0, 0.0);
  horizontal.weight = 10.0;
  vertical.point_h = Eigen::Vector3d(0.0, 1.0, 0.0);
  vertical.weight = 20.0;
  const AxisAssignment none =
      AssignAxes({horizontal}, origin, {std::nullopt, std::nullopt, Eigen::Vector2d(0.0, 1.0)});
  CHECK(none.group == std::array<int, 3>{0, -1, -1});
  CHECK(none.direction_at_origin[2].isZero());
  const AxisAssignment rule = AssignAxes({horizontal, vertical}, origin, {});
  CHECK(rule.group == std::array<int, 3>{0, -1, 1});
  CHECK((rule.direction_at_origin[2] - Eigen::Vector2d(0.0, -1.0)).norm() < 1e-12);
}

}  // namespace
}  // namespace viewaware
