// Private: the cost functors of §3.2, templated on T for automatic differentiation, each with
// a static Create(). Every cuboid is one parameter block of six doubles,
//   cuboid = [cx, cy, cz, log sx, log sy, log sz]   (world frame, sizes as logarithms),
// so sizes stay positive without bounds. Weights enter as sqrt(w) on the residuals, so a
// block's Ceres cost 0.5 |r|^2 is 0.5 * w * (the paper's squared distance).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "viewaware/geometry.h"

namespace viewaware {
struct ProxyFitOptions;
}  // namespace viewaware

namespace viewaware::internal {

// The Ceres settings of FitProxies (LM, dense QR, tolerances from the options); the observer
// benchmark solves with the same ones.
ceres::Solver::Options ProxyFitSolverOptions(const ProxyFitOptions& options);

constexpr int kCuboidParameters = 6;

inline void CuboidToParameters(const Cuboid& cuboid, double* p) {
  for (int a = 0; a < 3; ++a) {
    p[a] = cuboid.center[a];
    p[3 + a] = std::log(cuboid.size[a]);
  }
}

inline Cuboid CuboidFromParameters(const double* p) {
  Cuboid cuboid;
  for (int a = 0; a < 3; ++a) {
    cuboid.center[a] = p[a];
    cuboid.size[a] = std::exp(p[3 + a]);
  }
  return cuboid;
}

// Corner k (Cuboid::Corner numbering: bit 0 max x, bit 1 max y, bit 2 max z).
template <typename T>
void CuboidCorner(const T* center, const T* size, int k, T* corner) {
  for (int a = 0; a < 3; ++a) {
    const T half = T(0.5) * size[a];
    corner[a] = ((k >> a) & 1) ? center[a] + half : center[a] - half;
  }
}

// x = M X, dehomogenised ("normalised homogeneous coordinates").
template <typename T>
void ProjectPoint(const Eigen::Matrix<double, 3, 4>& m, const T* point, T* pixel) {
  T h[3];
  for (int r = 0; r < 3; ++r) {
    h[r] = T(m(r, 3));
    for (int c = 0; c < 3; ++c) h[r] += T(m(r, c)) * point[c];
  }
  pixel[0] = h[0] / h[2];
  pixel[1] = h[1] / h[2];
}

// Efitting of one cuboid: sqrt(wf) (M v_k - M v̄_k) for its 8 corners (16 residuals, in the
// image units of M: pixels for K [R | t], normalised coordinates for [R | t]).
struct CornerFittingCost {
  CornerFittingCost(const Eigen::Matrix<double, 3, 4>& m,
                    const std::array<Eigen::Vector2d, 8>& initial_corners_px, double sqrt_weight)
      : m_(m), target_(initial_corners_px), sqrt_weight_(sqrt_weight) {}

