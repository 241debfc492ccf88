// Part masks of a source's objects -> the category's components -> LabelMe polygons
// (part_import.h: names, instances, unions, pieces, overlaps, outlines).
#include "viewaware/part_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "import/import_internal.h"
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/scene.h"

namespace viewaware {

namespace {

namespace fs = std::filesystem;
using internal::PartSource;
using internal::Patch;
using internal::SourceObject;
using internal::SourcePart;

// One component of an object: the masks of the parts that make it, united.
struct ComponentMask {
  std::string type;
  int instance = 0;        // 0 until assigned
  int asked_instance = 0;  // the `_K` of the part's name, 0 when none
  Patch mask;
  std::vector<std::string> parts;  // the dataset's names
};

struct OutlinedComponent {
  ComponentMask component;
  Polygon2d polygon;
  Patch raster;  // the polygon's pixels
  int pixels = 0;
  int visible = 0;
};

std::string Join(const std::vector<std::string>& names, const char* separator) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : separator) + name;
  return joined;
}

// The type a part name maps to (exactly, then without its `_K`): the map's parts, its drop
// list (an empty type), the category's types. nullopt when none knows it.
std::optional<ComponentMask> ResolvePartName(const std::string& name, const ImportMap& map,
                                             const CategorySpec& spec) {
  const auto [base, suffix] = internal::SplitInstanceSuffix(name);
  std::vector<std::pair<std::string, int>> candidates = {{name, 0}};
  if (suffix > 0) candidates.emplace_back(base, suffix);
  for (const auto& [candidate, instance] : candidates) {
    for (const auto& [part, type] : map.parts) {
      if (part == candidate) return ComponentMask{type, 0, instance, {}, {name}};
    }
    if (std::find(map.drop.begin(), map.drop.end(), candidate) != map.drop.end()) {
      return ComponentMask{};
    }
    if (spec.FindType(candidate)) return ComponentMask{candidate, 0, instance, {}, {name}};
  }
  return std::nullopt;
}

void Unite(const Patch& add, Patch* into) {
  const cv::Rect roi = into->roi | add.roi;
  *into = Patch{roi, internal::MaskIn(*into, roi) | internal::MaskIn(add, roi)};
}

// Instances: a type of one instance unites its parts into #1; otherwise a part gets the `_K`
// of its name when free, then the others the lowest free ones, in file order.
std::vector<ComponentMask> AssignInstances(std::vector<ComponentMask> parts,
                                           const CategorySpec& spec) {
  std::map<std::string, std::set<int>> taken;  // by type
  for (ComponentMask& part : parts) {
    if (spec.FindType(part.type)->max_instances == 1) {
      part.instance = 1;
    } else if (part.asked_instance > 0 && taken[part.type].insert(part.asked_instance).second) {
      part.instance = part.asked_instance;
    }
  }
  for (ComponentMask& part : parts) {
    if (part.instance > 0) continue;
    std::set<int>& used = taken[part.type];
    int free = 1;
    while (used.count(free)) ++free;
    used.insert(free);
    part.instance = free;
  }
  std::vector<ComponentMask> components;
  for (ComponentMask& part : parts) {
    auto same = std::find_if(components.begin(), components.end(), [&](const ComponentMask& c) {
      return c.type == part.type && c.instance == part.instance;
    });
    if (same == components.end()) {
      components.push_back(std::move(part));
    } else {
      Unite(part.mask, &same->mask);
      same->parts.insert(same->parts.end(), part.parts.begin(), part.parts.end());
    }
  }
  return components;
}

// The object's parts as components: names resolved (an unknown one is an InputError), the
// dropped and the too small left out (the latter with a warning), instances assigned.
std::vector<ComponentMask> ComponentsOf(const PartSource& source, const SourceObject& object,
                                        const CategorySpec& spec, const ImportMap& map,
                                        const PartImportOptions& options,
                                        std::vector<std::string>* warnings) {
  std::vector<ComponentMask> parts;
  for (const SourcePart& part : object.parts) {
    std::optional<ComponentMask> resolved = ResolvePartName(part.name, map, spec);
    if (!resolved) {
      throw InputError(source.origin, part.field,
                       "part '" + part.name + "' (class '" + object.class_name +
                           "') is not a type of category '" + spec.name + "' and " +
                           (map.origin.empty() ? "no --map maps or drops it"
                                               : map.origin + " neither maps nor drops it"));
    }
    if (resolved->type.empty()) continue;  // dropped by the map
    const int pixels = part.mask.roi.empty() ? 0 : cv::countNonZero(part.mask.mask);
    if (pixels < options.min_mask_pixels) {
      warnings->push_back(
          FormatInputError(source.origin, part.field,
                           "part '" + part.name + "': " + std::to_string(pixels) + " pixel" +
                               (pixels == 1 ? "" : "s") + " (fewer than " +
                               std::to_string(options.min_mask_pixels) + "); dropped"));
      continue;
    }
    resolved->mask = part.mask;
    parts.push_back(std::move(*resolved));
  }
  return AssignInstances(std::move(parts), spec);
}

