// viewaware calibrate FILE.json [--focal F] [--hold-focal] [--trace T.jsonl] [--json]
// Coordinate-frame calibration of one LabelMe annotation (App. A.1). --json prints one
// object: {"camera" (as in *.truth.json), "focal_source", "focal_determined",
// "min_singular_value", "min_singular_value_no_prior", "residuals", "summary", "warnings"};
// the brief report goes to stderr. Exit 0 ok, 1 not converged / unusable, 2 bad input.
#include <cstdio>
#include <memory>

#include "cli/commands.h"

#include "viewaware/calibration.h"
#include "viewaware/json_writers.h"
#include "viewaware/labelme.h"
#include "viewaware/scene.h"
#include "viewaware/trace.h"

namespace viewaware::cli {
namespace {

struct CalibrateArgs {
  std::string path;
  double focal = 0.0;
  bool hold_focal = false;
  std::string trace_path;
  bool json = false;
};

int RunCalibrate(const CalibrateArgs& args) {
  const LabelMeDocument document = ReadLabelMe(args.path);
  CalibrationOptions options;
  options.source = args.path;
  options.focal_prior = args.focal;
  options.hold_focal = args.hold_focal;
  TraceRecorder recorder;
  if (!args.trace_path.empty()) options.observers.push_back(&recorder);
  // The annotation's polygons: their box-like outlines are a focal source (silhouettes), as
  // the components' are in `viewaware fit` and the evaluation (no category needed here).
  CalibrationInput input;
  input.frame = ExtractCoordinateFrame(document);
  input.width = document.image_width;
  input.height = document.image_height;
  for (const LabelMeShape& shape : document.shapes) {
    if (shape.shape_type == "polygon" && shape.points.size() >= 3) {
      input.silhouettes.push_back(shape.points);
    }
  }
  CalibrationSummary summary;
  const bool usable = Calibrate(options, input, &summary);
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
  command
      ->add_option("--focal", args->focal,
                   "focal length prior in pixels (default: 1.2 * max(width, height), weak)")
      ->check(CLI::PositiveNumber);
  command->add_flag("--hold-focal", args->hold_focal, "hold f at --focal (focal_source fixed)");
  command->add_option("--trace", args->trace_path, "write the solve's trace (JSON Lines)");
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback([args, exit_code] {
    if (args->hold_focal && !(args->focal > 0.0)) {
      std::fprintf(stderr, "error: --hold-focal needs --focal F\n");
      *exit_code = kExitBadInput;
      return;
    }
    *exit_code = RunGuarded([&] { return RunCalibrate(*args); });
  });
}

}  // namespace viewaware::cli
