#include "viewaware/viz/scene3d.h"

#include <doctest/doctest.h>

#include "chair_fixture.h"

namespace viewaware::viz {
namespace {

TEST_CASE("an OrbitCamera survives a JSON round trip") {
  OrbitCamera camera;
  camera.target = {0.25, -1.5, 0.75};
  camera.distance = 7.25;
  camera.yaw_deg = -121.5;
  camera.pitch_deg = 33.0;
  camera.fov_y_deg = 55.0;
  camera.near_clip = 0.05;
  camera.far_clip = 250.0;
  const std::string text = ToJson(camera).dump();
  OrbitCamera read;
  std::string why;
  REQUIRE_MESSAGE(OrbitCameraFromJson(nlohmann::json::parse(text), &read, &why), why);
  CHECK(read.target == camera.target);
  CHECK(read.distance == camera.distance);
  CHECK(read.yaw_deg == camera.yaw_deg);
  CHECK(read.pitch_deg == camera.pitch_deg);
  CHECK(read.fov_y_deg == camera.fov_y_deg);
  CHECK(read.near_clip == camera.near_clip);
  CHECK(read.far_clip == camera.far_clip);
  CHECK(ToJson(read) == ToJson(camera));
}

TEST_CASE("a malformed OrbitCamera field is named and the camera left as it was") {
  OrbitCamera camera;
  std::string why;
  CHECK_FALSE(OrbitCameraFromJson(nlohmann::json{{"distance", "far"}}, &camera, &why));
  CHECK(why == "orbit_camera.distance: expected a number");
  CHECK_FALSE(OrbitCameraFromJson(nlohmann::json{{"target", {1, 2}}}, &camera, &why));
  CHECK(why == "orbit_camera.target: expected 3 numbers");
  CHECK(camera.distance == OrbitCamera{}.distance);
}

TEST_CASE("the ray through a pixel lands on that pixel under the view and projection") {
  const OrbitCamera camera = testing::ChairOrbit();
  const int width = 640, height = 480;
  const Eigen::Vector2d pixel(123.0, 321.0);
  const Eigen::Vector3d point = camera.eye() + 2.5 * camera.RayDirection(pixel, width, height);
  const Eigen::Vector4f clip = camera.ProjectionMatrix(double(width) / height) *
                               camera.ViewMatrix() * point.cast<float>().homogeneous();
  const double x = (clip.x() / clip.w() + 1.0) * 0.5 * width;
  const double y = (1.0 - clip.y() / clip.w()) * 0.5 * height;
  CHECK(x == doctest::Approx(pixel.x()).epsilon(1e-4));
  CHECK(y == doctest::Approx(pixel.y()).epsilon(1e-4));
}

TEST_CASE("3D picking returns the nearest cuboid along the ray") {
  std::vector<SceneCuboid> cuboids(3);
  cuboids[0].cuboid = testing::Box(5, 0, 0, 1, 1, 1);
  cuboids[1].cuboid = testing::Box(2, 0, 0, 1, 1, 1);
  cuboids[2].cuboid = testing::Box(2, 3, 0, 1, 1, 1);
  CHECK(PickCuboid(cuboids, {0, 0, 0}, {1, 0, 0}) == 1);
  CHECK(PickCuboid(cuboids, {0, 0, 0}, {-1, 0, 0}) == -1);
  CHECK(PickCuboid(cuboids, {2, 0, 0}, {1, 0, 0}) == 1);  // from inside
  CHECK(PickCuboid(cuboids, {0, 3, 0}, Eigen::Vector3d(1, 0, 0)) == 2);
}

TEST_CASE("3D picking through the chair's seat from the source camera finds the seat") {
  const Camera camera = testing::ChairCamera();
  const auto parts = testing::MakeChair();
  std::vector<SceneCuboid> cuboids;
  for (const auto& part : parts) cuboids.push_back({part.cuboid});
  const Eigen::Vector2d seat_pixel = camera.Project({0.1, -0.1, 0.475});
  const int picked = PickCuboid(cuboids, camera.camera_center_in_world(),
                                camera.RayDirectionInWorld(seat_pixel));
  REQUIRE(picked >= 0);
  CHECK(parts[picked].name() == "seat#1");
}

TEST_CASE("cuboid styles and link kinds round-trip through their names") {
  for (CuboidStyle s : {CuboidStyle::kSolid, CuboidStyle::kWireframe,
                        CuboidStyle::kSolidWireframe, CuboidStyle::kGhost}) {
    CuboidStyle parsed;
    REQUIRE(CuboidStyleFromString(ToString(s), &parsed));
    CHECK(parsed == s);
  }
  for (LinkKind k : {LinkKind::kOn, LinkKind::kSide, LinkKind::kSymmetry}) {
    LinkKind parsed;
    REQUIRE(LinkKindFromString(ToString(k), &parsed));
    CHECK(parsed == k);
  }
}

}  // namespace
}  // namespace viewaware::viz
