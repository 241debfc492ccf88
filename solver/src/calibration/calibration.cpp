#include "viewaware/calibration.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

#include "calibration/calibration_costs.h"
#include "calibration/calibration_internal.h"
#include "core/hexagon.h"
#include "core/vanishing_points.h"
#include "trace/instrumented_problem.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

using internal::InstrumentedProblem;

constexpr const char* kAxisNames[3] = {"axis_x", "axis_y", "axis_z"};
constexpr const char* kAxisLetters[3] = {"x", "y", "z"};
constexpr double kDegrees = 180.0 / M_PI;

double DefaultFocal(int width, int height) { return 1.2 * std::max(width, height); }

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

double Finite(double value) { return std::isfinite(value) ? value : 0.0; }

bool SegmentFinite(const Segment2d& segment) {
  return segment.from.allFinite() && segment.to.allFinite();
}

// The image direction of world axis i at pixel p: (K r_i)_xy - p (r_i)_z (calibration_costs.h).
Eigen::Vector2d AxisImageDirection(const Camera& camera, int axis, const Eigen::Vector2d& p) {
  const Eigen::Vector3d r = camera.cam_from_world_rotation().col(axis);
  const Eigen::Vector2d c = camera.principal_point();
  return {camera.focal * r.x() + (c.x() - p.x()) * r.z(),
          camera.focal * r.y() + (c.y() - p.y()) * r.z()};
}

// ---------------------------------------------------------------------------------------
// Input checks: InputError naming the shape, or a warning.

using CircleArcs = std::array<std::vector<std::vector<Eigen::Vector2d>>, 3>;

struct CheckedInput {
  std::array<std::vector<Segment2d>, 3> parallel;  // usable parallel lines per axis
  std::array<std::vector<Segment2d>, 3> extra;     // usable extra lines per axis
  CircleArcs circles;                              // usable circle arcs per axis
};

bool HasCircles(const CircleArcs& circles) {
  return !circles[0].empty() || !circles[1].empty() || !circles[2].empty();
}

// The mean of a (non-empty) point set and the eigen decomposition of its scatter matrix
// (eigenvalues ascending: column 1 is the principal direction).
struct PointScatter {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
};

PointScatter ScatterOf(const std::vector<Eigen::Vector2d>& points) {
  PointScatter out;
  for (const Eigen::Vector2d& p : points) out.mean += p;
  out.mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) scatter += (p - out.mean) * (p - out.mean).transpose();
  out.eigen.compute(scatter);
  return out;
}

// The width of a point set across its principal direction (pixels): ~0 for an arc that is a
// line in the image (a circle seen edge-on).
double ArcWidth(const std::vector<Eigen::Vector2d>& points) {
  const double minor = ScatterOf(points).eigen.eigenvalues().minCoeff();
  return 4.0 * std::sqrt(std::max(0.0, minor) / points.size());  // ~ full width
}

// Throws InputError(file, field, reason); file = options.source or "coordinate frame".
[[noreturn]] void FailOn(const CalibrationOptions& options, const std::string& field,
                         const std::string& reason) {
  throw InputError(options.source.empty() ? "coordinate frame" : options.source, field, reason);
}

// The image size, and the three axis segments: finite, long enough, not nearly parallel in
// the image (a degenerate frame).
void CheckAxes(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
               int height) {
  if (width <= 0 || height <= 0) {
    FailOn(options, "imageWidth",
           "the image size must be positive, got " + std::to_string(width) + " x " +
               std::to_string(height));
  }
  if (!frame.origin.allFinite()) FailOn(options, "origin", "coordinates are not finite");
  if (!frame.up.allFinite()) FailOn(options, "up", "coordinates are not finite");
  const double min_length = options.min_segment_length_px;
  for (int i = 0; i < 3; ++i) {
    if (!SegmentFinite(frame.axes[i])) FailOn(options, kAxisNames[i], "coordinates are not finite");
    const double length = frame.axes[i].direction().norm();
    if (length < min_length) {
      FailOn(options, kAxisNames[i],
             (length < 1e-9 ? std::string("zero-length segment")
                            : Format("segment too short (%.3g px)", length)) +
                 Format(": at least %.3g px needed", min_length));
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const Eigen::Vector2d a = frame.axes[i].direction().normalized();
      const Eigen::Vector2d b = frame.axes[j].direction().normalized();
      const double angle = std::asin(std::min(1.0, std::abs(a.x() * b.y() - a.y() * b.x())));
      if (angle * kDegrees < options.min_axis_angle_deg) {
        FailOn(options, kAxisNames[j],
               std::string("nearly parallel to ") + kAxisNames[i] +
                   Format(" in the image (%.2f degrees; at least %.3g needed): "
                          "the coordinate frame is degenerate",
                          angle * kDegrees, options.min_axis_angle_deg));
      }
    }
  }
}

// The frame must be right-handed (DESIGN.md: x, y, z right-handed, z up, the origin on the
// ground). Seen from above, the ground plane keeps its orientation in the image, and the
// camera is above the ground in any photo of an object standing on it: so y must turn
// counter-clockwise from x as seen from above, which in the image (y down) is a negative
// cross product of the drawn x and y directions. A positive one is a mirrored frame (the
// calibration would fit it only with a camera below the floor, or badly: 4.09 px instead of
// 1.7 on a real chair). Which axis the annotator got wrong the image cannot say; flipping x
// is the safe fix, since x is the reflection plane's normal (the object is symmetric in it).
// Called after CheckAxes, so neither axis is degenerate.
void CheckHandedness(const CalibrationOptions& options, const CoordinateFrame& frame) {
  const Eigen::Vector2d x = frame.axes[0].direction().normalized();
  const Eigen::Vector2d y = frame.axes[1].direction().normalized();
  const double cross = x.x() * y.y() - x.y() * y.x();
  if (cross > 0.0) {
    FailOn(options, "axis_x",
           "the coordinate frame is left-handed (seen from above, +y must be counter-clockwise "
           "from +x, z up): flip axis_x (swap its two points; or flip axis_y if it is +y that "
           "points the wrong way)");
  }
}

// The up point: not on the origin, along +z, close to the z axis line (a warning when it is
// off by more than up_off_axis_warning).
void CheckUp(const CalibrationOptions& options, const CoordinateFrame& frame,
             std::vector<std::string>* warnings) {
  const Eigen::Vector2d up_offset = frame.up - frame.origin;
  if (up_offset.norm() < std::max(options.min_segment_length_px, 1e-9)) {
    FailOn(options, "up",
           Format("coincides with the origin (%.3g px apart): it must be the image of "
                  "(0, 0, 1)",
                  up_offset.norm()));
  }
  const Eigen::Vector2d z_dir = frame.axes[2].direction().normalized();
  const double along = up_offset.dot(z_dir);
  const double off = std::abs(up_offset.x() * z_dir.y() - up_offset.y() * z_dir.x());
  if (along <= 0.0) {
    FailOn(options, "up",
           "lies on the negative side of axis_z: the image of (0, 0, 1) must be along the "
           "drawn +z direction from the origin");
  }
  if (off > 0.5 * up_offset.norm()) {
    FailOn(options, "up",
           Format("far off the z axis line (%.1f px, %.0f degrees): it must be the image "
                  "of (0, 0, 1) on axis_z",
                  off, std::atan2(off, along) * kDegrees));
  }
  if (off > options.up_off_axis_warning * up_offset.norm()) {
    warnings->push_back(Format("up: %.1f px off the z axis line (%.1f %% of its distance to the "
                               "origin); the frame is not consistent",
                               off, 100.0 * off / up_offset.norm()));
  }
}

// The usable lines of `source` (named name + axis letter + [k]): non-finite ones are an
// error, too short ones a warning.
std::array<std::vector<Segment2d>, 3> UsableLines(
    const CalibrationOptions& options, const std::array<std::vector<Segment2d>, 3>& source,
    const std::string& name, std::vector<std::string>* warnings) {
  std::array<std::vector<Segment2d>, 3> out;
  for (int i = 0; i < 3; ++i) {
    for (size_t k = 0; k < source[i].size(); ++k) {
      const std::string field = name + kAxisLetters[i] + "[" + std::to_string(k) + "]";
      if (!SegmentFinite(source[i][k])) FailOn(options, field, "coordinates are not finite");
      const double length = source[i][k].direction().norm();
      if (length < options.min_segment_length_px) {
        warnings->push_back(field + Format(": segment too short (%.3g px), ignored", length));
        continue;
      }
      out[i].push_back(source[i][k]);
    }
  }
  return out;
}

// The usable circle arcs: at least 5 finite points (an error otherwise), not seen edge-on
// (a warning: thinner than min_circle_width_px fixes nothing).
CircleArcs UsableCircles(const CalibrationOptions& options, const CoordinateFrame& frame,
                         std::vector<std::string>* warnings) {
  CircleArcs out;
  for (int i = 0; i < 3; ++i) {
    for (size_t k = 0; k < frame.circles[i].size(); ++k) {
      const std::vector<Eigen::Vector2d>& arc = frame.circles[i][k];
      const std::string field =
          std::string("circle_") + kAxisLetters[i] + "[" + std::to_string(k) + "]";
      for (const Eigen::Vector2d& point : arc) {
        if (!point.allFinite()) FailOn(options, field, "coordinates are not finite");
      }
      if (arc.size() < 5) {
        FailOn(options, field,
               Format("needs at least 5 points on the circle, got %.0f", arc.size()));
      }
      const double width = ArcWidth(arc);
      if (width < options.min_circle_width_px) {
        warnings->push_back(field + Format(": ignored, its points lie on a line (%.2f px wide; at "
                                           "least %.3g needed): a circle seen edge-on fixes nothing",
                                           width, options.min_circle_width_px));
        continue;
      }
      out[i].push_back(arc);
    }
  }
  return out;
}

CheckedInput CheckFrame(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
                        int height, std::vector<std::string>* warnings) {
  CheckAxes(options, frame, width, height);
  CheckHandedness(options, frame);
  CheckUp(options, frame, warnings);
  CheckedInput checked;
  checked.parallel = UsableLines(options, frame.parallel, "parallel_", warnings);
  checked.extra = UsableLines(options, options.extra_lines, "extra_lines_", warnings);
  checked.circles = UsableCircles(options, frame, warnings);
  return checked;
}

// ---------------------------------------------------------------------------------------
// The least-squares problem: parameters, residual blocks, terms.

