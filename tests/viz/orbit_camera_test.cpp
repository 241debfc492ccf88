// Framing the 3D view (OrbitCamera::FitView, ResetView, SceneBounds) and its zoom steps.
#include <random>

#include "chair_fixture.h"
#include <doctest/doctest.h>

#include "viewaware/viz/scene3d.h"

namespace viewaware::viz {
namespace {

// Every corner of the box projects inside the width x height viewport, between the clip
// planes; returns how far out the farthest corner lands, as a fraction of the half-size of
// the viewport's narrower side (1 = on its edge).
double CheckCornersInside(const OrbitCamera& camera, const Eigen::AlignedBox3d& box, int width,
                          int height) {
  const Eigen::Vector3d eye = camera.eye();
  const Eigen::Vector3d forward = (camera.target - eye).normalized();
  const Eigen::Vector2d centre(0.5 * width, 0.5 * height);
  double reach = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    const double depth = (corner - eye).dot(forward);
    CHECK(depth > camera.near_clip);
    CHECK(depth < camera.far_clip);
    const Eigen::Vector2d pixel = camera.PixelFromWorld(corner, width, height);
    CHECK(pixel.x() > 0.0);
    CHECK(pixel.x() < width);
    CHECK(pixel.y() > 0.0);
    CHECK(pixel.y() < height);
    const Eigen::Vector2d offset = (pixel - centre).cwiseAbs();
    reach = std::max({reach, offset.x() / (0.5 * width), offset.y() / (0.5 * height)});
  }
  return reach;
}

TEST_CASE("a fitted view sees every corner of the box, whatever its size, place and the aspect") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const double scale = std::pow(10.0, -2.0 + 4.0 * unit(rng));  // 0.01 to 100 world units
    const Eigen::Vector3d size =
        scale * Eigen::Vector3d(0.1 + unit(rng), 0.1 + unit(rng), 0.1 + unit(rng));
    const Eigen::Vector3d centre = 50.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const Eigen::AlignedBox3d box(centre - 0.5 * size, centre + 0.5 * size);
    const int width = trial % 3 == 0 ? 400 : 900, height = trial % 3 == 1 ? 900 : 500;
    OrbitCamera camera;
    camera.yaw_deg = 360.0 * unit(rng);
    camera.pitch_deg = -80.0 + 160.0 * unit(rng);
    REQUIRE(camera.FitView(box, static_cast<double>(width) / height));
    CAPTURE(trial);
    const double reach = CheckCornersInside(camera, box, width, height);
    // The 10 % margin: a corner at most 0.9 of the half-angle off the axis lands at most
    // tan(0.9 a) / tan(a) < 0.9 of the way to the edge. Nor is the box lost in the middle
    // (these boxes reach 0.48 to 0.89).
    CHECK(reach < 0.9);
    CHECK(reach > 0.4);
    CHECK_FALSE(box.contains(camera.eye()));
  }
}

TEST_CASE("a fitted view of the chair frames it from outside, keeping the direction") {
  const Camera source = testing::ChairCamera();
  const Eigen::AlignedBox3d bounds = SceneBounds(testing::ChairScene(source, nullptr));
  // The chair's parts, their ghosts (moved and 15 % larger) and the slots.
  CHECK(bounds.min().z() == doctest::Approx(0.0));
  CHECK(bounds.max().z() == doctest::Approx(0.8 + 1.15 * 0.275));  // the back's ghost
  OrbitCamera camera = testing::ChairOrbit();
  camera.distance = 0.05;  // inside the seat, as on a real photograph's first frame
  REQUIRE(camera.FitView(bounds, 640.0 / 480.0));
  CHECK(camera.yaw_deg == testing::ChairOrbit().yaw_deg);
  CHECK(camera.pitch_deg == testing::ChairOrbit().pitch_deg);
  CHECK((camera.target - bounds.center()).norm() < 1e-12);
  CHECK(CheckCornersInside(camera, bounds, 640, 480) < 0.9);
}

TEST_CASE("reset view returns to the default direction and frames the box") {
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-2, -1, 0), Eigen::Vector3d(2, 1, 3));
  OrbitCamera camera;
  camera.yaw_deg = 170.0;
  camera.pitch_deg = -60.0;
  REQUIRE(camera.ResetView(box, 1.5));
  CHECK(camera.yaw_deg == OrbitCamera{}.yaw_deg);
  CHECK(camera.pitch_deg == OrbitCamera{}.pitch_deg);
  CHECK(CheckCornersInside(camera, box, 600, 400) < 0.9);
}

TEST_CASE("an empty or non-finite box leaves the view as it was") {
  OrbitCamera camera = testing::ChairOrbit();
  const nlohmann::json before = ToJson(camera);
  CHECK_FALSE(camera.FitView(Eigen::AlignedBox3d(), 1.0));
  CHECK_FALSE(camera.ResetView(SceneBounds(Scene3d{}), 1.0));
  const Eigen::Vector3d nan(std::nan(""), 0.0, 0.0);
  CHECK_FALSE(camera.FitView(Eigen::AlignedBox3d(nan, Eigen::Vector3d::Ones()), 1.0));
  CHECK_FALSE(
      camera.FitView(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), 0.0));
  // A diverged fit's box (seen once: 1e203 on a degenerate frame): finite, but its distance
  // would overflow and the view would draw nothing.
  CHECK_FALSE(camera.FitView(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e10, 1, 1e203)), 1.0));
  CHECK(ToJson(camera) == before);
}

TEST_CASE("a single point is framed at a small distance, not at zero") {
  OrbitCamera camera;
  const Eigen::Vector3d point(1.0, 2.0, 3.0);
  REQUIRE(camera.FitView(Eigen::AlignedBox3d(point, point), 1.0));
  CHECK(camera.distance > 0.0);
  CHECK(camera.near_clip > 0.0);
  CHECK((camera.target - point).norm() == 0.0);
}

TEST_CASE("a wheel step moves the eye a tenth of the way to the target, at any scale") {
  for (double distance : {0.05, 3.0, 2000.0}) {
    OrbitCamera camera;
    camera.distance = distance;
    camera.Zoom(1.0);
    CHECK(camera.distance == doctest::Approx(0.9 * distance));
    camera.Zoom(-2.0);
    CHECK(camera.distance == doctest::Approx(distance / 0.9));
  }
}

}  // namespace
}  // namespace viewaware::viz
