// Prints how the calibration fares on real photographs (../shared/realdata): the cookie tin's
// focal length, residuals, focal valley and proportions; the circle grid's per-view f from two
// vanishing points against the author's OpenCV calibration. An accuracy report, not a timing
// benchmark: a plain main(). The measurements are the ones tests/solver/calibration/realdata_test.cpp
// asserts on (that file is included with its test cases compiled out).
//   ./build/tests/bench/realdata_report
#define DOCTEST_CONFIG_DISABLE
#include "../solver/calibration/realdata_test.cpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <array>
#include <cstdio>

namespace {

using namespace viewaware;
using namespace viewaware::realdata;

void ReportTin(const char* name, const char* path) {
  const TinMeasurement m = MeasureTin(path);
  const CalibrationSummary& s = m.summary;
  std::printf("\n== Cookie tin, %s (%s)\n", name, path);
  std::printf("%s\n", s.BriefReport().c_str());
  std::printf(
      "  f = %.1f px from %s (determined: %s); rms %.2f px; origin %.2f px, up %.2f px; "
      "line rms x/y/z %.2f / %.2f / %.2f px\n",
      s.camera.focal, ToString(s.focal_source).c_str(), s.focal_determined ? "yes" : "no",
      s.residuals.rms_px, s.residuals.origin_px, s.residuals.up_px, s.residuals.line_rms_px[0],
      s.residuals.line_rms_px[1], s.residuals.line_rms_px[2]);
  std::printf("  lengths in tin heights (truth: long 25.8/7.5 = %.3f, short 18.9/7.5 = %.3f)\n",
              kTinLong, kTinShort);
  std::printf("    x edge: ground %.3f, side face y=0 %.3f, top z=1 %.3f -> mean %.3f (%+.1f %% "
              "vs short)\n",
              m.length_x_ground, m.length_x_top, m.back_top.x(), m.length_x,
              100.0 * (m.length_x / kTinShort - 1.0));
  std::printf("    y edge: ground %.3f, side face x=0 %.3f, top z=1 %.3f -> mean %.3f (%+.1f %% "
              "vs long)\n",
              m.length_y_ground, m.length_y_top, m.back_top.y(), m.length_y,
              100.0 * (m.length_y / kTinLong - 1.0));
  std::printf("    y/x %.3f (truth %.3f, %+.1f %%); far top corners at height %.3f (x face), "
              "%.3f (y face)\n",
              m.length_y / m.length_x, kTinLong / kTinShort,
              100.0 * (m.length_y / m.length_x / (kTinLong / kTinShort) - 1.0), m.height_x_face,
              m.height_y_face);
  std::printf("  focal valley (cost = frame + lines, 0.5 sum r^2 px^2): minimum at f = %.0f; "
              "residual sigma %.2f px; cost <= min + sigma^2/2 for f in [%.0f, %.0f]\n",
              m.valley_min_focal, m.sigma_px, m.focal_low, m.focal_high);
  std::printf("     f px    frame     lines     total\n");
  for (size_t k = 0; k < m.valley.size(); k += 6) {
    const FocalValleyPoint& p = m.valley[k];
    if (!p.valid) {
      std::printf("  %7.0f   (no valid rotation)\n", p.focal);
      continue;
    }
    std::printf("  %7.0f %8.3f %9.3f %9.3f\n", p.focal, p.frame_cost, p.line_cost,
                p.frame_cost + p.line_cost);
  }
}

void ReportGrid() {
  GridCalibration g;
  const std::string path = testing::SourcePath(kCircleGridXml);
  if (!LoadGridCalibration(path, &g)) {
    std::printf("cannot read %s\n", path.c_str());
    return;
  }
  const double truth = g.k(0, 0);
  std::printf("\n== Ximea circle grid (%s): %zu views %dx%d, %dx%d asymmetric grid, %.0f mm\n",
              path.c_str(), g.rvecs.size(), g.width, g.height, g.board_width, g.board_height,
              g.square);
  std::printf("   author's f = %.2f px, principal point (%.0f, %.0f), k1..k5 = %.4f %.4f %.4f "
              "%.4f %.4f\n",
              truth, g.k(0, 2), g.k(1, 2), g.dist[0], g.dist[1], g.dist[2], g.dist[3], g.dist[4]);
  // Cross-check our undistortion against OpenCV's.
  cv::Mat k(3, 3, CV_64F), d(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.at<double>(r, c) = g.k(r, c);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = g.dist[i];
  double worst = 0.0;
  for (const auto& view : g.image_points) {
    std::vector<cv::Point2d> src, dst;
    for (const Eigen::Vector2d& p : view) src.emplace_back(p.x(), p.y());
    cv::undistortPoints(src, dst, k, d, cv::noArray(), k,
                        cv::TermCriteria(cv::TermCriteria::COUNT, 50, 0.0));
    for (size_t i = 0; i < view.size(); ++i) {
      const Eigen::Vector2d ours = Undistort(g, view[i]);
      worst = std::max(worst, std::hypot(ours.x() - dst[i].x, ours.y() - dst[i].y));
    }
  }
  std::printf("   our undistortion vs cv::undistortPoints (P = K, 50 iterations): max %.2e px\n",
              worst);
  const std::vector<GridView> views = MeasureGrid(g);
  std::vector<GridView> sorted = views;
  std::sort(sorted.begin(), sorted.end(),
            [](const GridView& a, const GridView& b) { return Conditioning(a) < Conditioning(b); });
  std::printf("   elev = smaller elevation of a pair's two directions out of the image plane "
              "(deg); pair 0 rows/columns, 1 diagonals; the better-elevated pair is used\n");
  std::printf("   view  tilt  reproj  elev0  f0 undist  elev1  f1 undist  | pair  VP rms   f undist"
              "   err %%     f raw    err %%\n");
  std::vector<double> err, err_raw, err_all, err_raw_all, signed_err, signed_raw;
  for (const GridView& v : sorted) {
    const double e = v.focal_ok ? 100.0 * (v.focal / truth - 1.0) : NAN;
    const double er = v.focal_raw_ok ? 100.0 * (v.focal_raw / truth - 1.0) : NAN;
    std::printf("   %4d %5.1f  %6.3f  %5.1f  %9.1f  %5.1f  %9.1f  |  %d   %6.3f  %9.1f %7.2f %9.1f %7.2f%s\n",
                v.view, v.tilt_deg, v.reprojection_rms, v.elevation_deg[0],
                v.pair_ok[0] ? v.pair_focal[0] : NAN, v.elevation_deg[1],
                v.pair_ok[1] ? v.pair_focal[1] : NAN, v.best_pair, v.vp_rms_px,
                v.focal_ok ? v.focal : NAN, e, v.focal_raw_ok ? v.focal_raw : NAN, er,
                Conditioning(v) < kMinElevationDeg ? "  (excluded: elevation too small)" : "");
    if (v.focal_ok) err_all.push_back(std::abs(e));
    if (v.focal_raw_ok) err_raw_all.push_back(std::abs(er));
    if (Conditioning(v) < kMinElevationDeg) continue;
    if (v.focal_ok) {
      err.push_back(std::abs(e));
      signed_err.push_back(e);
    }
    if (v.focal_raw_ok) {
      err_raw.push_back(std::abs(er));
      signed_raw.push_back(er);
    }
  }
  auto spread = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? std::make_pair(0.0, 0.0) : std::make_pair(v.front(), v.back());
  };
  std::printf("   elevation >= %.0f deg: %zu views; median |err| undistorted %.2f %% (signed median "
              "%+.2f %%, range %+.2f .. %+.2f %%), raw %.2f %% (signed median %+.2f %%, range "
              "%+.2f .. %+.2f %%)\n",
              kMinElevationDeg, err.size(), Median(err), Median(signed_err), spread(signed_err).first,
              spread(signed_err).second, Median(err_raw), Median(signed_raw),
              spread(signed_raw).first, spread(signed_raw).second);
  std::printf("   all views: median |err| undistorted %.2f %%, raw %.2f %% (%zu / %zu with a real "
              "f)\n",
              Median(err_all), Median(err_raw_all), err_all.size(), err_raw_all.size());
  // Error against tilt, in bins.
  for (int by_tilt = 1; by_tilt >= 0; --by_tilt) {
  std::printf("   %s bin   n  median |err| undist  raw\n", by_tilt ? "tilt     " : "elevation");
  for (double lo : {0.0, 4.0, 8.0, 12.0, 16.0, 20.0, 24.0}) {
    std::vector<double> a, b;
    for (const GridView& v : views) {
      const double x = by_tilt ? v.tilt_deg : Conditioning(v);
      if (x < lo || x >= lo + 4.0) continue;
      if (v.focal_ok) a.push_back(std::abs(100.0 * (v.focal / truth - 1.0)));
      if (v.focal_raw_ok) b.push_back(std::abs(100.0 * (v.focal_raw / truth - 1.0)));
    }
    if (a.empty() && b.empty()) continue;
    std::printf("   %9.0f-%-3.0f %3zu  %8.2f %%          %6.2f %%\n", lo, lo + 4.0, a.size(),
                Median(a), Median(b));
  }
  }
}

}  // namespace

