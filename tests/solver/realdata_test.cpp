// Real photographs nobody here made (../shared/realdata, see PROVENANCE.md), annotated by hand
// in tests/data/. Skipped with a message when shared/ is not beside the checkout.
#include <doctest/doctest.h>

#include <filesystem>

#include "test_util.h"
#include "viewaware/scene.h"

namespace viewaware {
namespace {

const char* const kCookieTin = "tests/data/cookie_tin/cookie_tin.json";

bool RealDataPresent() {
  const bool present =
      std::filesystem::exists(testing::SourcePath("../shared/realdata/cookie_tin"));
  if (!present) MESSAGE("skipped: ../shared/realdata is not beside the checkout");
  return present;
}

TEST_CASE("the hand-annotated cookie tin loads as a one-component box object") {
  if (!RealDataPresent()) return;
  const std::string path = testing::SourcePath(kCookieTin);
  std::vector<std::string> warnings;
  const ImageObject object =
      LoadImageObject(path, ResolveCategory(path, ""), SceneOptions(), &warnings);
  CHECK(warnings.empty());
  CHECK(object.category == "box");
  CHECK(object.image.width == 718);
  CHECK(object.image.height == 480);
  REQUIRE(object.components.size() == 1);
  CHECK(object.edges.empty());
  for (int axis = 0; axis < 3; ++axis) CHECK(object.frame.parallel[axis].size() == 2);
  // The tin is yellow-orange: red > green > blue in its dominant colour.
  const Eigen::Vector3d colour = object.components[0].major_color_rgb;
  CHECK(colour.x() > colour.y());
  CHECK(colour.y() > colour.z());
}

}  // namespace
}  // namespace viewaware
