#include "viewaware/evaluation.h"

#include <doctest/doctest.h>

#include "solver/proxies/proxy_test_scenes.h"

namespace viewaware {
namespace {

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
