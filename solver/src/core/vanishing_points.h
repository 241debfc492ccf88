// Private: image lines, their least-squares vanishing points, and the focal length from two
// orthogonal vanishing points (principal point known). Core, because both the calibration
// (annotated parallel lines) and the annotation assistance (detected segments) use them.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "viewaware/scene.h"

namespace viewaware::internal {

// Vanishing points farther than this times f from the centre are badly conditioned (a
// real circle grid gave f -42 % / +46 % from views below 7 degrees of elevation).
constexpr double kMaxVanishingDistanceRatio = 8.0;

// Homogeneous line through a segment's two points, scaled so that (l0, l1) is a unit normal:
// l . (x, y, 1) is then the signed distance in pixels.
Eigen::Vector3d LineThrough(const Segment2d& segment);

struct VanishingPoint {
  Eigen::Vector3d point_h = Eigen::Vector3d::Zero();  // homogeneous, unit norm, pixels
  bool finite = false;         // false: the lines are (nearly) parallel in the image
  Eigen::Vector2d point = Eigen::Vector2d::Zero();    // pixel position when finite
  double rms_distance_px = 0.0;  // RMS distance of the segments' end points from lines to it
};

// Least-squares intersection of two or more lines (smallest right singular vector of the
// stacked lines, in coordinates centred on `center` and scaled by `scale` for conditioning).
// Returns false with fewer than two segments.
bool EstimateVanishingPoint(const std::vector<Segment2d>& segments, const Eigen::Vector2d& center,
                            double scale, VanishingPoint* vanishing_point);
// The same with a weight >= 0 per segment (its line's row scaled by sqrt(weight); the RMS
// distance weighted alike). Returns false with fewer than two segments of positive weight.
bool EstimateVanishingPoint(const std::vector<Segment2d>& segments,
                            const std::vector<double>& weights, const Eigen::Vector2d& center,
                            double scale, VanishingPoint* vanishing_point);

// f^2 = -(v_i - c) . (v_j - c) for two finite vanishing points of orthogonal directions.
// Returns false when the product is not negative (no real f: inconsistent or degenerate), or
// when the pair is badly conditioned: a vanishing point farther than max_distance_ratio * f
// from the principal point (its direction within atan(1 / ratio) of the image plane, e.g.
// 7.1 degrees for 8, the elevation cut the real circle-grid test found usable; <= 0
// disables the check).
bool FocalFromOrthogonalPair(const Eigen::Vector2d& v_i, const Eigen::Vector2d& v_j,
                             const Eigen::Vector2d& principal_point, double* focal,
                             double max_distance_ratio = kMaxVanishingDistanceRatio);

}  // namespace viewaware::internal
