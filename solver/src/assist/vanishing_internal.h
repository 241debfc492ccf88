// Private: the pieces the vanishing-point grouping (vanishing_groups.cpp) shares with its search
// for mutually orthogonal vanishing points (orthogonal_frame.cpp).
#pragma once

#include <array>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "viewaware/assist.h"

namespace viewaware::internal {

// How far a segment is from pointing at point_h: the distance (pixels) of its end points from
// the line through its midpoint and the point (half its length times the sine of the angle);
// half its length when the point is its midpoint. A length-aware test: a long segment's
// direction is known better than a short one's.
double VanishingResidual(const LineSegment& segment, const Eigen::Vector3d& point_h);

// The MSAC score of one segment for a point: weight * (1 - (residual / threshold)^2), >= 0.
double SegmentScore(const LineSegment& segment, const Eigen::Vector3d& point_h,
                    double threshold_px);

// What the grouping knows of the camera besides the segments.
struct GroupingGeometry {
  Eigen::Vector2d principal_point = Eigen::Vector2d::Zero();
  double larger_side = 1.0;  // of the image, pixels
  const VanishingPointOptions* options = nullptr;

  double FocalGuess() const;                // options->focal_px, else 1.2 times the larger side
  bool PlausibleFocal(double focal) const;  // 0.3 .. 5 times the larger side
  // The pixel position of a point within 1e4 larger sides of the centre; false: at infinity.
  bool Finite(const Eigen::Vector3d& point_h, Eigen::Vector2d* pixel) const;
};

// Three mutually orthogonal scene directions in the camera frame (the columns of
// `directions`) and f: vanishing point i is K directions.col(i).
struct OrthogonalFrame {
  Eigen::Matrix3d directions = Eigen::Matrix3d::Identity();
  double focal = 1.0;
  bool focal_fixed = true;            // given, or not observable from the frame's points: held
  double focal_relative_sigma = 0.0;  // f's standard deviation / f from the fit (inf: held)

  Eigen::Vector3d Point(int i, const Eigen::Vector2d& principal_point) const;
};

// The frame best supported by the segments (weighted RANSAC over pairs of segment pairs, each
// pair giving a point; refined by Levenberg-Marquardt on the directions and, when observable,
// f), with each point's inliers (a segment goes to its nearest point within
// inlier_distance_px). False when no frame has min_segments inliers at two points or more.
bool FindOrthogonalFrame(const std::vector<LineSegment>& segments, const GroupingGeometry& geometry,
                         std::mt19937_64* random, OrthogonalFrame* frame,
                         std::array<std::vector<int>, 3>* inliers);

}  // namespace viewaware::internal
