// The colour optimisation of a composition (§3.3, Fig. 7): the dataset's themes and palette
// (once per folder), the palette shifted to the base type's hue, a colour per component type
// of highest compatibility, and the per-component Reinhard transfer.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "compose/compose_cache.h"
#include "compose/compose_internal.h"
#include "core/cv_bridge.h"
#include "viewaware/compose.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The annotations of a folder: *.json but the demo's and compose's side files.
std::vector<std::string> AnnotationsIn(const std::string& folder) {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || !EndsWith(name, ".json") || name == "category.json" ||
        EndsWith(name, ".truth.json") || EndsWith(name, ".spec.json") ||
        EndsWith(name, ".category.json")) {
      continue;
    }
    paths.push_back(entry.path().lexically_normal().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

ColorSet ThemeOf(const ImageObject& object, const ColorOptions& options) {
  Image mask(object.image.width, object.image.height, 1);
  for (const Component& c : object.components) {
    for (size_t i = 0; i < mask.pixels.size(); ++i) mask.pixels[i] |= c.visible_mask.pixels[i];
  }
  ColorSet theme = ExtractTheme(object.image, mask, options);
  theme.source = object.source_path;
  return theme;
}

double DeltaE(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm(); }

}  // namespace

std::shared_ptr<const ColorDataset> SourceCache::Colors(const std::string& folder,
                                                        const CategorySpec& spec,
                                                        const ComposeOptions& options) {
  const std::string key = fs::path(folder).lexically_normal().string();
  const auto found = colors_.find(key);
  if (found != colors_.end()) return found->second;
  auto dataset = std::make_shared<ColorDataset>();
  dataset->folder = key;
  const bool use_disk = !options.cache_dir.empty();
  for (const std::string& path : AnnotationsIn(key)) {
    std::string disk_key;
    if (use_disk) {
      try {
        disk_key = internal::ThemeCacheKey(internal::ReadAnnotationBytes(path), spec, options);
      } catch (const InputError&) {
        continue;  // not an annotation (or unreadable): not part of the colour data
      }
      if (std::optional<ColorSet> theme = internal::ReadThemeCache(options.cache_dir, disk_key)) {
        theme->source = path;
        dataset->themes.push_back(std::move(*theme));
        ++disk_hits_;
        continue;
      }
    }
    const auto source = sources_.find(path);
    try {
      if (source != sources_.end()) {
        dataset->themes.push_back(ThemeOf(source->second->object, options.color_options));
      } else {
        // The major colours are not needed here: two samples each keep the load cheap.
        SceneOptions scene = options.scene;
        scene.color_samples = 2;
        scene.kmeans_attempts = 1;
        // Its holes cut as a source's are (compose_prepare.cpp), so that a theme is the same
        // whether or not the annotation was loaded as a source first.
        ImageObject object = LoadImageObject(path, spec, scene, nullptr);
        internal::CutBackgroundHoles(scene, &object);
        dataset->themes.push_back(ThemeOf(object, options.color_options));
      }
    } catch (const InputError&) {
      continue;  // not an annotation of this category (or unreadable): not part of the colour data
    }
    if (use_disk && internal::WriteThemeCache(options.cache_dir, disk_key, dataset->themes.back())) {
      ++disk_writes_;
    }
  }
  dataset->palette = BuildPalette(dataset->themes, options.color_options);
  colors_[key] = dataset;
  return dataset;
}