struct CalibrationProblem {
  double focal[1] = {1.0};
  double euler[3] = {0.0, 0.0, 0.0};
  double translation[3] = {0.0, 0.0, 1.0};
  int width = 0, height = 0;
  InstrumentedProblem problem;
  int frame_term = -1, lines_term = -1, circles_term = -1, prior_term = -1;
  std::vector<ceres::ResidualBlockId> prior_blocks, data_blocks;
  std::vector<ceres::ResidualBlockId> extra_blocks;  // the extra lines' (also in data_blocks)
  // The segments' (axes, parallel and extra lines; also in data_blocks): two rows each, but
  // one degree of freedom of noise (EstimateNoise).
  std::vector<ceres::ResidualBlockId> segment_blocks;
  double extra_weight = 1.0;                        // their weight, line_weight included
  // One (centre_u, centre_v, radius) block per circle arc (calibration_costs.h,
  // CirclePointCost); a deque so the blocks' addresses stay put.
  struct Circle {
    int axis = 2;
    std::vector<Eigen::Vector2d> points;
    std::array<double, 3> parameters{};
  };
  std::deque<Circle> circles;

  CalibrationProblem(const CalibrationOptions& options, const CoordinateFrame& frame,
                     const std::array<std::vector<Segment2d>, 3>& parallel,
                     const std::array<std::vector<Segment2d>, 3>& extra,
                     const CircleArcs& circle_arcs, int image_width, int image_height,
                     double focal_prior, bool with_prior)
      : width(image_width),
        height(image_height),
        extra_weight(options.line_weight * options.extra_line_weight) {
    const Eigen::Vector2d c(0.5 * width, 0.5 * height);
    frame_term = problem.AddTerm("frame", 1.0);
    lines_term = problem.AddTerm("lines", options.line_weight);
    circles_term = problem.AddTerm("circles", options.circle_weight);
    prior_term = problem.AddTerm("focal_prior", options.focal_prior_weight);
    problem.AddParameterBlock(focal, 1, "focal", {"f"});
    problem.AddParameterBlock(euler, 3, "rotation", {"a", "b", "c"});
    problem.AddParameterBlock(translation, 3, "translation", {"tx", "ty", "tz"});
    // f > 0 keeps the projection meaningful; the bound is far below any plausible focal.
    problem.problem().SetParameterLowerBound(focal, 0, 0.01 * std::max(width, height));

    AddFrameBlocks(options, frame, c);
    AddLineBlocks(parallel, "parallel", "vp_", options.line_weight, c);
    AddLineBlocks(extra, "extra", "edge_", extra_weight, c);
    AddCircleBlocks(options, circle_arcs, c);
    if (with_prior) {
      prior_blocks.push_back(problem.AddResidualBlock(
          internal::FocalPriorCost::Create(focal_prior, options.focal_prior_weight), nullptr,
          {focal}, prior_term, "focal_prior", {"focal"}));
    }
  }

  // A.1's frame: the origin and up points reprojected, each axis segment along its axis.
  void AddFrameBlocks(const CalibrationOptions& options, const CoordinateFrame& frame,
                      const Eigen::Vector2d& c) {
    data_blocks.push_back(problem.AddResidualBlock(
        internal::PointReprojectionCost::Create(Eigen::Vector3d::Zero(), frame.origin, c),
        nullptr, {focal, euler, translation}, frame_term, "origin", {"origin"}));
    data_blocks.push_back(problem.AddResidualBlock(
        internal::PointReprojectionCost::Create(Eigen::Vector3d::UnitZ(), frame.up, c), nullptr,
        {focal, euler, translation}, frame_term, "up", {"up"}));
    for (int i = 0; i < 3; ++i) {
      data_blocks.push_back(problem.AddResidualBlock(
          internal::SignedAxisCost::Create(i, frame.axes[i].from, frame.axes[i].to, c,
                                           options.axis_weight),
          nullptr, {focal, euler}, frame_term, kAxisNames[i], {kAxisNames[i]}));
      segment_blocks.push_back(data_blocks.back());
    }
  }

  // Lines through each axis's vanishing point: the parallel ones ("parallel_x#1", constraint
  // "vp_x") or the extra ones ("extra_x#1", "edge_x", also in extra_blocks).
  void AddLineBlocks(const std::array<std::vector<Segment2d>, 3>& lines, const std::string& name,
                     const std::string& constraint, double weight, const Eigen::Vector2d& c) {
    for (int i = 0; i < 3; ++i) {
      for (size_t k = 0; k < lines[i].size(); ++k) {
        const std::string shape = name + "_" + kAxisLetters[i] + "#" + std::to_string(k + 1);
        data_blocks.push_back(problem.AddResidualBlock(
            internal::ParallelLineCost::Create(i, lines[i][k].from, lines[i][k].to, c, weight),
            nullptr, {focal, euler}, lines_term, constraint + kAxisLetters[i], {shape}));
        if (name == "extra") extra_blocks.push_back(data_blocks.back());
        segment_blocks.push_back(data_blocks.back());
      }
    }
  }

  // One (centre_u, centre_v, radius) block per circle arc, its points on the imaged circle.
  void AddCircleBlocks(const CalibrationOptions& options, const CircleArcs& circle_arcs,
                       const Eigen::Vector2d& c) {
    for (int i = 0; i < 3; ++i) {
      for (size_t k = 0; k < circle_arcs[i].size(); ++k) {
        const std::string shape =
            std::string("circle_") + kAxisLetters[i] + "#" + std::to_string(k + 1);
        Circle& circle = circles.emplace_back();
        circle.axis = i;
        circle.points = circle_arcs[i][k];
        circle.parameters = {0.0, 0.0, 1.0};
        problem.AddParameterBlock(circle.parameters.data(), 3, shape, {"cu", "cv", "radius"});
        // The radius stays positive; the centre is free.
        problem.problem().SetParameterLowerBound(circle.parameters.data(), 2, 1e-9);
        data_blocks.push_back(problem.AddResidualBlock(
            internal::CircleArcCost::Create(i, circle.points, c, options.circle_weight), nullptr,
            {focal, euler, circle.parameters.data()}, circles_term,
            std::string("circle_") + kAxisLetters[i], {shape}));
      }
    }
  }

  void Set(const Camera& camera) {
    focal[0] = camera.focal;
    for (int k = 0; k < 3; ++k) {
      euler[k] = camera.euler_zyx[k];
      translation[k] = camera.translation[k];
    }
  }

  // A start: the camera, and each circle fitted to its points' back-projections (an
  // algebraic circle fit on the plane w = 1 of CirclePointCost).
  void SetStart(const Camera& camera) {
    Set(camera);
    for (Circle& circle : circles) circle.parameters = InitialCircle(camera, circle);
  }

  static std::array<double, 3> InitialCircle(const Camera& camera, const Circle& circle) {
    const Eigen::Matrix3d world_from_cam = camera.cam_from_world_rotation().transpose();
    const Eigen::Matrix3d k_inv = camera.K().inverse();
    const int w = circle.axis, u = (w + 1) % 3, v = (w + 2) % 3;
    // Kasa fit: x^2 + y^2 + D x + E y + F = 0 in least squares.
    Eigen::MatrixXd a(circle.points.size(), 3);
    Eigen::VectorXd b(circle.points.size());
    for (size_t k = 0; k < circle.points.size(); ++k) {
      const Eigen::Vector3d d =
          world_from_cam * k_inv * Eigen::Vector3d(circle.points[k].x(), circle.points[k].y(), 1.0);
      const Eigen::Vector2d p(d[u] / d[w], d[v] / d[w]);
      a.row(k) << p.x(), p.y(), 1.0;
      b[k] = -p.squaredNorm();
    }
    const Eigen::Vector3d def = a.colPivHouseholderQr().solve(b);
    const Eigen::Vector2d centre = -0.5 * def.head<2>();
    const double radius_squared = centre.squaredNorm() - def[2];
    if (!def.allFinite() || !(radius_squared > 0.0)) return {0.0, 0.0, 1.0};
    return {centre.x(), centre.y(), std::sqrt(radius_squared)};
  }

  // Per circle, the Sampson distance (pixels, unweighted) of each of its points at the
  // current parameters; 0 where the ray is parallel to the circle's plane.
  std::vector<std::vector<double>> CircleDistances() const {
    const Eigen::Vector2d c(0.5 * width, 0.5 * height);
    std::vector<std::vector<double>> distances;
    for (const Circle& circle : circles) {
      std::vector<double>& own = distances.emplace_back();
      for (const Eigen::Vector2d& point : circle.points) {
        double r = 0.0;
        if (!internal::CirclePointCost(circle.axis, point, c, 1.0)(focal, euler,
                                                                    circle.parameters.data(), &r)) {
          r = 0.0;
        }
        own.push_back(Finite(r));
      }
    }
    return distances;
  }

  Camera Get() const {
    Camera camera;
    camera.focal = focal[0];
    // Wrap the angles into the canonical range of EulerZYXFromRotation.
    camera.euler_zyx =
        EulerZYXFromRotation(RotationFromEulerZYX(Eigen::Vector3d(euler[0], euler[1], euler[2])));
    camera.translation = Eigen::Vector3d(translation[0], translation[1], translation[2]);
    camera.width = width;
    camera.height = height;
    return camera;
  }

  double Cost(std::vector<double>* terms = nullptr) const {
    double total = 0.0;
    std::vector<double> local;
    problem.EvaluateBlocks(nullptr, terms != nullptr ? terms : &local, &total);
    return total;
  }

  void HoldFocal(bool hold) {
    if (hold) {
      problem.problem().SetParameterBlockConstant(focal);
    } else {
      problem.problem().SetParameterBlockVariable(focal);
    }
  }

