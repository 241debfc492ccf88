// Ceres (through glog) defines CHECK: include it before doctest.
#include <ceres/ceres.h>

#include "calibration/calibration_costs.h"
#include "calibration/calibration_internal.h"
#include "core/hexagon.h"
#include "core/vanishing_points.h"
#include "viewaware/calibration.h"

#include <doctest/doctest.h>

#include "solver/calibration/stop_counter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "viewaware/errors.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kWidth = 1024;
constexpr int kHeight = 768;

// A camera looking at (0, 0, 0.5) from azimuth/elevation/distance, with a roll.
Camera OrbitCamera(double focal, double azimuth, double elevation, double distance,
                    double roll) {
  const Eigen::Vector3d target(0.0, 0.0, 0.5);
  const Eigen::Vector3d center_in_world =
      target + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                          std::cos(elevation) * std::sin(azimuth),
                                          std::sin(elevation));
  return viewaware::LookAtCamera(center_in_world, target, focal, kWidth, kHeight, roll);
}

Camera RandomCamera(std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double quadrant = std::floor(4.0 * unit(*rng)) * 90.0;
  return OrbitCamera(600.0 + 1200.0 * unit(*rng), (quadrant + 25.0 + 40.0 * unit(*rng)) * kDeg,
                      (10.0 + 30.0 * unit(*rng)) * kDeg, 3.0 + 3.0 * unit(*rng),
                      (-10.0 + 20.0 * unit(*rng)) * kDeg);
}

// The frame of a camera: origin, up, axis end points 0.5 along each axis; with_lines adds the
// projected edges of the unit box [-0.5, 0.5]^2 x [0, 1] as parallel lines for those axes.
CoordinateFrame RenderFrame(const Camera& camera, std::array<bool, 3> with_lines = {false, false,
                                                                                    false}) {
  CoordinateFrame frame;
  frame.origin = camera.Project(Eigen::Vector3d::Zero());
  frame.up = camera.Project(Eigen::Vector3d::UnitZ());
  for (int i = 0; i < 3; ++i) {
    frame.axes[i].from = frame.origin;
    frame.axes[i].to = camera.Project(0.5 * Eigen::Vector3d::Unit(i));
  }
  const Cuboid box{Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d::Ones()};
  for (const auto& edge : Cuboid::Edges()) {
    const Eigen::Vector3d a = box.Corner(edge[0]), b = box.Corner(edge[1]);
    int axis = 0;
    (b - a).cwiseAbs().maxCoeff(&axis);
    if (!with_lines[axis]) continue;
    frame.parallel[axis].push_back({camera.Project(a), camera.Project(b)});
  }
  return frame;
}

void AddNoise(double sigma, std::mt19937* rng, CoordinateFrame* frame) {
  std::normal_distribution<double> noise(0.0, sigma);
  auto jitter = [&](Eigen::Vector2d* p) { *p += Eigen::Vector2d(noise(*rng), noise(*rng)); };
  jitter(&frame->origin);
  jitter(&frame->up);
  for (int i = 0; i < 3; ++i) {
    // The axis segments start at the (noisy) origin, as an annotator draws them.
    frame->axes[i].from = frame->origin;
    jitter(&frame->axes[i].to);
    for (Segment2d& line : frame->parallel[i]) {
      jitter(&line.from);
      jitter(&line.to);
    }
  }
}

// Points on the images of two z circles of a cup (a rim of radius 0.35 at height 0.9 and a
// base of radius 0.3 at 0), `count` points each over the arc [q0, q1] (radians).
void AddCupCircles(const Camera& camera, CoordinateFrame* frame, int count = 16,
                   double q0 = 0.0, double q1 = 2.0 * M_PI) {
  for (const auto& [height, radius] : {std::pair{0.9, 0.35}, std::pair{0.0, 0.3}}) {
    std::vector<Eigen::Vector2d> arc;
    for (int k = 0; k < count; ++k) {
      const double q = q0 + (q1 - q0) * k / count;
      arc.push_back(camera.Project(Eigen::Vector3d(radius * std::cos(q), radius * std::sin(q),
                                                   height)));
    }
    frame->circles[2].push_back(arc);
  }
}

void AddCircleNoise(double sigma, std::mt19937* rng, CoordinateFrame* frame) {
  std::normal_distribution<double> noise(0.0, sigma);
  for (auto& arcs : frame->circles) {
    for (auto& arc : arcs) {
      for (Eigen::Vector2d& p : arc) p += Eigen::Vector2d(noise(*rng), noise(*rng));
    }
  }
}

double FocalError(const Camera& a, const Camera& b) { return std::abs(a.focal / b.focal - 1.0); }
double RotationError(const Camera& a, const Camera& b) {
  return RotationErrorDegrees(a.cam_from_world_rotation(), b.cam_from_world_rotation());
}

std::string CalibrationError(const CoordinateFrame& frame,
                             CalibrationOptions options = CalibrationOptions()) {
  options.source = "chair.json";
  CalibrationSummary summary;
  try {
    internal::CalibrateFrame(options, frame, kWidth, kHeight, &summary);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Autodiff Jacobians against central differences (step 1e-6 relative), |error| within
// 1e-5 of max(1, |J|). Reports the worst entry on failure.
template <typename Cost>
bool GradientsMatch(ceres::CostFunction* cost, std::vector<double*> blocks) {
  std::unique_ptr<ceres::CostFunction> owned(cost);
  const int m = owned->num_residuals();
  const std::vector<int32_t>& sizes = owned->parameter_block_sizes();
  std::vector<std::vector<double>> jacobians(blocks.size());
  std::vector<double*> jacobian_ptrs;
  for (size_t b = 0; b < blocks.size(); ++b) {
    jacobians[b].resize(m * sizes[b]);
    jacobian_ptrs.push_back(jacobians[b].data());
  }
  std::vector<double> residuals(m), plus(m), minus(m);
  if (!owned->Evaluate(blocks.data(), residuals.data(), jacobian_ptrs.data())) return false;
  double worst = 0.0;
  for (size_t b = 0; b < blocks.size(); ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      const double x = blocks[b][k];
      const double h = 1e-6 * std::max(1.0, std::abs(x));
      blocks[b][k] = x + h;
      owned->Evaluate(blocks.data(), plus.data(), nullptr);
      blocks[b][k] = x - h;
      owned->Evaluate(blocks.data(), minus.data(), nullptr);
      blocks[b][k] = x;
      for (int r = 0; r < m; ++r) {
        const double numeric = (plus[r] - minus[r]) / (2.0 * h);
        const double analytic = jacobians[b][r * sizes[b] + k];
        worst = std::max(worst, std::abs(numeric - analytic) / std::max(1.0, std::abs(analytic)));
      }
    }
  }
  if (worst > 1e-5) MESSAGE("worst relative Jacobian error " << worst);
  return worst <= 1e-5;
}

// ---- f's uncertainty and the lens's distortion (issue 12, part 4).

CalibrationInput InputOf(const CoordinateFrame& frame) {
  CalibrationInput input;
  input.frame = frame;
  input.width = kWidth;
  input.height = kHeight;
  return input;
}

TEST_CASE("f's 68 % interval against the true f at 1.5 px noise, frames with parallel lines") {
  // Random cameras, frames with the box's parallel lines, 1.5 px Gaussian noise on every
  // click (200 trials: a binomial standard error of 3 %). Measured: the truth inside the
  // 68 % interval in 132 / 200, inside 2 sigma in 185 / 200, the clicks' noise estimated
  // at 1.498 px (rms over the trials). The bounds: 55-80 % and >= 90 %.
  std::mt19937 rng(12);
  int inside_68 = 0, inside_2sigma = 0;
  double noise_variance = 0.0;  // the mean of the clicks' noise estimates, squared
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const Camera truth = RandomCamera(&rng);
    CoordinateFrame frame = RenderFrame(truth, {true, true, true});
    AddNoise(1.5, &rng, &frame);
    CalibrationSummary summary;
    REQUIRE(Calibrate(CalibrationOptions(), InputOf(frame), &summary));
    const double f = summary.camera.focal;
    REQUIRE(summary.focal_interval_68[0] < f);
    REQUIRE(summary.focal_interval_68[1] > f);
    // sigma_f is the interval's half-width in log f, times f.
    const double sigma_log = std::log(summary.focal_interval_68[1] / f);
    CHECK(summary.focal_sigma == doctest::Approx(f * sigma_log).epsilon(1e-9));
    CHECK(std::log(f / summary.focal_interval_68[0]) == doctest::Approx(sigma_log).epsilon(1e-9));
    inside_68 += truth.focal >= summary.focal_interval_68[0] &&
                 truth.focal <= summary.focal_interval_68[1];
    inside_2sigma += std::abs(std::log(truth.focal / f)) <= 2.0 * sigma_log;
    noise_variance += std::pow(summary.residuals.annotation_noise_px, 2) / trials;
  }
  MESSAGE("true f inside the 68 % interval: " << inside_68 << " / " << trials
                                               << ", inside 2 sigma: " << inside_2sigma
                                               << "; noise estimate (rms) "
                                               << std::sqrt(noise_variance) << " px of 1.5");
  // Each segment's two rows carry one degree of freedom of noise: counted as two, the
  // estimate came out too small and the interval held the truth in 99 and 153 / 200.
  CHECK(std::sqrt(noise_variance) == doctest::Approx(1.5).epsilon(0.1));
  CHECK(inside_68 >= 0.55 * trials);
  CHECK(inside_68 <= 0.80 * trials);
  CHECK(inside_2sigma >= 0.90 * trials);
}

