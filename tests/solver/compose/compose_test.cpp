#include "viewaware/compose.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "compose/compose_internal.h"
#include "test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using testing::InputErrorMessage;

TEST_CASE("default compose options are valid") {
  std::string why;
  CHECK(ComposeOptions().IsValid(&why));
  ComposeOptions bad;
  bad.reference_points = 2;
  CHECK_FALSE(bad.IsValid(&why));
  CHECK(why == "reference_points: must be >= 3");
}

TEST_CASE("reads a compose spec, resolving paths against its folder and keeping unknown fields") {
  const ComposeSpec spec = ParseComposeSpec(
      R"({"category": "chair", "base": "chair_03.json", "note": "kept",
          "parts": [{"component": "back#1", "from": "chair_17.json", "why": 7},
                    {"component": "front_leg", "from": "/abs/chair_09.json"}]})",
      "/data/cases/a.spec.json");
  CHECK(spec.category == "chair");
  CHECK(spec.base_path == "/data/cases/chair_03.json");
  REQUIRE(spec.parts.size() == 2);
  CHECK(spec.parts[0].component == "back#1");
  CHECK(spec.parts[0].from_path == "/data/cases/chair_17.json");
  CHECK(spec.parts[1].from_path == "/abs/chair_09.json");
  CHECK(spec.extra["note"] == "kept");
  CHECK(spec.parts[0].extra["why"] == 7);
  const ComposeSpec again = ParseComposeSpec(ComposeSpecToJson(spec), spec.path);
  CHECK(again.extra["note"] == "kept");
  CHECK(again.parts[0].extra["why"] == 7);
  CHECK(again.parts[1].from == "/abs/chair_09.json");
}

TEST_CASE("malformed compose specs name the field") {
  CHECK(InputErrorMessage([] { ParseComposeSpec(R"({"base": "a.json", "parts": []})", "s.json"); }) ==
        "s.json: category: missing");
  CHECK(InputErrorMessage([] {
          ParseComposeSpec(R"({"category": "chair", "base": "a.json", "parts": [{"from": "b.json"}]})",
                           "s.json");
        }) == "s.json: parts[0].component: missing");
  CHECK(InputErrorMessage([] {
          ParseComposeSpec(
              R"({"category": "chair", "base": "a.json", "parts": [{"component": "leg#x", "from": "b.json"}]})",
              "s.json");
        }) == "s.json: parts[0].component: instance after '#' must be an integer >= 1, got \"x\"");
  CHECK(InputErrorMessage([] {
          ParseComposeSpec(R"({"category": "chair", "base": 3, "parts": []})", "s.json");
        }) == "s.json: base: expected a string, got 3");
}

TEST_CASE("parses conjoin weights") {
  ConjoinWeights w;
  std::string why;
  CHECK(ParseConjoinWeights("c=2,t=0.3", &w, &why));
  CHECK(w.contact == 2.0);
  CHECK(w.scale == 0.5);
  CHECK(w.translation == doctest::Approx(0.3));
  CHECK_FALSE(ParseConjoinWeights("x=1", &w, &why));
  CHECK(why == "unknown weight \"x=1\"; expected c=, s=, t=, l=");
  CHECK(w.size == 1.0);  // the paper's: Ec's size terms weighted as its contact points
  CHECK(ParseConjoinWeights("l=0", &w, &why));
  CHECK(w.size == 0.0);
  CHECK(w.contact == 2.0);  // the other weights as they were
  CHECK_FALSE(ParseConjoinWeights("s=-1", &w, &why));
  CHECK(why == "s: must be >= 0, got -1");
}

TEST_CASE("the contact point is the centre of the intersection, else of the nearest face") {
  Cuboid a{Vector3d(0, 0, 0), Vector3d(2, 2, 2)};
  Cuboid b{Vector3d(1.5, 0, 0), Vector3d(1, 1, 1)};  // overlaps x in [1, 2] with a's [.., 1]
  CHECK((ContactPoint(a, b) - Vector3d(1, 0, 0)).norm() < 1e-12);
  Cuboid c{Vector3d(0, 0, -3), Vector3d(0.5, 0.5, 2)};  // below a, smaller: its top face
  CHECK((ContactPoint(a, c) - Vector3d(0, 0, -2)).norm() < 1e-12);
  CHECK((ContactPoint(c, a) - Vector3d(0, 0, -2)).norm() < 1e-12);
}

