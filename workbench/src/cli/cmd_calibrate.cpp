// viewaware calibrate FILE.json [--category NAME] [--focal F] [--hold-focal] [--trace T.jsonl]
//                               [--json]
// Coordinate-frame calibration of one LabelMe annotation (App. A.1). --json prints one
// object: {"camera" (as in *.truth.json), "focal_source", "focal_determined",
// "min_singular_value", "min_singular_value_no_prior", "residuals", "summary", "warnings"};
// the brief report goes to stderr. Exit 0 ok, 1 not converged / unusable / cancelled (Ctrl-C:
// the calibration ends at once, nothing is written), 2 bad input.
#include <atomic>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "viewaware/calibration.h"
#include "viewaware/json_writers.h"
#include "viewaware/trace.h"

namespace viewaware::cli {
namespace {

struct CalibrateArgs {
  std::string path, category;
  FocalArgs focal;
  std::string trace_path;
  bool json = false;
};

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
  // as `viewaware fit` and the evaluation calibrate; without one, every polygon of the file.
  CalibrationInput input;
  if (annotation.object) {
    input = CalibrationInputOf(*annotation.object);
  } else {
    input.frame = annotation.frame;
    input.silhouettes = annotation.polygons;
    input.width = AnnotationImage(annotation).width;
    input.height = AnnotationImage(annotation).height;
  }
  // Ctrl-C stops every solve of the calibration, the quiet starts and rounds included.
  const InterruptScope interrupt;
  const std::atomic<bool>* interrupted = interrupt.flag();
  options.stop_requested = [interrupted] { return interrupted->load(); };
  const bool usable = Calibrate(options, input, &summary);
  if (summary.solve.termination == Termination::kUserStop) {
    std::fprintf(stderr, "%s: calibration cancelled (Ctrl-C); nothing written\n",
                 args.path.c_str());
    return kExitUnusable;
  }
  if (!args.trace_path.empty()) WriteTraces(args.trace_path, {recorder.trace()});
  std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());
  if (args.json) std::printf("%s\n", CalibrationSummaryToJson(summary).dump(2).c_str());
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