TEST_CASE("f's interval: exact data narrow, held f exact, the prior alone as wide as the prior") {
  const Camera truth = OrbitCamera(900.0, 40.0 * kDeg, 25.0 * kDeg, 4.0, 5.0 * kDeg);
  CalibrationSummary exact;
  REQUIRE(Calibrate(CalibrationOptions(), InputOf(RenderFrame(truth, {true, true, true})), &exact));
  CHECK(exact.focal_sigma < 1e-3);
  CHECK(exact.focal_determined);
  CHECK(!exact.distortion_corrected);

  CalibrationOptions held;
  held.focal_prior = 1000.0;
  held.hold_focal = true;
  CalibrationSummary fixed;
  REQUIRE(Calibrate(held, InputOf(RenderFrame(truth)), &fixed));
  CHECK(fixed.focal_sigma == 0.0);
  CHECK(fixed.focal_interval_68[0] == 1000.0);
  CHECK(fixed.focal_interval_68[1] == 1000.0);

  CalibrationSummary prior;
  REQUIRE(Calibrate(CalibrationOptions(), InputOf(RenderFrame(truth)), &prior));
  REQUIRE(prior.focal_source == FocalSource::kPrior);
  CHECK(!prior.focal_determined);
  CHECK(prior.focal_interval_68[1] == doctest::Approx(prior.camera.focal * std::exp(0.3)));
  CHECK(prior.BriefReport().find("annotation noise only") != std::string::npos);
}

TEST_CASE("a wide interval makes f undetermined, with the bound named") {
  // One parallel line per axis at 3 px noise: vanishing points from two lines each, poorly
  // conditioned; with the bound at 1 %, f is not determined and the warning says why.
  std::mt19937 rng(5);
  const Camera truth = OrbitCamera(1200.0, 35.0 * kDeg, 20.0 * kDeg, 5.0, 0.0);
  CoordinateFrame frame = RenderFrame(truth, {true, true, true});
  AddNoise(3.0, &rng, &frame);
  CalibrationOptions options;
  options.max_focal_relative_sigma = 0.01;
  CalibrationSummary summary;
  REQUIRE(Calibrate(options, InputOf(frame), &summary));
  REQUIRE(summary.focal_sigma > 0.01 * summary.camera.focal);
  CHECK(!summary.focal_determined);
  bool named = false;
  for (const std::string& w : summary.warnings) {
    named |= w.find("max_focal_relative_sigma") != std::string::npos;
  }
  CHECK(named);
  options.max_focal_relative_sigma = 0.0;  // no bound
  REQUIRE(Calibrate(options, InputOf(frame), &summary));
  CHECK(summary.focal_determined);
}

TEST_CASE("a camera's distortion round trip: Undistort inverts Distort, Project distorts") {
  Camera camera = OrbitCamera(700.0, 30.0 * kDeg, 20.0 * kDeg, 4.0, 0.0);
  camera.distortion = {-0.092, 0.185, 0.001, -0.002, -0.14};
  REQUIRE(camera.HasDistortion());
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(10.0, 20.0), Eigen::Vector2d(1000.0, 700.0),
                                  Eigen::Vector2d(512.0, 384.0), Eigen::Vector2d(300.0, 650.0)}) {
    CHECK((camera.Distort(camera.Undistort(p)) - p).norm() < 1e-9);
    CHECK((camera.Undistort(camera.Distort(p)) - p).norm() < 1e-9);
  }
  // The principal point stays; a corner moves inwards (k1 < 0: barrel).
  CHECK((camera.Distort({512.0, 384.0}) - Eigen::Vector2d(512.0, 384.0)).norm() < 1e-12);
  const Eigen::Vector2d corner(1000.0, 700.0), c(512.0, 384.0);
  CHECK((camera.Distort(corner) - c).norm() < (corner - c).norm());
  Camera pinhole = camera;
  pinhole.distortion = {};
  const Eigen::Vector3d x(0.3, -0.2, 0.8);
  CHECK((camera.Project(x) - camera.Distort(pinhole.Project(x))).norm() < 1e-12);
  CHECK((camera.RayDirectionInWorld(camera.Project(x)) -
         (x - camera.camera_center_in_world()).normalized())
            .norm() < 1e-9);
}