TEST_CASE("proxies a hair apart touch: the contact is the facing faces' overlap, as when they touch") {
  // An arm beside a torso, reaching below it: touching, 0.0005 apart (1.5 % of its width, what
  // a soft Side term leaves), and 0.01 apart (30 %, beyond kTouchingGapFraction).
  const Cuboid torso{Vector3d(0, 0, 0.5), Vector3d(0.24, 0.26, 0.4)};  // x in [-0.12, 0.12]
  const auto arm_at = [](double face_x) {
    return Cuboid{Vector3d(face_x - 0.0165, 0.0, 0.45), Vector3d(0.033, 0.036, 0.41)};
  };
  // The face overlap spans z in [0.3, 0.655]: its centre 0.4775, not the arm's 0.45.
  const Cuboid touching = ContactRegion(torso, arm_at(-0.12));
  CHECK(touching.center.z() == doctest::Approx(0.4775));
  const Cuboid hair = ContactRegion(torso, arm_at(-0.1205));
  CHECK(hair.center.z() == doctest::Approx(0.4775));
  CHECK(hair.center.x() == doctest::Approx(-0.12025));
  CHECK(hair.size.x() == 0.0);
  CHECK(hair.size.z() == doctest::Approx(0.355));
  // Further off: the paper's rule, the arm's whole face towards the torso.
  const Cuboid apart = ContactRegion(torso, arm_at(-0.13));
  CHECK(apart.center.z() == doctest::Approx(0.45));
  CHECK(apart.center.x() == doctest::Approx(-0.13));
}

TEST_CASE("recovers an exact affine map from synthetic points") {
  Eigen::Matrix<double, 2, 3> truth;
  truth << 1.2, -0.3, 15.0, 0.25, 0.9, -7.5;
  std::vector<Vector2d> from, to;
  for (int i = 0; i < 50; ++i) {
    const Vector2d p(std::cos(i * 0.7) * 100 + 300, std::sin(i * 1.3) * 80 + 200);
    from.push_back(p);
    to.push_back(internal::ApplyAffine(truth, p));
  }
  CHECK((FitAffine(from, to) - truth).norm() < 1e-9);
  // Collinear points: only the translation between the centroids.
  const std::vector<Vector2d> line = {{0, 0}, {1, 1}, {2, 2}};
  const std::vector<Vector2d> moved = {{5, 0}, {6, 1}, {7, 2}};
  const Eigen::Matrix<double, 2, 3> shift = FitAffine(line, moved);
  CHECK(shift.leftCols<2>().isIdentity());
  CHECK((shift.col(2) - Vector2d(5, 0)).norm() < 1e-12);
}

TEST_CASE("weights and the similarity prior of the affine fit, by hand") {
  // A thin, tall part whose two edges swap sides (seen from its other side): the plain fit
  // flips its width (x-scale -1); regularised towards the similarity (scale 9999/10001,
  // no rotation) with lambda = 4 * 10^2 it keeps it:
  //   L00 = (-1 + 400 * 9999/10001) / (1 + 400),  L11 = (10000 + 400 * 9999/10001) / 10400.
  const std::vector<Vector2d> from = {{0, 0}, {1, 0}, {0, 100}, {1, 100}};
  const std::vector<Vector2d> to = {{1, 0}, {0, 0}, {1, 100}, {0, 100}};
  CHECK(FitAffine(from, to)(0, 0) == doctest::Approx(-1.0));
  const Eigen::Matrix<double, 2, 3> prior = FitAffine(from, to, {}, 10.0);
  const double s = 9999.0 / 10001.0;
  CHECK(prior(0, 0) == doctest::Approx((-1 + 400 * s) / 401.0));
  CHECK(prior(1, 1) == doctest::Approx((10000 + 400 * s) / 10400.0));
  CHECK(std::abs(prior(0, 1)) < 1e-12);
  // Weights: a pair of weight 0 does not count.
  std::vector<Vector2d> f = {{0, 0}, {10, 0}, {0, 10}, {5, 5}}, t = {{0, 0}, {20, 0}, {0, 20}, {99, -99}};
  const Eigen::Matrix<double, 2, 3> weighted = FitAffine(f, t, {1, 1, 1, 0});
  CHECK(weighted(0, 0) == doctest::Approx(2.0));
  CHECK(weighted(1, 1) == doctest::Approx(2.0));
  CHECK(std::abs(weighted(0, 2)) < 1e-9);
}

TEST_CASE("a ray hits the nearest face of a box") {
  Vector3d hit;
  const Cuboid box{Vector3d(0, 0, 0), Vector3d(2, 2, 2)};
  REQUIRE(internal::IntersectRayBox(Vector3d(0, -5, 0.5), Vector3d(0, 1, 0), box, &hit));
  CHECK((hit - Vector3d(0, -1, 0.5)).norm() < 1e-12);
  CHECK_FALSE(internal::IntersectRayBox(Vector3d(3, -5, 0), Vector3d(0, 1, 0), box, &hit));
}

