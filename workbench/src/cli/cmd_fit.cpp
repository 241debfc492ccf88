// viewaware fit FILE.json [--category NAME] [--focal F] [--hold-focal]
//                         [--weights fit=0.03,unary=10,pair=3]
//                         [--trace T.jsonl] [--json] [--out FITTED.json]
// Calibrates the coordinate frame, then fits the structure-aware cuboid proxies (§3.2).
// Ctrl-C ends the calibration or the fit at once: nothing is written (no trace, no --out),
// exit 1.
#include <atomic>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "viewaware/calibration.h"
#include "viewaware/json_writers.h"
#include "viewaware/labelme.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"
#include "viewaware/trace.h"

namespace viewaware::cli {
namespace {

nlohmann::json Vector3ToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json EnergiesToJson(const ProxyEnergies& e) {
  return {{"fit", e.fit}, {"unary", e.unary}, {"pair", e.pair}, {"total", e.total()}};
}

// Stops the proxy fit's solve once Ctrl-C was pressed.
class InterruptObserver : public SolverObserver {
 public:
  explicit InterruptObserver(const std::atomic<bool>* flag) : flag_(flag) {}
  ObserverAction OnIteration(const IterationRecord&) override {
    return flag_->load() ? ObserverAction::kStop : ObserverAction::kContinue;
  }

