// Private: the cost functors of coordinate-frame calibration. Parameter blocks: focal[1]
// (pixels), euler_zyx[3] (radians, R = Rz(a) Ry(b) Rx(c)), translation[3]. The principal point
// (u, v) is a constant. Every residual is in pixels. Circle points (CirclePointCost) add a
// circle[3] block per annotated circle.
//
// Axis and line residuals use the image direction of world axis i at an image point p:
//   d_i(p) = (K r_i)_xy - p (r_i)_z,
// the direction in which the image of a point in front of the camera moves when the point
// moves along +e_i (the derivative of the projection, up to a positive factor). d_i(p) is
// parallel to the image line through p and the vanishing point K r_i, so "d_i(from) parallel
// to the drawn segment" is the paper's l_i . (M e_i) = 0 for a segment through `from`; its
// sign is what makes the axis residual sign-aware (the projected axis points toward the drawn
// second point, not away). Deviation from the paper: A.1 writes the algebraic l_i . (K r_i),
// which is neither in pixels nor sign-aware; its value is reported (EvaluateA1Equations).
#pragma once

#include <ceres/ceres.h>
#include <ceres/dynamic_autodiff_cost_function.h>

#include <Eigen/Core>
#include <cmath>
#include <utility>
#include <vector>

namespace viewaware::internal {

// R = Rz(a) Ry(b) Rx(c), row-major r[row][col]; column i is world axis i in the camera frame.
template <typename T>
void RotationFromEuler(const T* abc, T r[3][3]) {
  using std::cos;
  using std::sin;
  const T ca = cos(abc[0]), sa = sin(abc[0]);
  const T cb = cos(abc[1]), sb = sin(abc[1]);
  const T cc = cos(abc[2]), sc = sin(abc[2]);
  r[0][0] = ca * cb;
  r[1][0] = sa * cb;
  r[2][0] = -sb;
  r[0][1] = ca * sb * sc - sa * cc;
  r[1][1] = ca * cc + sa * sb * sc;
  r[2][1] = cb * sc;
  r[0][2] = sa * sc + ca * sb * cc;
  r[1][2] = sa * sb * cc - ca * sc;
  r[2][2] = cb * cc;
}

// Pixel of a world point: residual = projection - observed (2 residuals).
struct PointReprojectionCost {
  PointReprojectionCost(const Eigen::Vector3d& point_in_world, const Eigen::Vector2d& pixel,
                        const Eigen::Vector2d& principal_point)
      : point_in_world_(point_in_world), pixel_(pixel), principal_point_(principal_point) {}

  template <typename T>
  bool operator()(const T* focal, const T* euler, const T* translation, T* residual) const {
    T r[3][3];
    RotationFromEuler(euler, r);
    T p[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = r[k][0] * point_in_world_.x() + r[k][1] * point_in_world_.y() +
             r[k][2] * point_in_world_.z() + translation[k];
    }
    residual[0] = focal[0] * p[0] / p[2] + principal_point_.x() - pixel_.x();
    residual[1] = focal[0] * p[1] / p[2] + principal_point_.y() - pixel_.y();
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Vector3d& point_in_world,
                                     const Eigen::Vector2d& pixel,
                                     const Eigen::Vector2d& principal_point) {
    return new ceres::AutoDiffCostFunction<PointReprojectionCost, 2, 1, 3, 3>(
        new PointReprojectionCost(point_in_world, pixel, principal_point));
  }

  Eigen::Vector3d point_in_world_;
  Eigen::Vector2d pixel_;
  Eigen::Vector2d principal_point_;
};

// A segment a -> b that is the image of a line parallel to world axis `axis`, with midpoint
// m = (a + b) / 2 and u the unit image direction d_i(m) (towards the vanishing point K r_i,
// finite or at infinity). The statistically sound (ML-style) residual of a segment whose two
// end points carry the same isotropic noise is the perpendicular distance of BOTH end points
// from the line through m and the vanishing point: r_a = u x (a - m), r_b = u x (b - m)
// (2 residuals, pixels; = -/+ (L/2) sin(angle)). The older form, the distance of b from the
// line through a, ignored the noise of a.
// kSigned = true (the axis segments, whose drawn direction matters): residual =
// (L / sqrt 2) (u - unit(b - a)), 2 residuals. Its squared norm is L^2 (1 - cos angle), which
// equals r_a^2 + r_b^2 = (L^2 / 2) sin^2(angle) to second order, but it is zero only when the
// projected axis points the drawn way (a reversed axis costs 2 L^2). kSigned = false (parallel
// lines, whose drawing direction means nothing): (r_a, r_b). Both are scaled by `weight`.
template <bool kSigned>
struct AxisDirectionCost {
  AxisDirectionCost(int axis, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                    const Eigen::Vector2d& principal_point, double weight)
      : axis_(axis), mid_(0.5 * (from + to)), principal_point_(principal_point) {
    const Eigen::Vector2d drawn = to - from;
    half_ = 0.5 * drawn * weight;  // b - m (scaled); a - m = -half_
    length_ = drawn.norm() * weight;
    drawn_unit_ = drawn.normalized();
  }