// Two unit-size boxes: a host at the origin with a slot at its top (0, 0, 0.5), and a guest
// whose own image put it 0.2 too high and saw the host twice as wide in x.
Composition TwoBoxes() {
  Composition c;
  c.category.name = "test";
  c.category.base_type = "host";
  ComposedComponent host, guest;
  host.name = "host#1";
  host.type = "host";
  host.proxy = {Vector3d(0, 0, 0), Vector3d(1, 1, 1)};
  guest.name = "guest#1";
  guest.type = "guest";
  guest.proxy = {Vector3d(0, 0, 1.2), Vector3d(1, 1, 1)};
  Slot to_guest;
  to_guest.partner_type = "guest";
  to_guest.partner_name = "guest#1";
  to_guest.contact_point = Vector3d(0, 0, 0.5);
  to_guest.partner_size = Vector3d(1, 1, 1);
  Slot to_host;
  to_host.partner_type = "host";
  to_host.partner_name = "host#1";
  to_host.contact_point = Vector3d(0, 0, 0.7);
  to_host.partner_size = Vector3d(2, 1, 1);
  host.slots = {to_guest};
  guest.slots = {to_host};
  host.block = 0;
  guest.block = 1;
  guest.source = 1;  // imported; the host is the base image's
  c.components = {host, guest};
  c.pairs = {{0, 1, 0, 0}};
  c.base_camera = LookAtCamera(Vector3d(0, -10, 3), Vector3d::Zero(), 800, 640, 480);
  return c;
}

TEST_CASE("conjoin energies of two boxes, by hand") {
  Composition c = TwoBoxes();
  ConjoinWeights w;  // 1, 0.5, 0.1
  // Identity: contact gap 0.2 along z -> 0.04; sizes: |l_a - ll_b|^2 = 0, |ll_a - l_b|^2 = 0
  // (host's slot says guest is 1 wide: it is); guest's slot says host is 2 wide: |1 - 2|^2 = 1.
  // Size terms as the paper: |s_a l_a - s_b ll_b|^2 + |s_a ll_a - s_b l_b|^2
  //   = |(1,1,1) - (2,1,1)|^2 + |(1,1,1) - (1,1,1)|^2 = 1.
  ConjoinEnergies e = EvaluateConjoinEnergies(w, c);
  CHECK(e.contact == doctest::Approx(0.04 + 1.0));
  CHECK(e.scale == 0.0);
  CHECK(e.translation == 0.0);
  // A guest moved down by 0.2 and a host scaled (0.8, 1, 1):
  c.components[1].translation = Vector3d(0, 0, -0.2);
  c.components[0].scale = Vector3d(0.8, 1, 1);
  // contact: host's (0,0,0.5) -> (0,0,0.5); guest's (0,0,0.7) -> (0,0,0.5): 0.
  // sizes: s_a l_a - s_b ll_b = (0.8,1,1) - (2,1,1) -> 1.44; s_a ll_a - s_b l_b = (0.8-1) -> 0.04.
  // Es = 0.5 * 0.04 = 0.02; Et = 0.1 * 0.04 = 0.004.
  e = EvaluateConjoinEnergies(w, c);
  CHECK(e.contact == doctest::Approx(1.44 + 0.04));
  CHECK(e.scale == doctest::Approx(0.02));
  CHECK(e.translation == doctest::Approx(0.004));
  // wl scales the size terms alone: 0.25 * 1.48 (the contact points coincide).
  w.size = 0.25;
  CHECK(EvaluateConjoinEnergies(w, c).contact == doctest::Approx(0.25 * 1.48));
}