 private:
  const std::atomic<bool>* flag_;
};

// The message of a cancelled step; exit 1.
int Cancelled(const std::string& file, const char* step) {
  std::fprintf(stderr, "%s: %s cancelled (Ctrl-C); nothing written\n", file.c_str(), step);
  return kExitUnusable;
}

struct FitArgs {
  std::string file, category, weights, trace, out;
  FocalArgs focal;
  bool json = false;
};

int RunFit(const FitArgs& args) {
  // Read and checked as by every command (the image's size, the polygons).
  Annotation annotation = ReadAnnotation(args.file, args.category, /*need_category=*/true);
  const CategorySpec& spec = *annotation.spec;
  ImageObject& object = *annotation.object;
  for (const std::string& warning : annotation.warnings) {
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }

  ProxyFitOptions fit;
  std::string why;
  if (!args.weights.empty() && !ParseProxyWeights(args.weights, &fit, &why)) {
    std::fprintf(stderr, "error: --weights: %s\n", why.c_str());
    return kExitBadInput;
  }
  CalibrationOptions calibration;
  calibration.source = args.file;
  ApplyFocal(args.focal, &calibration);
  TraceRecorder calibration_trace, fit_trace;
  if (!args.trace.empty()) calibration.observers.push_back(&calibration_trace);
  const InterruptScope interrupt;
  const std::atomic<bool>* interrupted = interrupt.flag();
  calibration.stop_requested = [interrupted] { return interrupted->load(); };
  CalibrationSummary calibrated;
  const bool calibrated_ok = Calibrate(calibration, CalibrationInputOf(object), &calibrated);
  if (calibrated.solve.termination == Termination::kUserStop) {
    return Cancelled(args.file, "calibration");
  }
  std::fprintf(stderr, "%s\n", calibrated.BriefReport().c_str());
  if (!calibrated_ok) {
    if (!args.trace.empty()) WriteTraces(args.trace, {calibration_trace.TakeTrace()});
    std::fprintf(stderr, "error: %s: calibration failed; no cuboids fitted\n", args.file.c_str());
    return kExitUnusable;
  }
  object.camera = calibrated.camera;

  fit.spec = &spec;
  fit.source = args.file;
  InterruptObserver stop(interrupted);
  fit.observers.push_back(&stop);
  if (!args.trace.empty()) fit.observers.push_back(&fit_trace);  // last: keeps the header
  ProxyFitSummary summary;
  const bool fitted = FitProxies(fit, calibrated.camera, &object, &summary);
  if (summary.solve.termination == Termination::kUserStop) return Cancelled(args.file, "fit");
  std::fprintf(stderr, "%s\n", summary.BriefReport().c_str());
  if (!args.trace.empty()) {
    WriteTraces(args.trace, {calibration_trace.TakeTrace(), fit_trace.TakeTrace()});
  }
  if (!summary.message.empty()) {
    std::fprintf(stderr, "error: %s\n", summary.message.c_str());
    return kExitBadInput;
  }

  const Camera& camera = calibrated.camera;
  const nlohmann::json camera_json = CameraToJson(camera);
  nlohmann::json cuboids = nlohmann::json::array();
  for (size_t i = 0; i < object.components.size(); ++i) {
    const Component& component = object.components[i];
    const Cuboid box = component.proxy.value_or(summary.init[i].cuboid);
    cuboids.push_back({{"component", component.name()},
                       {"center", Vector3ToJson(box.center)},
                       {"size", Vector3ToJson(box.size)},
                       {"init_method", ToString(summary.init[i].init_method)},
                       {"gauge", summary.init[i].gauge},
                       {"shape", ToString(summary.init[i].shape)},
                       {"taper", summary.init[i].taper},
                       {"initial_center", Vector3ToJson(summary.init[i].cuboid.center)},
                       {"initial_size", Vector3ToJson(summary.init[i].cuboid.size)}});
  }
  if (!args.out.empty()) {
    LabelMeDocument& document = annotation.document;
    document.extra["viewaware_camera"] = camera_json;
    document.extra["viewaware_focal_source"] = ToString(calibrated.focal_source);
    document.extra["viewaware_cuboids"] = cuboids;
    WriteLabelMe(args.out, document);
    std::fprintf(stderr, "wrote %s\n", args.out.c_str());
  }
  if (args.json) {
    nlohmann::json solve = SolveSummaryToJson(summary.solve);
    solve["residual_blocks"] = summary.residual_blocks;
    solve["usable"] = summary.IsSolutionUsable();
    const nlohmann::json out = {
        {"file", args.file},
        {"category", spec.name},
        {"camera", camera_json},
        {"focal_source", ToString(calibrated.focal_source)},
        {"focal_sigma", calibrated.focal_sigma},
        {"focal_interval_68", calibrated.focal_interval_68},
        {"cuboids", cuboids},
        {"energies",
         {{"before", EnergiesToJson(summary.before)}, {"after", EnergiesToJson(summary.after)}}},
        {"summary", solve}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%-16s %-17s %-10s %-14s %28s %24s\n", "component", "init_method", "shape",
                "gauge", "center (x, y, z)", "size (x, y, z)");
    for (const auto& c : cuboids) {
      const auto& p = c["center"];
      const auto& s = c["size"];
      std::printf("%-16s %-17s %-10s %-14s %9.4f %9.4f %9.4f %7.4f %7.4f %7.4f\n",
                  c["component"].get<std::string>().c_str(),
                  c["init_method"].get<std::string>().c_str(),
                  c["shape"].get<std::string>().c_str(),
                  c["gauge"].get<std::string>().substr(0, 14).c_str(), p[0].get<double>(),
                  p[1].get<double>(), p[2].get<double>(), s[0].get<double>(), s[1].get<double>(),
                  s[2].get<double>());
    }
    std::printf("energy      fit %.4g -> %.4g, unary %.4g -> %.4g, pair %.4g -> %.4g\n",
                summary.before.fit, summary.after.fit, summary.before.unary, summary.after.unary,
                summary.before.pair, summary.after.pair);
  }
  return fitted ? kExitOk : kExitUnusable;
}

}  // namespace

void RegisterFit(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<FitArgs>();
  CLI::App* fit = app.add_subcommand("fit", "calibrate, then fit the structure-aware cuboids");
  fit->add_option("file", args->file, "LabelMe annotation (.json)")->required();
  AddCategoryOption(fit, &args->category);
  AddFocalOptions(fit, &args->focal);
  fit->add_option("--weights", args->weights, "e.g. fit=0.03,unary=10,pair=3 (any subset)");
  fit->add_option("--trace", args->trace, "write the calibration and proxy_fit traces (JSONL)");
  fit->add_flag("--json", args->json, "print one JSON object on stdout");
  fit->add_option("--out", args->out, "write the annotation with camera and cuboids");
  fit->callback([args, exit_code] { *exit_code = RunGuarded([&] { return RunFit(*args); }); });
}

}  // namespace viewaware::cli
