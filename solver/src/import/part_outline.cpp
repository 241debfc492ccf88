// From a part's mask to its polygon: the largest piece, its holes filled, its outline traced
// over the pixel centres (marching squares) and simplified (Douglas-Peucker).
#include <array>
#include <cstdint>
#include <vector>

#include "import/import_internal.h"
#include <opencv2/imgproc.hpp>

namespace viewaware::internal {

cv::Mat LargestPieceFilled(const Patch& mask, cv::Point* offset, int* pieces, int* dropped_pixels) {
  cv::Mat padded(mask.roi.height + 2, mask.roi.width + 2, CV_8UC1, cv::Scalar(0));
  mask.mask.copyTo(padded(cv::Rect(1, 1, mask.roi.width, mask.roi.height)));
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(padded, labels, stats, centroids, 8, CV_32S);
  int largest = 0, total = 0;
  for (int label = 1; label < count; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    total += area;
    if (largest == 0 || area > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = label;
  }
  *pieces = count - 1;
  *dropped_pixels = largest == 0 ? 0 : total - stats.at<int>(largest, cv::CC_STAT_AREA);
  *offset = mask.roi.tl() - cv::Point(1, 1);
  cv::Mat piece = labels == largest;
  if (largest == 0) piece.setTo(0);
  // Holes: what the background reached from the border (4-connected, the dual of the piece's
  // 8-connectivity) does not reach.
  cv::floodFill(piece, cv::Point(0, 0), cv::Scalar(128), nullptr, cv::Scalar(0), cv::Scalar(0), 4);
  return piece != 128;
}

namespace {

// Marching squares on a padded 0/1 grid. A cell (r, c) has the pixel centres (r, c), (r, c+1),
// (r+1, c+1), (r+1, c) as its corners 0..3 (clockwise on screen); edge k runs from corner k to
// corner k+1. Walking the cell clockwise, an edge "enters" the piece (background corner, then
// piece corner) or "exits" it. The outline enters a cell through an entering edge and leaves by
// the first exiting edge met going back round the cell: the background corners passed are cut
// off, so two piece pixels meeting at a corner stay joined (8-connectivity) in a saddle cell.
class OutlineTracer {
 public:
  explicit OutlineTracer(const cv::Mat& grid) : grid_(grid) {}

  // The closed outline through the first piece pixel in row order, in grid coordinates
  // (pixel centre (r, c) at (c + 0.5, r + 0.5)).
  std::vector<cv::Point2f> Trace() const {
    std::vector<cv::Point2f> outline;
    cv::Point first(-1, -1);
    for (int r = 0; r < grid_.rows && first.x < 0; ++r) {
      const std::uint8_t* row = grid_.ptr<std::uint8_t>(r);
      for (int c = 0; c < grid_.cols; ++c) {
        if (row[c]) {
          first = cv::Point(c, r);
          break;
        }
      }
    }
    if (first.x < 1 || first.y < 1) return outline;  // empty, or not padded
    // The cell up and left of it has only its bottom-right corner in the piece: it is entered
    // through its right edge (1).
    const cv::Point start_cell = first - cv::Point(1, 1);
    cv::Point cell = start_cell;
    int entry = 1;
    const size_t limit = 4 * static_cast<size_t>(grid_.rows) * grid_.cols;
    do {
      const std::array<bool, 4> corner = Corners(cell);
      int exit = entry;
      do {
        exit = (exit + 3) % 4;
      } while (!(corner[exit] && !corner[(exit + 1) % 4]) && exit != entry);
      outline.push_back(EdgeMidpoint(cell, exit));
      static const std::array<cv::Point, 4> kStep = {cv::Point(0, -1), cv::Point(1, 0),
                                                     cv::Point(0, 1), cv::Point(-1, 0)};
      cell += kStep[exit];
      entry = (exit + 2) % 4;
    } while (!(cell == start_cell && entry == 1) && outline.size() < limit);
    return outline;
  }

 private:
  bool At(int r, int c) const {
    return r >= 0 && c >= 0 && r < grid_.rows && c < grid_.cols && grid_.at<std::uint8_t>(r, c);
  }
  std::array<bool, 4> Corners(cv::Point cell) const {
    return {At(cell.y, cell.x), At(cell.y, cell.x + 1), At(cell.y + 1, cell.x + 1),
            At(cell.y + 1, cell.x)};
  }
  // The midpoint of the two pixel centres edge k of the cell joins.
  static cv::Point2f EdgeMidpoint(cv::Point cell, int edge) {
    static const std::array<cv::Point2f, 4> kMidpoint = {
        cv::Point2f(1.0f, 0.5f), cv::Point2f(1.5f, 1.0f), cv::Point2f(1.0f, 1.5f),
        cv::Point2f(0.5f, 1.0f)};
    return cv::Point2f(static_cast<float>(cell.x), static_cast<float>(cell.y)) + kMidpoint[edge];
  }

  const cv::Mat& grid_;
};

}  // namespace

Polygon2d PieceOutline(const cv::Mat& padded_piece, cv::Point offset, double tolerance_px) {
  const std::vector<cv::Point2f> outline = OutlineTracer(padded_piece).Trace();
  std::vector<cv::Point2f> simplified;
  if (tolerance_px > 0.0 && outline.size() > 3) {
    cv::approxPolyDP(outline, simplified, tolerance_px, /*closed=*/true);
  }
  if (simplified.size() < 3) simplified = outline;
  Polygon2d polygon;
  polygon.reserve(simplified.size());
  for (const cv::Point2f& p : simplified) {
    polygon.emplace_back(static_cast<double>(p.x) + offset.x, static_cast<double>(p.y) + offset.y);
  }
  return polygon;
}

}  // namespace viewaware::internal