  // Noise of the annotation's clicks and of the extra lines (pixels; 0 when a group is
  // empty), by variance-component estimation (Foerstner): each group's weighted sum of
  // squared residuals over its redundancy, the sum of 1 - h_ii over its residuals, h the hat
  // matrix J (J^T J)^-1 J^T of all residuals (the focal prior's row included: it resolves
  // the gauge of f, as in the solve). Unlike a plain RMS, this is not fooled by a group that
  // its own parameters absorb (two silhouette edges fit any vanishing point exactly).
  // A segment's two rows carry one degree of freedom of its end points' noise: both are the
  // segment's angle error (the parallel line's (r_a, r_b) = (-x, x), the signed axis's the
  // x and y of L / sqrt 2 (u - unit(b - a)), u - unit(b - a) across the segment), i.e. noise of
  // covariance sigma^2 v v^T, v the unit direction in which the angle moves the two rows (the
  // column space of the block's Jacobian). Its redundancy is then v^T (I - H) v = 1 - v^T H v,
  // not 2 - h_aa - h_bb: counting two made the estimate of sigma about 1.4 to 1.6 times too
  // small (the 68 % interval held the truth in 45 % of the noisy demo's images without
  // silhouettes).
  void EstimateNoise(double* annotation_px, double* extra_px) {
    *annotation_px = *extra_px = 0.0;
    std::vector<ceres::ResidualBlockId> blocks = data_blocks;
    blocks.insert(blocks.end(), prior_blocks.begin(), prior_blocks.end());
    Eigen::VectorXd residuals;
    Eigen::MatrixXd jacobian;
    if (!DenseJacobian(blocks, /*focal_free=*/true, &residuals, &jacobian)) return;
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> inverse(normal);
    double sum[2] = {0.0, 0.0}, redundancy[2] = {0.0, 0.0};
    int row = 0;
    for (size_t b = 0; b < data_blocks.size(); ++b) {
      const bool extra =
          std::find(extra_blocks.begin(), extra_blocks.end(), data_blocks[b]) != extra_blocks.end();
      const double unweight = extra ? 1.0 / extra_weight : 1.0;
      const int rows = problem.problem().GetCostFunctionForResidualBlock(data_blocks[b])
                           ->num_residuals();
      const bool segment = rows == 2 && std::find(segment_blocks.begin(), segment_blocks.end(),
                                                  data_blocks[b]) != segment_blocks.end();
      if (segment) {
        const Eigen::MatrixXd j = jacobian.middleRows(row, 2).transpose();  // p x 2
        const Eigen::Vector2d v = SegmentNoiseDirection(j, residuals.segment<2>(row));
        const Eigen::VectorXd jv = j * v;
        const double leverage = jv.dot(inverse.solve(jv));
        sum[extra] += residuals.segment<2>(row).squaredNorm() * unweight * unweight;
        redundancy[extra] += std::clamp(1.0 - leverage, 0.0, 1.0);
        row += 2;
        continue;
      }
      for (int k = 0; k < rows; ++k, ++row) {
        const Eigen::VectorXd j = jacobian.row(row).transpose();
        const double leverage = j.dot(inverse.solve(j));
        sum[extra] += std::pow(residuals[row] * unweight, 2);
        redundancy[extra] += std::clamp(1.0 - leverage, 0.0, 1.0);
      }
    }
    // Measured on the demo dataset: shrinking the extra lines' estimate towards the
    // annotation's (an inverse-gamma prior of 2 to 16 pseudo-observations) made the noisy
    // focal error worse on all three seeds tried, so the plain estimate stands.
    for (int g = 0; g < 2; ++g) {
      const double sigma = redundancy[g] > 1e-6 ? std::sqrt(sum[g] / redundancy[g]) : 0.0;
      (g == 0 ? *annotation_px : *extra_px) = Finite(sigma);
    }
  }

  // The unit direction v of a segment's noise in its two rows: the dominant left singular
  // vector of its Jacobian rows (j: parameters x 2); the residual's direction when the
  // Jacobian vanishes, and (1, -1) / sqrt 2 (a parallel line's) when both do.
  static Eigen::Vector2d SegmentNoiseDirection(const Eigen::MatrixXd& j,
                                               const Eigen::Vector2d& residual) {
    const Eigen::Matrix2d gram = j.transpose() * j;
    if (gram.trace() > 1e-24) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(gram);
      return eigen.eigenvectors().col(1);  // the larger eigenvalue's
    }
    if (residual.norm() > 1e-12) return residual.normalized();
    return Eigen::Vector2d(1.0, -1.0) / std::sqrt(2.0);
  }

  // The residuals and the dense Jacobian of `blocks` in scaled parameters (MinSingularValue).
  bool DenseJacobian(const std::vector<ceres::ResidualBlockId>& blocks, bool focal_free,
                     Eigen::VectorXd* residuals, Eigen::MatrixXd* jacobian) {
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.residual_blocks = blocks;
    if (focal_free) evaluate.parameter_blocks.push_back(focal);
    evaluate.parameter_blocks.push_back(euler);
    evaluate.parameter_blocks.push_back(translation);
    for (Circle& circle : circles) evaluate.parameter_blocks.push_back(circle.parameters.data());
    ceres::CRSMatrix crs;
    double cost = 0.0;
    std::vector<double> values;
    if (!problem.problem().Evaluate(evaluate, &cost, &values, nullptr, &crs)) return false;
    *residuals = Eigen::Map<const Eigen::VectorXd>(values.data(), values.size());
    *jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int row = 0; row < crs.num_rows; ++row) {
      for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) {
        (*jacobian)(row, crs.cols[k]) = crs.values[k];
      }
    }
    const int offset = focal_free ? 1 : 0;
    if (focal_free) jacobian->col(0) *= focal[0];
    const double t_norm = Eigen::Vector3d(translation[0], translation[1], translation[2]).norm();
    for (int k = 0; k < 3; ++k) jacobian->col(offset + 3 + k) *= t_norm;
    int column = offset + 6;
    for (const Circle& circle : circles) {
      for (int k = 0; k < 3; ++k) jacobian->col(column++) *= circle.parameters[2];
    }
    return residuals->allFinite() && jacobian->allFinite();
  }

  // Smallest singular value of the Jacobian of `blocks` in scaled parameters: log f, radians,
  // t / |t| (so the value does not depend on the units of f and t).
  double MinSingularValue(const std::vector<ceres::ResidualBlockId>& blocks, bool focal_free,
                          double* max_singular_value = nullptr) {
    // The circles' own parameters are nuisance parameters: their columns are in, so that a
    // direction of f they can absorb counts as undetermined (scaled by the radius, like t).
    Eigen::VectorXd residuals;
    Eigen::MatrixXd jacobian;
    if (!DenseJacobian(blocks, focal_free, &residuals, &jacobian)) return 0.0;
    if (jacobian.rows() < jacobian.cols()) return 0.0;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian);
    if (max_singular_value != nullptr) *max_singular_value = svd.singularValues().maxCoeff();
    return svd.singularValues().minCoeff();
  }

  // The variance of log f per unit click variance (annotation_noise_px^2): the sandwich
  // A^-1 (J^T S J) A^-1, A = J^T J, of every weighted data and prior residual (scaled
  // parameters, log f first; the pose's and circles' parameters marginalised), S the
  // variance of each weighted row over the clicks': 1 for the clicks and the prior (its MAP
  // weight is in click units), and for an extra line (extra_weight * max(extra_px,
  // annotation_px) / annotation_px)^2. That is, the solve may weight the silhouette edges by
  // their own noise estimate, but their uncertainty is never taken as below the clicks': from
  // two or three edges per axis that estimate has almost no redundancy (two edges fit any
  // vanishing point) and came out 3 to 16 times too small on the demo. Infinite when a null
  // direction of A moves f.
  double FocalLogVariance(double annotation_px, double extra_px) {
    std::vector<ceres::ResidualBlockId> blocks = data_blocks;
    blocks.insert(blocks.end(), prior_blocks.begin(), prior_blocks.end());
    Eigen::VectorXd residuals;
    Eigen::MatrixXd jacobian;
    constexpr double kUnknown = std::numeric_limits<double>::infinity();
    if (!DenseJacobian(blocks, /*focal_free=*/true, &residuals, &jacobian)) return kUnknown;
    Eigen::VectorXd row_variance = Eigen::VectorXd::Ones(jacobian.rows());
    const double extra_scale =
        annotation_px > 0.0 ? extra_weight * std::max(extra_px, annotation_px) / annotation_px
                            : extra_weight;
    int row = 0;
    for (ceres::ResidualBlockId block : data_blocks) {
      const bool extra = std::find(extra_blocks.begin(), extra_blocks.end(), block) !=
                         extra_blocks.end();
      const int rows = problem.problem().GetCostFunctionForResidualBlock(block)->num_residuals();
      for (int k = 0; k < rows; ++k, ++row) {
        if (extra) row_variance[row] = extra_scale * extra_scale;
      }
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(normal, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::VectorXd& values = svd.singularValues();
    if (values.size() == 0 || !(values[0] > 0.0)) return kUnknown;
    // a = A^+ e_f; a null direction that moves f leaves f unknown, one that does not (a
    // circle's own gauge) is left out.
    Eigen::VectorXd a = Eigen::VectorXd::Zero(values.size());
    for (int k = 0; k < values.size(); ++k) {
      const double v0 = svd.matrixV()(0, k);
      if (values[k] > 1e-12 * values[0]) {
        a += svd.matrixV().col(k) * (v0 / values[k]);
      } else if (v0 * v0 > 1e-12) {
        return kUnknown;
      }
    }
    const Eigen::VectorXd ja = jacobian * a;
    return ja.cwiseProduct(ja).dot(row_variance);
  }
};

ceres::Solver::Options SolverOptions(int max_iterations) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  return options;
}

// Ends a solve once CalibrationOptions::stop_requested says so (Ceres reports USER_SUCCESS,
// our kUserStop; the state reached is kept).
class StopCallback : public ceres::IterationCallback {
 public:
  explicit StopCallback(const std::function<bool()>& stop_requested)
      : stop_requested_(stop_requested) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return stop_requested_() ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<bool()>& stop_requested_;
};

bool StopRequested(const CalibrationOptions& options) {
  return options.stop_requested && options.stop_requested();
}

// A calibration (or one of its steps) that a stop ended.
bool Stopped(const CalibrationSummary& summary) {
  return summary.solve.termination == Termination::kUserStop;
}

// Focal candidates: a log-spaced scan over plausible f (the closed form makes the frame fit at
// every f, so the line and prior residuals pick among them) plus any specific guesses.
std::vector<double> ScanFocals(int width, int height) {
  std::vector<double> focals;
  const double d = std::max(width, height);
  for (int k = 0; k < 25; ++k) focals.push_back(d * 0.25 * std::pow(32.0, k / 24.0));
  return focals;
}

struct Start {
  Camera camera;
  double cost = 0.0;
};