TEST_CASE("the conjoin recovers a known offset and reports through the observer") {
  Composition c = TwoBoxes();
  c.components[1].slots[0].partner_size = Vector3d(1, 1, 1);  // sizes agree: offset only
  ComposeOptions options;
  options.weights.translation = 1e-6;  // nearly free translations: the gap must close
  options.hold_base = false;           // Eq. 2 over both proxies
  TraceRecorder recorder;
  options.observers.push_back(&recorder);
  REQUIRE(ConjoinProxies(options, &c));
  // The gap of 0.2 is shared by the two translations (equal priors): 0.1 each.
  CHECK(c.components[0].translation.z() == doctest::Approx(0.1).epsilon(1e-4));
  CHECK(c.components[1].translation.z() == doctest::Approx(-0.1).epsilon(1e-4));
  CHECK((c.components[0].scale - Vector3d::Ones()).norm() < 1e-6);
  CHECK(c.before.contact == doctest::Approx(0.04));
  CHECK(c.after.contact < 1e-9);
  const Trace& trace = recorder.trace();
  CHECK(trace.header.stage == "conjoin");
  REQUIRE(trace.header.terms.size() == 3);
  CHECK(trace.header.terms[0].name == "contact");
  REQUIRE(trace.header.residual_blocks.size() == 3 + 2 * 2);
  CHECK(trace.header.residual_blocks[0].constraint == "contact_point#0");
  CHECK(trace.header.residual_blocks[0].components ==
        std::vector<std::string>{"host#1", "guest#1"});
  CHECK(!trace.iterations.empty());
  // The trace's cost is Ceres's 0.5 |r|^2: the paper's energy halved.
  CHECK(trace.iterations.front().cost == doctest::Approx(0.5 * c.before.total()));
}

TEST_CASE("with the base held, the imported part makes up the whole offset") {
  Composition c = TwoBoxes();
  c.components[1].slots[0].partner_size = Vector3d(1, 1, 1);
  ComposeOptions options;
  options.weights.translation = 1e-6;
  REQUIRE(options.hold_base);
  REQUIRE(ConjoinProxies(options, &c));
  CHECK(c.components[0].translation.norm() == 0.0);
  CHECK(c.components[0].scale == Vector3d::Ones());
  CHECK(c.components[1].translation.z() == doctest::Approx(-0.2).epsilon(1e-4));
}

TEST_CASE("the conjoin recovers a known scale from the size terms") {
  Composition c = TwoBoxes();
  // The guest's image saw the host at its size; the host's image saw the guest 1.5 tall.
  c.components[1].slots[0].partner_size = Vector3d(1, 1, 1);
  c.components[0].slots[0].partner_size = Vector3d(1, 1, 1.5);
  c.components[1].proxy.center.z() = 1.0;
  c.components[1].slots[0].contact_point = Vector3d(0, 0, 0.5);
  ComposeOptions options;
  options.weights.translation = 1e-9;  // translations free: the contact term is met by t
  options.hold_base = false;
  REQUIRE(ConjoinProxies(options, &c));
  // In z: (s_a - s_b)^2 + (1.5 s_a - s_b)^2 + 0.5 ((s_a - 1)^2 + (s_b - 1)^2); its gradient
  // vanishes at [[3.75, -2.5], [-2.5, 2.5]] s = (0.5, 0.5): s_a = 0.8, s_b = 1.0.
  CHECK(c.components[0].scale.z() == doctest::Approx(0.8).epsilon(1e-6));
  CHECK(c.components[1].scale.z() == doctest::Approx(1.0).epsilon(1e-6));
  // x and y agree everywhere: untouched.
  CHECK(c.components[0].scale.x() == doctest::Approx(1.0));
  CHECK(c.components[1].scale.y() == doctest::Approx(1.0));

  // wl = 0.5: (s_a - s_b)^2 + (1.5 s_a - s_b)^2 halved: [[2.125, -1.25], [-1.25, 1.5]] s =
  // (0.5, 0.5), s_a = 11/13, s_b = 27/26.
  options.weights.size = 0.5;
  REQUIRE(ConjoinProxies(options, &c));
  CHECK(c.components[0].scale.z() == doctest::Approx(11.0 / 13.0).epsilon(1e-6));
  CHECK(c.components[1].scale.z() == doctest::Approx(27.0 / 26.0).epsilon(1e-6));
  // wl = 0: no size blocks; each part keeps its own size.
  options.weights.size = 0.0;
  TraceRecorder recorder;
  options.observers.push_back(&recorder);
  REQUIRE(ConjoinProxies(options, &c));
  CHECK((c.components[0].scale - Vector3d::Ones()).norm() < 1e-9);
  CHECK((c.components[1].scale - Vector3d::Ones()).norm() < 1e-9);
  CHECK(recorder.trace().header.residual_blocks.size() == 1 + 2 * 2);
}