TEST_CASE("calibrating a distorted annotation with its distortion recovers the pinhole result") {
  // The circle grid's coefficients (k1 = -0.092): every point of an exact annotation moved
  // through the lens. Raw, f comes out wrong; with options.distortion, the camera of the
  // undistorted annotation comes back, and the summary's camera projects through the lens.
  Camera truth = OrbitCamera(800.0, 35.0 * kDeg, 25.0 * kDeg, 3.5, 4.0 * kDeg);
  const CoordinateFrame pinhole_frame = RenderFrame(truth, {true, true, true});
  truth.distortion = {-0.092, 0.185, 0.0, 0.0, -0.14};
  const CoordinateFrame distorted = RenderFrame(truth, {true, true, true});
  CalibrationSummary raw, corrected, pinhole;
  REQUIRE(Calibrate(CalibrationOptions(), InputOf(pinhole_frame), &pinhole));
  REQUIRE(Calibrate(CalibrationOptions(), InputOf(distorted), &raw));
  CalibrationOptions options;
  options.distortion = truth.distortion;
  REQUIRE(Calibrate(options, InputOf(distorted), &corrected));
  MESSAGE("f: raw " << raw.camera.focal << ", corrected " << corrected.camera.focal
                    << ", pinhole " << pinhole.camera.focal << ", truth 800");
  CHECK(FocalError(raw.camera, truth) > 1e-3);  // 0.24 %: the object is near the centre
  CHECK(corrected.camera.focal == doctest::Approx(800.0).epsilon(1e-5));
  CHECK(RotationError(corrected.camera, truth) < 1e-3);
  CHECK(corrected.distortion_corrected);
  CHECK(corrected.camera.distortion == truth.distortion);
  CHECK(corrected.BriefReport().find("undistorted") != std::string::npos);
  // Overlays through the lens: the calibrated camera projects onto the distorted clicks.
  CHECK((corrected.camera.Project(0.5 * Eigen::Vector3d::UnitX()) - distorted.axes[0].to).norm() <
        1e-3);
}

TEST_CASE("bad distortion options are explained in the summary") {
  CalibrationOptions options;
  options.distortion = {0.0, NAN, 0.0, 0.0, 0.0};
  std::string why;
  CHECK(!options.IsValid(&why));
  const std::string rule = "distortion coefficients must be finite, |k1|, |k2|, |k3| <= 2 and |p1|, |p2| <= 0.2";
  CHECK(why == rule);
  options.distortion = {19.0, 0.0, 0.0, 0.0, 0.0};  // a slip, not a lens
  CHECK(!options.IsValid(&why));
  CHECK(why == rule);
  options.distortion = {-2.0, 2.0, 0.2, -0.2, 2.0};  // the bounds themselves are lenses
  CHECK(options.IsValid(&why));
  options.distortion = {};
  options.distortion_rounds = 0;
  CHECK(!options.IsValid(&why));
  CHECK(why == "distortion_rounds must be >= 1");
}

}  // namespace

TEST_CASE("the default calibration options are valid") {
  std::string why;
  CHECK(CalibrationOptions().IsValid(&why));
  CalibrationOptions options;
  options.hold_focal = true;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why.find("hold_focal needs focal_prior > 0") == 0);
  options = CalibrationOptions();
  options.focal_prior = std::nan("");
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why.find("focal_prior") == 0);
}

TEST_CASE("every invalid calibration option is explained in the summary, no throw") {
  const std::vector<std::pair<void (*)(CalibrationOptions*), std::string>> cases = {
      {[](CalibrationOptions* o) { o->focal_prior = -1.0; },
       "focal_prior must be >= 0 pixels (0: the default)"},
      {[](CalibrationOptions* o) { o->hold_focal = true; },
       "hold_focal needs focal_prior > 0 (the focal length to hold)"},
      {[](CalibrationOptions* o) { o->focal_prior_weight = 0.0; },
       "focal_prior_weight must be > 0"},
      {[](CalibrationOptions* o) { o->axis_weight = -1.0; }, "axis_weight must be > 0"},
      {[](CalibrationOptions* o) { o->line_weight = 0.0; }, "line_weight must be > 0"},
      {[](CalibrationOptions* o) { o->min_segment_length_px = -1.0; },
       "min_segment_length_px must be >= 0"},
      {[](CalibrationOptions* o) { o->min_axis_angle_deg = 45.0; },
       "min_axis_angle_deg must be in [0, 45) degrees"},
      {[](CalibrationOptions* o) { o->up_off_axis_warning = 0.0; },
       "up_off_axis_warning must be > 0"},
      {[](CalibrationOptions* o) { o->focal_prior_sigma = INFINITY; },
       "focal_prior_sigma must be finite"},
      {[](CalibrationOptions* o) { o->max_iterations = 0; }, "max_iterations must be >= 1"},
      {[](CalibrationOptions* o) { o->max_starts = 0; }, "max_starts must be >= 1"},
      {[](CalibrationOptions* o) { o->noise_rounds = 0; }, "noise_rounds must be >= 1"},
      {[](CalibrationOptions* o) { o->silhouette_min_coverage = 1.5; },
       "silhouette_* options: lengths >= 0, fit distance > 0, fractions in [0, 1], rounds >= 0"},
      {[](CalibrationOptions* o) { o->observers.push_back(nullptr); },
       "observers must not hold null pointers"},
  };
  const Camera truth = OrbitCamera(1200.0, 40 * kDeg, 20 * kDeg, 4.0, 0.0);
  const CalibrationInput input{RenderFrame(truth, {true, true, true}), {}, kWidth, kHeight};
  for (const auto& [spoil, message] : cases) {
    CalibrationOptions options;
    spoil(&options);
    std::string why;
    CHECK_FALSE(options.IsValid(&why));
    CHECK(why == message);
    CalibrationSummary summary;
    CHECK_FALSE(Calibrate(options, input, &summary));
    CHECK(summary.solve.termination == Termination::kFailure);
    CHECK(summary.solve.message == "CalibrationOptions: " + message);
    CHECK(summary.solve.iterations == 0);
  }
}

TEST_CASE("focal sources spell as in the JSON and parse back") {
  CHECK(ToString(FocalSource::kPrior) == "prior");
  CHECK(ToString(FocalSource::kFixed) == "fixed");
  const FocalSource all =
      FocalSource::kVanishingPoints | FocalSource::kCircles | FocalSource::kSilhouettes;
  CHECK(ToString(all) == "vanishing_points+circles+silhouettes");
  CHECK(HasCue(all, FocalSource::kCircles));
  CHECK_FALSE(HasCue(all, FocalSource::kPrior));
  CHECK_FALSE(HasCue(FocalSource::kCircles, FocalSource::kVanishingPoints));
  for (FocalSource source : {FocalSource::kPrior, FocalSource::kFixed, all,
                             FocalSource::kVanishingPoints | FocalSource::kSilhouettes}) {
    FocalSource parsed = FocalSource::kFixed;
    REQUIRE(FocalSourceFromString(ToString(source), &parsed));
    CHECK(parsed == source);
  }
  FocalSource parsed = FocalSource::kPrior;
  CHECK_FALSE(FocalSourceFromString("", &parsed));
  CHECK_FALSE(FocalSourceFromString("circles+moon", &parsed));
}

TEST_CASE("calibration cost functors agree with numeric differentiation") {
  std::mt19937 rng(3);
  const Camera camera = RandomCamera(&rng);
  double focal[1] = {camera.focal};
  double euler[3] = {camera.euler_zyx[0] + 0.01, camera.euler_zyx[1] - 0.02,
                     camera.euler_zyx[2] + 0.03};
  double translation[3] = {camera.translation[0] + 0.05, camera.translation[1],
                           camera.translation[2] * 1.1};
  const Eigen::Vector2d c = camera.principal_point();
  const CoordinateFrame frame = RenderFrame(camera, {true, true, true});
  CHECK(GradientsMatch<internal::PointReprojectionCost>(
      internal::PointReprojectionCost::Create(Eigen::Vector3d::UnitZ(), frame.up, c),
      {focal, euler, translation}));
  for (int i = 0; i < 3; ++i) {
    CHECK(GradientsMatch<internal::SignedAxisCost>(
        internal::SignedAxisCost::Create(i, frame.axes[i].from, frame.axes[i].to, c, 1.0),
        {focal, euler}));
    CHECK(GradientsMatch<internal::ParallelLineCost>(
        internal::ParallelLineCost::Create(i, frame.parallel[i][1].from, frame.parallel[i][1].to,
                                           c, 1.0),
        {focal, euler}));
  }
  CHECK(GradientsMatch<internal::FocalPriorCost>(internal::FocalPriorCost::Create(900.0, 0.1),
                                                 {focal}));
  CoordinateFrame with_circles = frame;
  AddCupCircles(camera, &with_circles, 8);
  for (int axis = 0; axis < 3; ++axis) {
    // Any axis: the functor's plane is w = 1 along it (a circle off the data is fine here).
    double circle[3] = {0.1, -0.2, 0.4};
    for (const Eigen::Vector2d& point : with_circles.circles[2][0]) {
      CAPTURE(axis);
      CHECK(GradientsMatch<internal::CirclePointCost>(
          internal::CirclePointCost::Create(axis, point, c, 1.0), {focal, euler, circle}));
    }
  }
}

