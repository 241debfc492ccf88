#include "viewaware/geometry.h"

#include <doctest/doctest.h>

#include "test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"

namespace viewaware {
namespace {

TEST_CASE("polygon area, containment and perimeter by hand") {
  const Polygon2d square = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  CHECK(SignedArea(square) == doctest::Approx(16));
  CHECK(SignedArea({{0, 0}, {0, 4}, {4, 4}, {4, 0}}) == doctest::Approx(-16));
  CHECK(Perimeter(square) == doctest::Approx(16));
  CHECK(PolygonContains(square, {1, 1}));
  CHECK_FALSE(PolygonContains(square, {5, 1}));
  const Polygon2d samples = SampleBoundary(square, 8);
  REQUIRE(samples.size() == 8);
  CHECK((samples[1] - Eigen::Vector2d(2, 0)).norm() < 1e-12);
  CHECK((samples[3] - Eigen::Vector2d(4, 2)).norm() < 1e-12);
}

TEST_CASE("polygon IoU of two overlapping squares by hand is 1/3") {
  const Polygon2d a = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Polygon2d b = {{1, 0}, {3, 0}, {3, 2}, {1, 2}};
  CHECK(ConvexClipArea(b, a) == doctest::Approx(2.0));
  CHECK(ConvexPolygonIoU(a, b) == doctest::Approx(1.0 / 3.0));
  // Orientation does not matter.
  const Polygon2d reversed(b.rbegin(), b.rend());
  CHECK(ConvexPolygonIoU(a, reversed) == doctest::Approx(1.0 / 3.0));
  CHECK(ConvexPolygonIoU(a, {{5, 5}, {6, 5}, {6, 6}}) == doctest::Approx(0.0));
}

TEST_CASE("polygon IoU of a non-convex L against a convex bar by hand is 2/3") {
  const Polygon2d l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // area 3
  const Polygon2d bar = {{0, 0}, {1, 0}, {1, 2}, {0, 2}};                      // inside the L
  CHECK(ConvexClipArea(l_shape, bar) == doctest::Approx(2.0));
  CHECK(ConvexPolygonIoU(bar, l_shape) == doctest::Approx(2.0 / 3.0));
}

TEST_CASE("cuboid corners follow the bit convention") {
  Cuboid box;
  box.center = {1, 2, 3};
  box.size = {2, 4, 6};
  CHECK(box.Corner(0) == Eigen::Vector3d(0, 0, 0));
  CHECK(box.Corner(7) == Eigen::Vector3d(2, 4, 6));
  CHECK(box.Corner(1 | 4) == Eigen::Vector3d(2, 0, 6));
  for (const auto& edge : Cuboid::Edges()) {
    const Eigen::Vector3d d = box.Corner(edge[1]) - box.Corner(edge[0]);
    CHECK((d.array() != 0).count() == 1);  // every edge runs along one axis
  }
}

TEST_CASE("planes convert to and from their names") {
  for (Plane plane : {Plane::kYZ, Plane::kXZ, Plane::kXY}) {
    Plane back;
    REQUIRE(PlaneFromString(ToString(plane), &back));
    CHECK(back == plane);
  }
  Plane unused;
  CHECK_FALSE(PlaneFromString("zz", &unused));
  CHECK(PlaneNormalAxis(Plane::kXY) == 2);
}

TEST_CASE("atomic writes replace the file whole and leave no temporary behind") {
  const std::string dir = testing::FreshDir("atomic");
  const std::string path = dir + "/sub/file.txt";
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  CHECK(ReadFileToString(path) == "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir + "/sub")) {
    ++entries;
  }
  CHECK(entries == 1);
  CHECK(testing::InputErrorMessage([&] { ReadFileToString(dir + "/none.txt"); }) ==
        dir + "/none.txt: no such file");
  CHECK(testing::InputErrorMessage([&] { ReadFileToString(dir); }) ==
        dir + ": is a folder, not a file");
}

TEST_CASE("nearest point on a segment and the distance to it by hand") {
  const Eigen::Vector2d a(0, 0), b(10, 0);
  CHECK(NearestOnSegment({3, 4}, a, b) == doctest::Approx(0.3));
  CHECK(DistanceToSegment({3, 4}, a, b) == doctest::Approx(4));
  CHECK(NearestOnSegment({-5, 1}, a, b) == 0.0);  // clamped to the ends
  CHECK(DistanceToSegment({13, 4}, a, b) == doctest::Approx(5));
  CHECK(NearestOnSegment({1, 1}, a, a) == 0.0);
  CHECK(DistanceToSegment({3, 4}, a, a) == doctest::Approx(5));
}

TEST_CASE("a self-intersecting outline is found where it crosses, a simple one is not") {
  CHECK_FALSE(FirstSelfIntersection({{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  CHECK_FALSE(FirstSelfIntersection({{0, 0}, {4, 0}, {2, 1}, {4, 4}, {0, 4}}));  // concave
  // A bow tie: edges (0,0)-(4,4) and (4,0)-(0,4) cross at (2, 2).
  const auto bow = FirstSelfIntersection({{0, 0}, {4, 4}, {4, 0}, {0, 4}});
  REQUIRE(bow);
  CHECK((*bow - Eigen::Vector2d(2, 2)).norm() == doctest::Approx(0.0));
  // A spike folding back on its own edge: (4,0) -> (8,0) -> (6,0).
  const auto fold = FirstSelfIntersection({{0, 0}, {4, 0}, {8, 0}, {6, 0}, {4, 4}});
  REQUIRE(fold);
  // A vertex touching a non-neighbouring edge.
  const auto touch = FirstSelfIntersection({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}});
  REQUIRE(touch);
  CHECK((*touch - Eigen::Vector2d(2, 0)).norm() == doctest::Approx(0.0));
  CHECK_FALSE(FirstSelfIntersection({{0, 0}, {4, 0}}));  // no polygon at all
  // Repeated vertices are one corner, the closing one too; a bow tie stays one.
  CHECK_FALSE(FirstSelfIntersection({{0, 0}, {4, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}}));
  CHECK(FirstSelfIntersection({{0, 0}, {4, 4}, {4, 4}, {4, 0}, {0, 4}}));
}

TEST_CASE("PNG encoding round trips RGB and RGBA pixels") {
  Image rgba(3, 2, 4, 0);
  rgba.at(2, 1)[0] = 10;
  rgba.at(2, 1)[1] = 20;
  rgba.at(2, 1)[2] = 30;
  rgba.at(2, 1)[3] = 128;
  const Image back = DecodeImage(EncodePng(rgba), "memory");
  CHECK(back.channels == 4);
  CHECK(back.pixels == rgba.pixels);
  Image rgb(3, 2, 3, 0);
  rgb.at(0, 1)[2] = 255;  // blue stays blue (no BGR mix-up)
  const Image rgb_back = DecodeImage(EncodePng(rgb), "memory");
  CHECK(rgb_back.channels == 3);
  CHECK(rgb_back.at(0, 1)[2] == 255);
  CHECK(rgb_back.at(0, 1)[0] == 0);
}

}  // namespace
}  // namespace viewaware
