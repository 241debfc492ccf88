// The GL side's camera math (viz/src/gl_camera.h, GLM) against the solver's pinhole camera
// (camera.h): the same world point must land on the same pixel.
#include "gl_camera.h"

#include <random>

#include "chair_fixture.h"
#include <doctest/doctest.h>

namespace viewaware::viz {
namespace {

// A camera with an odd image size, rolled, off every axis.
Camera RolledCamera() {
  return LookAtCamera({2.1, -1.7, 1.2}, {0.1, 0.2, 0.4}, 713.0, 641, 479, 0.3);
}

TEST_CASE("the solver's camera as a GL projection puts a world point on the solver's pixel") {
  for (const Camera& camera : {testing::ChairCamera(), RolledCamera()}) {
    const glm::dmat4 clip_from_world = internal::ClipFromWorld(camera, 0.01, 100.0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::Vector3d point(0.6 * unit(rng), 0.6 * unit(rng), 0.6 + 0.6 * unit(rng));
      REQUIRE(camera.Depth(point) > 0.5);
      const Eigen::Vector2d expected = camera.Project(point);
      const Eigen::Vector2d pixel =
          internal::PixelFromWorld(clip_from_world, point, camera.width, camera.height);
      CHECK(pixel.x() == doctest::Approx(expected.x()).epsilon(1e-12));
      CHECK(pixel.y() == doctest::Approx(expected.y()).epsilon(1e-12));
    }
  }
}

TEST_CASE("the solver's camera as a GL projection maps the image corners to the viewport's") {
  const Camera camera = RolledCamera();
  const glm::dmat4 clip_from_world = internal::ClipFromWorld(camera, 0.01, 100.0);
  const Eigen::Vector3d centre = camera.camera_center_in_world();
  const double w = camera.width, h = camera.height;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0),
                                        Eigen::Vector2d(w, h), Eigen::Vector2d(0, h)}) {
    const Eigen::Vector3d point = centre + 3.0 * camera.RayDirectionInWorld(corner);
    const glm::dvec4 clip = clip_from_world * glm::dvec4(internal::ToGlm(point), 1.0);
    // x = 0 is the viewport's left edge (NDC -1), y = 0 its top edge (NDC +1).
    CHECK(clip.x / clip.w == doctest::Approx(corner.x() == 0 ? -1.0 : 1.0));
    CHECK(clip.y / clip.w == doctest::Approx(corner.y() == 0 ? 1.0 : -1.0));
  }
}

TEST_CASE("the solver's camera as a GL projection puts the clip planes at depths -1 and 1") {
  const Camera camera = RolledCamera();
  const glm::dmat4 clip_from_world = internal::ClipFromWorld(camera, 0.25, 40.0);
  const Eigen::Vector3d centre = camera.camera_center_in_world();
  const Eigen::Vector3d axis = camera.cam_from_world_rotation().transpose().col(2);
  const auto ndc_depth = [&](double distance) {
    const glm::dvec4 clip =
        clip_from_world * glm::dvec4(internal::ToGlm(centre + distance * axis), 1.0);
    return clip.z / clip.w;
  };
  CHECK(ndc_depth(0.25) == doctest::Approx(-1.0));
  CHECK(ndc_depth(40.0) == doctest::Approx(1.0));
  CHECK(ndc_depth(2.0) > -1.0);
  CHECK(ndc_depth(2.0) < 1.0);
}

TEST_CASE("the orbit camera's view puts its eye at the origin and its target down -z") {
  const OrbitCamera camera = testing::ChairOrbit();
  const glm::dmat4 view = internal::ViewFromWorld(camera);
  const glm::dvec4 eye = view * glm::dvec4(internal::ToGlm(camera.eye()), 1.0);
  const glm::dvec4 target = view * glm::dvec4(internal::ToGlm(camera.target), 1.0);
  CHECK(glm::length(glm::dvec3(eye)) == doctest::Approx(0.0));
  CHECK(target.x == doctest::Approx(0.0));
  CHECK(target.y == doctest::Approx(0.0));
  CHECK(target.z == doctest::Approx(-camera.distance));
  // World up stays up on the screen: a point above the target is above it in view space.
  const glm::dvec4 above =
      view * glm::dvec4(internal::ToGlm(camera.target) + glm::dvec3(0, 0, 1), 1.0);
  CHECK(above.y > 0.5);
}

TEST_CASE("the orbit camera's projection spans its vertical field of view") {
  OrbitCamera camera;
  camera.fov_y_deg = 50.0;
  const glm::dmat4 clip_from_view = internal::ClipFromView(camera, 1.5);
  const double half = std::tan(0.5 * 50.0 * M_PI / 180.0);
  const glm::dvec4 top_right = clip_from_view * glm::dvec4(1.5 * half * 4.0, half * 4.0, -4.0, 1.0);
  CHECK(top_right.x / top_right.w == doctest::Approx(1.0));
  CHECK(top_right.y / top_right.w == doctest::Approx(1.0));
}

TEST_CASE("the matrix the renderer uploads draws a point within a thousandth of its pixel") {
  const OrbitCamera camera = testing::ChairOrbit();
  const int width = 640, height = 480;
  const internal::GlView view = internal::OrbitView(camera, width, height);
  CHECK(view.eye_in_world == camera.eye());
  const Eigen::Vector3d point(0.2, -0.1, 0.45);
  const Eigen::Vector2d expected = camera.PixelFromWorld(point, width, height);
  const glm::vec4 clip = view.clip_from_world * glm::vec4(internal::ToGlm(point), 1.0);
  CHECK(std::abs((clip.x / clip.w + 1.0) * 0.5 * width - expected.x()) < 1e-3);
  CHECK(std::abs((1.0 - clip.y / clip.w) * 0.5 * height - expected.y()) < 1e-3);
}

}  // namespace
}  // namespace viewaware::viz
