// viewaware evaluate-compose DIR [--json] [--per-case] [--pictures OUT_DIR]
//                            [--warp moments|least-squares] [--weights c=,s=,t=,l=]
//                            [--no-cache] [--cache-dir DIR]
// Composes every demo compose case (DIR/<category>/composites/<case>.spec.json) view-aware
// and direct, with colour optimisation off, and prints the figures of
// viewaware/compose_evaluation.h against the true composites: iou_median,
// component_iou_median, contact_gap_px_median, pixel_error_median, time_s_median per mode.
// --per-case (text) prints a row per case before the medians: both IoUs, their difference
// and the view-aware composite's worst component, i.e. where the medians come from.
// --pictures writes OUT_DIR/<category>_<case>.png: direct | view-aware | truth over white.
// The sources come from the fit cache as in `compose` (--no-cache, --cache-dir; the same
// figures either way): a second run on a folder calibrates and fits nothing.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "cli/options.h"
#include "viewaware/compose_evaluation.h"
#include "viewaware/geometry.h"
#include "viewaware/image.h"

namespace viewaware::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

ordered_json MediansJson(const ComposeModeMedians& m) {
  return {{"cases", m.cases},
          {"failed", m.failed},
          {"iou_median", m.iou_median},
          {"component_iou_median", m.component_iou_median},
          {"contact_gap_px_median", m.contact_gap_px_median},
          {"pixel_error_median", m.pixel_error_median},
          {"time_s_median", m.time_s_median}};
}

ordered_json MetricsJson(const CompositeMetrics& m) {
  ordered_json components = ordered_json::object();
  for (const auto& [name, value] : m.component_iou) components[name] = value;
  return {{"iou", m.iou},
          {"component_iou", components},
          {"contact_gap_px_median", Median(m.contact_gaps_px)},
          {"pixel_error", m.pixel_error},
          {"time_s", m.time_s}};
}

// DIR/chair/composites/case_01.spec.json -> chair_case_01
std::string CaseName(const std::string& spec) {
  const fs::path path(spec);
  std::string stem = path.filename().string();
  stem = stem.substr(0, stem.size() - std::string(".spec.json").size());
  return path.parent_path().parent_path().filename().string() + "_" + stem;
}

void PrintPerCase(const ComposeDirectoryEvaluation& evaluation) {
  std::printf("%-20s %10s %8s %8s  %s\n", "case", "view_aware", "direct", "diff",
              "worst component (view_aware)");
  for (const ComposeCaseEvaluation& item : evaluation.cases) {
    if (!item.error.empty()) {
      std::printf("%-20s %s\n", CaseName(item.spec).c_str(), "failed (see the warning)");
      continue;
    }
    std::string worst = "-";
    double worst_iou = 2.0;
    for (const auto& [name, value] : item.view_aware.component_iou) {
      if (value < worst_iou) {
        worst_iou = value;
        worst = name;
      }
    }
    char worst_text[96];
    std::snprintf(worst_text, sizeof(worst_text), worst_iou <= 1.0 ? "%s %.3f" : "%s",
                  worst.c_str(), worst_iou);
    std::printf("%-20s %10.3f %8.3f %+8.3f  %s\n", CaseName(item.spec).c_str(),
                item.view_aware.iou, item.direct.iou, item.view_aware.iou - item.direct.iou,
                worst_text);
  }
}

struct EvaluateComposeArgs {
  std::string dir, pictures;
  ComposeCacheArgs cache;
  bool json = false, per_case = false;
  WarpModel warp = WarpModel::kMoments;
  std::string weights;  // --weights, as compose's
};

int RunEvaluateCompose(const EvaluateComposeArgs& args) {
  ComposeEvaluationOptions options;
  options.pictures = !args.pictures.empty();
  options.compose.warp = args.warp;
  if (!ApplyWeightsArg(args.weights, &options.compose.weights)) return kExitBadInput;
  options.compose.cache_dir = ComposeCacheDir(args.cache);
  const ComposeDirectoryEvaluation evaluation = EvaluateComposeDirectory(args.dir, options);
  ReportComposeCache(options.compose.cache_dir, evaluation.disk_hits, evaluation.disk_writes);
  ordered_json cases = ordered_json::array();
  for (const ComposeCaseEvaluation& item : evaluation.cases) {
    ordered_json entry = {{"spec", item.spec}};
    if (!item.error.empty()) {
      entry["error"] = item.error;
      std::fprintf(stderr, "warning: %s\n", item.error.c_str());
    } else {
      entry["view_aware"] = MetricsJson(item.view_aware);
      entry["direct"] = MetricsJson(item.direct);
      if (options.pictures) {
        fs::create_directories(args.pictures);
        const std::string path = (fs::path(args.pictures) / (CaseName(item.spec) + ".png")).string();
        WritePng(path, item.picture);
        entry["picture"] = path;
      }
    }
    cases.push_back(entry);
  }
  if (args.json) {
    const ordered_json out = {{"dir", args.dir},
                              {"cases", evaluation.cases.size()},
                              {"view_aware", MediansJson(evaluation.view_aware)},
                              {"direct", MediansJson(evaluation.direct)},
                              {"per_case", cases}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    if (args.per_case) PrintPerCase(evaluation);
    std::printf("%-11s %6s %6s %10s %14s %15s %12s\n", "mode", "cases", "iou", "comp_iou",
                "contact_gap_px", "pixel_error", "time_s");
    for (const auto& [name, m] :
         {std::pair<const char*, const ComposeModeMedians*>{"view_aware", &evaluation.view_aware},
          {"direct", &evaluation.direct}}) {
      std::printf("%-11s %6d %6.3f %10.3f %14.2f %15.1f %12.3f\n", name, m->cases, m->iou_median,
                  m->component_iou_median, m->contact_gap_px_median, m->pixel_error_median,
                  m->time_s_median);
    }
    std::printf("(medians over cases; component IoU and gaps over all components / slot pairs)\n");
    if (options.pictures) std::fprintf(stderr, "pictures: %s\n", args.pictures.c_str());
  }
  return evaluation.view_aware.failed == 0 ? kExitOk : kExitUnusable;
}

}  // namespace

void RegisterEvaluateCompose(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvaluateComposeArgs>();
  CLI::App* command = app.add_subcommand(
      "evaluate-compose", "compose the demo's compose cases both ways, against their truth");
  command->add_option("dir", args->dir, "a folder written by `viewaware demo`")->required();
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->add_flag("--per-case", args->per_case,
                    "text: a row per case (both IoUs, their difference, the worst component)");
  command->add_option("--pictures", args->pictures,
                      "write per case direct | view-aware | truth (PNG) into this folder");
  AddComposeCacheOptions(command, &args->cache);
  AddWarpOption(command, &args->warp);
  command->add_option("--weights", args->weights,
                      "the view-aware conjoin's weights, as compose's: c=1,s=0.5,t=0.1,l=1");
  command->callback([args, exit_code] {
    *exit_code = RunGuarded([&] { return RunEvaluateCompose(*args); });
  });
}

}  // namespace viewaware::cli
