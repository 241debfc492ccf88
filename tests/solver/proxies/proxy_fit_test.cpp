// Ceres (through glog) defines CHECK too: include it before doctest so doctest's wins.
#include "proxies/proxy_costs.h"

#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "solver/calibration/stop_counter.h"
#include "solver/proxies/proxy_test_scenes.h"
#include "viewaware/proxies.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using internal::CuboidToParameters;

// Compares a cost function's Jacobians with central differences at `parameters`.
void CheckAgainstNumericDiff(const ceres::CostFunction& cost,
                             std::vector<std::vector<double>> parameters) {
  const int blocks = static_cast<int>(parameters.size());
  const int residuals = cost.num_residuals();
  std::vector<const double*> pointers;
  for (auto& p : parameters) pointers.push_back(p.data());
  std::vector<std::vector<double>> jacobians(blocks);
  std::vector<double*> jacobian_pointers;
  for (int b = 0; b < blocks; ++b) {
    jacobians[b].resize(residuals * parameters[b].size());
    jacobian_pointers.push_back(jacobians[b].data());
  }
  std::vector<double> r(residuals), plus(residuals), minus(residuals);
  REQUIRE(cost.Evaluate(pointers.data(), r.data(), jacobian_pointers.data()));
  for (int b = 0; b < blocks; ++b) {
    const int size = static_cast<int>(parameters[b].size());
    for (int k = 0; k < size; ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(parameters[b][k]));
      const double saved = parameters[b][k];
      parameters[b][k] = saved + h;
      cost.Evaluate(pointers.data(), plus.data(), nullptr);
      parameters[b][k] = saved - h;
      cost.Evaluate(pointers.data(), minus.data(), nullptr);
      parameters[b][k] = saved;
      for (int i = 0; i < residuals; ++i) {
        const double numeric = (plus[i] - minus[i]) / (2.0 * h);
        const double analytic = jacobians[b][i * size + k];
        CHECK(analytic == doctest::Approx(numeric).epsilon(1e-5).scale(1.0));
      }
    }
  }
}

std::vector<double> Params(const Cuboid& box) {
  std::vector<double> p(6);
  CuboidToParameters(box, p.data());
  return p;
}

std::vector<double> Residuals(ceres::CostFunction* raw, std::vector<std::vector<double>> params) {
  std::unique_ptr<ceres::CostFunction> cost(raw);
  std::vector<const double*> pointers;
  for (auto& p : params) pointers.push_back(p.data());
  std::vector<double> r(cost->num_residuals());
  REQUIRE(cost->Evaluate(pointers.data(), r.data(), nullptr));
  return r;
}

TEST_CASE("proxy_fit: default options are valid") {
  std::string why;
  CHECK(ProxyFitOptions().IsValid(&why));
  ProxyFitOptions bad;
  bad.pair_weight = -1.0;
  CHECK_FALSE(bad.IsValid(&why));
  CHECK(why.find("pair_weight") != std::string::npos);
}

TEST_CASE("proxy_fit: every cost functor matches numeric differentiation") {
  const Camera camera = testing::ChairCamera();
  const Cuboid a = testing::Box(0.1, -0.05, 0.5, 0.4, 0.3, 0.07);
  const Cuboid b = testing::Box(-0.2, 0.2, 0.2, 0.05, 0.06, 0.4);
  std::array<Eigen::Vector2d, 8> corners;
  for (int k = 0; k < 8; ++k) corners[k] = camera.Project(b.Corner(k)) + Eigen::Vector2d(1, -2);
  std::unique_ptr<ceres::CostFunction> costs[] = {
      std::unique_ptr<ceres::CostFunction>(
          internal::CornerFittingCost::Create(camera.ProjectionMatrix(), corners, 0.17)),
      std::unique_ptr<ceres::CostFunction>(internal::GlobReflectionCost::Create(0, 3.0)),
      std::unique_ptr<ceres::CostFunction>(internal::OnGroundCost::Create(3.0)),
      std::unique_ptr<ceres::CostFunction>(internal::LogSizePriorCost::Create(1, 2, 0.1, 2.0))};
  for (const auto& cost : costs) CheckAgainstNumericDiff(*cost, {Params(a)});
  std::unique_ptr<ceres::CostFunction> pair_costs[] = {
      std::unique_ptr<ceres::CostFunction>(internal::SymmetryCost::Create(0, 1.7)),
      std::unique_ptr<ceres::CostFunction>(internal::OnCost::Create(1.7)),
      std::unique_ptr<ceres::CostFunction>(internal::SideCost::Create(1, -1, 1.7))};
  for (const auto& cost : pair_costs) CheckAgainstNumericDiff(*cost, {Params(a), Params(b)});
  // The lifting cost is piecewise smooth (a max over corners): away from ties it is exact.
  std::vector<internal::SupportLine> lines;
  for (int d = 0; d < 7; ++d) {
    const double angle = 0.3 + d;
    lines.push_back({{std::cos(angle), std::sin(angle)}, 100.0 * d, 0.5 + d});
  }
  std::unique_ptr<ceres::CostFunction> lift(
      internal::LiftSupportCost::Create(camera.ProjectionMatrix(), lines, {2, 0.0, 1}));
  CheckAgainstNumericDiff(*lift, {Params(a)});
}

