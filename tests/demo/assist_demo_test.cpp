// The annotation assistance on the built-in demo (3 images per category, seed 1), against its
// truth: GrabCut outlines against the parts' visible regions, vanishing points against the
// true cameras. The figures over more images and seeds: tests/bench/assist_report.
#include <map>
#include <string>

#include <unistd.h>

#include "demo/assist_measure.h"
#include "test_util.h"
#include <doctest/doctest.h>

namespace viewaware {
namespace {

using namespace assist_measure;

const std::vector<DemoView>& Views() {
  // A folder of this process's own: ctest runs the two cases at once, and a shared one was
  // wiped by one while the other read it ("chair_02.json: no such file").
  static const std::vector<DemoView> views =
      LoadDemoViews(testing::FreshDir("assist_demo_" + std::to_string(::getpid())), 1, 3);
  return views;
}

std::vector<double> Ious(Claimed claimed, std::vector<double>* ceiling = nullptr) {
  std::vector<double> ious;
  for (const DemoView& view : Views()) {
    for (const OutlineScore& score : MeasureOutlines(view, claimed, 4.0)) {
      ious.push_back(score.iou);
      if (ceiling != nullptr) ceiling->push_back(score.ceiling_iou);
    }
  }
  return ious;
}

TEST_CASE(
    "assist demo: a box around each part outlines its visible region, IoU 0.9 in the median") {
  std::vector<double> ceiling;
  const double plain = Median(Ious(Claimed::kNothing, &ceiling));
  const double earlier = Median(Ious(Claimed::kEarlierTrue));
  const double others = Median(Ious(Claimed::kOthersTrue));
  MESSAGE("median IoU: plain box " << plain << ", earlier parts claimed " << earlier
                                   << ", all other parts claimed " << others
                                   << "; the truth through MaskOutline " << Median(ceiling));
  // Measured (65 parts): 0.914, 0.925, 0.953; the polygons of the truth itself 0.980. Over 3
  // seeds x 8 images (assist_report): 0.927, 0.940, 0.958.
  CHECK(Median(ceiling) > 0.97);
  CHECK(plain >= 0.9);
  CHECK(earlier >= 0.9);
  CHECK(others >= 0.94);
  CHECK(others > plain);
}

TEST_CASE("assist demo: the vanishing points of the visible axes are found within 2 degrees") {
  int observable = 0, found = 0;
  std::vector<double> errors, focal_errors;
  for (const DemoView& view : Views()) {
    const VanishingScore score = MeasureVanishing(view);
    bool all_found = true;
    for (int axis = 0; axis < 3; ++axis) {
      if (!score.visible[axis]) continue;  // no line along it shows
      ++observable;
      found += score.error_deg[axis] <= 2.0;
      all_found &= score.error_deg[axis] <= 2.0;
      errors.push_back(score.error_deg[axis]);
    }
    if (all_found && score.focal_px) {
      focal_errors.push_back(std::abs(*score.focal_px / score.true_focal_px - 1.0));
    }
  }
  MESSAGE(found << " of " << observable << " visible axes found; median error " << Median(errors)
                << " deg; f on " << focal_errors.size() << " views with all axes found, median "
                << "|error| " << Median(focal_errors));
  CHECK(found >= 0.6 * observable);
  CHECK(Median(errors) <= 2.0);
  CHECK(focal_errors.size() >= 4);
  CHECK(Median(focal_errors) < 0.05);
}

}  // namespace
}  // namespace viewaware
