#include "viewaware/evaluation.h"

#include <doctest/doctest.h>

#include "solver/proxies/proxy_test_scenes.h"

namespace viewaware {
namespace {

TEST_CASE("evaluation: IoU of two overlapping squares by hand is 1/3") {
  const Polygon2d a = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Polygon2d b = {{1, 0}, {3, 0}, {3, 2}, {1, 2}};
  CHECK(ConvexClipArea(b, a) == doctest::Approx(2.0));
  CHECK(ConvexPolygonIoU(a, b) == doctest::Approx(1.0 / 3.0));
  // Orientation does not matter.
  const Polygon2d reversed(b.rbegin(), b.rend());
  CHECK(ConvexPolygonIoU(a, reversed) == doctest::Approx(1.0 / 3.0));
  CHECK(ConvexPolygonIoU(a, {{5, 5}, {6, 5}, {6, 6}}) == doctest::Approx(0.0));
}

TEST_CASE("evaluation: IoU of a non-convex L against a convex bar by hand is 2/3") {
  const Polygon2d l_shape = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // area 3
  const Polygon2d bar = {{0, 0}, {1, 0}, {1, 2}, {0, 2}};                      // inside the L
  CHECK(ConvexClipArea(l_shape, bar) == doctest::Approx(2.0));
  CHECK(ConvexPolygonIoU(bar, l_shape) == doctest::Approx(2.0 / 3.0));
}

TEST_CASE("evaluation: a cuboid against its own projected outline has IoU 1") {
  const Camera camera = testing::ChairCamera();
  const Cuboid box = testing::Box(0.0, 0.0, 0.48, 0.5, 0.5, 0.06);
  CHECK(ProjectedCuboidIoU(camera, box, testing::ProjectedHull(camera, box)) ==
        doctest::Approx(1.0));
  Cuboid shifted = box;
  shifted.center.x() += 0.25;
  const double iou = ProjectedCuboidIoU(camera, shifted, testing::ProjectedHull(camera, box));
  CHECK(iou > 0.2);
  CHECK(iou < 0.8);
}

TEST_CASE("evaluation: structure residuals by hand (On 0.02, OnGround 0.01, Symmetry 0.03)") {
  const Camera camera = testing::ChairCamera();
  auto parts = testing::ChairParts();
  const ImageObject object = testing::MakeObject(camera, parts);
  std::vector<Cuboid> boxes;
  for (const auto& part : parts) boxes.push_back(part.box);
  const StructureResiduals exact = MeasureStructure(testing::ChairSpec(), object, boxes);
  CHECK(exact.on == doctest::Approx(0.0).scale(1.0));
  CHECK(exact.on_ground == doctest::Approx(0.0).scale(1.0));
  CHECK(exact.symmetry == doctest::Approx(0.0).scale(1.0));
  boxes[0].center.z() += 0.02;   // seat 0.02 above all legs
  boxes[2].size.z() -= 0.02;     // front_leg#1 0.01 off the ground, top 0.03 below the seat
  boxes[5].center.x() += 0.03;   // back_leg#2 out of symmetry by 0.03
  const StructureResiduals r = MeasureStructure(testing::ChairSpec(), object, boxes);
  CHECK(r.on == doctest::Approx(0.03));
  CHECK(r.on_ground == doctest::Approx(0.01));
  CHECK(r.symmetry == doctest::Approx(0.03));
}

}  // namespace
}  // namespace viewaware