TEST_CASE("proxy_fit: each constraint's residual by hand on two cuboids") {
  // On: seat bottom at z = 0.45, leg top at 0.43 => 0.02.
  const Cuboid seat = testing::Box(0.0, 0.0, 0.48, 0.5, 0.5, 0.06);
  const Cuboid leg = testing::Box(0.2, -0.2, 0.215, 0.04, 0.04, 0.43);
  CHECK(Residuals(internal::OnCost::Create(1.0), {Params(seat), Params(leg)})[0] ==
        doctest::Approx(0.02));
  // The weight enters as its square root: wp = 4 doubles the residual.
  CHECK(Residuals(internal::OnCost::Create(2.0), {Params(seat), Params(leg)})[0] ==
        doctest::Approx(0.04));
  // OnGround: leg bottom at z = 0 => four zeros; lifted by 0.03 => four 0.03.
  for (double r : Residuals(internal::OnGroundCost::Create(1.0), {Params(leg)})) {
    CHECK(r == doctest::Approx(0.0).scale(1.0));
  }
  const Cuboid lifted = testing::Box(0.2, -0.2, 0.245, 0.04, 0.04, 0.43);
  const auto ground = Residuals(internal::OnGroundCost::Create(1.0), {Params(lifted)});
  REQUIRE(ground.size() == 4);
  for (double r : ground) CHECK(r == doctest::Approx(0.03));
  // GlobReflection: centre at x = 0.1 => 0.1.
  CHECK(Residuals(internal::GlobReflectionCost::Create(0, 1.0),
                  {Params(testing::Box(0.1, 0.3, 0.5, 1, 1, 1))})[0] == doctest::Approx(0.1));
  // Symmetry in yz: (0.2, -0.2, 0.2) mirrored is (-0.2, -0.2, 0.2); partner at x = -0.21.
  // Mirrored boxes are the same size too: the partner 0.02 longer in y, 0.03 shorter in z.
  const auto sym = Residuals(internal::SymmetryCost::Create(0, 1.0),
                             {Params(testing::Box(0.2, -0.2, 0.2, 0.1, 0.1, 0.1)),
                              Params(testing::Box(-0.21, -0.2, 0.25, 0.1, 0.12, 0.07))});
  REQUIRE(sym.size() == 6);
  CHECK(sym[0] == doctest::Approx(0.01));
  CHECK(sym[1] == doctest::Approx(0.0).scale(1.0));
  CHECK(sym[2] == doctest::Approx(-0.05));
  CHECK(sym[3] == doctest::Approx(0.0).scale(1.0));
  CHECK(sym[4] == doctest::Approx(-0.02));
  CHECK(sym[5] == doctest::Approx(0.03));
  // ProxyFitOptions::symmetric_sizes = false: the paper's Eq. (1), the centres alone.
  const auto centres = Residuals(internal::SymmetryCost::Create(0, 1.0, false),
                                 {Params(testing::Box(0.2, -0.2, 0.2, 0.1, 0.1, 0.1)),
                                  Params(testing::Box(-0.21, -0.2, 0.25, 0.1, 0.12, 0.07))});
  REQUIRE(centres.size() == 3);
  CHECK(centres[2] == doctest::Approx(-0.05));
  // Side along +y: a handle whose min-y face is at 0.26 beside a body whose max-y face is 0.25.
  const Cuboid body = testing::Box(0.0, 0.0, 0.5, 0.5, 0.5, 1.0);
  const Cuboid handle = testing::Box(0.0, 0.31, 0.5, 0.04, 0.1, 0.3);
  CHECK(Residuals(internal::SideCost::Create(1, 1, 1.0), {Params(handle), Params(body)})[0] ==
        doctest::Approx(0.01));
}

