// From a mask to its polygon (import/part_outline.cpp): the outline covers the mask's pixels
// in camera.h's convention, pieces are 8-connected, holes are filled.
#include "core/mask_patch.h"
#include "import/import_internal.h"
#include <doctest/doctest.h>
#include <opencv2/core.hpp>

#include "viewaware/geometry.h"

namespace viewaware {
namespace {

using internal::Patch;

// A width x height mask patch at (x0, y0) in the image, from rows of '#' and '.'.
Patch MaskOf(int x0, int y0, const std::vector<std::string>& rows) {
  cv::Mat mask(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1,
               cv::Scalar(0));
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) mask.at<std::uint8_t>(y, x) = rows[y][x] == '#' ? 255 : 0;
  }
  return Patch{cv::Rect(x0, y0, mask.cols, mask.rows), mask};
}

// The polygon of the mask's largest piece, and how many pixels it covers.
std::pair<Polygon2d, int> Outline(const Patch& mask, double tolerance, int* pieces = nullptr) {
  cv::Point offset;
  int count = 0, dropped = 0;
  const cv::Mat piece = internal::LargestPieceFilled(mask, &offset, &count, &dropped);
  if (pieces) *pieces = count;
  const Polygon2d polygon = internal::PieceOutline(piece, offset, tolerance);
  const Patch raster = internal::RasterisePolygon(polygon, 200, 100);
  return {polygon, cv::countNonZero(raster.mask)};
}

TEST_CASE("a box's outline runs along its pixels' edges, corners cut by half a pixel") {
  const auto [polygon, pixels] = Outline(MaskOf(10, 20, {"#####", "#####", "#####"}), 0.0);
  CHECK(pixels == 15);
  CHECK(std::abs(SignedArea(polygon)) == doctest::Approx(15.0 - 4 * 0.125));
  for (const Eigen::Vector2d& p : polygon) {
    CHECK(p.x() >= 10.0);
    CHECK(p.x() <= 15.0);
    CHECK(p.y() >= 20.0);
    CHECK(p.y() <= 23.0);
  }
  const auto [simplified, simplified_pixels] =
      Outline(MaskOf(10, 20, {"#####", "#####", "#####"}), 1.0);
  CHECK(simplified.size() < polygon.size());
  CHECK(simplified_pixels == doctest::Approx(15).epsilon(0.2));
}

TEST_CASE(
    "one pixel is a diamond around its centre, and pixels meeting at a corner are one piece") {
  const auto [diamond, one] = Outline(MaskOf(3, 4, {"#"}), 0.0);
  CHECK(diamond.size() == 4);
  CHECK(std::abs(SignedArea(diamond)) == doctest::Approx(0.5));
  CHECK(one == 1);
  int pieces = 0;
  const auto [joined, pixels] = Outline(MaskOf(3, 4, {"#..", ".#.", "..#"}), 0.0, &pieces);
  CHECK(pieces == 1);
  CHECK(pixels == 3);
}

TEST_CASE("holes are filled, the largest piece is kept, a mask at the image's edge stays in it") {
  int pieces = 0;
  const auto [ring, ring_pixels] =
      Outline(MaskOf(0, 0, {"####", "#..#", "#..#", "####", "....", "##.."}), 0.0, &pieces);
  CHECK(pieces == 2);
  CHECK(ring_pixels == 16);  // the 4 x 4 ring with its 2 x 2 hole
  for (const Eigen::Vector2d& p : ring) {
    CHECK(p.x() >= 0.0);
    CHECK(p.y() >= 0.0);
  }
}

TEST_CASE("instance suffixes: digits after the last underscore") {
  CHECK(internal::SplitInstanceSuffix("wheel_2") == std::pair<std::string, int>{"wheel", 2});
  CHECK(internal::SplitInstanceSuffix("front_leg_12") ==
        std::pair<std::string, int>{"front_leg", 12});
  CHECK(internal::SplitInstanceSuffix("front_leg") == std::pair<std::string, int>{"front_leg", 0});
  CHECK(internal::SplitInstanceSuffix("wheel_0") == std::pair<std::string, int>{"wheel_0", 0});
  CHECK(internal::SplitInstanceSuffix("wheel_") == std::pair<std::string, int>{"wheel_", 0});
  CHECK(internal::SplitInstanceSuffix("_3") == std::pair<std::string, int>{"_3", 0});
}

}  // namespace
}  // namespace viewaware
