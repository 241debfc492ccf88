// viewaware evaluate DIR [--json] [--category NAME] [--focal F] [--hold-focal] [--weights ...]
// Every annotation with a <stem>.truth.json beside it: calibration errors and, for the
// initial and the structure-aware cuboids, projected IoU, centre error and structure
// residuals (% of object height); a row per image, then medians per category and overall,
// and the share of images whose true f lies inside the calibration's 68 % and 2-sigma
// intervals.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/options.h"
#include <nlohmann/json.hpp>

#include "viewaware/evaluation.h"

namespace viewaware::cli {
namespace {

struct EvaluateArgs {
  std::string dir, weights, category;
  FocalArgs focal;
  bool json = false;
};

nlohmann::json SetToJson(const CuboidSetErrors& e) {
  return {{"median_iou", e.median_iou},
          {"median_iou_box_like", e.median_iou_box_like},
          {"median_center_error_pct", e.median_center_error_pct},
          {"on_pct", e.on_pct},
          {"on_ground_pct", e.on_ground_pct},
          {"symmetry_pct", e.symmetry_pct}};
}

nlohmann::json MediansToJson(const EvaluationMedians& m) {
  return {{"category", m.category},
          {"images", m.images},
          {"failed", m.failed},
          {"focal_error_pct", m.focal_error_pct},
          {"rotation_error_deg", m.rotation_error_deg},
          {"origin_px", m.origin_px},
          {"up_px", m.up_px},
          {"true_box_iou", m.true_box_iou},
          {"focal_coverage_68", m.focal_coverage_68},
          {"focal_coverage_2sigma", m.focal_coverage_2sigma},
          {"initial", SetToJson(m.initial)},
          {"fitted", SetToJson(m.fitted)}};
}

nlohmann::json ImageToJson(const ImageEvaluation& e) {
  nlohmann::json components = nlohmann::json::array();
  for (const ComponentErrors& c : e.components) {
    components.push_back({{"component", c.component},
                          {"init_method", ToString(c.init_method)},
                          {"iou_initial", c.iou_initial},
                          {"iou_fitted", c.iou_fitted},
                          {"center_error_initial_pct", c.center_error_initial_pct},
                          {"center_error_fitted_pct", c.center_error_fitted_pct}});
  }
  return {{"annotation", e.annotation},
          {"category", e.category},
          {"ok", e.ok},
          {"error", e.error},
          {"focal_error_pct", e.focal_error_pct},
          {"rotation_error_deg", e.rotation_error_deg},
          {"origin_px", e.origin_px},
          {"up_px", e.up_px},
          {"object_height", e.object_height},
          {"focal_source", ToString(e.focal_source)},
          {"focal", e.focal},
          {"true_focal", e.true_focal},
          {"focal_sigma", e.focal_sigma},
          {"focal_interval_68", e.focal_interval_68},
          {"focal_in_68", e.focal_in_68},
          {"focal_in_2sigma", e.focal_in_2sigma},
          {"true_box_iou", e.true_box_iou},
          {"initial", SetToJson(e.initial)},
          {"fitted", SetToJson(e.fitted)},
          {"components", components},
          {"fit_report", e.fit_report}};
}

std::string Cell(double value, const char* format = "%6.2f") {
  if (value < 0.0) return "     -";
  char text[32];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

void PrintRow(const std::string& name, double focal, double rotation, double origin, double up,
              double true_box_iou, const CuboidSetErrors& a, const CuboidSetErrors& b) {
  std::printf("%-26s %s %s %s %s %s | %s %s %s %s %s %s | %s %s %s %s %s %s\n",
              name.substr(0, 26).c_str(), Cell(focal).c_str(), Cell(rotation).c_str(),
              Cell(origin).c_str(), Cell(up).c_str(), Cell(true_box_iou, "%6.3f").c_str(),
              Cell(a.median_iou, "%6.3f").c_str(), Cell(a.median_iou_box_like, "%6.3f").c_str(),
              Cell(a.median_center_error_pct).c_str(), Cell(a.on_pct).c_str(),
              Cell(a.on_ground_pct).c_str(), Cell(a.symmetry_pct).c_str(),
              Cell(b.median_iou, "%6.3f").c_str(), Cell(b.median_iou_box_like, "%6.3f").c_str(),
              Cell(b.median_center_error_pct).c_str(), Cell(b.on_pct).c_str(),
              Cell(b.on_ground_pct).c_str(), Cell(b.symmetry_pct).c_str());
}

// Below this median sigma_f / f the annotations carry no noise to speak of (the noise-free
// demo: 1e-5; real clicks, or the demo at --noise 1.5: 2 to 50 %): f's intervals have no width,
// and whether the truth falls inside them is rounding.
constexpr double kNoiseFreeRelativeSigma = 1e-3;

// The share of images whose true f lies inside its interval: the calibration of sigma_f
// itself, which means something only when the annotations carry noise.
void PrintFocalCoverage(const DatasetEvaluation& result) {
  std::vector<double> relative_sigma;
  for (const ImageEvaluation& e : result.images) {
    if (e.ok && e.focal > 0.0) relative_sigma.push_back(e.focal_sigma / e.focal);
  }
  if (relative_sigma.empty()) return;
  std::nth_element(relative_sigma.begin(), relative_sigma.begin() + relative_sigma.size() / 2,
                   relative_sigma.end());
  const double median = relative_sigma[relative_sigma.size() / 2];
  const EvaluationMedians& m = result.overall;
  if (median < kNoiseFreeRelativeSigma) {
    std::printf("focal interval coverage: not meaningful here: the annotations carry no noise "
                "(median sigma_f %.2g %% of f); see it on noisy data, e.g. demo --noise 1.5\n",
                100.0 * median);
    return;
  }
  std::printf("focal interval coverage (true f inside): 68 %% interval %.0f %%, 2 sigma %.0f %% "
              "of %d images\n",
              100.0 * m.focal_coverage_68, 100.0 * m.focal_coverage_2sigma, m.images - m.failed);
}

int RunEvaluate(const EvaluateArgs& args) {
  EvaluationOptions options;
  options.focal_prior = args.focal.focal;
  options.hold_focal = args.focal.hold;
  options.distortion = args.focal.distortion;
  options.category = args.category;
  std::string why;
  if (!args.weights.empty() && !ParseProxyWeights(args.weights, &options.fit, &why)) {
    std::fprintf(stderr, "error: --weights: %s\n", why.c_str());
    return kExitBadInput;
  }
  const DatasetEvaluation result = EvaluateDirectory(args.dir, options);
  for (const ImageEvaluation& image : result.images) {
    if (!image.ok)
      std::fprintf(stderr, "failed: %s: %s\n", image.annotation.c_str(), image.error.c_str());
  }
  if (args.json) {
    nlohmann::json images = nlohmann::json::array(), categories = nlohmann::json::array();
    for (const ImageEvaluation& image : result.images) images.push_back(ImageToJson(image));
    for (const EvaluationMedians& m : result.per_category) categories.push_back(MediansToJson(m));
    const nlohmann::json out = {{"dir", args.dir},
                                {"images", images},
                                {"per_category", categories},
                                {"overall", MediansToJson(result.overall)}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%-26s %6s %6s %6s %6s %6s | %-41s | %-41s\n", "", "", "", "", "", "truth",
                "initial cuboids", "structure-aware cuboids");
    std::printf("%-26s %6s %6s %6s %6s %6s | %6s %6s %6s %6s %6s %6s | %6s %6s %6s %6s %6s %6s\n",
                "image", "f%", "rot°", "orig", "up", "IoU", "IoU", "IoUbox", "ctr%", "On%", "Gnd%",
                "Sym%", "IoU", "IoUbox", "ctr%", "On%", "Gnd%", "Sym%");
    for (const ImageEvaluation& e : result.images) {
      const std::string name = e.annotation.substr(e.annotation.find_last_of('/') + 1);
      if (!e.ok) {
        std::printf("%-26s failed\n", name.c_str());
        continue;
      }
      PrintRow(name, e.focal_error_pct, e.rotation_error_deg, e.origin_px, e.up_px, e.true_box_iou,
               e.initial, e.fitted);
    }
    std::printf("medians\n");
    for (const EvaluationMedians& m : result.per_category) {
      PrintRow(m.category + " (" + std::to_string(m.images) + ")", m.focal_error_pct,
               m.rotation_error_deg, m.origin_px, m.up_px, m.true_box_iou, m.initial, m.fitted);
    }
    const EvaluationMedians& m = result.overall;
    PrintRow("all (" + std::to_string(m.images) + ", " + std::to_string(m.failed) + " failed)",
             m.focal_error_pct, m.rotation_error_deg, m.origin_px, m.up_px, m.true_box_iou,
             m.initial, m.fitted);
    PrintFocalCoverage(result);
  }
  return result.overall.failed == 0 ? kExitOk : kExitUnusable;
}

}  // namespace

void RegisterEvaluate(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* evaluate =
      app.add_subcommand("evaluate", "errors of calibration and cuboids against *.truth.json");
  evaluate->add_option("dir", args->dir, "folder of annotations (searched recursively)")
      ->required();
  evaluate->add_flag("--json", args->json, "print one JSON object on stdout");
  AddCategoryOption(evaluate, &args->category);
  AddFocalOptions(evaluate, &args->focal);
  evaluate->add_option("--weights", args->weights, "proxy-fit weights, e.g. fit=0.03,pair=3");
  evaluate->callback(
      [args, exit_code] { *exit_code = RunGuarded([&] { return RunEvaluate(*args); }); });
}

}  // namespace viewaware::cli