// Slides each box along its own ray family (scaling about the camera centre): invisible in
// the image, so only the structure terms can undo it.
std::vector<Cuboid> SlideAlongRays(const Camera& camera, const std::vector<testing::TruePart>& parts,
                                   unsigned seed, double spread) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> factor(1.0 - spread, 1.0 + spread);
  const Eigen::Vector3d eye = camera.camera_center_in_world();
  std::vector<Cuboid> slid;
  for (const auto& part : parts) {
    const double s = factor(rng);
    Cuboid box = part.box;
    box.center = eye + s * (box.center - eye);
    box.size *= s;
    slid.push_back(box);
  }
  return slid;
}

// The exact synthetic chair, its initial cuboids slid along their rays (seed 7, up to 8 %).
struct SlidChair {
  Camera camera = testing::ChairCamera();
  std::vector<testing::TruePart> parts = testing::ChairParts();
  ImageObject object = testing::MakeObject(camera, parts);
  CategorySpec spec = testing::ChairSpec();
  std::vector<Cuboid> initial = SlideAlongRays(camera, parts, 7, 0.08);
};

TEST_CASE("proxy_fit: an exact synthetic chair is recovered and its structure terms go to ~0") {
  SlidChair chair;
  const Camera& camera = chair.camera;
  const auto& parts = chair.parts;
  ImageObject& object = chair.object;
  const CategorySpec& spec = chair.spec;
  const std::vector<Cuboid>& initial = chair.initial;
  ProxyFitOptions options;
  options.spec = &spec;
  options.initial = &initial;
  ProxyFitSummary summary;
  REQUIRE_MESSAGE(FitProxies(options, camera, &object, &summary), summary.BriefReport());
  CHECK(summary.before.unary + summary.before.pair > 1e-3);
  CHECK(summary.after.unary < 1e-10);
  CHECK(summary.after.pair < 1e-10);
  CHECK(summary.after.fit < 1e-6);
  for (size_t i = 0; i < parts.size(); ++i) {
    REQUIRE(object.components[i].proxy.has_value());
    INFO(object.components[i].type, "#", object.components[i].instance);
    CHECK((object.components[i].proxy->center - parts[i].box.center).norm() < 1e-5);
    CHECK((object.components[i].proxy->size - parts[i].box.size).norm() < 1e-5);
  }

  SUBCASE("and from its own initial cuboids") {
    ProxyFitOptions from_init;
    from_init.spec = &spec;
    ProxyFitSummary own;
    REQUIRE(FitProxies(from_init, camera, &object, &own));
    CHECK(own.init.size() == parts.size());
    for (size_t i = 0; i < parts.size(); ++i) {
      CHECK((object.components[i].proxy->center - parts[i].box.center).norm() < 1e-3);
    }
  }
}

TEST_CASE("proxy_fit: a distorted camera fits the undistorted silhouettes") {
  // Silhouettes through a strong barrel distortion (k1 = -0.25: 20 px at the image's corners).
  Camera lens = testing::ChairCamera();
  lens.distortion = {-0.25, 0.05, 0.0, 0.0, 0.0};
  const auto parts = testing::ChairParts();
  ImageObject object = testing::MakeObject(lens, parts);
  const std::vector<Polygon2d> drawn = [&] {
    std::vector<Polygon2d> silhouettes;
    for (const Component& c : object.components) silhouettes.push_back(c.silhouette);
    return silhouettes;
  }();
  const CategorySpec spec = testing::ChairSpec();
  ProxyFitOptions options;
  options.spec = &spec;
  auto worst_center_error = [&](const Camera& camera) {
    ProxyFitSummary summary;
    REQUIRE_MESSAGE(FitProxies(options, camera, &object, &summary), summary.BriefReport());
    double worst = 0.0;
    for (size_t i = 0; i < parts.size(); ++i) {
      worst = std::max(worst, (object.components[i].proxy->center - parts[i].box.center).norm());
    }
    return worst;
  };
  // Through the distortion: as exact as the pinhole chair from its own initial cuboids.
  const double through_lens = worst_center_error(lens);
  CHECK(through_lens < 1e-3);
  for (size_t i = 0; i < drawn.size(); ++i) CHECK(object.components[i].silhouette == drawn[i]);
  // The same silhouettes taken as pinhole ones put a box 3.4 mm off (7 % of a leg's width).
  Camera pinhole = lens;
  pinhole.distortion = {};
  const double as_pinhole = worst_center_error(pinhole);
  MESSAGE("worst centre error: " << through_lens << " through the lens, " << as_pinhole
                                 << " as a pinhole");
  CHECK(as_pinhole > 0.003);
  CHECK(as_pinhole > 5.0 * through_lens);
}