std::string ComponentName(const ComponentMask& component) {
  return component.type + "#" + std::to_string(component.instance) + " (" +
         Join(component.parts, " + ") + ")";
}

// The simplification may change a polygon's pixels by this much at most (a share of its
// piece's): else the tolerance is halved, down to kFinestTolerancePx, then none (the outline
// itself covers the piece's pixels exactly).
constexpr double kMaxAreaChange = 0.01;
constexpr double kFinestTolerancePx = 0.125;

// The component's polygon: its largest piece's outline, holes filled; nullopt (and a warning)
// when that covers fewer than min_mask_pixels pixels.
std::optional<OutlinedComponent> Outline(ComponentMask component, const PartSource& source,
                                         const std::string& field, const PartImportOptions& options,
                                         std::vector<std::string>* warnings) {
  cv::Point offset;
  int pieces = 0, dropped = 0;
  const cv::Mat piece = internal::LargestPieceFilled(component.mask, &offset, &pieces, &dropped);
  if (pieces > 1) {
    warnings->push_back(FormatInputError(
        source.origin, field,
        ComponentName(component) + ": " + std::to_string(pieces) +
            " pieces; kept the largest, dropped " + std::to_string(dropped) + " of " +
            std::to_string(cv::countNonZero(component.mask.mask)) + " pixels"));
  }
  OutlinedComponent outlined;
  const int piece_pixels = cv::countNonZero(piece);
  for (double tolerance = options.tolerance_px;; tolerance /= 2.0) {
    if (tolerance < kFinestTolerancePx) tolerance = 0.0;
    outlined.polygon = internal::PieceOutline(piece, offset, tolerance);
    outlined.pixels = 0;
    if (outlined.polygon.size() >= 3) {
      outlined.raster = internal::RasterisePolygon(outlined.polygon, source.width, source.height);
      outlined.pixels = outlined.raster.roi.empty() ? 0 : cv::countNonZero(outlined.raster.mask);
    }
    if (tolerance == 0.0 ||
        std::abs(outlined.pixels - piece_pixels) <= kMaxAreaChange * piece_pixels) {
      break;
    }
  }
  if (outlined.pixels < options.min_mask_pixels || std::abs(SignedArea(outlined.polygon)) < 1e-3) {
    warnings->push_back(FormatInputError(
        source.origin, field,
        ComponentName(component) + ": its outline covers " + std::to_string(outlined.pixels) +
            " pixels (fewer than " + std::to_string(options.min_mask_pixels) + "); dropped"));
    return std::nullopt;
  }
  outlined.component = std::move(component);
  return outlined;
}

// Largest first (LabelMe paints later shapes over earlier ones: each pixel shows the smallest
// polygon covering it), then the pixels each keeps.
void PaintOrder(int width, int height, std::vector<OutlinedComponent>* outlined) {
  std::stable_sort(outlined->begin(), outlined->end(), [](const auto& a, const auto& b) {
    if (a.pixels != b.pixels) return a.pixels > b.pixels;
    if (a.component.type != b.component.type) return a.component.type < b.component.type;
    return a.component.instance < b.component.instance;
  });
  cv::Mat top(height, width, CV_32S, cv::Scalar(-1));
  for (size_t i = 0; i < outlined->size(); ++i) {
    const Patch& raster = (*outlined)[i].raster;
    top(raster.roi).setTo(static_cast<int>(i), raster.mask);
  }
  for (size_t i = 0; i < outlined->size(); ++i) {
    const Patch& raster = (*outlined)[i].raster;
    (*outlined)[i].visible =
        cv::countNonZero((top(raster.roi) == static_cast<int>(i)) & raster.mask);
  }
}

ImportedObject ObjectOf(const std::vector<OutlinedComponent>& outlined, const PartSource& source,
                        const std::string& file_name, PartDataset dataset) {
  ImportedObject object;
  object.file_name = file_name;
  object.document.path = file_name;
  object.document.image_path = fs::path(source.photo_path).filename().string();
  object.document.image_width = source.width;
  object.document.image_height = source.height;
  for (const OutlinedComponent& c : outlined) {
    LabelMeShape shape;
    shape.label = c.component.type;
    shape.group_id = c.component.instance;
    shape.points = c.polygon;
    shape.extra["description"] =
        std::string(ToString(dataset)) + ": " + Join(c.component.parts, " + ");
    object.document.shapes.push_back(std::move(shape));
    object.polygons.push_back(
        {c.component.type, c.component.instance, c.pixels, c.visible, c.component.parts});
  }
  return object;
}

