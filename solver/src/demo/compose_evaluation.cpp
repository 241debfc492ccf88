// Composites against the demo's true composites (viewaware/compose_evaluation.h).
#include "viewaware/compose_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "viewaware/errors.h"
#include "viewaware/geometry.h"

namespace viewaware {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

bool Inside(const Image& rgba, int x, int y) {
  return rgba.channels != 4 || rgba.at(x, y)[3] >= 128;
}

template <typename InA, typename InB>
double MaskIoU(int width, int height, InA in_a, InB in_b) {
  size_t inter = 0, uni = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool a = in_a(x, y), b = in_b(x, y);
      inter += a && b;
      uni += a || b;
    }
  }
  return uni == 0 ? 1.0 : static_cast<double>(inter) / uni;
}

void AccumulateMedians(const std::vector<const CompositeMetrics*>& metrics, int failed,
                       ComposeModeMedians* medians) {
  std::vector<double> iou, component_iou, gaps, pixel_error, time_s;
  for (const CompositeMetrics* m : metrics) {
    iou.push_back(m->iou);
    for (const auto& [name, value] : m->component_iou) component_iou.push_back(value);
    gaps.insert(gaps.end(), m->contact_gaps_px.begin(), m->contact_gaps_px.end());
    pixel_error.push_back(m->pixel_error);
    time_s.push_back(m->time_s);
  }
  medians->cases = static_cast<int>(metrics.size());
  medians->failed = failed;
  medians->iou_median = Median(iou);
  medians->component_iou_median = Median(component_iou);
  medians->contact_gap_px_median = Median(gaps);
  medians->pixel_error_median = Median(pixel_error);
  medians->time_s_median = Median(time_s);
}

CompositeMetrics ComposeAndEvaluate(const ComposeSpec& spec, const CompositeTruth& truth,
                                    ComposeOptions options, bool direct, SourceCache* cache,
                                    Composition* composition) {
  options.direct = direct;
  const auto start = std::chrono::steady_clock::now();
  Compose(spec, options, cache, composition);
  const double time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CompositeMetrics metrics = EvaluateComposite(*composition, truth);
  metrics.time_s = time_s;
  return metrics;
}

}  // namespace

double SilhouetteIoU(const Image& a, const Image& b) {
  return MaskIoU(
      a.width, a.height, [&](int x, int y) { return Inside(a, x, y); },
      [&](int x, int y) { return Inside(b, x, y); });
}

double LabelIoU(const Image& a, int level_a, const Image& b, int level_b) {
  return MaskIoU(
      a.width, a.height, [&](int x, int y) { return a.at(x, y)[0] == level_a; },
      [&](int x, int y) { return b.at(x, y)[0] == level_b; });
}

double SilhouettePixelError(const Image& a, const Image& b) {
  double error = 0.0;
  size_t count = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const bool in_a = Inside(a, x, y), in_b = Inside(b, x, y);
      if (!in_a && !in_b) continue;
      for (int k = 0; k < 3; ++k) {
        const int va = in_a ? a.at(x, y)[k] : 0, vb = in_b ? b.at(x, y)[k] : 0;
        error += std::abs(va - vb) / 3.0;
      }
      ++count;
    }
  }
  return count ? error / count : 0.0;
}

CompositeTruth ReadCompositeTruth(const ComposeSpec& spec) {
  const fs::path folder = fs::path(spec.path).parent_path();
  const ordered_json truth = spec.extra.contains("truth") ? spec.extra["truth"] : ordered_json();
  if (!truth.is_object() || !truth.contains("image") || !truth.contains("labels_image") ||
      !truth.contains("labels") || !truth["labels"].is_object() || !truth["image"].is_string() ||
      !truth["labels_image"].is_string()) {
    throw InputError(spec.path, "truth", "missing or incomplete (image, labels_image, labels)");
  }
  CompositeTruth t;
  t.rgba = ReadImage((folder / truth["image"].get<std::string>()).string(), true);
  t.labels = ReadImage((folder / truth["labels_image"].get<std::string>()).string());
  for (auto it = truth["labels"].begin(); it != truth["labels"].end(); ++it) {
    if (!it.value().is_number_integer()) {
      throw InputError(spec.path, "truth.labels." + it.key(),
                       "expected a grey level, got " + it.value().dump());
    }
    t.levels[it.key()] = it.value().get<int>();
  }
  return t;
}