// The circle grid through Calibrate, as `viewaware calibrate [--distortion ...]` runs it: per
// view an annotation of the stored (distorted) centres, in our pixel convention (+0.5): the
// origin at centre 0, axis_x along row 0, axis_y along the first column, every other row and
// column as parallel_x / parallel_y lines from its first centre to its last (the clicked
// ends). The board is flat, so z (its normal) has no image: axis_z and up are the author's
// projection of (0, 0, 3 s) (x, y, z right-handed: behind the board), a virtual annotation that only the frame's equations see (the
// frame alone leaves f free: f comes from the rows' and columns' vanishing points). Each view
// raw and with the author's coefficients: f, its 68 % interval, the truth inside it.
void ReportGridCalibration() {
  GridCalibration g;
  if (!LoadGridCalibration(testing::SourcePath(kCircleGridXml), &g)) return;
  const double truth = g.k(0, 0);
  std::array<double, 5> lens;
  for (int i = 0; i < 5; ++i) lens[i] = g.dist[i];
  const Eigen::Vector2d half(0.5, 0.5);
  std::printf("\n   Calibrate per view (raw | --distortion %.4f,%.4f,%.4f,%.4f,%.4f), author's "
              "f = %.2f:\n",
              lens[0], lens[1], lens[2], lens[3], lens[4], truth);
  std::printf("   view     f raw  68 %% interval    in  det |  f undist  68 %% interval    in  "
              "det\n");
  int counts[2][3] = {{0, 0, 0}, {0, 0, 0}};  // views, inside 68 %, inside 2 sigma
  std::vector<double> errors[2];
  for (size_t v = 0; v < g.image_points.size(); ++v) {
    const std::vector<Eigen::Vector2d>& p = g.image_points[v];
    auto at = [&](int i, int j) { return p[i * g.board_width + j] + half; };
    CalibrationInput input;
    input.width = g.width;
    input.height = g.height;
    CoordinateFrame& frame = input.frame;
    frame.origin = at(0, 0);
    frame.up = ProjectGrid(g, static_cast<int>(v), Eigen::Vector3d(0.0, 0.0, 3.0 * g.square)) + half;
    frame.axes[0] = {frame.origin, at(0, g.board_width - 1)};
    frame.axes[1] = {frame.origin, at(g.board_height - 1 - (g.board_height - 1) % 2, 0)};
    frame.axes[2] = {frame.origin, frame.up};
    for (int i = 1; i < g.board_height; ++i) frame.parallel[0].push_back({at(i, 0), at(i, g.board_width - 1)});
    for (int parity = 0; parity < 2; ++parity) {
      const int last = g.board_height - 1 - ((g.board_height - 1 - parity) % 2);
      for (int j = parity == 0 ? 1 : 0; j < g.board_width; ++j) {
        frame.parallel[1].push_back({at(parity, j), at(last, j)});
      }
    }
    std::printf("   %4zu", v + 1);
    for (int corrected = 0; corrected < 2; ++corrected) {
      CalibrationOptions options;
      if (corrected) options.distortion = lens;
      CalibrationSummary s;
      bool ok = false;
      try {
        ok = Calibrate(options, input, &s);
      } catch (const InputError& e) {  // the virtual z axis along x or y in this view
        std::printf("  (%s)", e.what());
        break;
      }
      const double f = s.camera.focal, sigma_log = std::log(s.focal_interval_68[1] / f);
      const bool in68 = truth >= s.focal_interval_68[0] && truth <= s.focal_interval_68[1];
      const bool in2 = std::abs(std::log(truth / f)) <= 2.0 * sigma_log;
      std::printf("  %8.1f [%6.1f, %6.1f] %4s %4s %s", f, s.focal_interval_68[0],
                  s.focal_interval_68[1], in68 ? "yes" : "no", s.focal_determined ? "yes" : "no",
                  corrected ? "" : "|");
      if (!ok) std::printf("(failed) ");
      ++counts[corrected][0];
      counts[corrected][1] += in68;
      counts[corrected][2] += in2;
      errors[corrected].push_back(std::abs(f / truth - 1.0) * 100.0);
    }
    std::printf("\n");
  }
  for (int corrected = 0; corrected < 2; ++corrected) {
    std::printf("   %s: median |f error| %.2f %%; truth inside the 68 %% interval in %d / %d "
                "views, inside 2 sigma in %d / %d\n",
                corrected ? "with the distortion" : "raw", Median(errors[corrected]),
                counts[corrected][1], counts[corrected][0], counts[corrected][2],
                counts[corrected][0]);
  }
  // Camera::Undistort (the CLI's) against cv::undistortPoints run to convergence.
  Camera camera;
  camera.focal = truth;
  camera.width = g.width;
  camera.height = g.height;
  camera.distortion = lens;
  cv::Mat k = (cv::Mat_<double>(3, 3) << truth, 0, 0.5 * g.width, 0, truth, 0.5 * g.height, 0, 0, 1);
  cv::Mat d(1, 5, CV_64F, lens.data());
  double worst = 0.0;
  for (const auto& view : g.image_points) {
    std::vector<cv::Point2d> src, dst;
    for (const Eigen::Vector2d& q : view) src.emplace_back(q.x(), q.y());
    cv::undistortPoints(src, dst, k, d, cv::noArray(), k,
                        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-15));
    for (size_t i = 0; i < view.size(); ++i) {
      const Eigen::Vector2d ours = camera.Undistort(view[i]);
      worst = std::max(worst, std::hypot(ours.x() - dst[i].x, ours.y() - dst[i].y));
    }
  }
  std::printf("   Camera::Undistort vs cv::undistortPoints (200 iterations): max %.2e px\n", worst);
}

int main() {
  if (!std::filesystem::exists(testing::SourcePath("../shared/realdata"))) {
    std::printf("../shared/realdata is not beside the checkout: nothing to report\n");
    return 0;
  }
  ReportTin("refined annotation", kCookieTin);
  ReportTin("original hand annotation", kCookieTinHand);
  ReportGrid();
  ReportGridCalibration();
  return 0;
}
