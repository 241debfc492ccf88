// Line segments of a photo: OpenCV's LSD on the grey image, each scored by how much of it runs
// along a grey-level edge at right angles to it (its support).
#include <algorithm>
#include <cmath>
#include <vector>

#include "assist/assist_internal.h"
#include "core/cv_bridge.h"
#include <opencv2/imgproc.hpp>

#include "viewaware/assist.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

constexpr char kOrigin[] = "lines";
constexpr double kMinGradient = 8.0;         // grey levels per pixel, for a supporting sample
constexpr double kMaxNormalAngleDeg = 22.5;  // LSD's own angle tolerance
constexpr int kSobelScale = 8;               // a 3x3 Sobel's response to a unit ramp

cv::Mat GreyOf(const Image& image) {
  const cv::Mat view = internal::MatView(image);
  if (image.channels == 1) return view.clone();
  cv::Mat grey;
  cv::cvtColor(view, grey, image.channels == 3 ? cv::COLOR_RGB2GRAY : cv::COLOR_RGBA2GRAY);
  return grey;
}

struct Gradients {
  cv::Mat dx, dy;  // CV_32F, grey levels per pixel
};

Gradients GradientsOf(const cv::Mat& grey) {
  Gradients g;
  cv::Sobel(grey, g.dx, CV_32F, 1, 0, 3, 1.0 / kSobelScale);
  cv::Sobel(grey, g.dy, CV_32F, 0, 1, 3, 1.0 / kSobelScale);
  return g;
}

// Whether a pixel's gradient supports a segment with unit normal `normal`: strong enough and
// within kMaxNormalAngleDeg of the normal (either sign).
bool Supports(const Gradients& g, int x, int y, const Eigen::Vector2d& normal) {
  if (x < 0 || y < 0 || x >= g.dx.cols || y >= g.dx.rows) return false;
  const Eigen::Vector2d gradient(g.dx.at<float>(y, x), g.dy.at<float>(y, x));
  const double magnitude = gradient.norm();
  static const double kCos = std::cos(kMaxNormalAngleDeg * M_PI / 180.0);
  return magnitude >= kMinGradient && std::abs(gradient.dot(normal)) >= kCos * magnitude;
}

// The fraction of samples (one per pixel along the segment, work-image coordinates) where the
// pixel under it or one of its two neighbours across it supports it.
double SupportOf(const Gradients& g, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const double length = (to - from).norm();
  const int samples = std::max(1, static_cast<int>(std::floor(length)));
  const Eigen::Vector2d step = (to - from) / samples;
  const Eigen::Vector2d normal = Eigen::Vector2d(-step.y(), step.x()).normalized();
  int supported = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector2d p = from + (i + 0.5) * step;
    bool found = false;
    for (double offset : {0.0, -1.0, 1.0}) {
      const Eigen::Vector2d q = p + offset * normal;
      found = found || Supports(g, static_cast<int>(std::floor(q.x())),
                                static_cast<int>(std::floor(q.y())), normal);
    }
    supported += found;
  }
  return static_cast<double>(supported) / samples;
}

}  // namespace

bool LineDetectionOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (!(min_length_fraction >= 0.0 && min_length_fraction <= 1.0)) {
    return fail("min_length_fraction must be in [0, 1]");
  }
  if (max_image_side < 64) return fail("max_image_side must be at least 64");
  if (!(min_support >= 0.0 && min_support <= 1.0)) return fail("min_support must be in [0, 1]");
  return true;
}

std::vector<LineSegment> DetectLineSegments(const Image& image,
                                            const LineDetectionOptions& options) {
  internal::CheckImageAndOptions(kOrigin, image, options);
  cv::Mat grey = GreyOf(image);
  const double scale = std::min(
      1.0, static_cast<double>(options.max_image_side) / std::max(image.width, image.height));
  if (scale < 1.0) cv::resize(grey.clone(), grey, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<cv::Vec4f> found;
  cv::createLineSegmentDetector(cv::LSD_REFINE_STD)->detect(grey, found);
  const Gradients gradients = GradientsOf(grey);
  const double min_length = options.min_length_fraction * std::hypot(image.width, image.height);
  std::vector<LineSegment> segments;
  for (const cv::Vec4f& line : found) {
    // LSD puts pixel centres at integers; camera.h at + 0.5.
    const Eigen::Vector2d from_work(line[0] + 0.5, line[1] + 0.5),
        to_work(line[2] + 0.5, line[3] + 0.5);
    LineSegment segment;
    segment.from = from_work / scale;
    segment.to = to_work / scale;
    segment.length_px = (segment.to - segment.from).norm();
    if (segment.length_px < min_length || segment.length_px == 0.0) continue;
    segment.support = SupportOf(gradients, from_work, to_work);
    if (segment.support < options.min_support) continue;
    segment.weight = segment.length_px * segment.support;
    segments.push_back(segment);
  }
  std::stable_sort(
      segments.begin(), segments.end(),
      [](const LineSegment& a, const LineSegment& b) { return a.length_px > b.length_px; });
  return segments;
}

}  // namespace viewaware