std::vector<Start> RankStarts(CalibrationProblem* p, const std::vector<double>& focals,
                              const CoordinateFrame& frame) {
  std::vector<Start> starts;
  for (double f : focals) {
    for (const Camera& camera : internal::ClosedFormCameras(frame, f, p->width, p->height)) {
      p->SetStart(camera);
      const double cost = p->Cost();
      if (std::isfinite(cost)) starts.push_back({camera, cost});
    }
  }
  std::sort(starts.begin(), starts.end(),
            [](const Start& a, const Start& b) { return a.cost < b.cost; });
  return starts;
}

// The total-least-squares line through `points`, as the segment `ends` projected onto it;
// `ends` itself when the points are too few to fit.
Segment2d FitSegment(const std::vector<Eigen::Vector2d>& points, const Segment2d& ends) {
  if (points.size() < 3) return ends;
  const PointScatter scatter = ScatterOf(points);
  Eigen::Vector2d direction = scatter.eigen.eigenvectors().col(1);
  if (direction.dot(ends.direction()) < 0.0) direction = -direction;
  auto project = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(scatter.mean + (p - scatter.mean).dot(direction) * direction);
  };
  const Segment2d fitted{project(ends.from), project(ends.to)};
  return fitted.from.allFinite() && fitted.to.allFinite() ? fitted : ends;
}

void FillResiduals(const Camera& camera, const CoordinateFrame& frame,
                   const std::array<std::vector<Segment2d>, 3>& lines,
                   const std::array<std::vector<double>, 3>& circle_residuals,
                   const CalibrationOptions& options, CalibrationResiduals* out) {
  EvaluateA1Equations(camera, frame, &out->a1_equations, &out->a1_relative);
  double sum_squares = 0.0;
  int count = 0;
  const Eigen::Vector2d origin_error = camera.Project(Eigen::Vector3d::Zero()) - frame.origin;
  const Eigen::Vector2d up_error = camera.Project(Eigen::Vector3d::UnitZ()) - frame.up;
  out->origin_px = origin_error.norm();
  out->up_px = up_error.norm();
  sum_squares += origin_error.squaredNorm() + up_error.squaredNorm();
  count += 4;
  // Distance of each end point from the projected line through the segment's midpoint (the
  // residual of calibration_costs.h); sign-aware for the axes: a reversed axis counts its full
  // length.
  auto end_point_distance = [&](int axis, const Segment2d& segment) {
    const Eigen::Vector2d mid = 0.5 * (segment.from + segment.to);
    const Eigen::Vector2d d = AxisImageDirection(camera, axis, mid).normalized();
    const Eigen::Vector2d half = 0.5 * segment.direction();
    return std::abs(d.x() * half.y() - d.y() * half.x());
  };
  auto off_line = [&](int axis, const Segment2d& segment) {
    const Eigen::Vector2d mid = 0.5 * (segment.from + segment.to);
    const bool along = AxisImageDirection(camera, axis, mid).dot(segment.direction()) >= 0.0;
    return along ? end_point_distance(axis, segment) : segment.direction().norm();
  };
  for (int i = 0; i < 3; ++i) {
    out->axis_px[i] = Finite(off_line(i, frame.axes[i]) * options.axis_weight);
    sum_squares += 2.0 * out->axis_px[i] * out->axis_px[i];
    count += 2;
    double line_sum = 0.0;
    for (const Segment2d& segment : lines[i]) {
      const double r = end_point_distance(i, segment) * options.line_weight;
      line_sum += r * r;  // per end point (both end points are at this distance)
    }
    out->line_rms_px[i] = lines[i].empty() ? 0.0 : Finite(std::sqrt(line_sum / lines[i].size()));
    sum_squares += 2.0 * line_sum;
    count += 2 * static_cast<int>(lines[i].size());
    double circle_sum = 0.0;
    for (double r : circle_residuals[i]) circle_sum += r * r;
    out->circle_rms_px[i] =
        circle_residuals[i].empty() ? 0.0 : Finite(std::sqrt(circle_sum / circle_residuals[i].size()));
    sum_squares += circle_sum;
    count += static_cast<int>(circle_residuals[i].size());
  }
  out->rms_px = Finite(std::sqrt(sum_squares / count));
  out->count = count;
  out->origin_px = Finite(out->origin_px);
  out->up_px = Finite(out->up_px);
  for (double& value : out->a1_equations) value = Finite(value);
  for (double& value : out->a1_relative) value = Finite(value);
}

}  // namespace

// ---------------------------------------------------------------------------------------

bool CalibrationOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (!std::isfinite(focal_prior) || focal_prior < 0.0) {
    return fail("focal_prior must be >= 0 pixels (0: the default)");
  }
  if (hold_focal && !(focal_prior > 0.0)) {
    return fail("hold_focal needs focal_prior > 0 (the focal length to hold)");
  }
  if (!std::isfinite(focal_prior_weight) || focal_prior_weight <= 0.0) {
    return fail("focal_prior_weight must be > 0");
  }
  if (!std::isfinite(axis_weight) || axis_weight <= 0.0) return fail("axis_weight must be > 0");
  if (!std::isfinite(line_weight) || line_weight <= 0.0) return fail("line_weight must be > 0");
  if (!std::isfinite(min_segment_length_px) || min_segment_length_px < 0.0) {
    return fail("min_segment_length_px must be >= 0");
  }
  if (!(min_axis_angle_deg >= 0.0 && min_axis_angle_deg < 45.0)) {
    return fail("min_axis_angle_deg must be in [0, 45) degrees");
  }
  if (!(up_off_axis_warning > 0.0)) return fail("up_off_axis_warning must be > 0");
  if (!std::isfinite(focal_prior_sigma)) return fail("focal_prior_sigma must be finite");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (max_starts < 1) return fail("max_starts must be >= 1");
  if (noise_rounds < 1) return fail("noise_rounds must be >= 1");
  if (!std::isfinite(max_focal_relative_sigma)) {
    return fail("max_focal_relative_sigma must be finite (<= 0: no bound)");
  }
  for (int i = 0; i < 5; ++i) {
    if (!(std::abs(distortion[i]) <= MaxDistortionCoefficient(i))) {
      return fail("distortion coefficients must be finite, |k1|, |k2|, |k3| <= 2 and |p1|, |p2| <= 0.2");
    }
  }
  if (distortion_rounds < 1) return fail("distortion_rounds must be >= 1");
  if (!(silhouette_min_edge_px >= 0.0) || !(silhouette_max_fit_px > 0.0) ||
      !(silhouette_min_coverage >= 0.0 && silhouette_min_coverage <= 1.0) ||
      !(silhouette_box_like >= 0.0 && silhouette_box_like <= 1.0) || silhouette_rounds < 0) {
    return fail("silhouette_* options: lengths >= 0, fit distance > 0, fractions in [0, 1], "
                "rounds >= 0");
  }
  for (const SolverObserver* observer : observers) {
    if (observer == nullptr) return fail("observers must not hold null pointers");
  }
  return true;
}

std::vector<Eigen::Vector2d> ImagedCircle(const Camera& camera, const FittedCircle& circle,
                                          int samples) {
  // A direction d of the camera-centred world frame images at pi(K R d), whatever its sign
  // or length (t cancels for a ray from the camera centre).
  const int w = circle.axis, u = (w + 1) % 3, v = (w + 2) % 3;
  const Eigen::Matrix3d kr = camera.K() * camera.cam_from_world_rotation();
  std::vector<Eigen::Vector2d> pixels;
  for (int k = 0; k < samples; ++k) {
    const double q = 2.0 * M_PI * k / samples;
    Eigen::Vector3d d;
    d[w] = 1.0;
    d[u] = circle.centre_u + circle.radius * std::cos(q);
    d[v] = circle.centre_v + circle.radius * std::sin(q);
    const Eigen::Vector3d x = kr * d;
    if (std::abs(x.z()) > 1e-12) pixels.emplace_back(x.x() / x.z(), x.y() / x.z());
  }
  return pixels;
}

void EvaluateA1Equations(const Camera& camera, const CoordinateFrame& frame,
                         std::array<double, 7>* equations, std::array<double, 7>* relative) {
  const double f = camera.focal, u = 0.5 * camera.width, v = 0.5 * camera.height;
  const double c1 = std::cos(camera.euler_zyx[0]), s1 = std::sin(camera.euler_zyx[0]);
  const double c2 = std::cos(camera.euler_zyx[1]), s2 = std::sin(camera.euler_zyx[1]);
  const double c3 = std::cos(camera.euler_zyx[2]), s3 = std::sin(camera.euler_zyx[2]);
  const double t1 = camera.translation[0], t2 = camera.translation[1],
               t3 = camera.translation[2];
  const double o1 = frame.origin.x(), o2 = frame.origin.y();
  const double z1 = frame.up.x(), z2 = frame.up.y();
  // l = (l1, l2, 1): the line through each axis segment scaled to a third component of 1, as
  // printed; a line through pixel (0, 0) has no such form and keeps its unit-normal scale.
  std::array<Eigen::Vector3d, 3> l;
  for (int i = 0; i < 3; ++i) {
    l[i] = internal::LineThrough(frame.axes[i]);
    if (std::abs(l[i].z()) > 1e-12 * l[i].norm()) l[i] /= l[i].z();
  }
  const Eigen::Vector3d &lx = l[0], &ly = l[1], &lz = l[2];
  // Each equation as its monomials, so that relative = |sum| / sum |monomial|.
  const std::array<std::vector<double>, 7> terms = {{
      {f * c1 * c2 * lx[0], -u * s2 * lx[0], f * c2 * s1 * lx[1], -v * s2 * lx[1], -s2 * lx[2]},
      {f * c1 * s2 * s3 * ly[0], -f * c3 * s1 * ly[0], u * c2 * s3 * ly[0], f * c1 * c3 * ly[1],
       f * s1 * s2 * s3 * ly[1], v * c2 * s3 * ly[1], c2 * s3 * ly[2]},
      {f * s1 * s3 * lz[0], f * c1 * c3 * s2 * lz[0], u * c2 * c3 * lz[0],
       f * c3 * s1 * s2 * lz[1], -f * c1 * s3 * lz[1], v * c2 * c3 * lz[1], c2 * c3 * lz[2]},
      {f * t1, u * t3, -o1 * t3},
      {f * t2, v * t3, -o2 * t3},
      {f * s1 * s3, f * c1 * c3 * s2, u * c2 * c3, f * t1, u * t3, -z1 * c2 * c3, -z1 * t3},
      {f * c3 * s1 * s2, -f * c1 * s3, v * c2 * c3, f * t2, v * t3, -z2 * c2 * c3, -z2 * t3},
  }};
  for (int k = 0; k < 7; ++k) {
    double sum = 0.0, scale = 0.0;
    for (double term : terms[k]) {
      sum += term;
      scale += std::abs(term);
    }
    (*equations)[k] = sum;
    (*relative)[k] = scale > 0.0 ? sum / scale : 0.0;
  }
}

