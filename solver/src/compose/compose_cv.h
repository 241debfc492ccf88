// Private: the compose stage's OpenCV helpers (kept out of compose_internal.h, which the
// tests include without OpenCV).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace viewaware::internal {

// The cv::warpAffine matrix of an affine map in the camera.h pixel convention.
cv::Mat WarpMatrix(const Eigen::Matrix<double, 2, 3>& affine);

}  // namespace viewaware::internal
