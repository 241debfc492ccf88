// Real photographs nobody here made (../shared/realdata, see PROVENANCE.md), annotated by hand
// in tests/data/. Skipped with a message when shared/ is not beside the checkout.
//
// The measurements live in namespace viewaware::realdata so that tests/bench/realdata_report
// can include this file (with DOCTEST_CONFIG_DISABLE) and print the same figures the tests
// assert on. No OpenCV here: solver_tests does not see its headers. The circle-grid XML is
// read by a small tag reader and the distortion is inverted by the same fixed-point iteration
// as cv::undistortPoints (the report cross-checks both against OpenCV).
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "circle_grid_calibration.h"
#include "test_util.h"
#include "calibration/calibration_internal.h"
#include "core/vanishing_points.h"
#include "viewaware/calibration.h"
#include "viewaware/geometry.h"
#include "viewaware/scene.h"

namespace viewaware {
namespace realdata {

constexpr const char* kCookieTin = "tests/data/cookie_tin/cookie_tin.json";
constexpr const char* kCookieTinHand = "tests/data/cookie_tin/cookie_tin_hand.json";
constexpr const char* kCircleGridXml = "../shared/realdata/ximea_circle_grid/out_camera_data_left.xml";

// Tin: 25.8 x 18.9 x 7.5 cm (box.ply); lengths in units of the height.
constexpr double kTinLong = 25.8 / 7.5;   // 3.44
constexpr double kTinShort = 18.9 / 7.5;  // 2.52

inline bool RealDataPresent() {
  const bool present =
      std::filesystem::exists(testing::SourcePath("../shared/realdata/cookie_tin")) &&
      std::filesystem::exists(testing::SourcePath(kCircleGridXml));
  if (!present) MESSAGE("skipped: ../shared/realdata is not beside the checkout");
  return present;
}

// ---------------------------------------------------------------------------------------
// Cookie tin: calibrate, then back-project the visible corners onto the box's planes.

struct TinMeasurement {
  CalibrationSummary summary;
  bool ok = false;
  double length_x_ground = 0.0;  // Xb (end of axis_x) on z = 0
  double length_y_ground = 0.0;  // Yb (end of axis_y) on z = 0
  double length_x_top = 0.0;     // Xt on the face y = 0: its x
  double height_x_face = 0.0;    // Xt on the face y = 0: its z (1 if consistent)
  double length_y_top = 0.0;     // Yt on the face x = 0: its y
  double height_y_face = 0.0;    // Yt on the face x = 0: its z
  Eigen::Vector2d back_top = Eigen::Vector2d::Zero();  // B on z = 1: (x, y)
  double length_x = 0.0, length_y = 0.0;               // means of the estimates above
  std::vector<FocalValleyPoint> valley;
  double valley_min_focal = 0.0;
  double sigma_px = 0.0;                   // residual scale from the minimum (dof-corrected)
  double focal_low = 0.0, focal_high = 0.0;  // cost <= min + 0.5 sigma^2 (1-sigma interval)
};

// Intersection of the ray through `pixel` with the plane n . X = d (world frame).
inline Eigen::Vector3d OnPlane(const Camera& camera, const Eigen::Vector2d& pixel,
                               const Eigen::Vector3d& n, double d) {
  const Eigen::Vector3d c = camera.camera_center_in_world();
  const Eigen::Vector3d ray = camera.RayDirectionInWorld(pixel);
  const double s = (d - n.dot(c)) / n.dot(ray);
  return c + s * ray;
}

inline std::vector<double> LogFocals(double from, double to, int count) {
  std::vector<double> focals;
  for (int k = 0; k < count; ++k) focals.push_back(from * std::pow(to / from, k / (count - 1.0)));
  return focals;
}

inline TinMeasurement MeasureTin(const std::string& relative_path) {
  TinMeasurement m;
  const std::string path = testing::SourcePath(relative_path);
  std::vector<std::string> warnings;
  const ImageObject object =
      LoadImageObject(path, ResolveCategory(path, ""), SceneOptions(), &warnings);
  CalibrationOptions options;
  options.source = path;
  const int w = object.image.width, h = object.image.height;
  m.ok = internal::CalibrateFrame(options, object.frame, w, h, &m.summary);
  const Camera& camera = m.summary.camera;
  const CoordinateFrame& frame = object.frame;
  // Corners by their role in the annotation: axis ends on the ground, parallel line ends.
  const Eigen::Vector2d xb = frame.axes[0].to, yb = frame.axes[1].to;
  const Eigen::Vector2d xt = frame.parallel[0][0].to;    // U -> Xt
  const Eigen::Vector2d yt = frame.parallel[1][0].to;    // U -> Yt
  const Eigen::Vector2d back = frame.parallel[0][1].to;  // Yt -> B
  m.length_x_ground = OnPlane(camera, xb, Eigen::Vector3d::UnitZ(), 0.0).x();
  m.length_y_ground = OnPlane(camera, yb, Eigen::Vector3d::UnitZ(), 0.0).y();
  const Eigen::Vector3d xt_w = OnPlane(camera, xt, Eigen::Vector3d::UnitY(), 0.0);
  const Eigen::Vector3d yt_w = OnPlane(camera, yt, Eigen::Vector3d::UnitX(), 0.0);
  m.length_x_top = xt_w.x();
  m.height_x_face = xt_w.z();
  m.length_y_top = yt_w.y();
  m.height_y_face = yt_w.z();
  m.back_top = OnPlane(camera, back, Eigen::Vector3d::UnitZ(), 1.0).head<2>();
  m.length_x = (m.length_x_ground + m.length_x_top + m.back_top.x()) / 3.0;
  m.length_y = (m.length_y_ground + m.length_y_top + m.back_top.y()) / 3.0;

  m.valley = FocalValley(options, frame, w, h, LogFocals(300.0, 20000.0, 121));
  double best = std::numeric_limits<double>::infinity();
  for (const FocalValleyPoint& p : m.valley) {
    if (p.valid && p.frame_cost + p.line_cost < best) {
      best = p.frame_cost + p.line_cost;
      m.valley_min_focal = p.focal;
    }
  }
  // 16 pixel residuals (origin 2, up 2, axes 3 x 2, parallel lines 6), 7 parameters.
  m.sigma_px = std::sqrt(2.0 * best / (16 - 7));
  const double threshold = best + 0.5 * m.sigma_px * m.sigma_px;
  m.focal_low = m.focal_high = m.valley_min_focal;
  for (const FocalValleyPoint& p : m.valley) {
    if (!p.valid || p.frame_cost + p.line_cost > threshold) continue;
    m.focal_low = std::min(m.focal_low, p.focal);
    m.focal_high = std::max(m.focal_high, p.focal);
  }
  return m;
}

// ---------------------------------------------------------------------------------------
// Circle grid: the author's OpenCV calibration and detected centres.

// OpenCV's asymmetric circle grid: point i * board_width + j at ((2j + i%2) s, i s, 0).
inline Eigen::Vector3d GridObjectPoint(const GridCalibration& g, int index) {
  const int i = index / g.board_width, j = index % g.board_width;
  return {(2.0 * j + i % 2) * g.square, i * g.square, 0.0};
}

// Normalised (undistorted) -> distorted normalised, OpenCV's 5-coefficient model.
inline Eigen::Vector2d Distort(const double* d, const Eigen::Vector2d& x) {
  const double r2 = x.squaredNorm();
  const double radial = 1.0 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xy = x.x() * x.y();
  return {x.x() * radial + 2.0 * d[2] * xy + d[3] * (r2 + 2.0 * x.x() * x.x()),
          x.y() * radial + d[2] * (r2 + 2.0 * x.y() * x.y()) + 2.0 * d[3] * xy};
}

inline Eigen::Vector2d ProjectGrid(const GridCalibration& g, int view, const Eigen::Vector3d& X) {
  const Eigen::Vector3d c = Rodrigues(g.rvecs[view]) * X + g.tvecs[view];
  const Eigen::Vector2d x = Distort(g.dist, c.head<2>() / c.z());
  return {g.k(0, 0) * x.x() + g.k(0, 2), g.k(1, 1) * x.y() + g.k(1, 2)};
}

// cv::undistortPoints(src, dst, K, D, noArray(), K): fixed-point inversion of Distort.
inline Eigen::Vector2d Undistort(const GridCalibration& g, const Eigen::Vector2d& pixel,
                                 int iterations = 50) {
  const Eigen::Vector2d x0((pixel.x() - g.k(0, 2)) / g.k(0, 0), (pixel.y() - g.k(1, 2)) / g.k(1, 1));
  Eigen::Vector2d x = x0;
  for (int it = 0; it < iterations; ++it) {
    const double r2 = x.squaredNorm();
    const double radial = 1.0 + g.dist[0] * r2 + g.dist[1] * r2 * r2 + g.dist[4] * r2 * r2 * r2;
    const double xy = x.x() * x.y();
    const Eigen::Vector2d tangential(2.0 * g.dist[2] * xy + g.dist[3] * (r2 + 2.0 * x.x() * x.x()),
                                     g.dist[2] * (r2 + 2.0 * x.y() * x.y()) + 2.0 * g.dist[3] * xy);
    x = (x0 - tangential) / radial;
  }
  return {g.k(0, 0) * x.x() + g.k(0, 2), g.k(1, 1) * x.y() + g.k(1, 2)};
}

// Total-least-squares line through points, as the segment between the extreme projections.
inline Segment2d FitSegment(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= points.size();
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const Eigen::Vector2d d = eig.eigenvectors().col(1);
  double lo = 0.0, hi = 0.0;
  for (const Eigen::Vector2d& p : points) {
    lo = std::min(lo, (p - mean).dot(d));
    hi = std::max(hi, (p - mean).dot(d));
  }
  return {mean + lo * d, mean + hi * d};
}

struct GridView {
  int view = 0;
  double tilt_deg = 0.0;          // angle between the board normal and the optical axis
  double reprojection_rms = 0.0;  // author's model vs the stored centres (checks the order)
  // Two orthogonal direction pairs on the board: rows/columns (x, y) and the diagonals
  // (x + y, x - y). Each pair's conditioning: the smaller elevation (degrees) of its two
  // directions out of the image plane, from the author's extrinsics. A direction parallel to
  // the image plane has its vanishing point at infinity and the pair says nothing about f.
  double elevation_deg[2] = {0.0, 0.0};
  bool pair_ok[2] = {false, false}, pair_raw_ok[2] = {false, false};
  double pair_focal[2] = {0.0, 0.0}, pair_focal_raw[2] = {0.0, 0.0};
  int best_pair = 0;  // the better-conditioned pair: the view's estimate
  bool focal_ok = false, focal_raw_ok = false;
  double focal = 0.0;      // from undistorted centres (best pair)
  double focal_raw = 0.0;  // from the stored (distorted) centres (best pair)
  double vp_rms_px = 0.0;  // mean over the two VPs of EstimateVanishingPoint's rms distance
};

// Lines of the grid along a direction, as fitted segments: points grouped by `key`.
template <typename Key>
std::vector<Segment2d> GridLines(const GridCalibration& g, const std::vector<Eigen::Vector2d>& points,
                                 Key key) {
  std::vector<std::pair<int, std::vector<Eigen::Vector2d>>> groups;
  for (size_t index = 0; index < points.size(); ++index) {
    const int i = static_cast<int>(index) / g.board_width, j = static_cast<int>(index) % g.board_width;
    const int k = key(2 * j + i % 2, i);  // grid coordinates (x, y) in units of the spacing
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& e) { return e.first == k; });
    if (it == groups.end()) {
      groups.push_back({k, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(points[index]);
  }
  std::vector<Segment2d> lines;
  for (const auto& group : groups) {
    if (group.second.size() >= 3) lines.push_back(FitSegment(group.second));
  }
  return lines;
}

// f from one orthogonal pair of directions of one view, through the project's VP code.
// pair 0: rows (x) and columns (y); pair 1: the diagonals x + y and x - y.
inline bool GridFocal(const GridCalibration& g, const std::vector<Eigen::Vector2d>& points,
                      int pair, double* focal, double* vp_rms) {
  std::vector<Segment2d> a, b;
  if (pair == 0) {
    a = GridLines(g, points, [](int, int y) { return y; });
    b = GridLines(g, points, [](int x, int) { return x; });
  } else {
    a = GridLines(g, points, [](int x, int y) { return x - y; });
    b = GridLines(g, points, [](int x, int y) { return x + y; });
  }
  // Principal point (320, 256) in OpenCV's convention (pixel centres at integers); all
  // points here are in that convention too, so no half-pixel shift is needed.
  const Eigen::Vector2d c(g.k(0, 2), g.k(1, 2));
  const double scale = std::max(g.width, g.height);
  internal::VanishingPoint va, vb;
  if (!internal::EstimateVanishingPoint(a, c, scale, &va) ||
      !internal::EstimateVanishingPoint(b, c, scale, &vb) || !va.finite || !vb.finite) {
    return false;
  }
  *vp_rms = 0.5 * (va.rms_distance_px + vb.rms_distance_px);
  return internal::FocalFromOrthogonalPair(va.point, vb.point, c, focal);
}

inline std::vector<GridView> MeasureGrid(const GridCalibration& g) {
  std::vector<GridView> views;
  const double kDeg = 180.0 / M_PI;
  for (size_t v = 0; v < g.rvecs.size(); ++v) {
    GridView out;
    out.view = static_cast<int>(v) + 1;
    const Eigen::Matrix3d r = Rodrigues(g.rvecs[v]);
    out.tilt_deg = std::acos(std::min(1.0, std::abs(r(2, 2)))) * kDeg;
    const Eigen::Vector3d dirs[2][2] = {{r.col(0), r.col(1)},
                                        {(r.col(0) + r.col(1)).normalized(),
                                         (r.col(0) - r.col(1)).normalized()}};
    for (int p = 0; p < 2; ++p) {
      out.elevation_deg[p] =
          std::min(std::asin(std::abs(dirs[p][0].z())), std::asin(std::abs(dirs[p][1].z()))) * kDeg;
    }
    out.best_pair = out.elevation_deg[1] > out.elevation_deg[0] ? 1 : 0;
    double sum = 0.0;
    std::vector<Eigen::Vector2d> undistorted;
    for (size_t i = 0; i < g.image_points[v].size(); ++i) {
      sum += (ProjectGrid(g, static_cast<int>(v), GridObjectPoint(g, static_cast<int>(i))) -
              g.image_points[v][i]).squaredNorm();
      undistorted.push_back(Undistort(g, g.image_points[v][i]));
    }
    out.reprojection_rms = std::sqrt(sum / g.image_points[v].size());
    for (int p = 0; p < 2; ++p) {
      double rms = 0.0, rms_raw = 0.0;
      out.pair_ok[p] = GridFocal(g, undistorted, p, &out.pair_focal[p], &rms);
      out.pair_raw_ok[p] = GridFocal(g, g.image_points[v], p, &out.pair_focal_raw[p], &rms_raw);
      if (p == out.best_pair) out.vp_rms_px = rms;
    }
    out.focal_ok = out.pair_ok[out.best_pair];
    out.focal = out.pair_focal[out.best_pair];
    out.focal_raw_ok = out.pair_raw_ok[out.best_pair];
    out.focal_raw = out.pair_focal_raw[out.best_pair];
    views.push_back(out);
  }
  return views;
}

inline double Conditioning(const GridView& v) { return v.elevation_deg[v.best_pair]; }

// Views kept: the better pair's two directions both rise at least this much out of the image
// plane. Below it a vanishing point runs off towards infinity (|v - c| = f cot(elevation)) and
// f^2 = -(v1-c).(v2-c) becomes a product of a huge and a tiny, noisy number; a nearly
// fronto-parallel board (small tilt) has small elevations for every pair, but a large tilt
// about a grid axis is just as bad for that pair. See the report's error-vs-conditioning table.
constexpr double kMinElevationDeg = 8.0;

using viewaware::Median;

}  // namespace realdata

namespace {

using namespace realdata;

TEST_CASE("the hand-annotated cookie tin loads as a one-component box object") {
  if (!RealDataPresent()) return;
  const std::string path = testing::SourcePath(kCookieTin);
  std::vector<std::string> warnings;
  const ImageObject object =
      LoadImageObject(path, ResolveCategory(path, ""), SceneOptions(), &warnings);
  CHECK(warnings.empty());
  CHECK(object.category == "box");
  CHECK(object.image.width == 718);
  CHECK(object.image.height == 480);
  REQUIRE(object.components.size() == 1);
  CHECK(object.edges.empty());
  for (int axis = 0; axis < 3; ++axis) CHECK(object.frame.parallel[axis].size() == 2);
  // The tin is yellow-orange: red > green > blue in its dominant colour.
  const Eigen::Vector3d color = object.components[0].major_color_rgb;
  CHECK(color.x() > color.y());
  CHECK(color.y() > color.z());
}

TEST_CASE("real cookie tin: vanishing points fix f and the tin's proportions come out right") {
  if (!RealDataPresent()) return;
  const TinMeasurement m = MeasureTin(kCookieTin);
  INFO(m.summary.BriefReport());
  REQUIRE(m.ok);
  CHECK(m.summary.focal_source == FocalSource::kVanishingPoints);
  CHECK(m.summary.focal_determined);
  // The refined corners are consistent with a pinhole box to about a pixel.
  CHECK(m.summary.residuals.rms_px < 1.5);
  // A long lens (Canon-style IMG_ name, 3:2 frame): f well above the image size; the valley's
  // 1-sigma interval must contain the solution and be bounded on both sides.
  CHECK(m.summary.camera.focal > 1200.0);
  CHECK(m.summary.camera.focal < 3500.0);
  CHECK(m.focal_low < m.summary.camera.focal * 1.05);
  CHECK(m.focal_high > m.summary.camera.focal * 0.95);
  CHECK(m.focal_low > 300.0);     // not running off the scanned range
  CHECK(m.focal_high < 20000.0);
  // x (right bottom edge, towards the "GALLETAS BIRBA" face) is the 18.9 cm edge, y (left,
  // the landscape face) the 25.8 cm one. Measured about 8 % short each (in height units: the
  // up point's +-3 px on a ~100 px height is 3 %; the rest is the tin's rounded edges and
  // lid), while their ratio is within 2 %. Tolerances: 10 % on lengths, 5 % on the ratio.
  INFO("x " << m.length_x << " (ground " << m.length_x_ground << ", top " << m.length_x_top
            << ", back " << m.back_top.x() << "); y " << m.length_y << " (ground "
            << m.length_y_ground << ", top " << m.length_y_top << ", back " << m.back_top.y()
            << ")");
  CHECK(std::abs(m.length_x / kTinShort - 1.0) < 0.10);
  CHECK(std::abs(m.length_y / kTinLong - 1.0) < 0.10);
  CHECK(std::abs(m.length_y / m.length_x / (kTinLong / kTinShort) - 1.0) < 0.05);
  // The side faces' far top corners sit at height 1.
  CHECK(std::abs(m.height_x_face - 1.0) < 0.10);
  CHECK(std::abs(m.height_y_face - 1.0) < 0.10);
}

TEST_CASE("real circle grid: the stored centres follow OpenCV's asymmetric-grid order") {
  if (!RealDataPresent()) return;
  GridCalibration g;
  REQUIRE(LoadGridCalibration(testing::SourcePath(kCircleGridXml), &g));
  CHECK(g.rvecs.size() == 25);
  CHECK(g.board_width == 4);
  CHECK(g.board_height == 11);
  CHECK(g.k(0, 0) == doctest::Approx(522.78).epsilon(1e-4));
  for (const GridView& v : MeasureGrid(g)) {
    INFO("view " << v.view);
    // The file says 0.094 px on average: our projection of ((2j + i%2) s, i s, 0) agrees.
    CHECK(v.reprojection_rms < 0.3);
    // Undistort inverts Distort.
  }
  const Eigen::Vector2d p(600.0, 30.0);
  const Eigen::Vector2d u = Undistort(g, p);
  const Eigen::Vector2d x((u.x() - g.k(0, 2)) / g.k(0, 0), (u.y() - g.k(1, 2)) / g.k(1, 1));
  const Eigen::Vector2d back = Distort(g.dist, x);
  CHECK((Eigen::Vector2d(back.x() * g.k(0, 0) + g.k(0, 2), back.y() * g.k(1, 1) + g.k(1, 2)) - p)
            .norm() < 1e-3);
}

TEST_CASE("real circle grid: f from two vanishing points per view matches the author's 522.78") {
  if (!RealDataPresent()) return;
  GridCalibration g;
  REQUIRE(LoadGridCalibration(testing::SourcePath(kCircleGridXml), &g));
  const double truth = g.k(0, 0);
  std::vector<double> errors, raw_errors;
  for (const GridView& v : MeasureGrid(g)) {
    if (Conditioning(v) < kMinElevationDeg) continue;
    INFO("view " << v.view << " tilt " << v.tilt_deg << " f " << v.focal << " raw " << v.focal_raw);
    CHECK(v.focal_ok);
    if (v.focal_ok) errors.push_back(std::abs(v.focal / truth - 1.0));
    if (v.focal_raw_ok) raw_errors.push_back(std::abs(v.focal_raw / truth - 1.0));
  }
  REQUIRE(errors.size() >= 8);  // 9 of 25 views pass the 8 degree elevation cut
  const double median = Median(errors), median_raw = Median(raw_errors);
  INFO("median |error|: undistorted " << median << ", raw " << median_raw);
  // Measured (realdata_report): median 1.8 %, per-view range -5.2 .. +1.7 % over 9 views. The
  // per-view scatter (~3 % sd at 8-12 degrees) over 9 views gives a median uncertainty of about
  // 1.25 * 3 / sqrt(9) = 1.25 %: 3 % is the measured value plus one such margin.
  CHECK(median < 0.03);
  // Distortion costs accuracy: the raw centres do worse than the undistorted ones.
  CHECK(median_raw > median);
}

}  // namespace
}  // namespace viewaware