  template <typename T>
  bool operator()(const T* focal, const T* euler, T* residual) const {
    T r[3][3];
    RotationFromEuler(euler, r);
    const T rx = r[0][axis_], ry = r[1][axis_], rz = r[2][axis_];
    // (K r_i)_xy - mid * (r_i)_z with K's principal point.
    const T dx = focal[0] * rx + (principal_point_.x() - mid_.x()) * rz;
    const T dy = focal[0] * ry + (principal_point_.y() - mid_.y()) * rz;
    // Guarded norm: d = 0 only when the vanishing point sits on the midpoint (degenerate).
    const T norm = ceres::sqrt(dx * dx + dy * dy + T(1e-24));
    const T ux = dx / norm, uy = dy / norm;
    if constexpr (kSigned) {
      const double scale = length_ / std::sqrt(2.0);
      residual[0] = scale * (ux - drawn_unit_.x());
      residual[1] = scale * (uy - drawn_unit_.y());
    } else {
      const T across = ux * half_.y() - uy * half_.x();  // u x (b - m)
      residual[0] = -across;                             // u x (a - m)
      residual[1] = across;
    }
    return true;
  }

  static ceres::CostFunction* Create(int axis, const Eigen::Vector2d& from,
                                     const Eigen::Vector2d& to,
                                     const Eigen::Vector2d& principal_point, double weight) {
    return new ceres::AutoDiffCostFunction<AxisDirectionCost, 2, 1, 3>(
        new AxisDirectionCost(axis, from, to, principal_point, weight));
  }

  int axis_;
  Eigen::Vector2d mid_;
  Eigen::Vector2d principal_point_;
  Eigen::Vector2d half_;
  Eigen::Vector2d drawn_unit_;
  double length_ = 0.0;
};

using SignedAxisCost = AxisDirectionCost<true>;
using ParallelLineCost = AxisDirectionCost<false>;

// A point annotated on the image of a scene circle that lies in a plane perpendicular to
// world axis `axis` (a cup's rim: axis z). The circle's own parameters live on the plane
// w = 1 of the camera-centred, world-aligned frame (w the axis coordinate, (u, v) the next
// two axes in cyclic order): a pixel x back-projects to the world direction d = R^T K^-1 x,
// which meets that plane at P(x) = (d_u, d_v) / d_w. Every circle of the scene plane maps to
// a circle there (scaling about the camera centre, and the point reflection through it when
// the circle lies at w < 0, keep circles circles), so circle[3] = (centre_u, centre_v,
// radius) has no gauge, no sign and no depth; t plays no part. The residual is the Sampson
// (first-order geometric) distance in pixels of x from the imaged circle:
//   (|P(x) - centre| - radius) / |grad_x |P(x) - centre||,
// exact to first order in the point's offset, so the noise of a clicked rim point enters as
// it would for a point-to-ellipse distance. Fails (step rejected) when the ray is parallel
// to the plane: a circle seen edge-on, which images to a line and carries no information.
// The Sampson distance of one pixel, given R (r[row][col]) and the circle; false when the ray
// is parallel to the plane.
template <typename T>
bool CircleSampsonDistance(int axis, const Eigen::Vector2d& pixel,
                           const Eigen::Vector2d& principal_point, double weight, const T& focal,
                           const T r[3][3], const T* circle, T* residual) {
  const int w = axis, u = (axis + 1) % 3, v = (axis + 2) % 3;
  const T qx = (pixel.x() - principal_point.x()) / focal;
  const T qy = (pixel.y() - principal_point.y()) / focal;
  // d = R^T (qx, qy, 1); its derivatives along the pixel axes are rows 0 and 1 of R / f.
  T d[3];
  for (int k = 0; k < 3; ++k) d[k] = r[0][k] * qx + r[1][k] * qy + r[2][k];
  using std::abs;
  if (!(abs(d[w]) > T(1e-9))) return false;
  const T pu = d[u] / d[w], pv = d[v] / d[w];
  const T eu = pu - circle[0], ev = pv - circle[1];
  const T distance = ceres::sqrt(eu * eu + ev * ev + T(1e-30));
  T gradient[2];
  for (int j = 0; j < 2; ++j) {
    // dP/dx_j = (dd_u d_w - d_u dd_w) / d_w^2, with dd = R[j][.] / f.
    const T ddu = r[j][u] / focal, ddv = r[j][v] / focal, ddw = r[j][w] / focal;
    const T dpu = (ddu * d[w] - d[u] * ddw) / (d[w] * d[w]);
    const T dpv = (ddv * d[w] - d[v] * ddw) / (d[w] * d[w]);
    gradient[j] = (eu * dpu + ev * dpv) / distance;
  }
  const T gradient_norm =
      ceres::sqrt(gradient[0] * gradient[0] + gradient[1] * gradient[1] + T(1e-30));
  *residual = weight * (distance - circle[2]) / gradient_norm;
  return true;
}

// One point (1 residual).
struct CirclePointCost {
  CirclePointCost(int axis, const Eigen::Vector2d& pixel, const Eigen::Vector2d& principal_point,
                  double weight)
      : axis_(axis), pixel_(pixel), principal_point_(principal_point), weight_(weight) {}