  template <typename T>
  bool operator()(const T* cuboid, T* residuals) const {
    const T size[3] = {exp(cuboid[3]), exp(cuboid[4]), exp(cuboid[5])};
    for (int k = 0; k < 8; ++k) {
      T corner[3], pixel[2];
      CuboidCorner(cuboid, size, k, corner);
      ProjectPoint(m_, corner, pixel);
      residuals[2 * k] = T(sqrt_weight_) * (pixel[0] - T(target_[k].x()));
      residuals[2 * k + 1] = T(sqrt_weight_) * (pixel[1] - T(target_[k].y()));
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Matrix<double, 3, 4>& m,
                                     const std::array<Eigen::Vector2d, 8>& initial_corners_px,
                                     double sqrt_weight) {
    return new ceres::AutoDiffCostFunction<CornerFittingCost, 16, kCuboidParameters>(
        new CornerFittingCost(m, initial_corners_px, sqrt_weight));
  }

  Eigen::Matrix<double, 3, 4> m_;
  std::array<Eigen::Vector2d, 8> target_;
  double sqrt_weight_;
};

// GlobReflection: sqrt(wu) dist(c_i, plane) for a coordinate plane (normal axis 0 = yz).
struct GlobReflectionCost {
  GlobReflectionCost(int normal_axis, double sqrt_weight)
      : axis_(normal_axis), sqrt_weight_(sqrt_weight) {}
  template <typename T>
  bool operator()(const T* cuboid, T* residual) const {
    residual[0] = T(sqrt_weight_) * cuboid[axis_];
    return true;
  }
  static ceres::CostFunction* Create(int normal_axis, double sqrt_weight) {
    return new ceres::AutoDiffCostFunction<GlobReflectionCost, 1, kCuboidParameters>(
        new GlobReflectionCost(normal_axis, sqrt_weight));
  }
  int axis_;
  double sqrt_weight_;
};

// OnGround: sqrt(wu) dist(v_k, xy) for the 4 corners of the bottom face (z = cz - sz / 2;
// all four are equal for an axis-aligned box, kept as four residuals as the paper sums them).
struct OnGroundCost {
  explicit OnGroundCost(double sqrt_weight) : sqrt_weight_(sqrt_weight) {}
  template <typename T>
  bool operator()(const T* cuboid, T* residuals) const {
    const T bottom = cuboid[2] - T(0.5) * exp(cuboid[5]);
    for (int k = 0; k < 4; ++k) residuals[k] = T(sqrt_weight_) * bottom;
    return true;
  }
  static ceres::CostFunction* Create(double sqrt_weight) {
    return new ceres::AutoDiffCostFunction<OnGroundCost, 4, kCuboidParameters>(
        new OnGroundCost(sqrt_weight));
  }
  double sqrt_weight_;
};

// Symmetry(i, j, p): sqrt(wp) (rf(c_i, p) - c_j), p a coordinate plane through the origin,
// and with `sizes` sqrt(wp) (l_i - l_j) (ProxyFitOptions::symmetric_sizes). Deviation: the
// paper's Eq. (1) and its explanation tie the centres alone; its text asks for "the cuboids
// to be of reflectional symmetry", and an axis-aligned box mirrored in a coordinate plane
// keeps its size, so by default the pair's sizes are tied too (world units, as the centres).
// Without it a pair seen unequally (a wing edge-on, a leg half hidden) keeps unequal boxes:
// the demo's toy-plane wings' median |log size error| 0.85, with it 0.47.
struct SymmetryCost {
  SymmetryCost(int normal_axis, double sqrt_weight, bool sizes)
      : axis_(normal_axis), sqrt_weight_(sqrt_weight), sizes_(sizes) {}
  template <typename T>
  bool operator()(const T* cuboid_i, const T* cuboid_j, T* residuals) const {
    for (int a = 0; a < 3; ++a) {
      const T reflected = a == axis_ ? -cuboid_i[a] : cuboid_i[a];
      residuals[a] = T(sqrt_weight_) * (reflected - cuboid_j[a]);
      if (sizes_) residuals[3 + a] = T(sqrt_weight_) * (exp(cuboid_i[3 + a]) - exp(cuboid_j[3 + a]));
    }
    return true;
  }
  // 6 residuals with `sizes` (centres, then sizes), else the paper's 3.
  static ceres::CostFunction* Create(int normal_axis, double sqrt_weight, bool sizes = true) {
    auto* functor = new SymmetryCost(normal_axis, sqrt_weight, sizes);
    if (!sizes) {
      return new ceres::AutoDiffCostFunction<SymmetryCost, 3, kCuboidParameters, kCuboidParameters>(functor);
    }
    return new ceres::AutoDiffCostFunction<SymmetryCost, 6, kCuboidParameters, kCuboidParameters>(functor);
  }
  int axis_;
  double sqrt_weight_;
  bool sizes_;
};

// On(i, j): sqrt(wp) dist(bc_i, tp_j): bottom-face centre of i to the top plane of j.
struct OnCost {
  explicit OnCost(double sqrt_weight) : sqrt_weight_(sqrt_weight) {}
  template <typename T>
  bool operator()(const T* cuboid_i, const T* cuboid_j, T* residual) const {
    const T bottom_i = cuboid_i[2] - T(0.5) * exp(cuboid_i[5]);
    const T top_j = cuboid_j[2] + T(0.5) * exp(cuboid_j[5]);
    residual[0] = T(sqrt_weight_) * (bottom_i - top_j);
    return true;
  }
  static ceres::CostFunction* Create(double sqrt_weight) {
    return new ceres::AutoDiffCostFunction<OnCost, 1, kCuboidParameters, kCuboidParameters>(
        new OnCost(sqrt_weight));
  }
  double sqrt_weight_;
};

// Side(i, j): sqrt(wp) dist(sc_i, sp_j) for the facing side faces along `axis` (0 = x,
// 1 = y): sign = +1 when i lies on the + side of j (i's min face against j's max face),
// -1 for the other way round. Chosen once from the initial cuboids.
struct SideCost {
  SideCost(int axis, int sign, double sqrt_weight)
      : axis_(axis), sign_(sign), sqrt_weight_(sqrt_weight) {}
  template <typename T>
  bool operator()(const T* cuboid_i, const T* cuboid_j, T* residual) const {
    const T s = T(static_cast<double>(sign_));
    const T face_i = cuboid_i[axis_] - s * T(0.5) * exp(cuboid_i[3 + axis_]);
    const T face_j = cuboid_j[axis_] + s * T(0.5) * exp(cuboid_j[3 + axis_]);
    residual[0] = T(sqrt_weight_) * (face_i - face_j);
    return true;
  }
  static ceres::CostFunction* Create(int axis, int sign, double sqrt_weight) {
    return new ceres::AutoDiffCostFunction<SideCost, 1, kCuboidParameters, kCuboidParameters>(
        new SideCost(axis, sign, sqrt_weight));
  }
  int axis_, sign_;
  double sqrt_weight_;
};

// The depth gauge of a lifted cuboid: c[axis] = value + sign * s[axis] / 2 (sign 0: the
// centre lies on the plane; +1: the min face lies on it, e.g. the bottom on the ground).
struct LiftGauge {
  int axis = 2;
  double value = 0.0;
  int sign = 1;
};

// A support line of the silhouette approximation: outward normal n and offset h (pixels).
struct SupportLine {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0.0;
  double weight = 1.0;
};

// Lifting (proxy_init): for each support line, weight * (max_k n . M x_k - h): the projected
// solid's support along n against the silhouette's. The solid is sampled by points
// x_k = c + s * u_k, u_k in [-1/2, 1/2]^3 (UnitBoxCorners for the box; points on an inscribed
// cylinder's rims or ellipsoid's surface for a round part, proxy_init's RoundShapePoints), so
// its outline is the convex hull of their projections. The gauge coordinate of the parameters
// is ignored (held constant by the caller) and computed from the gauge.
inline std::vector<Eigen::Vector3d> UnitBoxCorners() {
  const auto corners = Cuboid().Corners();  // centre 0, size 1
  return {corners.begin(), corners.end()};
}

struct LiftSupportCost {
  LiftSupportCost(const Eigen::Matrix<double, 3, 4>& m, std::vector<SupportLine> lines,
                  LiftGauge gauge, std::vector<Eigen::Vector3d> unit_points = UnitBoxCorners())
      : m_(m), lines_(std::move(lines)), gauge_(gauge), unit_points_(std::move(unit_points)) {}

