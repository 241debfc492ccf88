// viewaware calibrate FILE.json [--category NAME] [--focal F] [--hold-focal] [--trace T.jsonl]
//                               [--json]
// Coordinate-frame calibration of one LabelMe annotation (App. A.1). --json prints one
// object: {"camera" (as in *.truth.json), "focal_source", "focal_determined",
// "min_singular_value", "min_singular_value_no_prior", "residuals", "summary", "warnings"};
// the brief report goes to stderr. Exit 0 ok, 1 not converged / unusable, 2 bad input.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/options.h"
#include "viewaware/calibration.h"
#include "viewaware/trace.h"

namespace viewaware::cli {
namespace {

struct CalibrateArgs {
  std::string path, category;
  FocalArgs focal;
  std::string trace_path;
  bool json = false;
};

nlohmann::ordered_json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

template <size_t N>
nlohmann::ordered_json Array(const std::array<double, N>& values) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (double value : values) out.push_back(value);
  return out;
}

nlohmann::ordered_json CalibrationToJson(const CalibrationSummary& summary) {
  const Camera& camera = summary.camera;
  const CalibrationResiduals& r = summary.residuals;
  nlohmann::ordered_json out;
  out["camera"] = {{"focal", camera.focal},
                   {"euler_zyx", Vector(camera.euler_zyx)},
                   {"translation", Vector(camera.translation)},
                   {"width", camera.width},
                   {"height", camera.height}};
  out["focal_source"] = summary.focal_source;
  out["focal_determined"] = summary.focal_determined;
  out["min_singular_value"] = summary.min_singular_value;
  out["min_singular_value_no_prior"] = summary.min_singular_value_no_prior;
  out["residuals"] = {{"a1_equations", Array(r.a1_equations)},
                      {"a1_relative", Array(r.a1_relative)},
                      {"origin_px", r.origin_px},
                      {"up_px", r.up_px},
                      {"axis_px", Array(r.axis_px)},
                      {"line_rms_px", Array(r.line_rms_px)},
                      {"circle_rms_px", Array(r.circle_rms_px)},
                      {"rms_px", r.rms_px}};
  const SolveSummary& s = summary.solve;
  out["summary"] = {{"termination", s.termination}, {"message", s.message},
                    {"iterations", s.iterations},   {"initial_cost", s.initial_cost},
                    {"final_cost", s.final_cost},   {"time_s", s.time_s}};
  out["warnings"] = summary.warnings;
  return out;
}

int RunCalibrate(const CalibrateArgs& args) {
  // Read and checked as by every command (the image's size, the polygons).
  const Annotation annotation = ReadAnnotation(args.path, args.category, /*need_category=*/false);
  for (const std::string& warning : annotation.warnings) {
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }
  CalibrationOptions options;
  options.source = args.path;
  ApplyFocal(args.focal, &options);
  TraceRecorder recorder;
  if (!args.trace_path.empty()) options.observers.push_back(&recorder);
  CalibrationSummary summary;
  // The silhouettes' box-like outlines are a focal source: with a category its components,
  // as `viewaware fit` and the evaluation calibrate (CalibrateImageObject); without one,
  // every polygon of the file.
  const bool usable =
      annotation.object
          ? CalibrateImageObject(options, *annotation.object, &summary)
          : CalibrateWithSilhouettes(options, annotation.frame, annotation.polygons,
                                     annotation.image.width, annotation.image.height, &summary);
  if (!args.trace_path.empty()) WriteTraces(args.trace_path, {recorder.trace()});
  std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());
  if (args.json) std::printf("%s\n", CalibrationToJson(summary).dump(2).c_str());
  return usable ? kExitOk : kExitUnusable;
}

}  // namespace

void RegisterCalibrate(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* command = app.add_subcommand(
      "calibrate", "coordinate-frame camera calibration of a LabelMe annotation (App. A.1)");
  command->add_option("file", args->path, "the LabelMe annotation (.json)")->required();
  AddCategoryOption(command, &args->category);
  AddFocalOptions(command, &args->focal);
  command->add_option("--trace", args->trace_path, "write the solve's trace (JSON Lines)");
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback(
      [args, exit_code] { *exit_code = RunGuarded([&] { return RunCalibrate(*args); }); });
}

}  // namespace viewaware::cli
