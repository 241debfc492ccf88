#include "core/vanishing_points.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace viewaware::internal {

Eigen::Vector3d LineThrough(const Segment2d& segment) {
  const Eigen::Vector3d line =
      Eigen::Vector3d(segment.from.x(), segment.from.y(), 1.0)
          .cross(Eigen::Vector3d(segment.to.x(), segment.to.y(), 1.0));
  const double normal = line.head<2>().norm();
  return normal > 0.0 ? Eigen::Vector3d(line / normal) : line;
}

bool EstimateVanishingPoint(const std::vector<Segment2d>& segments, const Eigen::Vector2d& center,
                            double scale, VanishingPoint* vanishing_point) {
  return EstimateVanishingPoint(segments, std::vector<double>(segments.size(), 1.0), center,
                                scale, vanishing_point);
}

bool EstimateVanishingPoint(const std::vector<Segment2d>& segments,
                            const std::vector<double>& weights, const Eigen::Vector2d& center,
                            double scale, VanishingPoint* vanishing_point) {
  assert(weights.size() == segments.size() && "one weight per segment");
  const auto weighted =
      std::count_if(weights.begin(), weights.end(), [](double w) { return w > 0.0; });
  if (weighted < 2) return false;
  Eigen::MatrixXd lines(segments.size(), 3);
  for (size_t i = 0; i < segments.size(); ++i) {
    Segment2d normalized;
    normalized.from = (segments[i].from - center) / scale;
    normalized.to = (segments[i].to - center) / scale;
    lines.row(i) = std::sqrt(std::max(0.0, weights[i])) * LineThrough(normalized).transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(lines, Eigen::ComputeFullV);
  const Eigen::Vector3d v = svd.matrixV().col(2);  // in normalised coordinates
  // Back to pixels: x_pix = scale * x_norm + center (w unchanged).
  Eigen::Vector3d in_pixels(scale * v.x() + center.x() * v.z(),
                            scale * v.y() + center.y() * v.z(), v.z());
  in_pixels.normalize();
  VanishingPoint out;
  out.point_h = in_pixels;
  // Finite when the point lies within ~1e4 image scales of the centre.
  out.finite = std::abs(v.z()) > 1e-4 * v.head<2>().norm();
  if (out.finite) out.point = in_pixels.head<2>() / in_pixels.z();
  double sum = 0.0, weight_sum = 0.0;
  for (size_t i = 0; i < segments.size(); ++i) {
    const Segment2d& segment = segments[i];
    // Distance of each end point from the line through the segment's midpoint and the VP.
    const Eigen::Vector2d mid = 0.5 * (segment.from + segment.to);
    Eigen::Vector2d direction = out.finite ? Eigen::Vector2d(out.point - mid)
                                           : Eigen::Vector2d(in_pixels.head<2>());
    if (direction.norm() == 0.0 || !(weights[i] > 0.0)) continue;
    direction.normalize();
    for (const Eigen::Vector2d& p : {segment.from, segment.to}) {
      const Eigen::Vector2d offset = p - mid;
      const double distance = offset.x() * direction.y() - offset.y() * direction.x();
      sum += weights[i] * distance * distance;
      weight_sum += weights[i];
    }
  }
  out.rms_distance_px = weight_sum > 0.0 ? std::sqrt(sum / weight_sum) : 0.0;
  *vanishing_point = out;
  return true;
}

bool FocalFromOrthogonalPair(const Eigen::Vector2d& v_i, const Eigen::Vector2d& v_j,
                             const Eigen::Vector2d& principal_point, double* focal,
                             double max_distance_ratio) {
  const double product = -(v_i - principal_point).dot(v_j - principal_point);
  if (!(product > 0.0) || !std::isfinite(product)) return false;
  const double f = std::sqrt(product);
  // |v - c| / f = cot of the direction's angle to the image plane: a VP far out belongs to a
  // direction nearly parallel to the image plane, where a small line error moves it far and
  // f^2 (linear in its position) by as much. Such pairs are badly conditioned: reject them.
  if (max_distance_ratio > 0.0 &&
      std::max((v_i - principal_point).norm(), (v_j - principal_point).norm()) >
          max_distance_ratio * f) {
    return false;
  }
  *focal = f;
  return true;
}

}  // namespace viewaware::internal
