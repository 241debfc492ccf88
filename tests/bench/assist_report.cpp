// Prints how the annotation assistance (viewaware/assist.h) fares: GrabCut outlines against the
// demo's visible regions, detected vanishing points against the demo's true cameras, f from the
// lines of the real circle-grid photos against the author's calibration. An accuracy report, not
// a timing benchmark (assist_bench times it): a plain main(). The measurements are the ones
// tests/demo/assist_demo_test.cpp and tests/solver/assist/assist_realdata_test.cpp assert on.
//   ./build/tests/bench/assist_report [IMAGES_PER_CATEGORY (default 8)] [SEEDS (default 3)]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "demo/assist_measure.h"
#include "solver/assist/assist_realdata.h"

#include "viewaware/geometry.h"

namespace {

using namespace viewaware;
using namespace viewaware::assist_measure;

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * (values.size() - 1);
  const size_t low = static_cast<size_t>(position);
  const size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (position - low) * (values[high] - values[low]);
}

void PrintSpread(const char* name, const std::vector<double>& values) {
  std::printf("  %-10s %5zu  median %.3f  p10 %.3f  p25 %.3f  p75 %.3f  min %.3f\n", name,
              values.size(), Median(values), Quantile(values, 0.1), Quantile(values, 0.25),
              Quantile(values, 0.75), Quantile(values, 0.0));
}

void ReportOutlines(const std::vector<std::vector<DemoView>>& seeds, double margin_px) {
  for (Claimed claimed :
       {Claimed::kNothing, Claimed::kEarlierTrue, Claimed::kEarlierOutput, Claimed::kOthersTrue}) {
    std::printf(
        "\n== Outlines: %s; box = the polygon's bounding box + %.0f px; IoU with the "
        "visible region\n",
        ToString(claimed), margin_px);
    std::map<std::string, std::vector<double>> by_category;
    std::vector<double> all, times, seed_medians, ceiling;
    for (const auto& views : seeds) {
      std::vector<double> seed_all;
      for (const DemoView& view : views) {
        for (const OutlineScore& s : MeasureOutlines(view, claimed, margin_px)) {
          by_category[s.category].push_back(s.iou);
          seed_all.push_back(s.iou);
          times.push_back(s.milliseconds);
          ceiling.push_back(s.ceiling_iou);
        }
      }
      seed_medians.push_back(Median(seed_all));
      all.insert(all.end(), seed_all.begin(), seed_all.end());
    }
    for (const auto& [category, values] : by_category) PrintSpread(category.c_str(), values);
    PrintSpread("all", all);
    PrintSpread("(ceiling)", ceiling);  // the truth itself through MaskOutline
    std::printf("  per seed median:");
    for (double m : seed_medians) std::printf(" %.3f", m);
    std::printf("; time per part: median %.0f ms, p90 %.0f ms, max %.0f ms\n", Median(times),
                Quantile(times, 0.9), Quantile(times, 1.0));
  }
}

// Per axis: how often the nearest group is within kFoundDeg and the median angle, over all
// images and over those whose lines along the axis show (VanishingScore::visible).
void PrintAxis(const std::vector<VanishingScore>& scores, int axis, double found_deg) {
  std::vector<double> all, visible;
  int found = 0, found_visible = 0;
  for (const VanishingScore& s : scores) {
    all.push_back(s.error_deg[axis]);
    found += s.error_deg[axis] <= found_deg;
    if (!s.visible[axis]) continue;
    visible.push_back(s.error_deg[axis]);
    found_visible += s.error_deg[axis] <= found_deg;
  }
  std::printf("  %3.0f %% %5.2f  %3d/%-3zu %5.2f", 100.0 * found / scores.size(), Median(all),
              found_visible, visible.size(), Median(visible));
}

void PrintFocal(const std::vector<VanishingScore>& scores) {
  std::vector<double> errors;
  for (const VanishingScore& s : scores) {
    if (s.focal_px) errors.push_back(100.0 * std::abs(*s.focal_px / s.true_focal_px - 1.0));
  }
  std::printf("   %3zu/%-3zu %5.1f %% %5.1f %%\n", errors.size(), scores.size(), Median(errors),
              Quantile(errors, 0.9));
}