TEST_CASE("symmetric parts share one mirrored transformation") {
  Composition c = TwoBoxes();
  c.category.pairwise.push_back({ConstraintType::kSymmetry, "guest", "guest", Plane::kYZ});
  c.category.slots.push_back({"host", "guest"});
  ComposedComponent left = c.components[1], right = c.components[1];
  left.name = "guest#1";
  left.proxy.center = Vector3d(-1, 0, 1.2);
  left.slots[0].contact_point = Vector3d(-1, 0, 0.7);
  left.slots[0].partner_size = Vector3d(1, 1, 1);
  right.name = "guest#2";
  right.proxy.center = Vector3d(1, 0, 1.2);
  right.slots[0].contact_point = Vector3d(1, 0, 0.7);
  right.slots[0].partner_size = Vector3d(1, 1, 1);
  Slot to_right = c.components[0].slots[0];
  to_right.partner_name = "guest#2";
  to_right.contact_point = Vector3d(0.6, 0, 0.5);  // asymmetric host slots
  c.components[0].slots[0].contact_point = Vector3d(-0.4, 0, 0.5);
  c.components[0].slots.push_back(to_right);
  c.components = {c.components[0], left, right};
  c.pairs = {{0, 1, 0, 0}, {0, 2, 1, 0}};
  REQUIRE(internal::AssignConjoinBlocks(&c) == 2);
  CHECK(c.components[1].block == c.components[2].block);
  CHECK(c.components[2].mirrored);
  c.components[1].source = c.components[2].source = 1;
  ComposeOptions options;
  REQUIRE(ConjoinProxies(options, &c));
  CHECK(c.components[1].translation.x() != 0.0);
  CHECK(c.components[1].translation.x() == doctest::Approx(-c.components[2].translation.x()));
  CHECK(c.components[1].translation.z() == doctest::Approx(c.components[2].translation.z()));
  CHECK((c.components[1].scale - c.components[2].scale).norm() < 1e-12);
}

}  // namespace
}  // namespace viewaware

namespace viewaware {
namespace {

// A component whose silhouette is exactly the pixels whose base-camera ray meets `box`,
// painted in one colour.
Component BoxComponent(const std::string& type, const Cuboid& box, const Camera& camera,
                       std::uint8_t grey) {
  Component c;
  c.type = type;
  c.mask = Image(camera.width, camera.height, 1);
  c.texture = Image(camera.width, camera.height, 3);
  int x0 = camera.width, y0 = camera.height, x1 = 0, y1 = 0;
  const Vector3d eye = camera.camera_center_in_world();
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      Vector3d hit;
      if (!internal::IntersectRayBox(eye, camera.RayDirectionInWorld({x + 0.5, y + 0.5}), box,
                                     &hit)) {
        continue;
      }
      *c.mask.at(x, y) = 255;
      for (int ch = 0; ch < 3; ++ch) c.texture.at(x, y)[ch] = grey;
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
    }
  }
  c.visible_mask = c.mask;
  c.silhouette = {Vector2d(x0, y0), Vector2d(x1, y0), Vector2d(x1, y1), Vector2d(x0, y1)};
  c.proxy = box;
  return c;
}

// A 640 x 480 source seen by `camera` showing `components` (BoxComponent).
std::shared_ptr<ComposeSource> BoxSource(const Camera& camera, std::vector<Component> components) {
  auto source = std::make_shared<ComposeSource>();
  source->object.image = Image(640, 480, 3);
  source->object.camera = camera;
  source->object.components = std::move(components);
  return source;
}

// A composition of one part: `source`'s first component (its proxy `proxy`, a `shape`),
// named type#1, to be seen by `base_camera` beside `base`.
Composition OnePartComposition(const Camera& base_camera, std::shared_ptr<ComposeSource> base,
                               std::shared_ptr<ComposeSource> source, const std::string& type,
                               const Cuboid& proxy, ProxyShape shape = ProxyShape::kBox) {
  Composition c;
  c.base_camera = base_camera;
  c.sources = {std::move(base), std::move(source)};
  ComposedComponent part;
  part.name = type + "#1";
  part.type = type;
  part.source = 1;
  part.component = 0;
  part.proxy = part.conjoined = proxy;
  part.shape = shape;
  c.components = {part};
  return c;
}