TEST_CASE("the circle residual is the point's distance from the imaged circle, in pixels") {
  const Camera camera = OrbitCamera(900.0, 35 * kDeg, 25 * kDeg, 4.0, 2 * kDeg);
  const Eigen::Vector2d c = camera.principal_point();
  // The rim (radius 0.35 at z = 0.9) on the plane w = 1 of the camera-centred frame: the
  // camera is above it, so the plane z = C_z - 1 scaled by 1 / (C_z - 0.9), then reflected
  // through the camera centre (d / d_w with d_w < 0).
  const Eigen::Vector3d centre = camera.camera_center_in_world();
  const double scale = 1.0 / (centre.z() - 0.9);
  double circle[3] = {(0.0 - centre.x()) * scale * -1.0, (0.0 - centre.y()) * scale * -1.0,
                      0.35 * scale};
  double focal[1] = {camera.focal};
  double euler[3] = {camera.euler_zyx[0], camera.euler_zyx[1], camera.euler_zyx[2]};
  std::vector<double> on, off;
  for (int k = 0; k < 12; ++k) {
    const double q = 2.0 * M_PI * k / 12;
    const Eigen::Vector3d point(0.35 * std::cos(q), 0.35 * std::sin(q), 0.9);
    const Eigen::Vector2d pixel = camera.Project(point);
    // 1 px off along the ellipse's normal (from the projected tangent; the image of the
    // radial direction is not the normal in general).
    const Eigen::Vector2d tangent =
        camera.Project(point + 1e-4 * Eigen::Vector3d(-std::sin(q), std::cos(q), 0.0)) - pixel;
    Eigen::Vector2d normal(-tangent.y(), tangent.x());
    normal.normalize();
    double r_on = 0.0, r_off = 0.0;
    REQUIRE(internal::CirclePointCost(2, pixel, c, 1.0)(focal, euler, circle, &r_on));
    REQUIRE(internal::CirclePointCost(2, pixel + normal, c, 1.0)(focal, euler, circle, &r_off));
    on.push_back(r_on);
    off.push_back(r_off);
  }
  for (size_t k = 0; k < on.size(); ++k) {
    CAPTURE(k);
    CHECK(std::abs(on[k]) < 1e-9);
    // First order: the error grows with the offset squared over the ellipse's curvature
    // radius (0.067 px at 2 px on this rim's flattest view, 0.02 at 1 px).
    CHECK(std::abs(std::abs(off[k]) - 1.0) < 0.03);
  }
}

TEST_CASE("the axis residual is sign-aware: a projected axis pointing away is not a fit") {
  const Camera camera = OrbitCamera(1000.0, 40 * kDeg, 20 * kDeg, 4.0, 0.0);
  const CoordinateFrame frame = RenderFrame(camera);
  double focal[1] = {camera.focal};
  double euler[3] = {camera.euler_zyx[0], camera.euler_zyx[1], camera.euler_zyx[2]};
  const Eigen::Vector2d c = camera.principal_point();
  const Segment2d& axis = frame.axes[0];
  const Segment2d reversed{axis.from, axis.from - axis.direction()};
  std::unique_ptr<ceres::CostFunction> good(
      internal::SignedAxisCost::Create(0, axis.from, axis.to, c, 1.0));
  std::unique_ptr<ceres::CostFunction> bad(
      internal::SignedAxisCost::Create(0, reversed.from, reversed.to, c, 1.0));
  double r_good[2], r_bad[2];
  const double* blocks[2] = {focal, euler};
  good->Evaluate(blocks, r_good, nullptr);
  bad->Evaluate(blocks, r_bad, nullptr);
  CHECK(std::hypot(r_good[0], r_good[1]) < 1e-9);
  // Opposite direction: |u - w| = 2, times L / sqrt(2).
  CHECK(std::hypot(r_bad[0], r_bad[1]) ==
        doctest::Approx(std::sqrt(2.0) * axis.direction().norm()));
}

TEST_CASE("the line residual is both end points' distance from the line through the midpoint") {
  // R = I, f = 1000: world x has its vanishing point at infinity along image +x, world z at
  // the principal point.
  double focal[1] = {1000.0};
  double euler[3] = {0.0, 0.0, 0.0};
  const double* blocks[2] = {focal, euler};
  const Eigen::Vector2d c(512.0, 384.0);
  double r[2];
  // x: a = (100, 200), b = (300, 210), m = (200, 205); the line through m along +x leaves a
  // 5 px below and b 5 px above it. (The old residual, b's distance from the line through a,
  // was 10 px, and a's noise did not count.)
  std::unique_ptr<ceres::CostFunction> x_line(internal::ParallelLineCost::Create(
      0, Eigen::Vector2d(100, 200), Eigen::Vector2d(300, 210), c, 1.0));
  REQUIRE(x_line->num_residuals() == 2);
  x_line->Evaluate(blocks, r, nullptr);
  CHECK(r[0] == doctest::Approx(-5.0));
  CHECK(r[1] == doctest::Approx(5.0));
  std::unique_ptr<ceres::CostFunction> weighted(internal::ParallelLineCost::Create(
      0, Eigen::Vector2d(100, 200), Eigen::Vector2d(300, 210), c, 2.0));
  weighted->Evaluate(blocks, r, nullptr);
  CHECK(r[1] == doctest::Approx(10.0));
  // z, a finite vanishing point at c: a = c + (100, 0), b = c + (300, 20), m = c + (200, 10);
  // u = (-200, -10) / |.|, b - m = (100, 10): u x (b - m) = (-2000 + 1000) / sqrt(40100).
  std::unique_ptr<ceres::CostFunction> z_line(internal::ParallelLineCost::Create(
      2, c + Eigen::Vector2d(100, 0), c + Eigen::Vector2d(300, 20), c, 1.0));
  z_line->Evaluate(blocks, r, nullptr);
  const double expected = -1000.0 / std::sqrt(40100.0);
  CHECK(r[1] == doctest::Approx(expected));
  CHECK(r[0] == doctest::Approx(-expected));
  // A segment on a line through the vanishing point: zero, whichever way it is drawn.
  std::unique_ptr<ceres::CostFunction> through(internal::ParallelLineCost::Create(
      2, c + Eigen::Vector2d(300, 30), c + Eigen::Vector2d(100, 10), c, 1.0));
  through->Evaluate(blocks, r, nullptr);
  CHECK(std::abs(r[0]) < 1e-9);
  CHECK(std::abs(r[1]) < 1e-9);
}