void ReportVanishing(const std::vector<std::vector<DemoView>>& seeds) {
  constexpr double kFoundDeg = 2.0;
  std::printf(
      "\n== Vanishing points on the demo: angle (deg) of the nearest returned group's direction "
      "to each true axis (through the true K); found = within %.0f deg; 'visible': the axes "
      "along which the generator annotated two lines or more\n",
      kFoundDeg);
  std::map<std::string, std::vector<VanishingScore>> by_category;
  std::vector<double> times;
  std::vector<std::array<int, 3>> seed_found;
  for (const auto& views : seeds) {
    std::array<int, 3> found{};
    for (const DemoView& view : views) {
      const VanishingScore s = MeasureVanishing(view);
      by_category[s.category].push_back(s);
      by_category["all"].push_back(s);
      times.push_back(s.milliseconds);
      for (int a = 0; a < 3; ++a) found[a] += s.visible[a] && s.error_deg[a] <= kFoundDeg;
    }
    seed_found.push_back(found);
  }
  std::printf(
      "  category  images |  x: found median visible-found median |  y: ... |  z: ... "
      "|  f: determined median|err| p90|err|\n");
  for (const auto& [category, scores] : by_category) {
    std::printf("  %-9s %6zu ", category.c_str(), scores.size());
    for (int a = 0; a < 3; ++a) PrintAxis(scores, a, kFoundDeg);
    PrintFocal(scores);
  }
  std::printf("  visible axes found per seed (x, y, z):");
  for (const auto& f : seed_found) std::printf("  %d/%d/%d", f[0], f[1], f[2]);
  std::printf("\n  time (detection + grouping): median %.0f ms, max %.0f ms\n", Median(times),
              Quantile(times, 1.0));
}

void ReportGrid() {
  using namespace viewaware::realdata;
  const std::string source = VIEWAWARE_SOURCE_DIR;
  std::string folder = source + "/" + kSharedGridFolder;
  if (!std::filesystem::exists(folder)) folder = source + "/" + kAssistGridFolder;
  GridCalibration g;
  if (!LoadGridCalibration(source + "/" + kAssistGridFolder + "/out_camera_data_left.xml", &g)) {
    std::printf("\n== Circle grid: cannot read the calibration\n");
    return;
  }
  const double truth = g.k(0, 0);
  std::printf(
      "\n== Circle grid (%s): f from the detected lines' orthogonal groups; author's "
      "f = %.2f px\n  view  elevation  segments  orthogonal  f undistorted (err)   f raw "
      "(err)\n",
      folder.c_str(), truth);
  std::vector<double> errors, raw_errors, tilted_errors;
  int views = 0, tilted = 0;
  for (const GridLineView& v : MeasureGridLines(folder, g)) {
    ++views;
    std::printf("  %4d  %7.1f  %8d  %10d", v.view, v.elevation_deg, v.segments,
                v.orthogonal_groups);
    if (v.focal) {
      std::printf("   %7.1f (%+5.1f %%, %.1f %%)", *v.focal, 100.0 * (*v.focal / truth - 1.0),
                  100.0 * v.focal_sigma);
    } else {
      std::printf("   %24s", "-");
    }
    if (v.focal_raw) {
      std::printf("   %7.1f (%+5.1f %%)\n", *v.focal_raw, 100.0 * (*v.focal_raw / truth - 1.0));
    } else {
      std::printf("   %17s\n", "-");
    }
    if (v.focal) errors.push_back(100.0 * std::abs(*v.focal / truth - 1.0));
    if (v.focal_raw) raw_errors.push_back(100.0 * std::abs(*v.focal_raw / truth - 1.0));
    if (v.elevation_deg < kMinTiltDeg) continue;
    ++tilted;
    if (v.focal) tilted_errors.push_back(100.0 * std::abs(*v.focal / truth - 1.0));
  }
  std::printf("  views tilted %.0f deg or more: %d; f determined in %zu, median |error| %.1f %%\n",
              kMinTiltDeg, tilted, tilted_errors.size(), Median(tilted_errors));
  std::printf(
      "  f determined in %zu of %d views (undistorted): median |error| %.1f %%, max %.1f "
      "%%; raw: %zu views, median %.1f %%\n",
      errors.size(), views, Median(errors), Quantile(errors, 1.0), raw_errors.size(),
      Median(raw_errors));
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 8;
  const int seed_count = argc > 2 ? std::atoi(argv[2]) : 3;
  const std::string dir =
      (std::filesystem::temp_directory_path() / "viewaware_assist_report").string();
  std::vector<std::vector<DemoView>> seeds;
  for (int seed = 1; seed <= seed_count; ++seed) {
    std::filesystem::remove_all(dir);
    seeds.push_back(LoadDemoViews(dir, static_cast<std::uint64_t>(seed), count));
  }
  std::printf("Annotation assistance on %d demo images per category, seeds 1..%d\n", count,
              seed_count);
  ReportOutlines(seeds, 4.0);
  ReportVanishing(seeds);
  ReportGrid();
  return 0;
}