TEST_CASE("layering: where two proxies overlap in the image the nearer one is painted over") {
  // A body box and a "handle" deep along the view axis, in front of its right part: the
  // handle's centre lies beyond the body's (10.5 against 10 from the camera), but over most
  // of where the two overlap in the image the handle's front face (y = -1.5) is nearer than
  // the body's (y = -1).
  const Camera camera = LookAtCamera(Vector3d(0, -10, 0), Vector3d::Zero(), 800, 640, 480);
  const Cuboid body_box{Vector3d(0, 0, 0), Vector3d(2, 2, 2)};
  const Cuboid handle_box{Vector3d(0.8, 0.5, 0), Vector3d(0.6, 4.0, 0.5)};
  auto source = std::make_shared<ComposeSource>();
  source->object.image = Image(camera.width, camera.height, 3);
  source->object.camera = camera;
  source->object.components = {BoxComponent("body", body_box, camera, 50),
                               BoxComponent("handle", handle_box, camera, 200)};
  Composition c;
  c.base_camera = camera;
  c.sources = {source};
  for (int k = 0; k < 2; ++k) {
    ComposedComponent part;
    part.type = source->object.components[k].type;
    part.name = part.type + "#1";
    part.component = k;
    part.proxy = part.conjoined = *source->object.components[k].proxy;
    c.components.push_back(part);
  }
  ComposeOptions options;
  options.feather_px = 0;
  Layer(options, &c);
  CHECK(c.components[1].depth > c.components[0].depth);  // the centres: handle beyond
  CHECK(c.paint_order == std::vector<int>{0, 1});         // handle painted last
  // A pixel of the overlap: both masks cover it, and it shows the handle.
  int overlap = 0, handle_on_top = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      if (*source->object.components[0].mask.at(x, y) && *source->object.components[1].mask.at(x, y)) {
        ++overlap;
        handle_on_top += *c.labels.at(x, y) == c.components[1].label;
      }
    }
  }
  CHECK(overlap > 100);
  CHECK(handle_on_top == overlap);
  // Without 3D reasoning (direct) the order is the centres' depth: the handle behind.
  options.direct = true;
  Layer(options, &c);
  CHECK(c.paint_order == std::vector<int>{1, 0});
}

}  // namespace
}  // namespace viewaware

