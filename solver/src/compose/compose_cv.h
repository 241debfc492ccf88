// Private: the compose stage's OpenCV helpers (kept out of compose_internal.h, which the
// tests include without OpenCV).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace viewaware::internal {

// The cv::warpAffine matrix of an affine map in the camera.h pixel convention.
cv::Mat WarpMatrix(const Eigen::Matrix<double, 2, 3>& affine);

// The image of the box [lo, hi] (source pixels) under `affine`, padded by 2 pixels and
// clipped to a width x height image: where a warped component can be non-zero.
cv::Rect WarpedBounds(const Eigen::Matrix<double, 2, 3>& affine, const Eigen::Vector2d& lo,
                      const Eigen::Vector2d& hi, int width, int height);

// cv::warpAffine of `source` by the full-image matrix `m` into dst(roi) only (dst allocated
// by the caller, zero outside roi); INTER_LINEAR, zeros outside the source.
void WarpInto(const cv::Mat& source, const cv::Mat& m, const cv::Rect& roi, cv::Mat* dst);

}  // namespace viewaware::internal