  template <typename T>
  bool operator()(const T* focal, const T* euler, const T* circle, T* residual) const {
    T r[3][3];
    RotationFromEuler(euler, r);
    return CircleSampsonDistance(axis_, pixel_, principal_point_, weight_, focal[0], r, circle,
                                 residual);
  }

  static ceres::CostFunction* Create(int axis, const Eigen::Vector2d& pixel,
                                     const Eigen::Vector2d& principal_point, double weight) {
    return new ceres::AutoDiffCostFunction<CirclePointCost, 1, 1, 3, 3>(
        new CirclePointCost(axis, pixel, principal_point, weight));
  }

  int axis_;
  Eigen::Vector2d pixel_;
  Eigen::Vector2d principal_point_;
  double weight_;
};

// All points of one arc (one residual each) in one block: R is computed once per
// evaluation instead of once per point, and Ceres handles one block per arc (the demo
// dataset's calibration went from 14.6 to 11.1 ms per image).
struct CircleArcCost {
  CircleArcCost(int axis, std::vector<Eigen::Vector2d> pixels,
                const Eigen::Vector2d& principal_point, double weight)
      : axis_(axis), pixels_(std::move(pixels)), principal_point_(principal_point),
        weight_(weight) {}

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const T* focal = parameters[0];
    const T* euler = parameters[1];
    const T* circle = parameters[2];
    T r[3][3];
    RotationFromEuler(euler, r);
    for (size_t k = 0; k < pixels_.size(); ++k) {
      if (!CircleSampsonDistance(axis_, pixels_[k], principal_point_, weight_, focal[0], r,
                                 circle, &residuals[k])) {
        return false;
      }
    }
    return true;
  }

  static ceres::CostFunction* Create(int axis, const std::vector<Eigen::Vector2d>& pixels,
                                     const Eigen::Vector2d& principal_point, double weight) {
    // Stride 7 = all 1 + 3 + 3 parameters in one pass of the dual numbers.
    auto* cost = new ceres::DynamicAutoDiffCostFunction<CircleArcCost, 7>(
        new CircleArcCost(axis, pixels, principal_point, weight));
    cost->AddParameterBlock(1);
    cost->AddParameterBlock(3);
    cost->AddParameterBlock(3);
    cost->SetNumResiduals(static_cast<int>(pixels.size()));
    return cost;
  }

  int axis_;
  std::vector<Eigen::Vector2d> pixels_;
  Eigen::Vector2d principal_point_;
  double weight_;
};

// The weak focal prior: weight * (f - prior) / prior. Only resolves the gauge of f.
struct FocalPriorCost {
  FocalPriorCost(double prior, double weight) : prior_(prior), weight_(weight) {}

  template <typename T>
  bool operator()(const T* focal, T* residual) const {
    residual[0] = weight_ * (focal[0] - prior_) / prior_;
    return true;
  }

  static ceres::CostFunction* Create(double prior, double weight) {
    return new ceres::AutoDiffCostFunction<FocalPriorCost, 1, 1>(
        new FocalPriorCost(prior, weight));
  }

  double prior_;
  double weight_;
};

}  // namespace viewaware::internal
