// ADE20K 2021 annotations: the image's JSON (objects, their polygons and part tree) and the
// part masks of `<stem>_parts_N.png` (class = (R / 10) * 256 + G, instance = B).
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/cv_bridge.h"
#include "import/import_internal.h"
#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/json_text.h"

namespace viewaware::internal {

namespace {

using json = nlohmann::json;

int IntField(const std::string& path, const std::string& field, const json& node, const char* key) {
  if (!node.contains(key) || !node[key].is_number_integer()) {
    throw InputError(path, field + "." + key, "expected an integer");
  }
  return node[key].get<int>();
}

// `ispartof`: the parent's id, or [] (none), or [id].
int ParentId(const std::string& path, const std::string& field, const json& value) {
  if (value.is_number_integer()) return value.get<int>();
  if (value.is_array() && value.empty()) return -1;
  if (value.is_array() && value.size() == 1 && value[0].is_number_integer()) {
    return value[0].get<int>();
  }
  throw InputError(path, field, "expected a parent id or []");
}

Polygon2d PolygonOf(const std::string& path, const std::string& field, const json& node) {
  Polygon2d polygon;
  if (!node.contains("polygon")) return polygon;
  if (!node["polygon"].is_object())
    throw InputError(path, field + ".polygon", "expected an object");
  const json& xs = node["polygon"].value("x", json());
  const json& ys = node["polygon"].value("y", json());
  if (!xs.is_array() || !ys.is_array() || xs.size() != ys.size()) {
    throw InputError(path, field + ".polygon", "expected arrays x and y of one length");
  }
  for (size_t k = 0; k < xs.size(); ++k) {
    if (!xs[k].is_number() || !ys[k].is_number()) {
      throw InputError(path, field + ".polygon", "point " + std::to_string(k) + " is not numbers");
    }
    polygon.emplace_back(xs[k].get<double>(), ys[k].get<double>());
  }
  return polygon;
}

AdeEntry EntryOf(const std::string& path, size_t index, const json& node) {
  AdeEntry entry;
  entry.field = "annotation.object[" + std::to_string(index) + "]";
  if (!node.is_object()) throw InputError(path, entry.field, "expected an object");
  entry.id = IntField(path, entry.field, node, "id");
  entry.class_index = IntField(path, entry.field, node, "name_ndx");
  if (!node.contains("name") || !node["name"].is_string()) {
    throw InputError(path, entry.field + ".name", "expected text");
  }
  const std::string name = node["name"].get<std::string>();
  entry.name = name.substr(0, name.find(','));
  if (!node.contains("parts") || !node["parts"].is_object()) {
    throw InputError(path, entry.field + ".parts", "expected an object");
  }
  entry.level = IntField(path, entry.field + ".parts", node["parts"], "part_level");
  if (entry.level < 0 || entry.level > 9) {
    throw InputError(path, entry.field + ".parts.part_level", "expected 0 to 9");
  }
  entry.parent_id = ParentId(path, entry.field + ".parts.ispartof",
                             node["parts"].value("ispartof", json::array()));
  entry.polygon = PolygonOf(path, entry.field, node);
  return entry;
}

// The object (level 0) a part belongs to: its `ispartof` chain's end; -1 when broken.
int RootOf(const std::map<int, const AdeEntry*>& by_id, const AdeEntry& entry) {
  const AdeEntry* at = &entry;
  for (int step = 0; step < 10 && at->level > 0; ++step) {
    const auto parent = by_id.find(at->parent_id);
    if (parent == by_id.end()) return -1;
    at = parent->second;
  }
  return at->level == 0 ? at->id : -1;
}

// One `<stem>_parts_N.png`: each pixel's class and instance.
struct PartLevelMasks {
  std::string file;
  cv::Mat classes;                      // CV_32S
  cv::Mat instances;                    // CV_8U (B)
  std::set<std::pair<int, int>> taken;  // (class, instance) regions given to a part
};

PartLevelMasks ReadPartLevel(const std::string& path, const std::string& file,
                             const PartSource& source) {
  const std::string name = std::filesystem::path(file).filename().string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(path, "parts", "no part masks '" + name + "' beside it");
  }
  const Image image = ReadImage(file);
  CheckMaskSize(path, name, image.width, image.height, source);
  PartLevelMasks level;
  level.file = name;
  level.classes = cv::Mat(image.height, image.width, CV_32S);
  level.instances = cv::Mat(image.height, image.width, CV_8U);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* rgb = image.at(x, y);
      level.classes.at<int>(y, x) = rgb[0] / 10 * 256 + rgb[1];
      level.instances.at<std::uint8_t>(y, x) = rgb[2];
    }
  }
  return level;
}