std::string CalibrationSummary::BriefReport() const {
  std::string report = "calibration: f = " + Format("%.2f px", camera.focal) +
                       Format(" (68 %% interval [%.1f, %.1f] px", focal_interval_68[0],
                              focal_interval_68[1]) +
                       Format(", sigma %.1f px; ", focal_sigma) +
                       (distortion_corrected ? "the annotation undistorted)"
                                             : "annotation noise only: no lens distortion "
                                               "given)") +
                       " from " + ToString(focal_source) +
                       (focal_determined ? "" : " (f UNDETERMINED by the data)");
  report += Format(", euler_zyx = (%.3f, %.3f, %.3f) deg", camera.euler_zyx[0] * kDegrees,
                   camera.euler_zyx[1] * kDegrees, camera.euler_zyx[2] * kDegrees);
  report += Format(", t = (%.4g, %.4g, %.4g)\n", camera.translation[0], camera.translation[1],
                   camera.translation[2]);
  report += Format("  residuals: rms %.3g px, origin %.3g px, up %.3g px", residuals.rms_px,
                   residuals.origin_px, residuals.up_px);
  report += Format("; min singular value %.3g (without the focal prior %.3g)\n",
                   min_singular_value, min_singular_value_no_prior);
  report += "  " + solve.BriefReport("calibration");
  for (const std::string& warning : warnings) report += "\n  warning: " + warning;
  return report;
}

// ---------------------------------------------------------------------------------------
// The steps of one solve (App. A.1 with the focal cues), then the noise rounds and the
// silhouette rounds around it.

