// viewaware evaluate-compose DIR [--json]
// Composes every demo compose case (DIR/<category>/composites/<case>.spec.json) view-aware
// and direct, and compares each with its true composite (<case>.truth.png, .truth.labels.png;
// the grey levels listed in the spec's "truth.labels"):
//   iou_median              whole-object silhouette IoU (alpha >= 128 against the truth's)
//   component_iou_median    per component, matched by name
//   contact_gap_px_median   after the 2D conjoin, distance between matched slot-point centres
//   pixel_error_median      mean absolute RGB error (0..255) inside the union of the masks
// Colour optimisation is off throughout (it is not implemented yet).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "viewaware/compose.h"
#include "viewaware/geometry.h"
#include "viewaware/errors.h"
#include "viewaware/image.h"

namespace viewaware::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

double Iou(const std::vector<bool>& a, const std::vector<bool>& b) {
  size_t inter = 0, uni = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    inter += a[i] && b[i];
    uni += a[i] || b[i];
  }
  return uni == 0 ? 1.0 : static_cast<double>(inter) / uni;
}

std::vector<bool> LevelMask(const Image& labels, int level) {
  std::vector<bool> mask(static_cast<size_t>(labels.width) * labels.height);
  for (int y = 0; y < labels.height; ++y) {
    for (int x = 0; x < labels.width; ++x) mask[y * labels.width + x] = labels.at(x, y)[0] == level;
  }
  return mask;
}

std::vector<bool> AlphaMask(const Image& rgba) {
  std::vector<bool> mask(static_cast<size_t>(rgba.width) * rgba.height);
  for (int y = 0; y < rgba.height; ++y) {
    for (int x = 0; x < rgba.width; ++x) {
      mask[y * rgba.width + x] = rgba.channels == 4 ? rgba.at(x, y)[3] >= 128 : true;
    }
  }
  return mask;
}

struct ModeMetrics {
  std::vector<double> iou, component_iou, gaps, pixel_error, time_s;
  int failed = 0;
  ordered_json Json() const {
    return {{"cases", iou.size()},
            {"failed", failed},
            {"iou_median", Median(iou)},
            {"component_iou_median", Median(component_iou)},
            {"contact_gap_px_median", Median(gaps)},
            {"pixel_error_median", Median(pixel_error)},
            {"time_s_median", Median(time_s)}};
  }
};

struct Truth {
  Image rgba, labels;
  std::map<std::string, int> levels;
};

Truth ReadTruth(const ComposeSpec& spec) {
  const fs::path folder = fs::path(spec.path).parent_path();
  const auto& truth = spec.extra.contains("truth") ? spec.extra["truth"] : ordered_json();
  if (!truth.is_object() || !truth.contains("image") || !truth.contains("labels_image") ||
      !truth.contains("labels") || !truth["labels"].is_object()) {
    throw InputError(spec.path, "truth", "missing or incomplete (image, labels_image, labels)");
  }
  Truth t;
  t.rgba = ReadImage((folder / truth["image"].get<std::string>()).string(), true);
  t.labels = ReadImage((folder / truth["labels_image"].get<std::string>()).string());
  for (auto it = truth["labels"].begin(); it != truth["labels"].end(); ++it) {
    t.levels[it.key()] = it.value().get<int>();
  }
  return t;
}