TEST_CASE("a badly conditioned vanishing point pair is rejected for the focal start") {
  const Eigen::Vector2d c(0.0, 0.0);
  double focal = 0.0;
  // Well conditioned: both VPs at f from the centre, f^2 = 1000 * 1000.
  REQUIRE(internal::FocalFromOrthogonalPair({1000.0, 0.0}, {-1000.0, 0.0}, c, &focal));
  CHECK(focal == doctest::Approx(1000.0));
  // The same f, but one VP 10 f out (its direction 5.7 degrees from the image plane): a 1 %
  // error of that VP's position is a 1 % error of f^2 and it moves by 100 px per pixel of line
  // error: rejected by default, accepted when the check is disabled.
  focal = -1.0;
  CHECK_FALSE(internal::FocalFromOrthogonalPair({10000.0, 0.0}, {-100.0, 0.0}, c, &focal));
  CHECK(focal == -1.0);
  REQUIRE(internal::FocalFromOrthogonalPair({10000.0, 0.0}, {-100.0, 0.0}, c, &focal, 0.0));
  CHECK(focal == doctest::Approx(1000.0));
  // Same side of the centre: no real f.
  CHECK_FALSE(internal::FocalFromOrthogonalPair({1000.0, 0.0}, {500.0, 0.0}, c, &focal));
}

TEST_CASE("the closed-form rotation for the true f reproduces the camera") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const Camera truth = RandomCamera(&rng);
    const std::vector<Camera> cameras =
        internal::ClosedFormCameras(RenderFrame(truth), truth.focal, kWidth, kHeight);
    REQUIRE_FALSE(cameras.empty());
    double best = 1e9;
    for (const Camera& camera : cameras) best = std::min(best, RotationError(camera, truth));
    CHECK(best < 1e-6);
  }
}

TEST_CASE("two orthogonal vanishing points give the focal length") {
  const Camera truth = OrbitCamera(1234.0, 35 * kDeg, 25 * kDeg, 4.0, 5 * kDeg);
  const CoordinateFrame frame = RenderFrame(truth, {true, true, false});
  double focal = 0.0;
  std::vector<std::string> notes;
  REQUIRE(internal::FocalFromVanishingPoints(frame.parallel, frame, kWidth, kHeight, &focal,
                                             &notes));
  CHECK(focal == doctest::Approx(1234.0).epsilon(1e-9));
}

TEST_CASE("recovers random cameras from exact frames with parallel lines") {
  std::mt19937 rng(7);
  double worst_focal = 0.0, worst_rotation = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Camera truth = RandomCamera(&rng);
    // Alternate: all three axes, two axes, and a single axis with parallel lines.
    const std::array<std::array<bool, 3>, 3> patterns = {
        {{true, true, true}, {true, true, false}, {false, true, false}}};
    CalibrationSummary summary;
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), RenderFrame(truth, patterns[trial % 3]),
                                     kWidth, kHeight, &summary));
    CHECK(summary.focal_source == FocalSource::kVanishingPoints);
    CHECK(summary.focal_determined);
    worst_focal = std::max(worst_focal, FocalError(summary.camera, truth));
    worst_rotation = std::max(worst_rotation, RotationError(summary.camera, truth));
    CHECK((summary.camera.translation - truth.translation).norm() <
          1e-3 * truth.translation.norm());
  }
  MESSAGE("exact frames: worst focal error " << worst_focal * 100 << " %, worst rotation error "
                                             << worst_rotation << " deg");
  CHECK(worst_focal < 1e-3);
  CHECK(worst_rotation < 0.01);
}

TEST_CASE("the seven equations of A.1 hold at a recovered exact solution") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    const Camera truth = RandomCamera(&rng);
    const CoordinateFrame frame = RenderFrame(truth, {true, true, true});
    CalibrationSummary summary;
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
    for (int k = 0; k < 7; ++k) {
      CAPTURE(k);
      CHECK(std::abs(summary.residuals.a1_relative[k]) < 1e-6);
    }
    // And they do not hold for a wrong camera (the check can fail).
    Camera wrong = summary.camera;
    wrong.euler_zyx[0] += 0.05;
    std::array<double, 7> equations, relative;
    EvaluateA1Equations(wrong, frame, &equations, &relative);
    CHECK(std::abs(relative[0]) > 1e-4);
    CHECK(summary.residuals.rms_px < 1e-4);  // the weak prior's pull: ~1e-5 px
  }
}

TEST_CASE("recovers cameras from frames with 1.5 px noise within loose bounds") {
  std::mt19937 rng(21);
  std::vector<double> focal_errors, rotation_errors;
  for (int trial = 0; trial < 30; ++trial) {
    const Camera truth = RandomCamera(&rng);
    CoordinateFrame frame = RenderFrame(truth, {true, true, true});
    AddNoise(1.5, &rng, &frame);
    CalibrationSummary summary;
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
    focal_errors.push_back(FocalError(summary.camera, truth));
    rotation_errors.push_back(RotationError(summary.camera, truth));
  }
  std::sort(focal_errors.begin(), focal_errors.end());
  std::sort(rotation_errors.begin(), rotation_errors.end());
  MESSAGE("1.5 px noise: focal error median " << focal_errors[15] * 100 << " %, worst "
                                              << focal_errors.back() * 100
                                              << " %; rotation median " << rotation_errors[15]
                                              << " deg, worst " << rotation_errors.back());
  CHECK(focal_errors[15] < 0.06);
  CHECK(focal_errors.back() < 0.4);
  CHECK(rotation_errors[15] < 1.0);
  CHECK(rotation_errors.back() < 5.0);
}

TEST_CASE("without parallel lines or prior, f is reported undetermined and the valley is flat") {
  const Camera truth = OrbitCamera(800.0, 40 * kDeg, 20 * kDeg, 4.0, 3 * kDeg);
  const CoordinateFrame frame = RenderFrame(truth);
  CalibrationSummary summary;
  REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
  CHECK(summary.focal_source == FocalSource::kPrior);
  CHECK_FALSE(summary.focal_determined);
  CHECK(summary.camera.focal == doctest::Approx(1.2 * kWidth).epsilon(1e-6));
  REQUIRE_FALSE(summary.warnings.empty());
  CHECK(summary.warnings.back().find("f is not determined") == 0);
  CHECK(summary.BriefReport().find("UNDETERMINED") != std::string::npos);
  // The frame is still fitted exactly, and the Jacobian without the prior is rank deficient.
  CHECK(summary.residuals.rms_px < 1e-6);
  CHECK(summary.min_singular_value_no_prior < 1e-6 * summary.min_singular_value + 1e-9);
  CHECK(summary.min_singular_value > 1e-3);

  const std::vector<FocalValleyPoint> valley =
      FocalValley(CalibrationOptions(), frame, kWidth, kHeight, {500, 800, 1200, 2000});
  REQUIRE(valley.size() == 4);
  for (const FocalValleyPoint& point : valley) {
    CAPTURE(point.focal);
    CHECK(point.valid);
    CHECK(point.frame_cost < 1e-12);
  }
}