void OptimizeColors(const ColorOptions& options, std::shared_ptr<const ColorDataset> dataset,
                    const CompatibilityModel& model, Composition* composition) {
  CompositionColor& color = composition->color;
  color = CompositionColor();
  color.model = model.Name();
  std::vector<ComposedComponent>& parts = composition->components;
  for (ComposedComponent& part : parts) part.recolored_texture = Image();
  if (parts.empty() || !dataset || dataset->palette.lab.empty()) return;
  auto source_of = [&](const ComposedComponent& part) -> const Component& {
    return composition->sources[part.source]->object.components[part.component];
  };

  // One colour per type, the type's weight its share of the composite's (warped) pixels;
  // its own colour the major colour of its largest part. The paper takes "the largest
  // component" for the hue; we take the category's base type (the seat), which is also the
  // BFS root, so that the part the composite is built around keeps its colour.
  std::vector<ColorChoice>& choices = color.choices;
  std::vector<int> type_of(parts.size(), -1), largest;
  std::vector<double> area(parts.size(), 0.0);
  double total = 0.0;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!parts[i].warped_mask.empty()) {
      area[i] = cv::countNonZero(internal::MatView(parts[i].warped_mask));
    }
    total += area[i];
    int t = -1;
    for (size_t k = 0; k < choices.size(); ++k) {
      if (choices[k].type == parts[i].type) t = static_cast<int>(k);
    }
    if (t < 0) {
      t = static_cast<int>(choices.size());
      choices.push_back({parts[i].type});
      largest.push_back(static_cast<int>(i));
    }
    if (area[i] > area[largest[t]]) largest[t] = static_cast<int>(i);
    type_of[i] = t;
  }
  int base = 0;
  for (size_t i = 0; i < parts.size(); ++i) choices[type_of[i]].weight += area[i] / std::max(total, 1.0);
  for (size_t t = 0; t < choices.size(); ++t) {
    choices[t].own_lab = source_of(parts[largest[t]]).major_color_lab;
    choices[t].chosen_lab = choices[t].own_lab;
    if (choices[t].type == composition->category.base_type) base = static_cast<int>(t);
  }
  color.dataset = dataset;
  color.base_hue_deg = std::atan2(choices[base].own_lab[2], choices[base].own_lab[1]) * 180.0 /
                       3.14159265358979323846;
  color.shifted = ShiftPalette(dataset->palette, choices[base].own_lab, options.hue_sigma_deg);
  const std::vector<Eigen::Vector3d>& palette = color.shifted.lab;

  // The theme scored is the composite's: one colour per type, weighted by its share. The
  // paper maximises compatibility alone; with nothing else a type may take any colour, so a
  // fidelity term (ours) charges `fidelity` per 100 delta-E a type moves from its own colour.
  auto objective = [&](const std::vector<int>& pick, double* compatibility) {
    ColorSet theme;
    double penalty = 0.0;
    for (size_t t = 0; t < choices.size(); ++t) {
      const Eigen::Vector3d& c = pick[t] < 0 ? choices[t].own_lab : palette[pick[t]];
      theme.lab.push_back(c);
      theme.weights.push_back(choices[t].weight);
      penalty += choices[t].weight * DeltaE(c, choices[t].own_lab) / 100.0;
    }
    const double score = model.Score(theme);
    if (compatibility) *compatibility = score;
    return score - options.fidelity * penalty;
  };
  std::vector<int> pick(choices.size(), -1);
  objective(pick, &color.compatibility_before);
  // Coordinate ascent from the nearest palette colours: the paper follows O'Donovan's
  // optimisation [45], which is not given; per type, the best of the palette, the others
  // held, until a round changes nothing.
  for (size_t t = 0; t < choices.size(); ++t) {
    if (static_cast<int>(t) == base) continue;
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < palette.size(); ++k) {
      const double d = DeltaE(palette[k], choices[t].own_lab);
      if (d < best) {
        best = d;
        pick[t] = static_cast<int>(k);
      }
    }
  }
  double value = objective(pick, nullptr);
  for (color.rounds = 1; color.rounds <= options.max_rounds; ++color.rounds) {
    bool changed = false;
    for (size_t t = 0; t < choices.size(); ++t) {
      if (static_cast<int>(t) == base) continue;
      std::vector<int> trial = pick;
      for (size_t k = 0; k < palette.size(); ++k) {
        trial[t] = static_cast<int>(k);
        const double v = objective(trial, nullptr);
        if (v > value + 1e-12) {
          value = v;
          pick[t] = static_cast<int>(k);
          changed = true;
        }
      }
    }
    if (!changed) break;
  }
  color.rounds = std::min(color.rounds, options.max_rounds);
  color.objective = objective(pick, &color.compatibility_after);
  for (size_t t = 0; t < choices.size(); ++t) {
    choices[t].palette_index = pick[t];
    if (pick[t] < 0) continue;
    choices[t].chosen_lab = palette[pick[t]];
    std::vector<int> own = pick;
    own[t] = -1;
    choices[t].gain = value - objective(own, nullptr);
  }

  // Transfer (Reinhard in L*a*b*, statistics inside the component's own mask, on its source
  // texture; the warp then carries it). The target mean moves the component's mean by the
  // step from its major colour to the chosen one, so that the major colour lands on it; the
  // shading (L* spread) is kept, the a*b* spread scales with the chroma ratio (in 0.5..2).
  for (size_t i = 0; i < parts.size(); ++i) {
    const ColorChoice& choice = choices[type_of[i]];
    if (choice.palette_index < 0) continue;
    const Component& component = source_of(parts[i]);
    if (component.texture.empty()) continue;
    const LabStatistics from = MaskedLabStatistics(component.texture, component.mask);
    LabStatistics to = from;
    const Eigen::Vector3d own = component.major_color_lab;
    to.mean = from.mean + (choice.chosen_lab - own);
    const double ratio = std::clamp((choice.chosen_lab.tail<2>().norm() + 1.0) /
                                        (own.tail<2>().norm() + 1.0),
                                    0.5, 2.0);
    to.stddev.tail<2>() *= ratio;
    parts[i].recolored_texture =
        TransferLabStatistics(component.texture, component.mask, from, to);
  }
  color.applied = true;
}

}  // namespace viewaware