  template <typename T>
  bool Evaluate(const T* cuboid, T* residuals) const {
    T center[3] = {cuboid[0], cuboid[1], cuboid[2]};
    const T size[3] = {exp(cuboid[3]), exp(cuboid[4]), exp(cuboid[5])};
    center[gauge_.axis] = T(gauge_.value) + T(0.5 * gauge_.sign) * size[gauge_.axis];
    std::vector<std::array<T, 2>> pixels(unit_points_.size());
    for (size_t k = 0; k < unit_points_.size(); ++k) {
      T point[3];
      for (int a = 0; a < 3; ++a) point[a] = center[a] + size[a] * T(unit_points_[k][a]);
      ProjectPoint(m_, point, pixels[k].data());
    }
    for (size_t e = 0; e < lines_.size(); ++e) {
      const SupportLine& line = lines_[e];
      T best = T(line.normal.x()) * pixels[0][0] + T(line.normal.y()) * pixels[0][1];
      for (size_t k = 1; k < pixels.size(); ++k) {
        const T value = T(line.normal.x()) * pixels[k][0] + T(line.normal.y()) * pixels[k][1];
        if (value > best) best = value;
      }
      residuals[e] = T(line.weight) * (best - T(line.offset));
    }
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Matrix<double, 3, 4>& m,
                                     std::vector<SupportLine> lines, LiftGauge gauge,
                                     std::vector<Eigen::Vector3d> unit_points = UnitBoxCorners()) {
    const int count = static_cast<int>(lines.size());
    auto* cost = new ceres::DynamicAutoDiffCostFunction<LiftSupportCost, 8>(
        new LiftSupportCost(m, std::move(lines), gauge, std::move(unit_points)));
    cost->AddParameterBlock(kCuboidParameters);
    cost->SetNumResiduals(count);
    return cost;
  }

  // DynamicAutoDiffCostFunction passes parameter blocks as an array of pointers.
  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    return Evaluate(parameters[0], residuals);
  }

  Eigen::Matrix<double, 3, 4> m_;
  std::vector<SupportLine> lines_;
  LiftGauge gauge_;
  std::vector<Eigen::Vector3d> unit_points_;
};

// A prior on sizes: weight * (log s_a - log s_b - log ratio) (b < 0: against log ratio alone).
struct LogSizePriorCost {
  LogSizePriorCost(int a, int b, double log_target, double weight)
      : a_(a), b_(b), log_target_(log_target), weight_(weight) {}
  template <typename T>
  bool operator()(const T* cuboid, T* residual) const {
    const T other = b_ >= 0 ? cuboid[3 + b_] : T(0.0);
    residual[0] = T(weight_) * (cuboid[3 + a_] - other - T(log_target_));
    return true;
  }
  static ceres::CostFunction* Create(int a, int b, double log_target, double weight) {
    return new ceres::AutoDiffCostFunction<LogSizePriorCost, 1, kCuboidParameters>(
        new LogSizePriorCost(a, b, log_target, weight));
  }
  int a_, b_;
  double log_target_, weight_;
};

}  // namespace viewaware::internal