namespace {

using Lines = std::array<std::vector<Segment2d>, 3>;

// Bad options, the one path of every solver: no solve, the reason in the summary.
bool FailOnOptions(const std::string& why, CalibrationSummary* summary) {
  *summary = CalibrationSummary();
  summary->solve.termination = Termination::kFailure;
  summary->solve.message = "CalibrationOptions: " + why;
  return false;
}

bool HasLines(const Lines& lines) {
  return !lines[0].empty() || !lines[1].empty() || !lines[2].empty();
}

// The extra lines in use: they complete the axes with fewer than two parallel lines (one
// line and the axis segment give a poor vanishing point; none gives none), or every axis.
Lines UsedExtraLines(const CalibrationOptions& options, const CheckedInput& input) {
  Lines extra;
  for (int i = 0; i < 3; ++i) {
    if (input.parallel[i].size() < 2 || options.extra_lines_all_axes) extra[i] = input.extra[i];
  }
  return extra;
}

// The cues that fix f: (a) vanishing points, (b) circles, (c) extra lines; or fixed / prior.
FocalSource FocalSourceOf(const CalibrationOptions& options, const CheckedInput& input,
                          const Lines& extra) {
  if (options.hold_focal) return FocalSource::kFixed;
  FocalSource source = FocalSource::kPrior;
  if (HasLines(input.parallel)) source = source | FocalSource::kVanishingPoints;
  if (HasCircles(input.circles)) source = source | FocalSource::kCircles;
  if (HasLines(extra)) source = source | FocalSource::kSilhouettes;
  return source;
}

// Focal candidates of the start scan: the log-spaced scan, the prior, and the f of the
// vanishing points when they give one (its notes become warnings); the prior alone when held.
std::vector<double> CandidateFocals(const CalibrationOptions& options, const CoordinateFrame& frame,
                                    const Lines& lines, int width, int height, double focal_prior,
                                    std::vector<std::string>* warnings) {
  if (options.hold_focal) return {focal_prior};
  std::vector<double> focals = ScanFocals(width, height);
  focals.push_back(focal_prior);
  double vp_focal = 0.0;
  std::vector<std::string> notes;
  if (internal::FocalFromVanishingPoints(lines, frame, width, height, &vp_focal, &notes)) {
    focals.push_back(vp_focal);
  }
  for (const std::string& note : notes) warnings->push_back(note);
  return focals;
}

// The starts: a warm start alone (options.start_camera, the reweighting rounds) when it
// evaluates; else the closed-form cameras of every candidate f, lowest cost first.
std::vector<Start> StartsOf(const CalibrationOptions& options, const CoordinateFrame& frame,
                            const std::vector<double>& focals, CalibrationProblem* p) {
  std::vector<Start> starts;
  if (options.start_camera.has_value() && options.start_camera->IsFinite()) {
    p->SetStart(*options.start_camera);
    const double cost = p->Cost();
    if (std::isfinite(cost)) starts.push_back({*options.start_camera, cost});
  }
  if (starts.empty()) starts = RankStarts(p, focals, frame);
  return starts;
}

// A finite placeholder camera at f = focal_prior.
Camera PlaceholderCamera(double focal_prior, int width, int height) {
  Camera camera;
  camera.focal = focal_prior;
  camera.width = width;
  camera.height = height;
  camera.translation = Eigen::Vector3d(0.0, 0.0, 1.0);
  return camera;
}

// The placeholder of a calibration stopped before its first solve.
Camera FallbackCamera(const CalibrationOptions& options, int width, int height) {
  return PlaceholderCamera(options.focal_prior > 0.0 ? options.focal_prior
                                                     : DefaultFocal(width, height),
                           width, height);
}

// No start: a finite placeholder camera and the reason.
bool FailWithoutStart(double focal_prior, int width, int height, CalibrationSummary* summary) {
  summary->camera = PlaceholderCamera(focal_prior, width, height);
  summary->solve.termination = Termination::kFailure;
  summary->solve.message =
      "no camera with the object in front matches the drawn axis directions (a left-handed "
      "frame? the best solution puts the object behind the camera): check the axis "
      "directions and the up point";
  return false;
}

// Levenberg-Marquardt from up to max_starts starts, quietly; the best (usable, finite, the
// object in front, lowest cost) is left in *p with its solve. Without observers it is kept as
// refined; with them it is solved again so that they see that solve. Returns the start used.
int RefineBestStart(const CalibrationOptions& options, const std::vector<Start>& starts,
                    CalibrationProblem* p, SolveSummary* solve) {
  ceres::Solver::Options solver_options = SolverOptions(options.max_iterations);
  StopCallback stop(options.stop_requested);
  if (options.stop_requested) solver_options.callbacks.push_back(&stop);
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  // One start: nothing to choose, the observed solve is the only one.
  const int count = starts.size() == 1 ? 0 : std::min<int>(options.max_starts, starts.size());
  struct Refined {
    Camera camera;
    std::vector<std::array<double, 3>> circles;
    SolveSummary solve;
  };
  std::optional<Refined> kept;
  for (int k = 0; k < count; ++k) {
    p->SetStart(starts[k].camera);
    const SolveSummary attempt =
        p->problem.Solve(solver_options, "calibration", options.source, {});
    if (attempt.termination == Termination::kUserStop) {  // no further start
      *solve = attempt;
      return k;
    }
    const double cost = p->Cost();
    const Camera camera = p->Get();
    if (attempt.IsSolutionUsable() && std::isfinite(cost) && camera.IsFinite() &&
        camera.Depth(Eigen::Vector3d::Zero()) > 0.0 && cost < best_cost) {
      best = k;
      best_cost = cost;
      if (options.observers.empty()) {
        kept = Refined{camera, {}, attempt};
        for (const auto& circle : p->circles) kept->circles.push_back(circle.parameters);
      }
    }
  }
  const int used = best >= 0 ? best : 0;
  if (kept.has_value()) {
    p->Set(kept->camera);
    for (size_t c = 0; c < p->circles.size(); ++c) p->circles[c].parameters = kept->circles[c];
    *solve = kept->solve;
  } else {
    p->SetStart(starts[used].camera);
    *solve = p->problem.Solve(solver_options, "calibration", options.source, options.observers);
  }
  return used;
}

// The fitted circles at the solution, and per axis their points' weighted distances.
std::array<std::vector<double>, 3> FitCircles(const CalibrationOptions& options,
                                              const CalibrationProblem& p,
                                              std::vector<FittedCircle>* fitted_circles) {
  const std::vector<std::vector<double>> distances = p.CircleDistances();
  std::array<std::vector<double>, 3> circle_residuals;
  for (size_t c = 0; c < p.circles.size(); ++c) {
    const CalibrationProblem::Circle& circle = p.circles[c];
    FittedCircle fitted;
    fitted.axis = circle.axis;
    fitted.centre_u = Finite(circle.parameters[0]);
    fitted.centre_v = Finite(circle.parameters[1]);
    fitted.radius = Finite(circle.parameters[2]);
    double sum = 0.0;
    for (double r : distances[c]) {
      sum += r * r;
      circle_residuals[circle.axis].push_back(r * options.circle_weight);
    }
    fitted.rms_px = Finite(std::sqrt(sum / distances[c].size()));
    fitted_circles->push_back(fitted);
  }
  return circle_residuals;
}

// Is f determined? By the user (fixed, --focal), or by cues whose Jacobian has no (near-)null
// direction without the prior, relative to the largest singular value (the scaled
// Jacobian's conditioning).
void JudgeFocal(bool user_prior, double focal_prior, double max_singular_value,
                CalibrationSummary* summary) {
  if (summary->focal_source == FocalSource::kFixed) {
    summary->focal_determined = true;
  } else if (summary->focal_source == FocalSource::kPrior) {
    summary->focal_determined = user_prior;
    summary->warnings.push_back(
        std::string("f is not determined by the coordinate frame (a one-parameter family "
                    "(f, R(f)) fits it equally well); no parallel_* lines, circle_* arcs or "
                    "silhouette edges: ") +
        (user_prior ? Format("used the given focal prior f = %.1f px", focal_prior)
                    : Format("used the default prior f = 1.2 * max(width, height) = %.1f px; "
                             "pass --focal or annotate parallel lines",
                             focal_prior)));
  } else {
    summary->focal_determined =
        summary->min_singular_value_no_prior > 1e-6 * std::max(1e-300, max_singular_value);
    if (!summary->focal_determined) {
      summary->warnings.push_back(ToString(summary->focal_source) +
                                  ": the lines and circles do not determine f (degenerate "
                                  "configuration); "
                                  "the focal prior resolved it");
    }
  }
}

// sigma_f and the 68 % interval (CalibrationSummary::focal_sigma), and the bound on it for
// focal_determined.
void FocalUncertainty(const CalibrationOptions& options, CalibrationProblem* p,
                      CalibrationSummary* summary) {
  const double f = summary->camera.focal;
  double sigma_log = 0.0;  // held: exact
  if (summary->focal_source == FocalSource::kPrior) {
    sigma_log = options.focal_prior_sigma > 0.0 ? options.focal_prior_sigma : 0.3;
  } else if (summary->focal_source != FocalSource::kFixed) {
    const double sigma_px = summary->residuals.annotation_noise_px;
    sigma_log = sigma_px * std::sqrt(p->FocalLogVariance(sigma_px, summary->residuals.extra_noise_px));
    // An undetermined f (a null direction): as wide as the prior allows.
    if (!std::isfinite(sigma_log)) sigma_log = options.focal_prior_sigma > 0.0 ? options.focal_prior_sigma : 0.3;
  }
  summary->focal_sigma = Finite(f * sigma_log);
  summary->focal_interval_68 = {Finite(f * std::exp(-sigma_log)), Finite(f * std::exp(sigma_log))};
  if (summary->focal_determined && summary->focal_source != FocalSource::kFixed &&
      options.max_focal_relative_sigma > 0.0 && sigma_log > options.max_focal_relative_sigma) {
    summary->focal_determined = false;
    summary->warnings.push_back(
        Format("f is poorly determined: its 68 %% interval [%.0f, %.0f] px", summary->focal_interval_68[0],
               summary->focal_interval_68[1]) +
        Format(" is wider than +-%.0f %% (max_focal_relative_sigma)",
               100.0 * options.max_focal_relative_sigma));
  }
}

// What the solution says about itself: sensitivity with and without the focal prior, the
// fitted circles, the residuals, the noise estimates, whether f is determined.
void Summarize(const CalibrationOptions& options, const CoordinateFrame& frame, const Lines& lines,
               bool user_prior, double focal_prior, CalibrationProblem* p,
               CalibrationSummary* summary) {
  std::vector<ceres::ResidualBlockId> all = p->data_blocks;
  all.insert(all.end(), p->prior_blocks.begin(), p->prior_blocks.end());
  summary->min_singular_value = Finite(p->MinSingularValue(all, !options.hold_focal));
  double max_singular_value = 0.0;
  summary->min_singular_value_no_prior =
      Finite(p->MinSingularValue(p->data_blocks, !options.hold_focal, &max_singular_value));
  const std::array<std::vector<double>, 3> circle_residuals =
      FitCircles(options, *p, &summary->circles);
  FillResiduals(summary->camera, frame, lines, circle_residuals, options, &summary->residuals);
  p->EstimateNoise(&summary->residuals.annotation_noise_px, &summary->residuals.extra_noise_px);
  JudgeFocal(user_prior, focal_prior, max_singular_value, summary);
  FocalUncertainty(options, p, summary);
}

// One plain solve (no reweighting): check the input, choose the cues and the starts, refine,
// summarise. Options are valid.
bool SolveFrame(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
                int height, CalibrationSummary* summary) {
  *summary = CalibrationSummary();
  if (StopRequested(options)) {
    summary->camera = FallbackCamera(options, width, height);
    summary->solve.termination = Termination::kUserStop;
    return false;
  }
  const CheckedInput input = CheckFrame(options, frame, width, height, &summary->warnings);
  const bool user_prior = options.focal_prior > 0.0;
  const double focal_prior = user_prior ? options.focal_prior : DefaultFocal(width, height);
  const Lines extra = UsedExtraLines(options, input);
  Lines lines = input.parallel;
  for (int i = 0; i < 3; ++i) lines[i].insert(lines[i].end(), extra[i].begin(), extra[i].end());
  summary->focal_source = FocalSourceOf(options, input, extra);
  if (options.hold_focal && (HasLines(input.parallel) || HasCircles(input.circles))) {
    summary->warnings.push_back(
        "f is held fixed: the parallel lines and circles only refine the rotation");
  }

  CalibrationProblem p(options, frame, input.parallel, extra, input.circles, width, height,
                       focal_prior, !options.hold_focal);
  p.HoldFocal(options.hold_focal);
  const std::vector<Start> starts = StartsOf(
      options, frame,
      CandidateFocals(options, frame, lines, width, height, focal_prior, &summary->warnings), &p);
  if (starts.empty()) return FailWithoutStart(focal_prior, width, height, summary);

  const int used = RefineBestStart(options, starts, &p, &summary->solve);
  Camera camera = p.Get();
  if (!camera.IsFinite()) {
    camera = starts[used].camera;
    summary->solve.termination = Termination::kFailure;
    summary->solve.message = "the solve produced non-finite parameters";
  }
  summary->camera = camera;
  if (Stopped(*summary)) return false;  // nothing more: the caller ends the calibration
  p.Set(camera);
  Summarize(options, frame, lines, user_prior, focal_prior, &p, summary);

  if (camera.Depth(Eigen::Vector3d::Zero()) <= 0.0 ||
      camera.Depth(Eigen::Vector3d::UnitZ()) <= 0.0) {
    summary->solve.termination = Termination::kFailure;
    summary->solve.message = "the best solution puts the object behind the camera";
    return false;
  }
  if (summary->residuals.rms_px > 0.05 * std::max(width, height)) {
    summary->warnings.push_back(Format("large residuals (rms %.1f px): the annotation is not "
                                       "consistent with a pinhole camera",
                                       summary->residuals.rms_px));
  }
  return summary->solve.IsSolutionUsable();
}

// The next noise round's options (CalibrationOptions::focal_prior_sigma): the prior's weight
// raised to sigma / focal_prior_sigma, and the extra lines weighted by the ratio of the two
// noise estimates, each floored at kNoiseFloorPx so that exact data stay finite; *notes says
// what changed.
CalibrationOptions NoiseWeighted(const CalibrationOptions& options, CalibrationOptions round,
                                 const CalibrationSummary& current, bool ok,
                                 std::vector<std::string>* notes) {
  constexpr double kNoiseFloorPx = 0.01;
  const CalibrationResiduals& r = current.residuals;
  const double sigma = r.annotation_noise_px;
  const double weight = sigma / options.focal_prior_sigma;
  const bool raise = ok && current.focal_source != FocalSource::kPrior && std::isfinite(weight) &&
                     weight > options.focal_prior_weight;
  round.focal_prior_weight = raise ? weight : options.focal_prior_weight;
  // Extra lines (silhouette edges traced from masks) carry other noise than the clicks.
  const bool reweigh = ok && r.extra_noise_px > 0.0 && std::isfinite(sigma);
  round.extra_line_weight = reweigh ? options.extra_line_weight * std::max(sigma, kNoiseFloorPx) /
                                          std::max(r.extra_noise_px, kNoiseFloorPx)
                                    : options.extra_line_weight;
  notes->clear();
  if (raise) {
    notes->push_back(Format("focal prior weight %.3g: the annotation's noise estimate is %.2f px",
                            weight, sigma) +
                     Format(", prior sigma %.0f %% of f", 100.0 * options.focal_prior_sigma));
  }
  if (reweigh) {
    notes->push_back(
        Format("extra lines weighted %.3g: their noise estimate %.2f px against "
               "the annotation's %.2f px",
               round.extra_line_weight, r.extra_noise_px, sigma));
  }
  // Reweighting moves the solution a little: start from the last one.
  if (ok) round.start_camera = current.camera;
  return round;
}

// The MAP prior and the noise weights: a first quiet solve estimates the annotation's noise
// from its residuals, which sets the prior's weight (and the extra lines') for the next
// solve; the last of options.noise_rounds such solves is the one the observers see.
bool SolveWithNoiseWeights(const CalibrationOptions& options, const CoordinateFrame& frame,
                           int width, int height, CalibrationSummary* summary) {
  CalibrationOptions round = options;
  round.observers.clear();
  round.focal_prior_sigma = 0.0;
  CalibrationSummary current;
  bool ok = SolveFrame(round, frame, width, height, &current);
  std::vector<std::string> notes;
  for (int k = 0; k < options.noise_rounds && !Stopped(current); ++k) {
    round = NoiseWeighted(options, round, current, ok, &notes);
    // The reweighted rounds judge f's uncertainty with the user's prior width (only the
    // first, plain solve runs without it): a prior-only f's interval is that prior's.
    round.focal_prior_sigma = options.focal_prior_sigma;
    if (k + 1 == options.noise_rounds) round.observers = options.observers;
    ok = SolveFrame(round, frame, width, height, &current);
  }
  *summary = current;
  for (const std::string& note : notes) summary->warnings.push_back(note);
  return ok;
}

// The outline of a polygon sampled about every pixel.
std::vector<Eigen::Vector2d> SampledOutline(const Polygon2d& polygon) {
  std::vector<Eigen::Vector2d> outline;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d a = polygon[k], b = polygon[(k + 1) % polygon.size()];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
    for (int s = 0; s < steps; ++s) outline.push_back(a + (b - a) * (double(s) / steps));
  }
  return outline;
}

// A grouped hexagon edge as a line when the outline supports it: at least
// silhouette_min_coverage of its 1 px bins hold an outline point within
// silhouette_max_fit_px of its line. The hexagon's corners are outline vertices, off the true
// edge by the outline's own error: the line is the total-least-squares fit of the supporting
// outline points (away from the corners), its ends the corners projected onto it.
std::optional<Segment2d> SupportedEdge(const CalibrationOptions& options,
                                       const internal::GroupedEdge& edge,
                                       const std::vector<Eigen::Vector2d>& outline) {
  const Eigen::Vector2d d = edge.to - edge.from;
  const double length = d.norm();
  if (edge.axis < 0 || length < options.silhouette_min_edge_px) return std::nullopt;
  const Eigen::Vector2d unit = d / length;
  const int bins = static_cast<int>(std::ceil(length));
  std::vector<char> supported(bins, 0);
  std::vector<Eigen::Vector2d> support;
  for (const Eigen::Vector2d& p : outline) {
    const Eigen::Vector2d q = p - edge.from;
    const double along = q.dot(unit);
    const double across = std::abs(q.x() * unit.y() - q.y() * unit.x());
    if (along < 0.0 || along >= length || across > options.silhouette_max_fit_px) continue;
    supported[std::min(bins - 1, static_cast<int>(along))] = 1;
    if (along > 0.1 * length && along < 0.9 * length) support.push_back(p);
  }
  const int count = static_cast<int>(std::count(supported.begin(), supported.end(), 1));
  if (count < options.silhouette_min_coverage * bins) return std::nullopt;
  return FitSegment(support, {edge.from, edge.to});
}