TEST_CASE("proxy_fit: a rejected step appears in the trace as rejected") {
  const Camera camera = testing::ChairCamera();
  const auto parts = testing::ChairParts();
  ImageObject object = testing::MakeObject(camera, parts);
  const CategorySpec spec = testing::ChairSpec();
  // Legs squashed to 0.05 high: On wants them 9 times taller; the linearised step in log
  // size from a huge trust region overshoots (exp) and is rejected.
  std::vector<Cuboid> initial;
  for (const auto& part : parts) initial.push_back(part.box);
  for (int leg = 2; leg < 6; ++leg) {
    initial[leg].size.z() = 0.05;
    initial[leg].center.z() = 0.025;
  }
  TraceRecorder recorder;
  ProxyFitOptions options;
  options.spec = &spec;
  options.initial = &initial;
  options.initial_trust_region_radius = 1e12;  // a near Gauss-Newton first step overshoots
  options.fit_weight = 1e-6;                   // let On drive the legs' log sizes
  options.observers = {&recorder};
  ProxyFitSummary summary;
  FitProxies(options, camera, &object, &summary);
  const Trace& trace = recorder.trace();
  REQUIRE(!trace.iterations.empty());
  bool rejected = false;
  for (const auto& record : trace.iterations) {
    if (!record.accepted) {
      rejected = true;
      // The candidate's cost is above the cost of the state that was kept.
      double kept = 0.0;
      for (double r : record.residuals) kept += r;
      CHECK(record.cost > kept);
    }
  }
  CHECK(rejected);
  CHECK(trace.header.stage == "proxy_fit");
  CHECK(trace.header.terms.size() == 3);
}

TEST_CASE("proxy_fit: an observer's stop ends the fit at once, no cuboid written") {
  SlidChair chair;
  const Camera& camera = chair.camera;
  ImageObject& object = chair.object;
  const CategorySpec& spec = chair.spec;
  const std::vector<Cuboid>& initial = chair.initial;
  testing::StopAtFirstIteration stopper;
  ProxyFitOptions options;
  options.spec = &spec;
  options.initial = &initial;
  options.observers = {&stopper};
  ProxyFitSummary summary;
  CHECK_FALSE(FitProxies(options, camera, &object, &summary));
  CHECK(summary.solve.termination == Termination::kUserStop);
  CHECK_FALSE(summary.IsSolutionUsable());
  CHECK(stopper.starts == 1);
  CHECK(stopper.iterations == 2);  // the stop and the final record: no further step
  CHECK(summary.solve.iterations <= 1);
  for (const Component& component : object.components) CHECK_FALSE(component.proxy.has_value());
}

int CountBlocks(const TraceHeader& header, const std::string& constraint) {
  int count = 0;
  for (const auto& block : header.residual_blocks) count += block.constraint == constraint;
  return count;
}

TEST_CASE("proxy_fit: residual blocks carry their term and components, toggles remove them") {
  const Camera camera = testing::ChairCamera();
  const auto parts = testing::ChairParts();
  const CategorySpec spec = testing::ChairSpec();
  auto header_with = [&](const ProxyFitOptions& base) {
    ImageObject object = testing::MakeObject(camera, parts);
    TraceRecorder recorder;
    ProxyFitOptions options = base;
    options.spec = &spec;
    options.observers = {&recorder};
    ProxyFitSummary summary;
    FitProxies(options, camera, &object, &summary);
    return recorder.trace().header;
  };
  const TraceHeader all = header_with(ProxyFitOptions());
  CHECK(CountBlocks(all, "fit") == 6);
  CHECK(CountBlocks(all, "GlobReflection") == 2);
  CHECK(CountBlocks(all, "OnGround") == 4);
  CHECK(CountBlocks(all, "On") == 5);        // seat on 4 legs, back on seat
  CHECK(CountBlocks(all, "Symmetry") == 2);  // each leg pair once
  for (const auto& block : all.residual_blocks) {
    if (block.constraint == "On" && block.components[0] == "back#1") {
      CHECK(block.term == "pair");
      CHECK(block.components[1] == "seat#1");
    }
    if (block.constraint == "Symmetry") {
      CHECK(block.components[0].substr(0, block.components[0].find('#')) ==
            block.components[1].substr(0, block.components[1].find('#')));
    }
  }
  ProxyFitOptions no_on;
  no_on.on = false;
  const TraceHeader without = header_with(no_on);
  CHECK(CountBlocks(without, "On") == 0);
  CHECK(CountBlocks(without, "Symmetry") == 2);
  ProxyFitOptions no_ground;
  no_ground.on_ground = false;
  no_ground.symmetry = false;
  const TraceHeader without_ground = header_with(no_ground);
  CHECK(CountBlocks(without_ground, "OnGround") == 0);
  CHECK(CountBlocks(without_ground, "Symmetry") == 0);
  CHECK(CountBlocks(without_ground, "On") == 5);
}