TEST_CASE("the focal valley has its minimum at the true f when parallel lines exist") {
  const Camera truth = OrbitCamera(1100.0, 50 * kDeg, 25 * kDeg, 4.0, 0.0);
  const std::vector<FocalValleyPoint> valley = FocalValley(
      CalibrationOptions(), RenderFrame(truth, {true, true, true}), kWidth, kHeight,
      {600, 900, 1100, 1400, 2000});
  REQUIRE(valley.size() == 5);
  CHECK(valley[2].line_cost < 1e-12);
  CHECK(valley[0].line_cost > 1.0);
  CHECK(valley[4].line_cost > 1.0);
}

TEST_CASE("a given focal prior resolves the gauge, hold_focal keeps f fixed") {
  const Camera truth = OrbitCamera(900.0, 30 * kDeg, 30 * kDeg, 5.0, 0.0);
  CalibrationOptions options;
  options.focal_prior = 900.0;
  CalibrationSummary summary;
  REQUIRE(internal::CalibrateFrame(options, RenderFrame(truth), kWidth, kHeight, &summary));
  CHECK(summary.focal_source == FocalSource::kPrior);
  CHECK(FocalError(summary.camera, truth) < 1e-6);
  CHECK(RotationError(summary.camera, truth) < 1e-4);
  // The prior resolves the gauge but the frame says nothing about f: its 68 % interval is
  // the prior's own width, exp(-+0.3), wider than max_focal_relative_sigma (0.2) allows.
  CHECK_FALSE(summary.focal_determined);
  CHECK(summary.focal_interval_68[0] == doctest::Approx(900.0 * std::exp(-0.3)));
  CHECK(summary.focal_interval_68[1] == doctest::Approx(900.0 * std::exp(0.3)));
  // A prior the user is sure of (10 %) is inside the bound: f is determined, by the user.
  options.focal_prior_sigma = 0.1;
  REQUIRE(internal::CalibrateFrame(options, RenderFrame(truth), kWidth, kHeight, &summary));
  CHECK(summary.focal_determined);
  CHECK(summary.focal_sigma == doctest::Approx(90.0));
  options.focal_prior_sigma = 0.3;

  options.focal_prior = 1500.0;
  options.hold_focal = true;
  REQUIRE(internal::CalibrateFrame(options, RenderFrame(truth, {true, true, true}), kWidth, kHeight,
                                   &summary));
  CHECK(summary.focal_source == FocalSource::kFixed);
  CHECK(summary.camera.focal == 1500.0);
}

TEST_CASE("extra lines from silhouettes resolve f when no parallel lines are annotated") {
  const Camera truth = OrbitCamera(1300.0, 120 * kDeg, 15 * kDeg, 4.0, 2 * kDeg);
  const CoordinateFrame with_lines = RenderFrame(truth, {true, true, false});
  CalibrationOptions options;
  options.extra_lines = with_lines.parallel;
  CalibrationSummary summary;
  REQUIRE(internal::CalibrateFrame(options, RenderFrame(truth), kWidth, kHeight, &summary));
  CHECK(summary.focal_source == FocalSource::kSilhouettes);
  CHECK(summary.focal_determined);
  CHECK(FocalError(summary.camera, truth) < 1e-3);
}

// The outlines of two box-like components under `camera`.
std::vector<Polygon2d> BoxSilhouettes(const Camera& camera) {
  std::vector<Polygon2d> silhouettes;
  for (const Cuboid& box : {Cuboid{Eigen::Vector3d(0.0, 0.0, 0.5), Eigen::Vector3d(1, 1, 1)},
                            Cuboid{Eigen::Vector3d(0.3, -0.2, 1.2), Eigen::Vector3d(0.6, 0.4, 0.4)}}) {
    Polygon2d corners;
    for (const Eigen::Vector3d& corner : box.Corners()) corners.push_back(camera.Project(corner));
    silhouettes.push_back(internal::ConvexHull(corners));
  }
  return silhouettes;
}

TEST_CASE("silhouettes of boxes resolve f when no parallel lines are annotated") {
  const Camera truth = OrbitCamera(1300.0, 120 * kDeg, 15 * kDeg, 4.0, 2 * kDeg);
  // Two box-like components (their projected outlines) and, below, a cylinder-like one (two
  // straight sides only: not box-like, must not count).
  const std::vector<Polygon2d> silhouettes = BoxSilhouettes(truth);
  CalibrationOptions options;
  CalibrationSummary plain;
  REQUIRE(internal::CalibrateFrame(options, RenderFrame(truth), kWidth, kHeight, &plain));
  REQUIRE(plain.focal_source == FocalSource::kPrior);
  REQUIRE(FocalError(plain.camera, truth) > 0.02);  // the prior alone is off
  CalibrationSummary summary;
  REQUIRE(Calibrate(options, {RenderFrame(truth), silhouettes, kWidth, kHeight}, &summary));
  CHECK(summary.focal_source == FocalSource::kSilhouettes);
  CHECK(summary.focal_determined);
  CHECK(FocalError(summary.camera, truth) < 0.02);
  CHECK(RotationError(summary.camera, truth) < 0.5);
  // The lines it used: box edges, each through its axis' true vanishing point.
  const auto lines = internal::SilhouetteLines(options, silhouettes, truth, 2.0 * kDeg);
  for (int i = 0; i < 3; ++i) {
    CHECK(lines[i].size() >= 2);
    for (const Segment2d& line : lines[i]) {
      const Eigen::Vector3d l = internal::LineThrough(line);
      const Eigen::Vector3d v = truth.K() * truth.cam_from_world_rotation().col(i);
      CHECK(std::abs(l.dot(v)) < 1e-6 * v.norm() * std::max(kWidth, kHeight));
    }
  }
  // With silhouettes off, or only a tall thin strip (two straight sides), it is the prior.
  options.use_silhouettes = false;
  CHECK(Calibrate(options, {RenderFrame(truth), silhouettes, kWidth, kHeight}, &summary));
  CHECK(summary.focal_source == FocalSource::kPrior);
  options.use_silhouettes = true;
  const Eigen::Vector2d o = truth.Project(Eigen::Vector3d::Zero());
  const Polygon2d strip = {o + Eigen::Vector2d(-20, -300), o + Eigen::Vector2d(20, -300),
                           o + Eigen::Vector2d(25, 0), o + Eigen::Vector2d(-25, 0)};
  CHECK(Calibrate(options, {RenderFrame(truth), {strip}, kWidth, kHeight}, &summary));
  CHECK(summary.focal_source == FocalSource::kPrior);
}