// Whether a quiet round's result with silhouette edges stands. Silhouette edges are guesses:
// only when they determine f, fit it (the box edges are straight lines through the vanishing
// points) and leave the object at a sane depth and f in [0.25, 4] * max(width, height).
bool AcceptSilhouetteRound(const CalibrationOptions& options, const CalibrationSummary& attempt,
                           int width, int height) {
  double worst = 0.0;
  for (double rms : attempt.residuals.line_rms_px) worst = std::max(worst, rms);
  const double depth = attempt.camera.Depth(Eigen::Vector3d::Zero());
  return attempt.focal_determined && worst <= 2.0 * options.silhouette_max_fit_px &&
         depth > 1e-6 * attempt.camera.translation.norm() && depth > 0.0 &&
         attempt.camera.focal >= 0.25 * std::max(width, height) &&
         attempt.camera.focal <= 4.0 * std::max(width, height);
}

// What the quiet silhouette rounds found: the last accepted camera and its edges.
struct SilhouetteSearch {
  Camera camera;  // the last accepted quiet camera (the plain one when none was)
  Lines lines;    // the accepted edges (empty when none)
  bool found = false;
  std::vector<std::string> notes;
  std::optional<CalibrationSummary> stopped;  // a round a stop ended
};

// The quiet rounds, from the plain quiet solution: group the silhouette edges by the current
// camera's vanishing points (a loose tolerance first, as f may be the prior's; tighter as the
// camera improves), calibrate with them, accept or stop.
SilhouetteSearch FindSilhouetteEdges(const CalibrationOptions& quiet, const CalibrationInput& input,
                                     const std::array<bool, 3>& needed,
                                     const CalibrationSummary& plain) {
  SilhouetteSearch search;
  search.camera = plain.camera;
  for (int round = 0; round < quiet.silhouette_rounds; ++round) {
    const double tolerance = (round == 0 ? 6.0 : round == 1 ? 3.0 : 2.0) * M_PI / 180.0;
    Lines lines = internal::SilhouetteLines(quiet, input.silhouettes, search.camera, tolerance);
    // An axis's silhouette lines count only in twos or more: with the axis segment they are
    // then three lines through one vanishing point, one more than it needs, so a wrong edge
    // shows in the residuals instead of bending the camera silently.
    for (int i = 0; i < 3; ++i) {
      if (!needed[i] || lines[i].size() < 2) lines[i].clear();
    }
    if (!HasLines(lines)) break;
    CalibrationOptions with_lines = quiet;
    with_lines.extra_lines = lines;
    // The first round searches from scratch (the edges may move f to another basin); later
    // rounds only regroup, and start from the last camera.
    if (round > 0) with_lines.start_camera = search.camera;
    CalibrationSummary attempt;
    if (!internal::CalibrateFrame(with_lines, input.frame, input.width, input.height, &attempt)) {
      if (Stopped(attempt)) search.stopped = attempt;
      break;
    }
    if (!AcceptSilhouetteRound(quiet, attempt, input.width, input.height)) {
      search.notes.push_back(
          "silhouettes: edges rejected (they do not determine f or do not "
          "fit a common vanishing point)");
      break;
    }
    search.camera = attempt.camera;
    search.lines = lines;
    search.found = true;
  }
  return search;
}

}  // namespace

std::string ToString(FocalSource source) {
  if (source == FocalSource::kPrior) return "prior";
  std::string text;
  for (auto [cue, name] :
       {std::pair<FocalSource, const char*>{FocalSource::kVanishingPoints, "vanishing_points"},
        {FocalSource::kCircles, "circles"},
        {FocalSource::kSilhouettes, "silhouettes"},
        {FocalSource::kFixed, "fixed"}}) {
    if (HasCue(source, cue)) text += (text.empty() ? "" : "+") + std::string(name);
  }
  return text;
}

bool FocalSourceFromString(const std::string& name, FocalSource* source) {
  FocalSource parsed = FocalSource::kPrior;
  if (name != "prior") {
    std::stringstream stream(name);
    std::string cue;
    while (std::getline(stream, cue, '+')) {
      bool known = false;
      for (FocalSource flag : {FocalSource::kVanishingPoints, FocalSource::kCircles,
                               FocalSource::kSilhouettes, FocalSource::kFixed}) {
        if (cue == ToString(flag)) {
          parsed = parsed | flag;
          known = true;
        }
      }
      if (!known) return false;
    }
    if (parsed == FocalSource::kPrior) return false;  // "" or "+"
  }
  *source = parsed;
  return true;
}

namespace internal {

bool CalibrateFrame(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
                    int height, CalibrationSummary* summary) {
  assert(summary != nullptr && "CalibrateFrame needs a summary to write to");
  std::string why;
  if (!options.IsValid(&why)) return FailOnOptions(why, summary);
  if (!options.hold_focal && options.focal_prior_sigma > 0.0) {
    return SolveWithNoiseWeights(options, frame, width, height, summary);
  }
  return SolveFrame(options, frame, width, height, summary);
}

std::array<std::vector<Segment2d>, 3> SilhouetteLines(const CalibrationOptions& options,
                                                      const std::vector<Polygon2d>& silhouettes,
                                                      const Camera& camera,
                                                      double tolerance_rad) {
  Lines lines;
  for (const Polygon2d& silhouette : silhouettes) {
    if (silhouette.size() < 3) continue;
    const Polygon2d hexagon = ApproximatePolygon(silhouette, 6);
    const double hexagon_area = std::abs(SignedArea(hexagon));
    if (!(hexagon_area > 0.0) ||
        std::abs(SignedArea(silhouette)) < options.silhouette_box_like * hexagon_area) {
      continue;  // not box-like
    }
    const std::vector<Eigen::Vector2d> outline = SampledOutline(silhouette);
    Lines own;
    for (const GroupedEdge& edge : GroupEdgesByVanishingPoint(hexagon, camera, tolerance_rad)) {
      if (const std::optional<Segment2d> line = SupportedEdge(options, edge, outline)) {
        own[edge.axis].push_back(*line);
      }
    }
    // A box's outline shows straight edges of at least two axes; a lone pair of straight
    // sides (a pole, a cup, a tapered cylinder whose sides meet at its apex, not at a
    // vanishing point) is not evidence of a box.
    int axes = 0;
    for (int i = 0; i < 3; ++i) axes += own[i].empty() ? 0 : 1;
    if (axes < 2) continue;
    for (int i = 0; i < 3; ++i) lines[i].insert(lines[i].end(), own[i].begin(), own[i].end());
  }
  return lines;
}

}  // namespace internal

CoordinateFrame UndistortedFrame(const CoordinateFrame& frame, const Camera& camera) {
  CoordinateFrame out = frame;
  auto undistort = [&](Eigen::Vector2d* p) { *p = camera.Undistort(*p); };
  auto segment = [&](Segment2d* s) {
    undistort(&s->from);
    undistort(&s->to);
  };
  undistort(&out.origin);
  undistort(&out.up);
  for (int i = 0; i < 3; ++i) {
    segment(&out.axes[i]);
    for (Segment2d& line : out.parallel[i]) segment(&line);
    for (auto& circle : out.circles[i]) {
      for (Eigen::Vector2d& p : circle) undistort(&p);
    }
  }
  return out;
}

CalibrationInput CalibrationInputOf(const ImageObject& object) {
  CalibrationInput input;
  input.frame = object.frame;
  for (const Component& component : object.components) {
    input.silhouettes.push_back(component.silhouette);
  }
  input.width = object.image.width;
  input.height = object.image.height;
  return input;
}

namespace {

// Calibrate on a pinhole annotation (options.distortion is not looked at).
bool CalibratePinhole(const CalibrationOptions& options, const CalibrationInput& input,
                      CalibrationSummary* summary) {
  const CoordinateFrame& frame = input.frame;
  std::array<bool, 3> needed{};
  for (int i = 0; i < 3; ++i)
    needed[i] = frame.parallel[i].size() < 2 || options.extra_lines_all_axes;
  const bool any_needed = needed[0] || needed[1] || needed[2];
  if (options.hold_focal || !options.use_silhouettes || input.silhouettes.empty() || !any_needed) {
    return internal::CalibrateFrame(options, frame, input.width, input.height, summary);
  }
  // The rounds that group edges are quiet and plain (no observers, no noise reweighting);
  // the final calibration, with the edges found or without, is the full one.
  CalibrationOptions quiet = options;
  quiet.observers.clear();
  quiet.focal_prior_sigma = 0.0;
  quiet.max_focal_relative_sigma = 0.0;  // the rounds judge f as before the interval existed
  CalibrationSummary plain;
  if (!internal::CalibrateFrame(quiet, frame, input.width, input.height, &plain)) {
    if (Stopped(plain)) return *summary = plain, false;
    return internal::CalibrateFrame(options, frame, input.width, input.height, summary);
  }
  SilhouetteSearch search = FindSilhouetteEdges(quiet, input, needed, plain);
  if (search.stopped) return *summary = *search.stopped, false;
  CalibrationOptions final_options = options;
  final_options.start_camera = search.camera;
  if (search.found) final_options.extra_lines = search.lines;
  bool ok = internal::CalibrateFrame(final_options, frame, input.width, input.height, summary);
  if (Stopped(*summary)) return false;
  if (!ok && search.found) {
    // The edges' full calibration failed where their quiet one did not: without them.
    search.notes.push_back(
        "silhouettes: the final calibration with the edges failed; without "
        "them");
    final_options = options;
    final_options.start_camera = plain.camera;
    search.found = false;
    ok = internal::CalibrateFrame(final_options, frame, input.width, input.height, summary);
  }
  for (const std::string& note : search.notes) summary->warnings.push_back(note);
  if (search.found) {
    summary->warnings.push_back("silhouettes: " + std::to_string(search.lines[0].size()) + " x, " +
                                std::to_string(search.lines[1].size()) + " y, " +
                                std::to_string(search.lines[2].size()) +
                                " z edges of box-like silhouettes used as lines");
  }
  return ok;
}

bool HasDistortion(const std::array<double, 5>& distortion) {
  Camera lens;
  lens.distortion = distortion;
  return lens.HasDistortion();
}

// Every point of the annotation through camera.Undistort (the camera's f normalises).
CalibrationInput Undistorted(const CalibrationInput& input, const Camera& camera) {
  CalibrationInput out = input;
  out.frame = UndistortedFrame(input.frame, camera);
  for (Polygon2d& silhouette : out.silhouettes) {
    for (Eigen::Vector2d& p : silhouette) p = camera.Undistort(p);
  }
  return out;
}

// With a lens's distortion: the annotation undistorted with the current f, calibrated, again
// with the new f, until f settles (1e-6 relative) or distortion_rounds; the rounds quiet, the
// observers on the last. A held f needs one round.
bool CalibrateDistorted(const CalibrationOptions& options, const CalibrationInput& input,
                        CalibrationSummary* summary) {
  CalibrationOptions quiet = options;
  quiet.observers.clear();
  Camera lens;
  lens.width = input.width;
  lens.height = input.height;
  lens.distortion = options.distortion;
  if (options.hold_focal) {
    lens.focal = options.focal_prior;
  } else {
    CalibrationSummary raw;  // the first f: the raw annotation's
    if (!CalibratePinhole(quiet, input, &raw)) {
      if (Stopped(raw)) return *summary = raw, false;
      return CalibratePinhole(options, input, summary);
    }
    lens.focal = raw.camera.focal;
  }
  int rounds = 1;
  for (; rounds < options.distortion_rounds && !options.hold_focal; ++rounds) {
    CalibrationSummary attempt;
    if (!CalibratePinhole(quiet, Undistorted(input, lens), &attempt)) {
      if (Stopped(attempt)) return *summary = attempt, false;
      break;
    }
    const double change = std::abs(attempt.camera.focal / lens.focal - 1.0);
    lens.focal = attempt.camera.focal;
    if (change < 1e-6) break;
  }
  const bool ok = CalibratePinhole(options, Undistorted(input, lens), summary);
  if (Stopped(*summary)) return false;
  summary->distortion_corrected = true;
  summary->camera.distortion = options.distortion;
  summary->warnings.push_back(
      Format("lens distortion k1 %.4g, k2 %.4g, p1 %.4g", options.distortion[0],
             options.distortion[1], options.distortion[2]) +
      Format(", p2 %.4g, k3 %.4g: the annotation undistorted with f = ", options.distortion[3],
             options.distortion[4]) +
      Format("%.2f px (%.0f rounds)", lens.focal, rounds));
  return ok;
}

}  // namespace