ImportedObject ImportObject(const PartSource& source, const SourceObject& object,
                            const std::string& file_name, const CategorySpec& spec,
                            const ImportMap& map, const PartImportOptions& options,
                            PartDataset dataset) {
  std::vector<std::string> warnings;
  std::vector<OutlinedComponent> outlined;
  for (ComponentMask& component : ComponentsOf(source, object, spec, map, options, &warnings)) {
    std::optional<OutlinedComponent> polygon =
        Outline(std::move(component), source, object.field, options, &warnings);
    if (polygon) outlined.push_back(std::move(*polygon));
  }
  PaintOrder(source.width, source.height, &outlined);
  ImportedObject imported = ObjectOf(outlined, source, file_name, dataset);
  imported.warnings = std::move(warnings);
  return imported;
}

PartSource ReadSource(const std::string& source, PartDataset dataset, const CategorySpec& spec,
                      const ImportMap& map) {
  switch (dataset) {
    case PartDataset::kPascalPart:
      return internal::ReadPascalPart(source, map.classes);
    case PartDataset::kAde20k:
      return internal::ReadAde20k(source, map.classes);
    case PartDataset::kMasks:
      return internal::ReadMaskFolder(source, spec.name);
  }
  return PartSource();
}

std::string FileNameOf(const PartSource& source, const std::string& class_name, int ordinal) {
  std::string name = source.stem + "_" + class_name + "_" + std::to_string(ordinal) + ".json";
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

}  // namespace

const char* ToString(PartDataset dataset) {
  switch (dataset) {
    case PartDataset::kPascalPart:
      return "pascal-part";
    case PartDataset::kAde20k:
      return "ade20k";
    case PartDataset::kMasks:
      return "masks";
  }
  return "?";
}

bool PartDatasetFromString(const std::string& name, PartDataset* dataset) {
  for (PartDataset d : {PartDataset::kPascalPart, PartDataset::kAde20k, PartDataset::kMasks}) {
    if (name == ToString(d)) {
      *dataset = d;
      return true;
    }
  }
  return false;
}

PartDataset PartDatasetOfSource(const std::string& source) {
  std::error_code error;
  if (fs::is_directory(source, error)) return PartDataset::kMasks;
  const std::string extension = fs::path(source).extension().string();
  if (extension == ".mat") return PartDataset::kPascalPart;
  if (extension == ".json") return PartDataset::kAde20k;
  throw InputError(source, "",
                   "not a folder, a .mat or a .json: say which with --format "
                   "pascal-part|ade20k|masks");
}

bool PartImportOptions::IsValid(std::string* why) const {
  if (!(tolerance_px >= 0.0 && tolerance_px <= 50.0)) {
    if (why) *why = "tolerance_px must be in [0, 50]";
    return false;
  }
  if (min_mask_pixels < 1) {
    if (why) *why = "min_mask_pixels must be at least 1";
    return false;
  }
  return true;
}

PartImport ImportParts(const std::string& source_path, PartDataset dataset,
                       const CategorySpec& spec, const ImportMap& map,
                       const PartImportOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(source_path, "options", why);
  const PartSource source = ReadSource(source_path, dataset, spec, map);
  PartImport result;
  result.photo_path = source.photo_path;
  result.warnings = source.warnings;
  std::map<std::string, int> ordinal;                       // by class
  std::map<std::string, std::vector<std::string>> skipped;  // by class: the objects' fields
  std::vector<std::string> classes_seen;
  for (const SourceObject& object : source.objects) {
    classes_seen.push_back(object.class_name);
    if (!object.wanted) continue;
    const int k = ++ordinal[object.class_name];
    ImportedObject imported = ImportObject(source, object, FileNameOf(source, object.class_name, k),
                                           spec, map, options, dataset);
    if (imported.polygons.empty()) {
      skipped[object.class_name].push_back(object.field);
      result.warnings.insert(result.warnings.end(), imported.warnings.begin(),
                             imported.warnings.end());
      continue;
    }
    result.objects.push_back(std::move(imported));
  }
  for (const auto& [class_name, fields] : skipped) {
    result.warnings.push_back(FormatInputError(source.origin, Join(fields, ", "),
                                               std::to_string(fields.size()) + " '" + class_name +
                                                   "' object" + (fields.size() == 1 ? "" : "s") +
                                                   " without parts to import; skipped"));
  }
  if (ordinal.empty()) {
    std::sort(classes_seen.begin(), classes_seen.end());
    classes_seen.erase(std::unique(classes_seen.begin(), classes_seen.end()), classes_seen.end());
    throw InputError(source.origin, "",
                     "no object of class " + Join(map.classes, " or ") + " (its objects: " +
                         (classes_seen.empty() ? "none" : Join(classes_seen, ", ")) + ")");
  }
  if (result.objects.empty()) {
    throw InputError(source.origin, "",
                     "no object of class " + Join(map.classes, " or ") + " has parts to import");
  }
  return result;
}

}  // namespace viewaware