TEST_CASE("circle arcs resolve f without parallel lines: exact, and 1.5 px noise") {
  std::mt19937 rng(11);
  std::vector<double> exact_errors, noisy_errors;
  for (int trial = 0; trial < 12; ++trial) {
    const Camera truth = RandomCamera(&rng);
    CoordinateFrame frame = RenderFrame(truth);  // no parallel lines
    AddCupCircles(truth, &frame, 24);
    CalibrationSummary summary;
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
    CHECK(summary.focal_source == FocalSource::kCircles);
    CHECK(summary.focal_determined);
    CHECK(summary.residuals.circle_rms_px[2] < 1e-3);
    // The fitted circles image onto the true rims (dense samples of the truth, 0.05 px).
    REQUIRE(summary.circles.size() == 2);
    for (size_t c = 0; c < 2; ++c) {
      CHECK(summary.circles[c].rms_px < 1e-3);
      const double height = c == 0 ? 0.9 : 0.0, radius = c == 0 ? 0.35 : 0.3;
      for (const Eigen::Vector2d& pixel : ImagedCircle(summary.camera, summary.circles[c], 16)) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 4000; ++k) {
          const double q = 2.0 * M_PI * k / 4000;
          nearest = std::min(nearest, (truth.Project(Eigen::Vector3d(radius * std::cos(q),
                                                                     radius * std::sin(q),
                                                                     height)) -
                                       pixel).norm());
        }
        CHECK(nearest < 0.05);
      }
    }
    exact_errors.push_back(FocalError(summary.camera, truth));
    AddNoise(1.5, &rng, &frame);
    AddCircleNoise(1.5, &rng, &frame);
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
    noisy_errors.push_back(FocalError(summary.camera, truth));
    // The noise estimate sees the 1.5 px it was given (variance components, dof counted).
    CHECK(summary.residuals.annotation_noise_px > 0.9);
    CHECK(summary.residuals.annotation_noise_px < 2.1);
  }
  std::sort(exact_errors.begin(), exact_errors.end());
  std::sort(noisy_errors.begin(), noisy_errors.end());
  MESSAGE("circles: exact worst " << exact_errors.back() * 100 << " %; 1.5 px median "
                                  << noisy_errors[6] * 100 << " %, worst "
                                  << noisy_errors.back() * 100 << " %");
  CHECK(exact_errors.back() < 1e-4);
  CHECK(noisy_errors[6] < 0.1);
}

TEST_CASE("circles that break the two-fold focal ambiguity of a single vanishing point") {
  // One vanishing point (z lines only) and the frame admit two (f, R) solutions for some
  // views; the rim picks the true one. Found on the demo's cup_22 (true f 1046, the z lines
  // alone gave 647).
  std::mt19937 rng(4);
  int with_lines_wrong = 0, with_circles_wrong = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const Camera truth = RandomCamera(&rng);
    CoordinateFrame frame = RenderFrame(truth, {false, false, true});
    CalibrationSummary summary;
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
    with_lines_wrong += FocalError(summary.camera, truth) > 0.01;
    AddCupCircles(truth, &frame, 16);
    REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
    CHECK(summary.focal_source == (FocalSource::kVanishingPoints | FocalSource::kCircles));
    with_circles_wrong += FocalError(summary.camera, truth) > 0.01;
  }
  MESSAGE("single vanishing point: " << with_lines_wrong << " of 20 off by > 1 %; with circles "
                                     << with_circles_wrong);
  CHECK(with_circles_wrong == 0);
}

TEST_CASE("bad circle arcs: too few points, non-finite, edge-on") {
  const Camera truth = OrbitCamera(900.0, 35 * kDeg, 25 * kDeg, 4.0, 0.0);
  CoordinateFrame frame = RenderFrame(truth);
  AddCupCircles(truth, &frame, 16);
  frame.circles[2][0].resize(4);
  CHECK(CalibrationError(frame) ==
        "chair.json: circle_z[0]: needs at least 5 points on the circle, got 4");
  frame = RenderFrame(truth);
  AddCupCircles(truth, &frame, 16);
  frame.circles[2][1][3].x() = std::nan("");
  CHECK(CalibrationError(frame) == "chair.json: circle_z[1]: coordinates are not finite");
  // Points on a line: a circle seen edge-on is ignored with a warning, f falls to the prior.
  frame = RenderFrame(truth);
  std::vector<Eigen::Vector2d> line;
  for (int k = 0; k < 8; ++k) line.emplace_back(300.0 + 10.0 * k, 400.0 + 0.01 * k);
  frame.circles[2].push_back(line);
  CalibrationSummary summary;
  REQUIRE(internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary));
  CHECK(summary.focal_source == FocalSource::kPrior);
  const bool warned = std::any_of(summary.warnings.begin(), summary.warnings.end(),
                                  [](const std::string& w) {
                                    return w.find("circle_z[0]: ignored, its points lie on a "
                                                  "line") == 0;
                                  });
  CHECK(warned);
}

TEST_CASE("calibration reports every iteration to observers with named terms and blocks") {
  const Camera truth = OrbitCamera(1000.0, 60 * kDeg, 20 * kDeg, 4.0, 0.0);
  CoordinateFrame frame = RenderFrame(truth, {true, false, true});
  std::mt19937 rng(1);
  AddNoise(1.0, &rng, &frame);
  TraceRecorder recorder;
  CalibrationOptions options;
  options.source = "chair.json";
  options.observers = {&recorder};
  CalibrationSummary summary;
  REQUIRE(internal::CalibrateFrame(options, frame, kWidth, kHeight, &summary));
  const Trace& trace = recorder.trace();
  CHECK(trace.header.stage == "calibration");
  CHECK(trace.header.source == "chair.json");
  CHECK(trace.TermIndex("frame") == 0);
  CHECK(trace.TermIndex("focal_prior") >= 0);
  std::vector<std::string> constraints;
  for (const ResidualBlockInfo& block : trace.header.residual_blocks) {
    constraints.push_back(block.constraint);
  }
  for (const char* name : {"origin", "up", "axis_x", "axis_y", "axis_z", "vp_x", "vp_z"}) {
    CHECK(std::count(constraints.begin(), constraints.end(), name) >= 1);
  }
  CHECK(std::count(constraints.begin(), constraints.end(), "vp_y") == 0);
  REQUIRE(trace.iterations.size() >= 2);
  CHECK(trace.iterations.back().parameters[0] == doctest::Approx(summary.camera.focal));
  CHECK(trace.summary.termination == summary.solve.termination);
}

// The silhouette calibration (quiet plain solve, edge rounds, noise rounds, the observed final
// solve, and a fallback without the edges when that one fails) on two boxes, 1 px noise.
CalibrationInput NoisyBoxes(unsigned seed) {
  const Camera truth = OrbitCamera(1300.0, 120 * kDeg, 15 * kDeg, 4.0, 2 * kDeg);
  CoordinateFrame frame = RenderFrame(truth);
  std::mt19937 rng(seed);
  AddNoise(1.0, &rng, &frame);
  return {frame, BoxSilhouettes(truth), kWidth, kHeight};
}

constexpr char kStoppedMessage[] =
    "stopped on request (Cancel, Ctrl-C or an observer's stop): no camera was calibrated";

TEST_CASE("an observer's stop ends the whole calibration: no fallback solve runs after it") {
  const CalibrationInput input = NoisyBoxes(3);
  CalibrationOptions options;
  CalibrationSummary full;
  REQUIRE(Calibrate(options, input, &full));
  REQUIRE(full.focal_source == FocalSource::kSilhouettes);  // the path with the most solves
  for (bool distorted : {false, true}) {
    INFO("distorted: ", distorted);
    testing::StopAtFirstIteration stopper;
    options.observers = {&stopper};
    if (distorted) options.distortion = {0.01, 0.0, 0.0, 0.0, 0.0};
    CalibrationSummary summary;
    CHECK_FALSE(Calibrate(options, input, &summary));
    CHECK(summary.solve.termination == Termination::kUserStop);
    CHECK(summary.solve.message == kStoppedMessage);
    CHECK(summary.camera.IsFinite());
    // One observed solve, stopped at its first iteration (and its final record); before the
    // fix the failed final solve was retried without the edges: a second start.
    CHECK(stopper.starts == 1);
    CHECK(stopper.iterations == 2);
    CHECK(stopper.finishes == 1);
  }
}