bool Calibrate(const CalibrationOptions& options, const CalibrationInput& input,
               CalibrationSummary* summary) {
  assert(summary != nullptr && "Calibrate needs a summary to write to");
  std::string why;
  if (!options.IsValid(&why)) return FailOnOptions(why, summary);
  const bool ok = HasDistortion(options.distortion) ? CalibrateDistorted(options, input, summary)
                                                    : CalibratePinhole(options, input, summary);
  if (!Stopped(*summary)) return ok;
  summary->solve.message =
      "stopped on request (Cancel, Ctrl-C or an observer's stop): no camera was calibrated";
  summary->warnings.clear();
  return false;
}

void CheckCoordinateFrame(const CalibrationOptions& options, const CoordinateFrame& frame,
                          int width, int height, std::vector<std::string>* warnings) {
  std::vector<std::string> ignored;
  CheckFrame(options, frame, width, height, warnings != nullptr ? warnings : &ignored);
}

std::vector<FocalValleyPoint> FocalValley(const CalibrationOptions& options,
                                          const CoordinateFrame& frame, int width, int height,
                                          const std::vector<double>& focals) {
  std::vector<std::string> warnings;
  const CheckedInput input = CheckFrame(options, frame, width, height, &warnings);
  const Lines extra = UsedExtraLines(options, input);
  CalibrationProblem p(options, frame, input.parallel, extra, input.circles, width, height, 1.0,
                       false);
  p.HoldFocal(true);
  const ceres::Solver::Options solver_options = SolverOptions(20);
  std::vector<FocalValleyPoint> valley;
  for (double f : focals) {
    FocalValleyPoint point;
    point.focal = f;
    point.frame_cost = point.line_cost = std::numeric_limits<double>::infinity();
    if (f > 0.0 && std::isfinite(f)) {
      const std::vector<Start> starts = RankStarts(&p, {f}, frame);
      for (int k = 0; k < std::min<int>(2, starts.size()); ++k) {
        p.SetStart(starts[k].camera);
        p.problem.Solve(solver_options, "focal_valley", options.source, {});
        std::vector<double> terms;
        const double cost = p.Cost(&terms);
        const double cue_cost = terms[p.lines_term] + terms[p.circles_term];
        if (std::isfinite(cost) && p.Get().Depth(Eigen::Vector3d::Zero()) > 0.0 &&
            terms[p.frame_term] + cue_cost < point.frame_cost + point.line_cost) {
          point.frame_cost = terms[p.frame_term];
          point.line_cost = cue_cost;
          point.valid = true;
        }
      }
    }
    if (!point.valid) point.frame_cost = point.line_cost = 0.0;  // no NaN/inf in outputs
    valley.push_back(point);
  }
  return valley;
}

// ---------------------------------------------------------------------------------------

namespace internal {

std::vector<Camera> ClosedFormCameras(const CoordinateFrame& frame, double focal, int width,
                                      int height) {
  Camera base;
  base.focal = focal;
  base.width = width;
  base.height = height;
  const Eigen::Matrix3d k = base.K();
  std::array<Eigen::Vector3d, 3> n;
  for (int i = 0; i < 3; ++i) n[i] = (k.transpose() * LineThrough(frame.axes[i])).normalized();
  // Orthonormal basis (p, q) of the plane orthogonal to n_3.
  Eigen::Vector3d p = n[2].unitOrthogonal();
  const Eigen::Vector3d q = n[2].cross(p);
  const double a1 = p.dot(n[0]), b1 = q.dot(n[0]), a2 = p.dot(n[1]), b2 = q.dot(n[1]);
  const double n12 = n[0].dot(n[1]);
  // (r3 . n1)(r3 . n2) - n1 . n2 = 0 with r3 = cos(th) p + sin(th) q:
  //   A c^2 + B c s + C s^2 = 0  <=>  (A+C)/2 + (A-C)/2 cos(2th) + B/2 sin(2th) = 0.
  const double A = a1 * a2 - n12, B = a1 * b2 + a2 * b1, C = b1 * b2 - n12;
  const double amplitude = std::hypot(0.5 * (A - C), 0.5 * B);
  std::vector<double> angles;
  if (amplitude < 1e-12) {
    for (int s = 0; s < 8; ++s) angles.push_back(s * M_PI / 4.0);  // degenerate: sample
  } else {
    const double phi = std::atan2(0.5 * B, 0.5 * (A - C));
    const double alpha = std::acos(std::clamp(-0.5 * (A + C) / amplitude, -1.0, 1.0));
    for (double two_theta : {phi + alpha, phi - alpha}) {
      angles.push_back(0.5 * two_theta);
      angles.push_back(0.5 * two_theta + M_PI);
    }
  }
  const Eigen::Matrix3d k_inv = k.inverse();
  const Eigen::Vector3d o_ray = k_inv * Eigen::Vector3d(frame.origin.x(), frame.origin.y(), 1.0);
  const Eigen::Vector3d up_ray = k_inv * Eigen::Vector3d(frame.up.x(), frame.up.y(), 1.0);
  std::vector<Camera> cameras;
  for (double theta : angles) {
    const Eigen::Vector3d r3 = std::cos(theta) * p + std::sin(theta) * q;
    Eigen::Vector3d r1 = r3.cross(n[0]);
    if (r1.norm() < 1e-12) continue;
    r1.normalize();
    for (double sign : {1.0, -1.0}) {
      Eigen::Matrix3d rotation;
      rotation.col(0) = sign * r1;
      rotation.col(2) = r3;
      rotation.col(1) = r3.cross(sign * r1);
      Camera camera = base;
      camera.euler_zyx = EulerZYXFromRotation(rotation);
      // Sign-awareness: each projected axis points along its drawn direction.
      bool along = true;
      for (int i = 0; i < 3; ++i) {
        along &= AxisImageDirection(camera, i, frame.axes[i].from)
                     .dot(frame.axes[i].direction()) > 0.0;
      }
      if (!along) continue;
      // lambda o_ray + r3 = mu up_ray (least squares), lambda, mu > 0: both in front.
      Eigen::Matrix<double, 3, 2> m;
      m.col(0) = o_ray;
      m.col(1) = -up_ray;
      const Eigen::Vector2d lambda_mu = m.colPivHouseholderQr().solve(-r3);
      if (!(lambda_mu[0] > 0.0 && lambda_mu[1] > 0.0)) continue;
      camera.translation = lambda_mu[0] * o_ray;
      if (camera.IsFinite()) cameras.push_back(camera);
    }
  }
  return cameras;
}

bool FocalFromVanishingPoints(const std::array<std::vector<Segment2d>, 3>& lines,
                              const CoordinateFrame& frame, int width, int height,
                              double* focal, std::vector<std::string>* notes) {
  const Eigen::Vector2d c(0.5 * width, 0.5 * height);
  const double scale = std::max(width, height);
  std::array<VanishingPoint, 3> vps;
  std::array<bool, 3> have{};
  for (int i = 0; i < 3; ++i) {
    if (lines[i].empty()) continue;
    std::vector<Segment2d> segments = lines[i];
    segments.push_back(frame.axes[i]);  // the axis line also passes through the VP
    have[i] = EstimateVanishingPoint(segments, c, scale, &vps[i]) && vps[i].finite;
  }
  std::vector<double> focals;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      double f = 0.0;
      if (have[i] && have[j] && FocalFromOrthogonalPair(vps[i].point, vps[j].point, c, &f)) {
        focals.push_back(f);
      } else if (have[i] && have[j]) {
        notes->push_back(std::string("vanishing points of ") + kAxisLetters[i] + " and " +
                         kAxisLetters[j] +
                         " give no real f or are badly conditioned (a vanishing point beyond " +
                         Format("%.0f f", internal::kMaxVanishingDistanceRatio) +
                         " from the centre); pair ignored for the start");
      }
    }
  }
  if (focals.empty()) return false;
  std::sort(focals.begin(), focals.end());
  *focal = focals[focals.size() / 2];  // median: one bad pair of three does not decide
  return true;
}

}  // namespace internal
}  // namespace viewaware