TEST_CASE("proxy_fit: a polygon too small to fit is explained in the summary") {
  const Camera camera = testing::ChairCamera();
  ImageObject object = testing::MakeObject(camera, testing::ChairParts());
  object.components[2].silhouette = {{10, 10}, {11, 10}, {10, 11}};
  const CategorySpec spec = testing::ChairSpec();
  ProxyFitOptions options;
  options.spec = &spec;
  ProxyFitSummary summary;
  CHECK_FALSE(FitProxies(options, camera, &object, &summary));
  CHECK(summary.message.find("front_leg#1") != std::string::npos);
  CHECK(summary.message.find("too small") != std::string::npos);
  CHECK(summary.BriefReport().find("not run") != std::string::npos);
  CHECK_FALSE(object.components[0].proxy.has_value());
}

TEST_CASE("proxy_fit: every invalid option is explained in the summary, no solve") {
  const std::vector<std::pair<void (*)(ProxyFitOptions*), std::string>> cases = {
      {[](ProxyFitOptions* o) { o->fit_weight = -1.0; }, "fit_weight must be >= 0"},
      {[](ProxyFitOptions* o) { o->unary_weight = std::nan(""); }, "unary_weight must be >= 0"},
      {[](ProxyFitOptions* o) { o->pair_weight = -3.0; }, "pair_weight must be >= 0"},
      {[](ProxyFitOptions* o) { o->max_iterations = 0; }, "max_iterations must be >= 1"},
      {[](ProxyFitOptions* o) { o->function_tolerance = 0.0; }, "function_tolerance must be > 0"},
      {[](ProxyFitOptions* o) { o->initial_trust_region_radius = -1.0; },
       "initial_trust_region_radius must be > 0"},
      {[](ProxyFitOptions* o) { o->observers.push_back(nullptr); },
       "observers must not hold null pointers"},
      {[](ProxyFitOptions* o) { o->init.max_sides = 2; }, "init.max_sides must be in 4..12"},
  };
  const Camera camera = testing::ChairCamera();
  const CategorySpec spec = testing::ChairSpec();
  for (const auto& [spoil, message] : cases) {
    ProxyFitOptions options;
    options.spec = &spec;
    spoil(&options);
    std::string why;
    CHECK_FALSE(options.IsValid(&why));
    CHECK(why == message);
    ImageObject object = testing::MakeObject(camera, testing::ChairParts());
    ProxyFitSummary summary;
    CHECK_FALSE(FitProxies(options, camera, &object, &summary));
    CHECK(summary.message == "ProxyFitOptions: " + message);
    CHECK(summary.solve.termination == Termination::kNotRun);
    CHECK_FALSE(object.components[0].proxy.has_value());
  }
}

TEST_CASE("proxy_fit: given initial cuboids are reported as such") {
  const Camera camera = testing::ChairCamera();
  const CategorySpec spec = testing::ChairSpec();
  ImageObject object = testing::MakeObject(camera, testing::ChairParts());
  std::vector<Cuboid> initial;
  for (const auto& part : testing::ChairParts()) initial.push_back(part.box);
  ProxyFitOptions options;
  options.spec = &spec;
  options.initial = &initial;
  ProxyFitSummary summary;
  CHECK(FitProxies(options, camera, &object, &summary));
  REQUIRE(summary.init.size() == initial.size());
  CHECK(summary.init[0].init_method == InitMethod::kGiven);
  CHECK(summary.init[0].gauge == "given");
  initial.pop_back();
  CHECK_FALSE(FitProxies(options, camera, &object, &summary));
  CHECK(summary.message == "ProxyFitOptions: initial holds " + std::to_string(initial.size()) +
                               " cuboids for " + std::to_string(initial.size() + 1) +
                               " components");
}

TEST_CASE("proxy_fit: weights parse from the command-line form") {
  ProxyFitOptions options;
  std::string why;
  REQUIRE(ParseProxyWeights("fit=0.5,pair=7", &options, &why));
  CHECK(options.fit_weight == 0.5);
  CHECK(options.unary_weight == 10.0);
  CHECK(options.pair_weight == 7.0);
  CHECK_FALSE(ParseProxyWeights("fit=0.5,bogus=1", &options, &why));
  CHECK(why.find("bogus") != std::string::npos);
  CHECK_FALSE(ParseProxyWeights("unary=-2", &options, &why));
  CHECK(options.fit_weight == 0.5);
}

}  // namespace
}  // namespace viewaware
