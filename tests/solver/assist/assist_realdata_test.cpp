// f from the line segments detected in real photographs (the circle-grid views copied into
// tests/data/real/assist/, PROVENANCE.md there), against the author's OpenCV calibration.
#include "solver/assist/assist_realdata.h"

#include <cmath>
#include <string>
#include <vector>

#include "test_util.h"
#include <doctest/doctest.h>

#include "viewaware/geometry.h"

namespace viewaware {
namespace {

using namespace realdata;

constexpr double kMinTiltDeg = 7.0;  // both board axes at least this far out of the image plane

std::vector<GridLineView> MeasureCopiedViews(double* truth) {
  GridCalibration g;
  const std::string folder = testing::SourcePath(kAssistGridFolder);
  REQUIRE(LoadGridCalibration(folder + "/out_camera_data_left.xml", &g));
  *truth = g.k(0, 0);
  return MeasureGridLines(folder, g);
}

TEST_CASE("real circle grid: f from the board's detected edges within 3 % where they are tilted") {
  double truth = 0.0;
  const std::vector<GridLineView> views = MeasureCopiedViews(&truth);
  REQUIRE(views.size() == 8);
  CHECK(truth == doctest::Approx(522.78).epsilon(1e-4));
  std::vector<double> errors, raw_errors;
  int tilted = 0;
  for (const GridLineView& v : views) {
    if (v.elevation_deg < kMinTiltDeg) continue;
    ++tilted;
    INFO("view " << v.view << " elevation " << v.elevation_deg << " f " << v.focal.value_or(0.0)
                 << " raw " << v.focal_raw.value_or(0.0));
    if (v.focal) {
      errors.push_back(std::abs(*v.focal / truth - 1.0));
      CHECK(v.orthogonal_groups >= 2);
    }
    if (v.focal_raw) raw_errors.push_back(std::abs(*v.focal_raw / truth - 1.0));
  }
  CHECK(tilted == 7);
  MESSAGE("f determined in " << errors.size() << " of " << tilted
                             << " tilted views, median |error| " << Median(errors)
                             << "; raw (distorted) segments: " << raw_errors.size() << " views, "
                             << Median(raw_errors));
  // Measured: 5 of 7, -0.1 / +0.8 / -1.7 / -8.5 / -5.4 %: median 1.7 %. Views 7 and 13 (7.1 and
  // 7.7 degrees) are left undetermined: their vanishing points lie beyond 8 f of the centre.
  REQUIRE(errors.size() >= 4);
  CHECK(Median(errors) < 0.03);
  // The lens's distortion bends the board's long edges: without undistortion f is worse.
  CHECK(Median(raw_errors) > Median(errors));
}

TEST_CASE("real circle grid: a nearly fronto-parallel board leaves f undetermined") {
  double truth = 0.0;
  for (const GridLineView& v : MeasureCopiedViews(&truth)) {
    if (v.view != 4) continue;
    CHECK(v.elevation_deg < 2.0);
    CHECK(v.orthogonal_groups == 2);  // the board's two edge directions are still found
    CHECK_FALSE(v.focal.has_value());
    return;
  }
  FAIL("view 4 is missing");
}

}  // namespace
}  // namespace viewaware