namespace viewaware {
namespace {

TEST_CASE("the BFS matches the slots' 3D contact region, not the view-dependent contact edges") {
  // A host box and a guest box on it (they touch in z = 0.5), the guest imported from an
  // image taken 50 degrees round. The contact edges' samples are where the silhouettes
  // touch in each image, which depends on the view: here the host's at its bottom (as a
  // back leg's past a seat), the guest's halfway up its side. Matching their centres moved
  // the guest by ~100 px; the region's samples are of one 3D place in both images.
  const Camera base_camera = LookAtCamera(Vector3d(0, -10, 3), Vector3d::Zero(), 800, 640, 480);
  const Camera other = LookAtCamera(Vector3d(7.66, -6.43, 3), Vector3d::Zero(), 800, 640, 480);
  const Cuboid host_box{Vector3d(0, 0, 0), Vector3d(2, 2, 1)};
  const Cuboid guest_box{Vector3d(0, 0, 1.5), Vector3d(0.5, 0.5, 2)};
  const auto base = BoxSource(base_camera, {BoxComponent("host", host_box, base_camera, 50)});
  const auto source = BoxSource(other, {BoxComponent("host", host_box, other, 50),
                                        BoxComponent("guest", guest_box, other, 200)});
  Composition c;
  c.category.base_type = "host";
  c.base_camera = base_camera;
  c.sources = {base, source};
  const Cuboid region = ContactRegion(host_box, guest_box);
  CHECK((region.center - Vector3d(0, 0, 0.5)).norm() < 1e-12);
  CHECK((region.size - Vector3d(0.5, 0.5, 0)).norm() < 1e-12);
  ComposedComponent host, guest;
  host.name = "host#1";
  host.type = "host";
  host.proxy = host.conjoined = host_box;
  guest.name = "guest#1";
  guest.type = "guest";
  guest.source = 1;
  guest.component = 1;
  host.component = 0;
  guest.proxy = guest.conjoined = guest_box;
  Slot to_guest, to_host;
  to_guest.partner_type = "guest";
  to_host.partner_type = "host";
  to_guest.contact_region = to_host.contact_region = region;
  to_guest.contact_point = to_host.contact_point = region.center;
  to_guest.contact_points_px = {base_camera.Project(Vector3d(0, -1, -0.5))};
  to_host.contact_points_px = {other.Project(Vector3d(0, 0, 1.0))};
  host.slots = {to_guest};
  guest.slots = {to_host};
  c.components = {host, guest};
  c.pairs = {{0, 1, 0, 0}};
  ComposeOptions options;
  WarpComponents(options, &c);
  Conjoin2d(options, &c);
  const Vector2d truth = base_camera.Project(region.center);
  const ComposedComponent& g = c.components[1];
  CHECK((internal::Centroid(c.components[0].slots[0].warped_contact_points_px) - truth).norm() < 0.5);
  CHECK((internal::Centroid(g.slots[0].warped_contact_points_px) - truth).norm() < 3.0);
  CHECK(g.translation_px.norm() < 3.0);
  // direct (no 3D): the contact edges' samples, and the guest moves by their difference.
  options.direct = true;
  WarpComponents(options, &c);
  Conjoin2d(options, &c);
  CHECK(c.components[1].translation_px.norm() > 50.0);
}

TEST_CASE("the moment-matched affine recovers any affine map of an outline, reflections too") {
  // The corners of a box seen by two cameras are, for a plane part, related by an affine map;
  // here the points are such an image exactly, one map with a shear and one with a reflection
  // (a plate seen from its other side). Every hull moment transforms as C' = L C L^T, so the
  // map is recovered whatever the points' order, and a wrong moment formula would not be.
  const std::vector<Vector2d> from = {{100, 100}, {160, 110}, {170, 190}, {90, 180}, {130, 140},
                                      {120, 105}};
  for (const Eigen::Matrix2d& linear :
       {Eigen::Matrix2d((Eigen::Matrix2d() << 1.3, 0.4, -0.2, 0.8).finished()),
        Eigen::Matrix2d((Eigen::Matrix2d() << -0.7, 0.1, 0.3, 1.1).finished())}) {
    Eigen::Matrix<double, 2, 3> truth;
    truth.leftCols<2>() = linear;
    truth.col(2) = Vector2d(40, -25);
    std::vector<Vector2d> to;
    for (const Vector2d& p : from) to.push_back(internal::ApplyAffine(truth, p));
    Eigen::Matrix<double, 2, 3> fitted;
    REQUIRE(FitMomentAffine(from, to, &fitted));
    CHECK((fitted - truth).norm() < 1e-6);
  }
  // Fewer than 3 points, or an outline of no area: no map.
  Eigen::Matrix<double, 2, 3> untouched = Eigen::Matrix<double, 2, 3>::Zero();
  CHECK_FALSE(FitMomentAffine({{0, 0}, {1, 1}}, {{0, 0}, {1, 1}}, &untouched));
  CHECK_FALSE(FitMomentAffine({{0, 0}, {1, 1}, {2, 2}}, {{0, 0}, {1, 1}, {2, 2}}, &untouched));
  CHECK(untouched.isZero());
}

TEST_CASE("an upright part's vertical axis stays vertical under the moment-matched affine") {
  // A pedestal-like box (as tall as wide) seen 80 degrees round: its corners turn in 3D, and
  // the orthogonal map closest to their correspondence tilts it; given the vertical axis in
  // both images, A maps the one onto the other.
  const Camera base_camera = LookAtCamera(Vector3d(0, -10, 4), Vector3d(0, 0, 0.3), 800, 640, 480);
  const Camera other = LookAtCamera(Vector3d(9.85, -1.74, 4), Vector3d(0, 0, 0.3), 800, 640, 480);
  const Cuboid box{Vector3d(0.3, 0.2, 0.3), Vector3d(0.6, 0.6, 0.6)};
  std::vector<Vector2d> from, to;
  for (const Vector3d& corner : box.Corners()) {
    from.push_back(other.Project(corner));
    to.push_back(base_camera.Project(corner));
  }
  const Vector3d half_up(0, 0, 0.3);
  const Vector2d up_from = other.Project(box.center + half_up) - other.Project(box.center - half_up);
  const Vector2d up_to = base_camera.Project(box.center + half_up) - base_camera.Project(box.center - half_up);
  auto cosine = [&](const Eigen::Matrix<double, 2, 3>& a) {
    const Vector2d mapped = a.leftCols<2>() * up_from;
    return mapped.dot(up_to) / (mapped.norm() * up_to.norm());
  };
  Eigen::Matrix<double, 2, 3> upright, corners;
  REQUIRE(FitMomentAffine(from, to, &upright, &up_from, &up_to));
  REQUIRE(FitMomentAffine(from, to, &corners));
  MESSAGE("vertical axis after A: cos " << cosine(upright) << " (upright), " << cosine(corners)
                                        << " (corners' correspondence)");
  CHECK(cosine(upright) > 0.9999);
  CHECK(cosine(corners) < 0.999);
  // Both carry the outline: the same area change.
  CHECK(std::abs(upright.leftCols<2>().determinant()) ==
        doctest::Approx(std::abs(corners.leftCols<2>().determinant())).epsilon(1e-9));
}

TEST_CASE("a flat part round about z keeps its vertical axis, a flat box follows its corners") {
  // A lamp's base disc (0.6 wide, 0.05 high) seen 80 degrees round. As a box it is flat, so its
  // corners' turn sets A's orthogonal part and its rim swings off the bottom of its outline;
  // as a cylinder_z (or an ellipsoid) its corners' turn is no turn of its image (turning it
  // about z changes nothing), so A takes its vertical axis onto the base's. An oval one
  // (0.6 by 0.3) does turn in the image as it turns about z: its corners decide again.
  const Camera base_camera = LookAtCamera(Vector3d(0, -10, 4), Vector3d(0, 0, 0.3), 800, 640, 480);
  const Camera other = LookAtCamera(Vector3d(9.85, -1.74, 4), Vector3d(0, 0, 0.3), 800, 640, 480);
  const Cuboid disc{Vector3d(0.1, 0.2, 0.025), Vector3d(0.6, 0.6, 0.05)};
  const Cuboid oval{Vector3d(0.1, 0.2, 0.025), Vector3d(0.6, 0.3, 0.05)};
  const auto base = BoxSource(base_camera, {BoxComponent("pole", Cuboid{Vector3d(0.1, 0.2, 0.5), Vector3d(0.05, 0.05, 0.9)}, base_camera, 50)});
  const Vector3d half_up(0, 0, 0.3);
  const Vector2d up_from = other.Project(disc.center + half_up) - other.Project(disc.center - half_up);
  const Vector2d up_to = base_camera.Project(disc.center + half_up) - base_camera.Project(disc.center - half_up);
  auto vertical_cosine = [&](const Cuboid& proxy, ProxyShape shape) {
    const auto source = BoxSource(other, {BoxComponent("base", proxy, other, 200)});
    Composition c = OnePartComposition(base_camera, base, source, "base", proxy, shape);
    WarpComponents(ComposeOptions(), &c);
    const Vector2d mapped = c.components[0].affine.leftCols<2>() * up_from;
    return mapped.dot(up_to) / (mapped.norm() * up_to.norm());
  };
  const double round = vertical_cosine(disc, ProxyShape::kCylinderZ);
  const double box = vertical_cosine(disc, ProxyShape::kBox);
  const double oval_round = vertical_cosine(oval, ProxyShape::kCylinderZ);
  MESSAGE("the disc's vertical axis after A: cos " << round << " (cylinder_z), " << box
                                                   << " (box); the oval's " << oval_round);
  CHECK(round > 0.9999);
  CHECK(box < 0.999);
  CHECK(vertical_cosine(disc, ProxyShape::kEllipsoid) > 0.9999);
  CHECK(oval_round < 0.999);
  CHECK(oval_round == doctest::Approx(vertical_cosine(oval, ProxyShape::kBox)));
}

TEST_CASE("a thin leg seen from 45 degrees round keeps its width: moments, not least squares") {
  // A square-section leg, face-on in the base camera and seen along its diagonal in its own.
  // Its outline is sqrt(2) wider in its own image. The least-squares fit regresses the width
  // (the boundary points of one view fall inside the outline of the other); the moments carry
  // the outline over. Measured against the leg's own mask in the base camera.
  const Camera base_camera = LookAtCamera(Vector3d(0, -10, 3), Vector3d(0, 0, 1), 800, 640, 480);
  const Camera other = LookAtCamera(Vector3d(7.07, -7.07, 3), Vector3d(0, 0, 1), 800, 640, 480);
  const Cuboid leg{Vector3d(0, 0, 1), Vector3d(0.2, 0.2, 2)};
  const Cuboid host_box{Vector3d(0, 0, 2.2), Vector3d(1, 1, 0.4)};
  const auto base = BoxSource(base_camera, {BoxComponent("host", host_box, base_camera, 50)});
  const auto source = BoxSource(other, {BoxComponent("leg", leg, other, 200)});
  const Image truth = BoxComponent("leg", leg, base_camera, 200).mask;
  Composition c = OnePartComposition(base_camera, base, source, "leg", leg);
  auto iou = [&](WarpModel warp) {
    ComposeOptions options;
    options.warp = warp;
    WarpComponents(options, &c);
    const Image& warped = c.components[0].warped_mask;
    int both = 0, either = 0;
    for (int y = 0; y < truth.height; ++y) {
      for (int x = 0; x < truth.width; ++x) {
        const bool a = *warped.at(x, y) > 0, b = *truth.at(x, y) > 0;
        both += a && b;
        either += a || b;
      }
    }
    return static_cast<double>(both) / std::max(either, 1);
  };
  const double moments = iou(WarpModel::kMoments), least_squares = iou(WarpModel::kLeastSquares);
  MESSAGE("leg IoU in the base camera: moments " << moments << ", least squares " << least_squares);
  CHECK(moments > 0.9);
  CHECK(least_squares < moments - 0.1);
}

}  // namespace
}  // namespace viewaware