// The part's region: the instance of its class that overlaps its polygon most, among those no
// other part took; an empty patch when none does.
Patch RegionOf(const AdeEntry& part, const PartSource& source, PartLevelMasks* level) {
  if (part.polygon.size() < 3) return Patch();
  const Patch inside = RasterisePolygon(part.polygon, source.width, source.height);
  std::vector<int> overlap(256, 0);
  for (int y = 0; y < inside.roi.height; ++y) {
    for (int x = 0; x < inside.roi.width; ++x) {
      const cv::Point p = inside.roi.tl() + cv::Point(x, y);
      if (inside.mask.at<std::uint8_t>(y, x) && level->classes.at<int>(p) == part.class_index) {
        ++overlap[level->instances.at<std::uint8_t>(p)];
      }
    }
  }
  int best = -1;
  for (int b = 0; b < 256; ++b) {
    if (overlap[b] > 0 && !level->taken.count({part.class_index, b}) &&
        (best < 0 || overlap[b] > overlap[best])) {
      best = b;
    }
  }
  if (best < 0) return Patch();
  level->taken.insert({part.class_index, best});
  cv::Mat mask = (level->classes == part.class_index) & (level->instances == best);
  return PatchOfMask(mask);
}

// The parts of the wanted objects (`object_of_id`: a level-0 id's index in source->objects),
// each the region of its level's part masks that its polygon overlaps.
void ReadWantedParts(const std::string& json_path, const std::vector<AdeEntry>& entries,
                     const std::map<int, size_t>& object_of_id, PartSource* source) {
  std::map<int, const AdeEntry*> by_id;
  for (const AdeEntry& entry : entries) by_id[entry.id] = &entry;
  std::map<int, PartLevelMasks> levels;
  const std::string stem_path =
      (std::filesystem::path(json_path).parent_path() / source->stem).string();
  for (const AdeEntry& part : entries) {
    if (part.level == 0) continue;
    const auto owner = object_of_id.find(RootOf(by_id, part));
    if (owner == object_of_id.end() || !source->objects[owner->second].wanted) continue;
    if (!levels.count(part.level)) {
      const std::string file = stem_path + "_parts_" + std::to_string(part.level) + ".png";
      levels.emplace(part.level, ReadPartLevel(json_path, file, *source));
    }
    PartLevelMasks& level = levels.at(part.level);
    SourcePart source_part{part.name, part.field, RegionOf(part, *source, &level)};
    if (source_part.mask.roi.empty()) {
      source->warnings.push_back(FormatInputError(
          json_path, part.field,
          "part '" + part.name + "': no region of class " + std::to_string(part.class_index) +
              " in " + level.file + " overlaps its polygon; dropped"));
      continue;
    }
    source->objects[owner->second].parts.push_back(std::move(source_part));
  }
}

}  // namespace

AdeAnnotation ParseAdeAnnotation(const std::string& json_text, const std::string& origin) {
  const json root = ParseJsonText(json_text, origin);
  if (!root.is_object() || !root.contains("annotation") || !root["annotation"].is_object()) {
    throw InputError(origin, "annotation", "expected an object (not an ADE20K image JSON)");
  }
  const json& annotation = root["annotation"];
  const json filename = annotation.value("filename", json());
  if (!filename.is_string() || filename.get<std::string>().empty() ||
      filename.get<std::string>().find('/') != std::string::npos) {
    throw InputError(origin, "annotation.filename", "expected the photo's file name");
  }
  const json objects = annotation.value("object", json());
  if (!objects.is_array()) throw InputError(origin, "annotation.object", "expected an array");
  AdeAnnotation parsed;
  parsed.filename = filename.get<std::string>();
  for (size_t i = 0; i < objects.size(); ++i) {
    parsed.entries.push_back(EntryOf(origin, i, objects[i]));
  }
  return parsed;
}

PartSource ReadAde20k(const std::string& json_path, const std::vector<std::string>& classes) {
  PartSource source;
  source.origin = json_path;
  source.stem = std::filesystem::path(json_path).stem().string();
  const AdeAnnotation annotation = ParseAdeAnnotation(ReadFileToString(json_path), json_path);
  ReadPhotoSize(json_path,
                (std::filesystem::path(json_path).parent_path() / annotation.filename).string(),
                &source);
  const std::vector<AdeEntry>& entries = annotation.entries;
  std::map<int, size_t> object_of_id;  // a level-0 entry's id -> its index in source.objects
  for (const AdeEntry& entry : entries) {
    if (entry.level != 0) continue;
    SourceObject object;
    object.class_name = entry.name;
    object.field = entry.field;
    object.wanted = std::find(classes.begin(), classes.end(), entry.name) != classes.end();
    object_of_id[entry.id] = source.objects.size();
    source.objects.push_back(std::move(object));
  }
  ReadWantedParts(json_path, entries, object_of_id, &source);
  return source;
}

}  // namespace viewaware::internal
