#include "viewaware/viz/scene3d.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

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
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(123.0, 321.0), Eigen::Vector2d(0.0, 0.0),
                                       Eigen::Vector2d(639.5, 12.25)}) {
    const Eigen::Vector3d point = camera.eye() + 2.5 * camera.RayDirection(pixel, width, height);
    const Eigen::Vector2d drawn = camera.PixelFromWorld(point, width, height);
    CHECK(drawn.x() == doctest::Approx(pixel.x()).epsilon(1e-9));
    CHECK(drawn.y() == doctest::Approx(pixel.y()).epsilon(1e-9));
  }
}

TEST_CASE("the ray through the viewport's centre is the orbit camera's line of sight") {
  const OrbitCamera camera = testing::ChairOrbit();
  const Eigen::Vector3d forward = (camera.target - camera.eye()).normalized();
  CHECK((camera.RayDirection({320.0, 240.0}, 640, 480) - forward).norm() < 1e-12);
  // Half the viewport up is half the vertical field of view up.
  const Eigen::Vector3d top = camera.RayDirection({320.0, 0.0}, 640, 480);
  CHECK(std::acos(top.dot(forward)) * 180.0 / M_PI == doctest::Approx(0.5 * camera.fov_y_deg));
  CHECK(top.z() > forward.z());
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

// The chair moved off the world axes (which the renderer always draws), solid white: lit
// faces come out grey, on a black background.
struct ChairOffTheAxes {
  std::vector<Cuboid> parts;
  Camera camera = LookAtCamera({2.3, -2.0, 1.35}, {1.0, 0.0, 0.45}, 820.0, 640, 480);
  Scene3d scene;
  ChairOffTheAxes() {
    for (const auto& part : testing::MakeChair()) {
      Cuboid moved = part.cuboid;
      moved.center.x() += 1.0;
      parts.push_back(moved);
      scene.cuboids.push_back({moved, IM_COL32(255, 255, 255, 255), CuboidStyle::kSolid});
    }
  }
};

bool Grey(const std::uint8_t* p) { return p[0] == p[1] && p[1] == p[2] && p[0] >= 40; }

Scene3dOptions BlackWithoutGrid() {
  Scene3dOptions options;
  for (float& c : options.clear_rgba) c = 0.0f;
  options.clear_rgba[3] = 1.0f;
  options.show_grid = false;
  return options;
}

TEST_CASE("rendered from the source camera, the cuboids cover the pixels the solver says") {
  testing::Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 64, 64, &why), why);
  const ChairOffTheAxes chair;
  Scene3dRenderer renderer;
  renderer.RenderFromCamera(chair.scene, chair.camera, BlackWithoutGrid());
  const Image image = renderer.Capture();
  REQUIRE(image.width == chair.camera.width);
  REQUIRE(image.height == chair.camera.height);
  std::vector<Polygon2d> silhouettes;
  for (const Cuboid& part : chair.parts) {
    silhouettes.push_back(testing::Silhouette(chair.camera, part));
  }
  const auto inside = [&](const Eigen::Vector2d& point) {
    return std::any_of(silhouettes.begin(), silhouettes.end(),
                       [&](const Polygon2d& s) { return PolygonContains(s, point); });
  };
  // GL covers a pixel when its centre is inside a triangle; camera.h puts the centre of
  // pixel (c, r) at (c + 0.5, r + 0.5). Only centres within rounding of an edge may
  // disagree; with the centre taken at (c, r) instead, pixels along every edge would.
  long covered = 0, disagree = 0, disagree_half_pixel_off = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const bool drawn = Grey(image.at(x, y));
      covered += drawn;
      disagree += drawn != inside({x + 0.5, y + 0.5});
      disagree_half_pixel_off += drawn != inside({x, y});
    }
  }
  MESSAGE(covered << " pixels covered; " << disagree << " disagree with the solver's "
                  << "projection, " << disagree_half_pixel_off << " with the centres off by half");
  CHECK(covered > 10000);
  CHECK(disagree <= 4);
  CHECK(disagree_half_pixel_off > 500);
}

TEST_CASE("rendered from the source camera, its own frustum and photograph are left out") {
  testing::Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 64, 64, &why), why);
  ChairOffTheAxes chair;
  Image green(chair.camera.width, chair.camera.height, 3);
  for (int y = 0; y < green.height; ++y) {
    for (int x = 0; x < green.width; ++x) green.at(x, y)[1] = 255;
  }
  chair.scene.source_camera = chair.camera;
  chair.scene.source_image = &green;
  Scene3dRenderer renderer;
  const auto greenish = [](const Image& image) {  // the photograph's pure green
    long count = 0;
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = image.at(x, y);
        count += p[0] == 0 && p[1] == 255 && p[2] == 0;
      }
    }
    return count;
  };
  renderer.RenderFromCamera(chair.scene, chair.camera, BlackWithoutGrid());
  CHECK(greenish(renderer.Capture()) == 0);
  // The orbit view of the same scene does show the photograph on the frustum.
  OrbitCamera orbit;
  orbit.target = {1.0, -0.8, 0.6};
  orbit.yaw_deg = -60.0;
  orbit.distance = 5.0;
  renderer.Render(chair.scene, orbit, 640, 480, BlackWithoutGrid());
  CHECK(greenish(renderer.Capture()) > 1000);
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
