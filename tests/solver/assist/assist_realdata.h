// f from the line segments detected in the real circle-grid photos (viewaware/assist.h), against
// the author's OpenCV calibration (f = 522.78 px). Shared by assist_realdata_test.cpp (asserts
// on the views copied into tests/data/real/assist/) and tests/bench/assist_report.cpp (prints
// every view of ../shared/realdata when it is there). No doctest here.
//
// The photos show a planar board: its edges (the card's and the paper's) give two orthogonal
// directions, rows and columns of the grid; the floor behind has a third, not orthogonal to
// them. Segments are undistorted with the author's model (through Camera::Undistort, with the
// author's f, which the undistortion needs to normalise pixels) before the grouping.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "circle_grid_calibration.h"
#include <Eigen/Geometry>

#include "viewaware/assist.h"
#include "viewaware/camera.h"
#include "viewaware/image.h"

namespace viewaware::realdata {

constexpr const char* kAssistGridFolder = "tests/data/real/assist/ximea_circle_grid";
constexpr const char* kSharedGridFolder = "../shared/realdata/ximea_circle_grid";
// Views whose board axes both rise at least this far out of the image plane (the author's
// extrinsics): below it the edges' vanishing points run off beyond ~8 f and f^2 =
// -(v1 - c).(v2 - c) is a product of a huge and a noisy number.
constexpr double kMinTiltDeg = 7.0;

struct GridLineView {
  int view = 0;                // 1-based, as left01.jpg
  double elevation_deg = 0.0;  // the smaller rise of the board's x and y axes out of the image
                               // plane (author's extrinsics): their vanishing points' conditioning
  int segments = 0;
  int orthogonal_groups = 0;
  std::optional<double> focal;      // from undistorted segments
  double focal_sigma = 0.0;         // its relative standard deviation (VanishingPoints)
  std::optional<double> focal_raw;  // from the segments as detected (distorted)
};

inline std::string GridImageName(int view) {
  char name[32];
  std::snprintf(name, sizeof(name), "left%02d.jpg", view);
  return name;
}

// The author's camera as a Camera (principal point at the image centre, as the author fixed it).
inline Camera GridCamera(const GridCalibration& g) {
  Camera camera;
  camera.focal = g.k(0, 0);
  camera.width = g.width;
  camera.height = g.height;
  for (int i = 0; i < 5; ++i) camera.distortion[i] = g.dist[i];
  return camera;
}

inline std::vector<LineSegment> UndistortedSegments(std::vector<LineSegment> segments,
                                                    const Camera& camera) {
  for (LineSegment& segment : segments) {
    segment.from = camera.Undistort(segment.from);
    segment.to = camera.Undistort(segment.to);
  }
  return segments;
}

// The views of `folder` (the left*.jpg there) measured: f from each view's orthogonal groups.
inline std::vector<GridLineView> MeasureGridLines(const std::string& folder,
                                                  const GridCalibration& g) {
  const Camera camera = GridCamera(g);
  VanishingPointOptions options;
  // The author's (320, 256) puts pixel centres at integers; camera.h at + 0.5.
  options.principal_point = Eigen::Vector2d(g.k(0, 2) + 0.5, g.k(1, 2) + 0.5);
  std::vector<GridLineView> views;
  for (int view = 1; view <= static_cast<int>(g.rvecs.size()); ++view) {
    const std::string path = folder + "/" + GridImageName(view);
    if (!std::filesystem::exists(path)) continue;
    GridLineView out;
    out.view = view;
    const Eigen::Vector3d& r = g.rvecs[view - 1];
    const Eigen::Matrix3d board = Rodrigues(r);
    out.elevation_deg =
        std::min(std::asin(std::abs(board(2, 0))), std::asin(std::abs(board(2, 1)))) * 180.0 / M_PI;
    const Image image = ReadImage(path);
    const std::vector<LineSegment> segments = DetectLineSegments(image);
    out.segments = static_cast<int>(segments.size());
    const VanishingPoints undistorted = GroupByVanishingPoint(UndistortedSegments(segments, camera),
                                                              image.width, image.height, options);
    out.orthogonal_groups = undistorted.orthogonal_groups;
    out.focal = undistorted.focal_px;
    out.focal_sigma = undistorted.focal_relative_sigma;
    out.focal_raw = GroupByVanishingPoint(segments, image.width, image.height, options).focal_px;
    views.push_back(out);
  }
  return views;
}

}  // namespace viewaware::realdata
