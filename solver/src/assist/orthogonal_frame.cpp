// Mutually orthogonal vanishing points (a "Manhattan" frame): hypotheses from two pairs of
// segments (each pair's lines meet at one point; f from f^2 = -(v1 - c).(v2 - c), the third
// point from the cross product of the two directions), scored by every segment's best point,
// refined by Levenberg-Marquardt on the three directions and f.
#include <algorithm>
#include <cmath>
#include <limits>

#include "assist/vanishing_internal.h"
#include "core/vanishing_points.h"
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace viewaware::internal {
namespace {

constexpr double kMaxGuessSkewDeg = 10.0;  // with f held: two directions this near 90 deg
constexpr int kRefineRounds = 2;           // inlier assignments, each followed by a refinement
constexpr int kSolverIterations = 12;      // Levenberg-Marquardt iterations per refinement

Eigen::Vector3d LineOf(const LineSegment& segment) {
  return LineThrough(Segment2d{segment.from, segment.to});
}

Eigen::Vector3d Direction(const Eigen::Vector3d& point_h, const Eigen::Vector2d& c, double f) {
  return Eigen::Vector3d((point_h.x() - c.x() * point_h.z()) / f,
                         (point_h.y() - c.y() * point_h.z()) / f, point_h.z())
      .normalized();
}

// f for two points of orthogonal directions: from f^2 = -(v1 - c).(v2 - c) when both are
// finite, give a plausible f and lie within max_vanishing_distance f of the centre (*fixed =
// false); else the given f or the guess, held (*fixed = true): FrameFromPoints then tests
// whether the two directions can be orthogonal with it.
void FocalFor(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2,
              const GroupingGeometry& geometry, double* focal, bool* fixed) {
  const VanishingPointOptions& options = *geometry.options;
  const Eigen::Vector2d& c = geometry.principal_point;
  *fixed = true;
  *focal = geometry.FocalGuess();
  Eigen::Vector2d p1, p2;
  double f = 0.0;
  if (options.focal_px || !geometry.Finite(v1, &p1) || !geometry.Finite(v2, &p2) ||
      !FocalFromOrthogonalPair(p1, p2, c, &f, options.max_vanishing_distance) ||
      !geometry.PlausibleFocal(f)) {
    return;
  }
  *focal = f;
  *fixed = false;
}

// The frame of two points (homogeneous pixels) of orthogonal directions; false when they
// cannot be (with f held, their directions more than kMaxGuessSkewDeg off 90 degrees).
bool FrameFromPoints(const Eigen::Vector3d& v1, const Eigen::Vector3d& v2,
                     const GroupingGeometry& geometry, OrthogonalFrame* frame) {
  FocalFor(v1, v2, geometry, &frame->focal, &frame->focal_fixed);
  const Eigen::Vector2d& c = geometry.principal_point;
  const Eigen::Vector3d d1 = Direction(v1, c, frame->focal);
  Eigen::Vector3d d2 = Direction(v2, c, frame->focal);
  if (std::abs(d1.dot(d2)) > std::sin(kMaxGuessSkewDeg * M_PI / 180.0)) return false;
  d2 = (d2 - d2.dot(d1) * d1).normalized();
  frame->directions.col(0) = d1;
  frame->directions.col(1) = d2;
  frame->directions.col(2) = d1.cross(d2);
  return true;
}

// Each segment's best point's score, summed.
double FrameScore(const std::vector<LineSegment>& segments, const OrthogonalFrame& frame,
                  const GroupingGeometry& geometry) {
  std::array<Eigen::Vector3d, 3> points;
  for (int i = 0; i < 3; ++i) points[i] = frame.Point(i, geometry.principal_point);
  const double threshold = geometry.options->inlier_distance_px;
  double score = 0.0;
  for (const LineSegment& segment : segments) {
    double best = 0.0;
    for (const Eigen::Vector3d& point : points) {
      best = std::max(best, SegmentScore(segment, point, threshold));
    }
    score += best;
  }
  return score;
}

std::array<std::vector<int>, 3> FrameInliers(const std::vector<LineSegment>& segments,
                                             const OrthogonalFrame& frame,
                                             const GroupingGeometry& geometry) {
  std::array<std::vector<int>, 3> inliers;
  for (int s = 0; s < static_cast<int>(segments.size()); ++s) {
    int best = -1;
    double best_residual = geometry.options->inlier_distance_px;
    for (int i = 0; i < 3; ++i) {
      const double residual =
          VanishingResidual(segments[s], frame.Point(i, geometry.principal_point));
      if (residual <= best_residual) {
        best = i;
        best_residual = residual;
      }
    }
    if (best >= 0) inliers[best].push_back(s);
  }
  return inliers;
}

// The frame after a small rotation (rotation vector, camera frame) and a log-scale of f.
OrthogonalFrame Perturbed(const OrthogonalFrame& frame, const Eigen::Vector4d& step) {
  OrthogonalFrame out = frame;
  const Eigen::Vector3d rotation = step.head<3>();
  if (rotation.norm() > 0.0) {
    out.directions = Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix() *
                     frame.directions;
  }
  if (!frame.focal_fixed) out.focal = frame.focal * std::exp(step[3]);
  return out;
}

// Weighted residuals of every inlier against its point.
Eigen::VectorXd FrameResiduals(const std::vector<LineSegment>& segments,
                               const std::array<std::vector<int>, 3>& inliers,
                               const OrthogonalFrame& frame, const GroupingGeometry& geometry) {
  std::vector<double> residuals;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d point = frame.Point(i, geometry.principal_point);
    for (int s : inliers[i]) {
      residuals.push_back(std::sqrt(segments[s].weight) * VanishingResidual(segments[s], point));
    }
  }
  return Eigen::Map<Eigen::VectorXd>(residuals.data(), residuals.size());
}

// d residuals / d (rotation, log f) by forward differences: `parameters` columns (3: f held).
Eigen::MatrixXd FrameJacobian(const std::vector<LineSegment>& segments,
                              const std::array<std::vector<int>, 3>& inliers,
                              const GroupingGeometry& geometry, const OrthogonalFrame& frame,
                              const Eigen::VectorXd& residuals, int parameters) {
  constexpr double kStep = 1e-6;
  OrthogonalFrame free = frame;
  free.focal_fixed = false;
  Eigen::MatrixXd jacobian(residuals.size(), parameters);
  for (int p = 0; p < parameters; ++p) {
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    step[p] = kStep;
    jacobian.col(p) =
        (FrameResiduals(segments, inliers, Perturbed(free, step), geometry) - residuals) / kStep;
  }
  return jacobian;
}

// Levenberg-Marquardt on (rotation, log f), f held when fixed.
void RefineFrame(const std::vector<LineSegment>& segments,
                 const std::array<std::vector<int>, 3>& inliers, const GroupingGeometry& geometry,
                 OrthogonalFrame* frame) {
  const int parameters = frame->focal_fixed ? 3 : 4;
  double damping = 1e-3;
  Eigen::VectorXd residuals = FrameResiduals(segments, inliers, *frame, geometry);
  for (int iteration = 0; iteration < kSolverIterations && residuals.size() > parameters;
       ++iteration) {
    const Eigen::MatrixXd jacobian =
        FrameJacobian(segments, inliers, geometry, *frame, residuals, parameters);
    Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    normal.diagonal() *= 1.0 + damping;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    step.head(parameters) = -normal.ldlt().solve(jacobian.transpose() * residuals);
    const OrthogonalFrame candidate = Perturbed(*frame, step);
    const Eigen::VectorXd candidate_residuals =
        FrameResiduals(segments, inliers, candidate, geometry);
    if (candidate_residuals.squaredNorm() < residuals.squaredNorm() &&
        (frame->focal_fixed || geometry.PlausibleFocal(candidate.focal))) {
      *frame = candidate;
      residuals = candidate_residuals;
      damping = std::max(1e-9, damping * 0.1);
    } else {
      damping *= 10.0;
    }
  }
}

// The standard deviation of log f (f's relative one) from the residuals' scatter and the
// Jacobian (first order); infinite when f is held or not determined.
double FocalRelativeSigma(const std::vector<LineSegment>& segments,
                          const std::array<std::vector<int>, 3>& inliers,
                          const GroupingGeometry& geometry, const OrthogonalFrame& frame) {
  const Eigen::VectorXd residuals = FrameResiduals(segments, inliers, frame, geometry);
  if (frame.focal_fixed || residuals.size() <= 4) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd jacobian = FrameJacobian(segments, inliers, geometry, frame, residuals, 4);
  const double variance = residuals.squaredNorm() / (residuals.size() - 4);
  const Eigen::Matrix4d normal = jacobian.transpose() * jacobian;
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(normal);
  if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();
  return std::sqrt(variance * lu.inverse()(3, 3));
}

int SupportedPoints(const std::array<std::vector<int>, 3>& inliers, int min_segments) {
  int supported = 0;
  for (const auto& points : inliers) supported += static_cast<int>(points.size()) >= min_segments;
  return supported;
}

// The best-scoring hypothesis from two weighted-random pairs of segments each time.
bool BestHypothesis(const std::vector<LineSegment>& segments, const GroupingGeometry& geometry,
                    std::mt19937_64* random, OrthogonalFrame* best) {
  std::vector<double> weights;
  for (const LineSegment& segment : segments) weights.push_back(segment.weight);
  std::discrete_distribution<int> pick(weights.begin(), weights.end());
  double best_score = 0.0;
  for (int iteration = 0; iteration < geometry.options->orthogonal_iterations; ++iteration) {
    const int a = pick(*random), b = pick(*random), c = pick(*random), d = pick(*random);
    if (a == b || c == d) continue;
    const Eigen::Vector3d v1 = LineOf(segments[a]).cross(LineOf(segments[b]));
    const Eigen::Vector3d v2 = LineOf(segments[c]).cross(LineOf(segments[d]));
    OrthogonalFrame frame;
    if (!(v1.norm() > 1e-12 && v2.norm() > 1e-12) ||
        !FrameFromPoints(v1.normalized(), v2.normalized(), geometry, &frame)) {
      continue;
    }
    const double score = FrameScore(segments, frame, geometry);
    if (score > best_score) {
      best_score = score;
      *best = frame;
    }
  }
  return best_score > 0.0;
}

}  // namespace

Eigen::Vector3d OrthogonalFrame::Point(int i, const Eigen::Vector2d& principal_point) const {
  const Eigen::Vector3d& d = directions.col(i);
  return Eigen::Vector3d(focal * d.x() + principal_point.x() * d.z(),
                         focal * d.y() + principal_point.y() * d.z(), d.z())
      .normalized();
}

bool FindOrthogonalFrame(const std::vector<LineSegment>& segments, const GroupingGeometry& geometry,
                         std::mt19937_64* random, OrthogonalFrame* frame,
                         std::array<std::vector<int>, 3>* inliers) {
  if (segments.size() < 4 || !BestHypothesis(segments, geometry, random, frame)) return false;
  for (int round = 0; round < kRefineRounds; ++round) {
    *inliers = FrameInliers(segments, *frame, geometry);
    RefineFrame(segments, *inliers, geometry, frame);
  }
  *inliers = FrameInliers(segments, *frame, geometry);
  frame->focal_relative_sigma = FocalRelativeSigma(segments, *inliers, geometry, *frame);
  return SupportedPoints(*inliers, geometry.options->min_segments) >= 2;
}

}  // namespace viewaware::internal