CompositeMetrics EvaluateComposite(const Composition& c, const CompositeTruth& truth) {
  if (c.composite.width != truth.rgba.width || c.composite.height != truth.rgba.height ||
      truth.labels.width != truth.rgba.width || truth.labels.height != truth.rgba.height) {
    throw InputError(c.spec_path, "truth.image", "its size differs from the base image's");
  }
  CompositeMetrics metrics;
  metrics.iou = SilhouetteIoU(c.composite, truth.rgba);
  for (const ComposedComponent& part : c.components) {
    const auto level = truth.levels.find(part.name);
    metrics.component_iou[part.name] =
        level == truth.levels.end() ? 0.0
                                    : LabelIoU(c.labels, part.label, truth.labels, level->second);
  }
  metrics.contact_gaps_px = ContactGapsPx(c);
  metrics.pixel_error = SilhouettePixelError(c.composite, truth.rgba);
  return metrics;
}

ComposeDirectoryEvaluation EvaluateComposeDirectory(const std::string& dir,
                                                    const ComposeEvaluationOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "not a folder");
  std::vector<fs::path> specs;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && entry.path().parent_path().filename() == "composites" &&
        name.size() > 10 && name.compare(name.size() - 10, 10, ".spec.json") == 0) {
      specs.push_back(entry.path());
    }
  }
  std::sort(specs.begin(), specs.end());
  if (specs.empty()) {
    throw InputError(dir, "", "no compose cases (*/composites/*.spec.json); run `viewaware demo`");
  }
  ComposeDirectoryEvaluation evaluation;
  std::map<std::string, SourceCache> caches;  // per category folder: each source fitted once
  std::vector<const CompositeMetrics*> view_aware, direct;
  int failed = 0;
  for (const fs::path& path : specs) {
    ComposeCaseEvaluation item;
    item.spec = path.string();
    try {
      const ComposeSpec spec = ReadComposeSpec(path.string());
      const CompositeTruth truth = ReadCompositeTruth(spec);
      SourceCache& cache = caches[path.parent_path().parent_path().string()];
      Composition a, b;
      item.view_aware = ComposeAndEvaluate(spec, truth, options.compose, false, &cache, &a);
      item.direct = ComposeAndEvaluate(spec, truth, options.compose, true, &cache, &b);
      if (options.pictures) item.picture = SideBySide({&b.composite, &a.composite, &truth.rgba});
    } catch (const InputError& e) {
      item.error = e.what();
      ++failed;
    }
    evaluation.cases.push_back(std::move(item));
  }
  for (const ComposeCaseEvaluation& item : evaluation.cases) {
    if (!item.error.empty()) continue;
    view_aware.push_back(&item.view_aware);
    direct.push_back(&item.direct);
  }
  for (const auto& [folder, cache] : caches) {
    evaluation.disk_hits += cache.disk_hits();
    evaluation.disk_writes += cache.disk_writes();
  }
  AccumulateMedians(view_aware, failed, &evaluation.view_aware);
  AccumulateMedians(direct, failed, &evaluation.direct);
  return evaluation;
}

Image SideBySide(const std::vector<const Image*>& images) {
  constexpr int kGap = 4;
  int width = 0, height = 0;
  for (const Image* image : images) {
    width += image->width + (width > 0 ? kGap : 0);
    height = std::max(height, image->height);
  }
  Image out(width, height, 3, 255);
  int left = 0;
  for (const Image* image : images) {
    for (int y = 0; y < image->height; ++y) {
      for (int x = 0; x < image->width; ++x) {
        const std::uint8_t* p = image->at(x, y);
        const int alpha = image->channels == 4 ? p[3] : 255;
        std::uint8_t* q = out.at(left + x, y);
        for (int k = 0; k < 3; ++k) {
          const int v = image->channels == 1 ? p[0] : p[k];
          q[k] = static_cast<std::uint8_t>((v * alpha + 255 * (255 - alpha) + 127) / 255);
        }
      }
    }
    left += image->width + kGap;
  }
  return out;
}

}  // namespace viewaware
