#include <doctest/doctest.h>

#include <string>
#include <utility>
#include <vector>

#include "proxies/proxy_init.h"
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
  std::vector<ProxyInit> init;
  std::string why;
  REQUIRE(internal::InitialCuboids(ProxyInitOptions(), camera, testing::ChairSpec(), object, &init,
                                   &why));
  REQUIRE(init.size() == parts.size());
  for (size_t i = 0; i < parts.size(); ++i) {
    INFO(init[i].component, " ", ToString(init[i].init_method), " ", init[i].gauge, " rms ",
         init[i].fit_rms_px);
    const Cuboid& box = init[i].cuboid;
    // Within 0.1 % of the object height (1.01) for the centre and 10 % of each size.
    CHECK((box.center - parts[i].box.center).norm() < 1e-3);
    for (int a = 0; a < 3; ++a) {
      CHECK(box.size[a] == doctest::Approx(parts[i].box.size[a]).epsilon(0.1));
    }
  }
  CHECK(init[0].init_method == InitMethod::kHexagon);
  CHECK(init[0].gauge == "reflection");
  CHECK(init[2].init_method == InitMethod::kThinFallback);
  CHECK(init[2].gauge == "ground");
}

TEST_CASE("proxy_init: a polygon too small to fit gives a clear message, no throw") {
  const Camera camera = testing::ChairCamera();
  ImageObject object = testing::MakeObject(camera, testing::ChairParts());
  object.components[1].silhouette = {{10, 10}, {12, 10}, {11, 11}};
  std::vector<ProxyInit> init;
  std::string why;
  CHECK_FALSE(internal::InitialCuboids(ProxyInitOptions(), camera, testing::ChairSpec(), object,
                                       &init, &why));
  CHECK(why.find("synthetic_chair.json: components[back#1]: silhouette too small to fit a "
                 "cuboid: area 1 px^2 with 3 points (needs >= 16 px^2") == 0);
  CHECK(init.empty());
}

TEST_CASE("proxy_init: an uncalibrated camera or bad options are explained") {
  const Camera camera = testing::ChairCamera();
  const ImageObject object = testing::MakeObject(camera, testing::ChairParts());
  std::vector<ProxyInit> init;
  std::string why;
  Camera uncalibrated = camera;
  uncalibrated.focal = 0.0;
  CHECK_FALSE(internal::InitialCuboids(ProxyInitOptions(), uncalibrated, testing::ChairSpec(),
                                       object, &init, &why));
  CHECK(why == "synthetic_chair.json: camera: not calibrated (non-finite or focal <= 0)");
  ProxyInitOptions bad;
  bad.max_sides = 3;
  CHECK_FALSE(internal::InitialCuboids(bad, camera, testing::ChairSpec(), object, &init, &why));
  CHECK(why == "ProxyInitOptions: init.max_sides must be in 4..12");
}

TEST_CASE("proxy_init: every invalid option names itself") {
  const std::vector<std::pair<void (*)(ProxyInitOptions*), std::string>> cases = {
      {[](ProxyInitOptions* o) { o->max_sides = 13; }, "init.max_sides must be in 4..12"},
      {[](ProxyInitOptions* o) { o->vp_tolerance_deg = 0.0; },
       "init.vp_tolerance_deg must be in (0, 45)"},
      {[](ProxyInitOptions* o) { o->vp_tolerance_deg = 45.0; },
       "init.vp_tolerance_deg must be in (0, 45)"},
      {[](ProxyInitOptions* o) { o->thin_elongation = 1.0; }, "init.thin_elongation must be > 1"},
      {[](ProxyInitOptions* o) { o->min_polygon_area_px = -1.0; },
       "init.min_polygon_area_px must be >= 0"},
      {[](ProxyInitOptions* o) { o->max_iterations = 0; }, "init.max_iterations must be >= 1"},
  };
  for (const auto& [spoil, message] : cases) {
    ProxyInitOptions options;
    spoil(&options);
    std::string why;
    CHECK_FALSE(options.IsValid(&why));
    CHECK(why == message);
  }
}

TEST_CASE("proxy_init: init methods spell as in the JSON") {
  for (InitMethod method : {InitMethod::kHexagon, InitMethod::kThinFallback,
                            InitMethod::kEdgeOnFallback, InitMethod::kGiven}) {
    InitMethod parsed = InitMethod::kHexagon;
    REQUIRE(InitMethodFromString(ToString(method), &parsed));
    CHECK(parsed == method);
  }
  CHECK(std::string(ToString(InitMethod::kEdgeOnFallback)) == "edge_on_fallback");
  CHECK(std::string(ToString(InitMethod::kGiven)) == "given");
  InitMethod parsed = InitMethod::kHexagon;
  CHECK_FALSE(InitMethodFromString("hexagons", &parsed));
}

}  // namespace
}  // namespace viewaware
