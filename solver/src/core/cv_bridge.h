// Private: views between viewaware::Image (RGB order) and cv::Mat (BGR order).
#pragma once

#include <opencv2/core.hpp>

#include "viewaware/image.h"

namespace viewaware::internal {

// A cv::Mat header over the image's pixels (no copy; channels stay in RGB order).
inline cv::Mat MatView(Image& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), image.pixels.data());
}
inline cv::Mat MatView(const Image& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels),
                 const_cast<std::uint8_t*>(image.pixels.data()));
}

// A copy of a continuous 8-bit Mat whose channels are already in RGB(A) order.
inline Image ImageFromMat(const cv::Mat& mat) {
  Image image(mat.cols, mat.rows, mat.channels());
  cv::Mat view = MatView(image);
  mat.copyTo(view);
  return image;
}

}  // namespace viewaware::internal