ordered_json EvaluateCase(const ComposeSpec& spec, const Truth& truth, bool direct,
                          SourceCache* cache, ModeMetrics* metrics) {
  ComposeOptions options;
  options.direct = direct;
  Composition c;
  const auto start = std::chrono::steady_clock::now();
  Compose(spec, options, cache, &c);
  const double time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (c.composite.width != truth.rgba.width || c.composite.height != truth.rgba.height) {
    throw InputError(spec.path, "truth.image", "its size differs from the base image's");
  }
  const std::vector<bool> ours = AlphaMask(c.composite), theirs = AlphaMask(truth.rgba);
  const double iou = Iou(ours, theirs);
  std::vector<double> component_iou;
  ordered_json per_component = ordered_json::object();
  for (const ComposedComponent& part : c.components) {
    const auto level = truth.levels.find(part.name);
    const double value =
        level == truth.levels.end()
            ? 0.0
            : Iou(LevelMask(c.labels, part.label), LevelMask(truth.labels, level->second));
    component_iou.push_back(value);
    per_component[part.name] = value;
  }
  const std::vector<double> gaps = ContactGapsPx(c);
  double error = 0.0;
  size_t count = 0;
  for (int y = 0; y < truth.rgba.height; ++y) {
    for (int x = 0; x < truth.rgba.width; ++x) {
      const size_t i = static_cast<size_t>(y) * truth.rgba.width + x;
      if (!ours[i] && !theirs[i]) continue;
      const std::uint8_t* a = c.composite.at(x, y);
      const std::uint8_t* b = truth.rgba.at(x, y);
      for (int k = 0; k < 3; ++k) {
        const int va = ours[i] ? a[k] : 0, vb = theirs[i] ? b[k] : 0;
        error += std::abs(va - vb) / 3.0;
      }
      ++count;
    }
  }
  const double pixel_error = count ? error / count : 0.0;
  metrics->iou.push_back(iou);
  metrics->component_iou.insert(metrics->component_iou.end(), component_iou.begin(),
                                component_iou.end());
  metrics->gaps.insert(metrics->gaps.end(), gaps.begin(), gaps.end());
  metrics->pixel_error.push_back(pixel_error);
  metrics->time_s.push_back(time_s);
  return {{"iou", iou},
          {"component_iou", per_component},
          {"contact_gap_px_median", Median(gaps)},
          {"pixel_error", pixel_error},
          {"time_s", time_s}};
}

struct EvaluateComposeArgs {
  std::string dir;
  bool json = false;
};

int RunEvaluateCompose(const EvaluateComposeArgs& args) {
  std::error_code ec;
  if (!fs::is_directory(args.dir, ec)) throw InputError(args.dir, "", "not a folder");
  std::vector<fs::path> specs;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(args.dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && entry.path().parent_path().filename() == "composites" &&
        name.size() > 10 && name.compare(name.size() - 10, 10, ".spec.json") == 0) {
      specs.push_back(entry.path());
    }
  }
  std::sort(specs.begin(), specs.end());
  if (specs.empty()) {
    throw InputError(args.dir, "", "no compose cases (*/composites/*.spec.json); run `viewaware demo`");
  }
  ModeMetrics view_aware, direct;
  ordered_json cases = ordered_json::array();
  std::map<std::string, SourceCache> caches;  // per category folder: each source fitted once
  for (const fs::path& path : specs) {
    ordered_json entry = {{"spec", path.string()}};
    try {
      const ComposeSpec spec = ReadComposeSpec(path.string());
      const Truth truth = ReadTruth(spec);
      SourceCache& cache = caches[path.parent_path().parent_path().string()];
      entry["view_aware"] = EvaluateCase(spec, truth, false, &cache, &view_aware);
      entry["direct"] = EvaluateCase(spec, truth, true, &cache, &direct);
    } catch (const InputError& e) {
      entry["error"] = e.what();
      ++view_aware.failed;
      ++direct.failed;
      std::fprintf(stderr, "warning: %s\n", e.what());
    }
    cases.push_back(entry);
  }
  if (args.json) {
    const ordered_json out = {{"dir", args.dir},
                              {"cases", specs.size()},
                              {"view_aware", view_aware.Json()},
                              {"direct", direct.Json()},
                              {"per_case", cases}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%-11s %6s %6s %10s %14s %15s %12s\n", "mode", "cases", "iou", "comp_iou",
                "contact_gap_px", "pixel_error", "time_s");
    for (const auto& [name, m] : {std::pair<const char*, const ModeMetrics*>{"view_aware", &view_aware},
                                  {"direct", &direct}}) {
      std::printf("%-11s %6zu %6.3f %10.3f %14.2f %15.1f %12.3f\n", name, m->iou.size(),
                  Median(m->iou), Median(m->component_iou), Median(m->gaps),
                  Median(m->pixel_error), Median(m->time_s));
    }
    std::printf("(medians over cases; component IoU and gaps over all components / slot pairs)\n");
  }
  return view_aware.failed == 0 ? kExitOk : kExitUnusable;
}

}  // namespace

void RegisterEvaluateCompose(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EvaluateComposeArgs>();
  CLI::App* command = app.add_subcommand(
      "evaluate-compose", "compose the demo's compose cases both ways, against their truth");
  command->add_option("dir", args->dir, "a folder written by `viewaware demo`")->required();
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback([args, exit_code] {
    *exit_code = RunGuarded([&] { return RunEvaluateCompose(*args); });
  });
}

}  // namespace viewaware::cli
