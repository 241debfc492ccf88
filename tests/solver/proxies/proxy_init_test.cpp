#include <doctest/doctest.h>

#include <string>

#include "solver/proxies/proxy_test_scenes.h"
#include "viewaware/errors.h"
#include "viewaware/proxies.h"

namespace viewaware {
namespace {

TEST_CASE("proxy_init: default options are valid") {
  std::string why;
  CHECK(ProxyInitOptions().IsValid(&why));
}

TEST_CASE("proxy_init: cuboids lifted from exact silhouettes of known boxes are close to truth") {
  const Camera camera = testing::ChairCamera();
  const auto parts = testing::ChairParts();
  const ImageObject object = testing::MakeObject(camera, parts);
  const auto init = InitialCuboids(ProxyInitOptions(), camera, testing::ChairSpec(), object);
  REQUIRE(init.size() == parts.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    INFO(init[i].component, " ", init[i].init_method, " ", init[i].gauge, " rms ",
         init[i].fit_rms_px);
    const Cuboid& box = init[i].cuboid;
    // Within 0.1 % of the object height (1.01) for the centre and 10 % of each size.
    CHECK((box.center - parts[i].box.center).norm() < 1e-3);
    for (int a = 0; a < 3; ++a) {
      CHECK(box.size[a] == doctest::Approx(parts[i].box.size[a]).epsilon(0.1));
    }
  }
  CHECK(init[0].init_method == "hexagon");
  CHECK(init[0].gauge == "reflection");
  CHECK(init[2].init_method == "thin_fallback");
  CHECK(init[2].gauge == "ground");
}

TEST_CASE("proxy_init: a polygon too small to fit gives a clear message") {
  const Camera camera = testing::ChairCamera();
  ImageObject object = testing::MakeObject(camera, testing::ChairParts());
  object.components[1].silhouette = {{10, 10}, {12, 10}, {11, 11}};
  try {
    InitialCuboids(ProxyInitOptions(), camera, testing::ChairSpec(), object);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    const std::string message = e.what();
    CHECK(message.find("back#1") != std::string::npos);
    CHECK(message.find("too small") != std::string::npos);
  }
}

}  // namespace
}  // namespace viewaware