TEST_CASE("stop_requested ends the quiet starts and rounds at once: it is not polled again") {
  const CalibrationInput input = NoisyBoxes(4);
  // Stops at the n-th poll: 1 before the first solve, later ones inside the quiet solves
  // (every iteration of every start polls) or in the observed final one.
  for (int stop_at : {1, 2, 5, 12, 40}) {
    INFO("stop at poll ", stop_at);
    int polls = 0;
    CalibrationOptions options;
    TraceRecorder recorder;
    options.observers = {&recorder};
    options.stop_requested = [&polls, stop_at] { return ++polls >= stop_at; };
    CalibrationSummary summary;
    CHECK_FALSE(Calibrate(options, input, &summary));
    CHECK(summary.solve.termination == Termination::kUserStop);
    CHECK(summary.solve.message == kStoppedMessage);
    CHECK(summary.warnings.empty());
    CHECK(summary.camera.IsFinite());
    CHECK(polls == stop_at);  // nothing ran after the stop to poll again
  }
  // Never true: the same calibration as without it, polled at every iteration.
  int polls = 0;
  CalibrationOptions options;
  options.stop_requested = [&polls] { return ++polls < 0; };
  CalibrationSummary polled, plain;
  REQUIRE(Calibrate(options, input, &polled));
  options.stop_requested = nullptr;
  REQUIRE(Calibrate(options, input, &plain));
  CHECK(polled.camera.focal == plain.camera.focal);
  CHECK(polls > 40);  // the quiet work polled too: every stop_at above was reachable
}

TEST_CASE("bad coordinate frames are rejected with a message naming the shape") {
  const Camera truth = OrbitCamera(1000.0, 40 * kDeg, 20 * kDeg, 4.0, 0.0);
  const CoordinateFrame good = RenderFrame(truth, {true, false, false});
  CHECK(CalibrationError(good).empty());

  CoordinateFrame frame = good;
  frame.origin.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(CalibrationError(frame) == "chair.json: origin: coordinates are not finite");

  frame = good;
  frame.axes[2].to.y() = std::numeric_limits<double>::infinity();
  CHECK(CalibrationError(frame) == "chair.json: axis_z: coordinates are not finite");

  frame = good;
  frame.parallel[0][1].from.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(CalibrationError(frame) == "chair.json: parallel_x[1]: coordinates are not finite");

  frame = good;
  frame.axes[0].to = frame.axes[0].from;
  CHECK(CalibrationError(frame) ==
        "chair.json: axis_x: zero-length segment: at least 2 px needed");

  frame = good;  // axis_y drawn 1 degree off axis_x
  frame.axes[1].to = frame.axes[1].from + Eigen::Rotation2Dd(1.0 * kDeg) * frame.axes[0].direction();
  CHECK(CalibrationError(frame).find("chair.json: axis_y: nearly parallel to axis_x in the image "
                                     "(1.00 degrees") == 0);

  frame = good;
  frame.up = frame.origin;
  CHECK(CalibrationError(frame).find("chair.json: up: coincides with the origin") == 0);

  const std::string left_handed =
      "chair.json: axis_x: the coordinate frame is left-handed (seen from above, +y must be "
      "counter-clockwise from +x, z up): flip axis_x (swap its two points; or flip axis_y if it "
      "is +y that points the wrong way)";
  for (int axis : {0, 1}) {  // either ground axis mirrored
    frame = good;
    frame.axes[axis].to = 2.0 * frame.axes[axis].from - frame.axes[axis].to;
    CHECK(CalibrationError(frame) == left_handed);
    CalibrationOptions options;  // the same check alone, as the workbench's annotate stage runs it
    options.source = "chair.json";
    CHECK_THROWS_WITH_AS(CheckCoordinateFrame(options, frame, kWidth, kHeight, nullptr),
                         left_handed.c_str(), InputError);
  }
  CHECK_NOTHROW(CheckCoordinateFrame(CalibrationOptions(), good, kWidth, kHeight, nullptr));
  frame = good;  // x and y swapped: a mirror too
  std::swap(frame.axes[0], frame.axes[1]);
  CHECK(CalibrationError(frame) == left_handed);
  frame = good;  // both flipped: a half turn about z, right-handed again
  for (int axis : {0, 1}) frame.axes[axis].to = 2.0 * frame.axes[axis].from - frame.axes[axis].to;
  CHECK(CalibrationError(frame).find("left-handed") == std::string::npos);

  frame = good;
  frame.up = frame.origin - (good.up - good.origin);
  CHECK(CalibrationError(frame).find("chair.json: up: lies on the negative side of axis_z") == 0);

  frame = good;  // 60 degrees off the z line
  frame.up = frame.origin + Eigen::Rotation2Dd(60 * kDeg) * (good.up - good.origin);
  CHECK(CalibrationError(frame).find("chair.json: up: far off the z axis line") == 0);

  CHECK_THROWS_WITH_AS(
      [&] {
        CalibrationSummary summary;
        internal::CalibrateFrame(CalibrationOptions(), good, 0, kHeight, &summary);
      }(),
      "coordinate frame: imageWidth: the image size must be positive, got 0 x 768", InputError);
}

TEST_CASE("a slightly inconsistent up point gives a warning with the reason") {
  const Camera truth = OrbitCamera(1000.0, 40 * kDeg, 20 * kDeg, 4.0, 0.0);
  CoordinateFrame frame = RenderFrame(truth, {true, true, false});
  frame.up = frame.origin + Eigen::Rotation2Dd(10 * kDeg) * (frame.up - frame.origin);
  CalibrationSummary summary;
  internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary);
  REQUIRE_FALSE(summary.warnings.empty());
  CHECK(summary.warnings.front().find("up: ") == 0);
  CHECK(summary.warnings.front().find("off the z axis line") != std::string::npos);
  CHECK(std::isfinite(summary.residuals.rms_px));
}

TEST_CASE("random valid-looking frames never produce non-finite outputs") {
  // The closed-form starts only put the object in front, so the "behind the camera" failure
  // is a guard; what every frame must give is finite numbers and a message when unusable.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> x(0.0, kWidth), y(0.0, kHeight);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    CoordinateFrame frame;
    frame.origin = {x(rng), y(rng)};
    for (int i = 0; i < 3; ++i) frame.axes[i] = {frame.origin, {x(rng), y(rng)}};
    const Eigen::Vector2d dx = frame.axes[0].direction(), dy = frame.axes[1].direction();
    if (dx.x() * dy.y() - dx.y() * dy.x() > 0.0) std::swap(frame.axes[0], frame.axes[1]);  // right-handed
    frame.up = frame.origin + 0.8 * frame.axes[2].direction();
    if (trial % 2 == 0) frame.parallel[0].push_back({{x(rng), y(rng)}, {x(rng), y(rng)}});
    CalibrationSummary summary;
    bool ok = false;
    try {
      ok = internal::CalibrateFrame(CalibrationOptions(), frame, kWidth, kHeight, &summary);
    } catch (const InputError&) {
      continue;  // e.g. nearly parallel axes
    }
    ++checked;
    CHECK(summary.camera.IsFinite());
    CHECK(std::isfinite(summary.min_singular_value));
    CHECK(std::isfinite(summary.min_singular_value_no_prior));
    CHECK(std::isfinite(summary.residuals.rms_px));
    for (double value : summary.residuals.a1_relative) CHECK(std::isfinite(value));
    if (!ok) CHECK_FALSE(summary.solve.message.empty());
  }
  CHECK(checked > 20);
}

}  // namespace viewaware
