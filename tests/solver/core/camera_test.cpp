#include "viewaware/camera.h"

#include <doctest/doctest.h>

#include <random>

namespace viewaware {
namespace {

Camera FrontCamera() {
  // Looking along world +y from y = -5 at height 1: world x -> image right, world z -> up.
  Camera camera;
  camera.focal = 800;
  camera.width = 640;
  camera.height = 480;
  // cam x = world x, cam y = -world z, cam z = world y.
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  camera.euler_zyx = EulerZYXFromRotation(r);
  camera.translation = -r * Eigen::Vector3d(0, -5, 1);
  return camera;
}

TEST_CASE("a point straight ahead projects to the principal point") {
  const Camera camera = FrontCamera();
  const Eigen::Vector2d pixel = camera.Project({0, 0, 1});
  CHECK(pixel.x() == doctest::Approx(320));
  CHECK(pixel.y() == doctest::Approx(240));
  CHECK(camera.Depth({0, 0, 1}) == doctest::Approx(5));
  // One unit right at depth 5: f / 5 = 160 px right; one unit up: 160 px up (smaller y).
  CHECK(camera.Project({1, 0, 1}).x() == doctest::Approx(480));
  CHECK(camera.Project({0, 0, 2}).y() == doctest::Approx(80));
  CHECK((camera.camera_center_in_world() - Eigen::Vector3d(0, -5, 1)).norm() ==
        doctest::Approx(0).epsilon(1e-12));
}

TEST_CASE("the projection matrix agrees with Project") {
  const Camera camera = FrontCamera();
  const Eigen::Vector3d point(0.3, 0.7, -0.2);
  const Eigen::Vector3d homogeneous = camera.ProjectionMatrix() * point.homogeneous();
  CHECK((homogeneous.hnormalized() - camera.Project(point)).norm() < 1e-9);
}

TEST_CASE("ZYX Euler angles round trip through rotation matrices") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), pitch(-1.5, 1.5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d euler(angle(rng), pitch(rng), angle(rng));
    const Eigen::Matrix3d r = RotationFromEulerZYX(euler);
    CHECK(RotationErrorDegrees(RotationFromEulerZYX(EulerZYXFromRotation(r)), r) < 1e-7);
  }
  // R = Rz(a) Ry(b) Rx(c): a pure a rotates x towards y.
  const Eigen::Matrix3d rz = RotationFromEulerZYX({M_PI / 2, 0, 0});
  CHECK((rz * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK(RotationErrorDegrees(Eigen::Matrix3d::Identity(), rz) == doctest::Approx(90));
}

TEST_CASE("the ray through a projected point passes through it") {
  const Camera camera = FrontCamera();
  const Eigen::Vector3d point(0.4, 1.2, 0.3);
  const Eigen::Vector3d ray = camera.RayDirectionInWorld(camera.Project(point));
  const Eigen::Vector3d to_point = (point - camera.camera_center_in_world()).normalized();
  CHECK((ray - to_point).norm() < 1e-9);
}

}  // namespace
}  // namespace viewaware
