#include "core/mask_patch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <vector>

namespace viewaware::internal {

// The bounding box of a mask's non-zero pixels (empty for an empty mask).
cv::Rect MaskBounds(const cv::Mat& mask) {
  int x0 = mask.cols, x1 = -1, y0 = -1, y1 = -1;
  const auto set = [](std::uint8_t value) { return value != 0; };
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    const std::uint8_t* end = row + mask.cols;
    const std::uint8_t* first = std::find_if(row, end, set);
    if (first == end) continue;
    const std::uint8_t* last =
        std::find_if(std::make_reverse_iterator(end), std::make_reverse_iterator(first), set)
            .base() - 1;
    if (y0 < 0) y0 = y;
    y1 = y;
    x0 = std::min(x0, static_cast<int>(first - row));
    x1 = std::max(x1, static_cast<int>(last - row));
  }
  return y1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
}

// The bounding box of a patch's pixels, in image coordinates.
cv::Rect MaskBounds(const Patch& patch) {
  const cv::Rect bounds = MaskBounds(patch.mask);
  return bounds.empty() ? bounds : bounds + patch.roi.tl();
}

// The patch's pixels inside `rect` (zero where the patch has none).
cv::Mat MaskIn(const Patch& patch, const cv::Rect& rect) {
  cv::Mat out(rect.size(), CV_8UC1, cv::Scalar(0));
  const cv::Rect common = patch.roi & rect;
  if (!common.empty()) patch.mask(common - patch.roi.tl()).copyTo(out(common - rect.tl()));
  return out;
}

// Each edge adds its crossings to the rows it spans (bucketed by row), so the cost is the
// number of points plus the number of crossings plus the polygon's bounding box (the patch's
// roi, clipped to the width x height image), not rows times points.
Patch RasterisePolygon(const Polygon2d& polygon, int width, int height) {
  Eigen::Vector2d low = polygon[0], high = polygon[0];
  for (const Eigen::Vector2d& p : polygon) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  // Every pixel whose centre lies inside [low, high] (ceil(low - 0.5) >= floor(low)).
  const auto clamp = [](double value, int lo, int hi) {
    return static_cast<int>(std::clamp(value, double(lo), double(hi)));
  };
  const int x0 = clamp(std::floor(low.x()), 0, width);
  const int y0 = clamp(std::floor(low.y()), 0, height);
  const int x1 = clamp(std::ceil(high.x()) + 1.0, x0, width);
  const int y1 = clamp(std::ceil(high.y()) + 1.0, y0, height);
  Patch patch{cv::Rect(x0, y0, x1 - x0, y1 - y0), cv::Mat()};
  patch.mask = cv::Mat(patch.roi.size(), CV_8UC1, cv::Scalar(0));
  if (patch.roi.empty()) return patch;
  const int rows = y1 - y0;
  // Calls visit(row - y0, x) for every crossing of an edge with a row's centre line y + 0.5
  // (the rows lo <= y + 0.5 < hi: the range is widened by a row each side, then each row
  // tested exactly as the even-odd rule says).
  auto for_each_crossing = [&](auto&& visit) {
    for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[j];
      const double lo = std::min(a.y(), b.y()), hi = std::max(a.y(), b.y());
      const int first = static_cast<int>(std::max(double(y0), std::ceil(lo - 0.5) - 1.0));
      const int last = static_cast<int>(std::min(double(y1), std::ceil(hi - 0.5) + 1.0));
      for (int y = first; y < last; ++y) {
        const double yc = y + 0.5;
        if ((a.y() > yc) != (b.y() > yc)) {
          visit(y - y0, a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
        }
      }
    }
  };
  // Crossings bucketed by row (counting sort): row r's are [start[r], start[r + 1]).
  std::vector<int> start(static_cast<size_t>(rows) + 1, 0);
  for_each_crossing([&](int r, double) { ++start[r + 1]; });
  for (int r = 0; r < rows; ++r) start[r + 1] += start[r];
  std::vector<double> crossings(start[rows]);
  std::vector<int> next(start.begin(), start.end() - 1);
  for_each_crossing([&](int r, double x) { crossings[next[r]++] = x; });
  for (int r = 0; r < rows; ++r) {
    double* row = crossings.data() + start[r];
    const int count = start[r + 1] - start[r];
    std::sort(row, row + count);
    std::uint8_t* out = patch.mask.ptr<std::uint8_t>(r);
    for (int k = 0; k + 1 < count; k += 2) {
      // Pixels whose centre x + 0.5 lies in [left, right).
      const int left = std::max(x0, static_cast<int>(std::ceil(row[k] - 0.5)));
      const int right = std::min(x1, static_cast<int>(std::ceil(row[k + 1] - 0.5)));
      if (left < right) std::memset(out + (left - x0), 255, static_cast<size_t>(right - left));
    }
  }
  return patch;
}

}  // namespace viewaware::internal
