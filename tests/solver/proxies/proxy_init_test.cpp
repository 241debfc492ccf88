#include <doctest/doctest.h>

#include <cmath>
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

// A solid of revolution about the vertical through (x, y): the hull of its two rims (radii
// r_bottom at z0, r_top at z1), densely sampled, seen by `camera`.
Polygon2d UprightRoundOutline(const Camera& camera, double x, double y, double z0, double z1,
                              double r_bottom, double r_top) {
  Polygon2d points;
  for (int k = 0; k < 256; ++k) {
    const double a = 2.0 * M_PI * k / 256;
    points.push_back(camera.Project({x + r_bottom * std::cos(a), y + r_bottom * std::sin(a), z0}));
    points.push_back(camera.Project({x + r_top * std::cos(a), y + r_top * std::sin(a), z1}));
  }
  return internal::ConvexHull(points);
}

// One type standing on the ground, mirrored in x = 0, that may be the given round solids.
CategorySpec StandingSpec(std::vector<ProxyShape> round) {
  CategorySpec spec;
  spec.name = "stand";
  spec.base_type = "part";
  ComponentType part{"part", 1, false, {}};
  part.round = std::move(round);
  spec.types = {part};
  spec.unary = {{ConstraintType::kGlobReflection, "part"}, {ConstraintType::kOnGround, "part"}};
  return spec;
}

ProxyInit LiftOne(const Camera& camera, const CategorySpec& spec, const Polygon2d& silhouette) {
  ImageObject object;
  object.source_path = "synthetic_stand.json";
  object.category = "stand";
  Component component;
  component.type = "part";
  component.instance = 1;
  component.silhouette = silhouette;
  object.components.push_back(component);
  std::vector<ProxyInit> init;
  std::string why;
  REQUIRE_MESSAGE(internal::InitialCuboids(ProxyInitOptions(), camera, spec, object, &init, &why),
                  why);
  REQUIRE(init.size() == 1);
  return init[0];
}

TEST_CASE("proxy_init: a round part's proxy is the box around its cylinder, not a box fitted to its outline") {
  const Camera camera = testing::ChairCamera();
  // A drum 0.5 across and 0.4 tall: its bounding box is the proxy the composites assume.
  const Polygon2d drum = UprightRoundOutline(camera, 0.0, 0.0, 0.0, 0.4, 0.25, 0.25);
  const ProxyInit as_box = LiftOne(camera, StandingSpec({}), drum);
  CHECK(as_box.shape == ProxyShape::kBox);
  // The bias the round solids remove: the box's outline is wider than the drum's, so the
  // fitted box is narrower than the drum.
  CHECK(as_box.cuboid.size.x() < 0.9 * 0.5);
  const ProxyInit round =
      LiftOne(camera, StandingSpec({ProxyShape::kCylinderZ, ProxyShape::kEllipsoid}), drum);
  INFO("outline iou box ", as_box.outline_iou, " round ", round.outline_iou);
  CHECK(round.shape == ProxyShape::kCylinderZ);
  CHECK(round.taper == 1.0);
  CHECK(round.outline_iou > 0.99);
  CHECK(round.outline_iou > as_box.outline_iou + 0.02);
  for (int a = 0; a < 3; ++a) {
    CHECK(round.cuboid.size[a] == doctest::Approx(Eigen::Vector3d(0.5, 0.5, 0.4)[a]).epsilon(0.02));
  }
  CHECK((round.cuboid.center - Eigen::Vector3d(0.0, 0.0, 0.2)).norm() < 0.01);
  CHECK(std::abs(round.cuboid.min_corner().z()) < 1e-9);  // still on the ground
}

TEST_CASE("proxy_init: the fit records the solid each proxy bounds (Component::proxy_shape)") {
  const Camera camera = testing::ChairCamera();
  const Polygon2d drum = UprightRoundOutline(camera, 0.0, 0.0, 0.0, 0.4, 0.25, 0.25);
  for (const auto& [round, expected] :
       {std::pair{std::vector<ProxyShape>{ProxyShape::kCylinderZ}, ProxyShape::kCylinderZ},
        std::pair{std::vector<ProxyShape>{}, ProxyShape::kBox}}) {
    const CategorySpec spec = StandingSpec(round);
    ImageObject object;
    object.source_path = "synthetic_stand.json";
    object.category = "stand";
    Component component;
    component.type = "part";
    component.silhouette = drum;
    component.proxy_shape = ProxyShape::kEllipsoid;  // stale: the fit overwrites it
    object.components.push_back(component);
    ProxyFitOptions options;
    options.spec = &spec;
    ProxyFitSummary summary;
    REQUIRE_MESSAGE(FitProxies(options, camera, &object, &summary), summary.BriefReport());
    CHECK(object.components[0].proxy_shape == expected);
    CHECK(object.components[0].proxy_shape == summary.init[0].shape);
  }
}

TEST_CASE("proxy_init: a cone's taper is found, and a box allowed to be round stays a box") {
  const Camera camera = testing::ChairCamera();
  const CategorySpec spec = StandingSpec({ProxyShape::kCylinderZ, ProxyShape::kEllipsoid});
  // A lamp shade: 0.6 across at the bottom, 0.3 at the top, 0.3 tall.
  const ProxyInit shade =
      LiftOne(camera, spec, UprightRoundOutline(camera, 0.0, 0.0, 0.0, 0.3, 0.3, 0.15));
  CHECK(shade.shape == ProxyShape::kCylinderZ);
  CHECK(shade.taper == 0.5);
  CHECK(shade.cuboid.size.x() == doctest::Approx(0.6).epsilon(0.02));
  CHECK(shade.cuboid.size.z() == doctest::Approx(0.3).epsilon(0.02));
  // A box's exact outline: no round solid fits it better.
  const Cuboid crate = testing::Box(0.0, 0.0, 0.2, 0.5, 0.3, 0.4);
  const ProxyInit box = LiftOne(camera, spec, testing::ProjectedHull(camera, crate));
  CHECK(box.shape == ProxyShape::kBox);
  CHECK(box.outline_iou > 0.99);
  CHECK((box.cuboid.size - crate.size).norm() < 0.01);
}

TEST_CASE("proxy_init: round solids spell as in the category spec") {
  for (ProxyShape shape : {ProxyShape::kBox, ProxyShape::kCylinderX, ProxyShape::kCylinderY,
                           ProxyShape::kCylinderZ, ProxyShape::kEllipsoid}) {
    ProxyShape parsed = ProxyShape::kBox;
    REQUIRE(ProxyShapeFromString(ToString(shape), &parsed));
    CHECK(parsed == shape);
  }
  CHECK(std::string(ToString(ProxyShape::kCylinderZ)) == "cylinder_z");
  ProxyShape parsed = ProxyShape::kBox;
  CHECK_FALSE(ProxyShapeFromString("cone", &parsed));
}

}  // namespace
}  // namespace viewaware
