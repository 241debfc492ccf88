// Import maps: a dataset's class and part names onto a category's types (part_import.h), the
// built-in ones compiled in from solver/data/import_maps/.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_text.h"
#include "viewaware/part_import.h"

namespace viewaware {

namespace internal {
// Generated from solver/data/import_maps/*.json (embed_specs.cmake): (stem, JSON text).
const std::vector<std::pair<std::string, std::string>>& BuiltinImportMapSources();
}  // namespace internal

namespace {

using json = nlohmann::ordered_json;

const char* const kMapKeys[] = {"format", "category", "description", "classes", "parts", "drop"};

std::string TypeNames(const CategorySpec& spec) {
  std::string names;
  for (const ComponentType& type : spec.types) names += (names.empty() ? "" : ", ") + type.name;
  return names;
}

std::string RequireText(const std::string& origin, const std::string& field, const json& node) {
  if (!node.is_string() || node.get<std::string>().empty()) {
    throw InputError(origin, field, "expected a non-empty string");
  }
  return node.get<std::string>();
}

std::vector<std::string> TextList(const std::string& origin, const std::string& field,
                                  const json& node) {
  if (!node.is_array()) throw InputError(origin, field, "expected an array of names");
  std::vector<std::string> names;
  for (size_t i = 0; i < node.size(); ++i) {
    names.push_back(RequireText(origin, field + "[" + std::to_string(i) + "]", node[i]));
  }
  return names;
}

void CheckHeader(const json& root, const std::string& origin, PartDataset dataset,
                 const CategorySpec& spec) {
  if (!root.is_object()) throw InputError(origin, "", "expected a JSON object (an import map)");
  for (const auto& [key, value] : root.items()) {
    if (std::find(std::begin(kMapKeys), std::end(kMapKeys), key) == std::end(kMapKeys)) {
      throw InputError(origin, key,
                       "unknown key (an import map has format, category, description, classes, "
                       "parts, drop)");
    }
  }
  if (root.contains("format")) {
    const std::string format = RequireText(origin, "format", root["format"]);
    if (format != ToString(dataset)) {
      throw InputError(origin, "format",
                       "the map is for " + format + ", the source is " + ToString(dataset));
    }
  }
  if (root.contains("category") && RequireText(origin, "category", root["category"]) != spec.name) {
    throw InputError(origin, "category",
                     "the map is for category '" + root["category"].get<std::string>() +
                         "', the import's is '" + spec.name + "'");
  }
  if (root.contains("description")) RequireText(origin, "description", root["description"]);
}

}  // namespace

ImportMap ParseImportMap(const std::string& json_text, const std::string& origin,
                         PartDataset dataset, const CategorySpec& spec) {
  const json root = ParseJsonText<json>(json_text, origin);
  CheckHeader(root, origin, dataset, spec);
  ImportMap map;
  map.origin = origin;
  map.classes = root.contains("classes") ? TextList(origin, "classes", root["classes"])
                                         : std::vector<std::string>{spec.name};
  if (map.classes.empty()) throw InputError(origin, "classes", "names no class");
  if (root.contains("drop")) map.drop = TextList(origin, "drop", root["drop"]);
  if (root.contains("parts")) {
    if (!root["parts"].is_object()) {
      throw InputError(origin, "parts", "expected an object {\"part name\": \"type\", ...}");
    }
    for (const auto& [name, value] : root["parts"].items()) {
      const std::string type = RequireText(origin, "parts." + name, value);
      if (!spec.FindType(type)) {
        throw InputError(origin, "parts." + name,
                         "'" + type + "' is not a type of category '" + spec.name + "' (" +
                             TypeNames(spec) + ")");
      }
      if (std::find(map.drop.begin(), map.drop.end(), name) != map.drop.end()) {
        throw InputError(origin, "parts." + name, "the name is in drop too");
      }
      map.parts.emplace_back(name, type);
    }
  }
  return map;
}

const std::vector<std::string>& BuiltinImportMapNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& [stem, text] : internal::BuiltinImportMapSources()) list.push_back(stem);
    return list;
  }();
  return names;
}

ImportMap LoadImportMap(const std::string& name_or_path, PartDataset dataset,
                        const CategorySpec& spec) {
  const std::string name =
      name_or_path.empty() ? std::string(ToString(dataset)) + "_" + spec.name : name_or_path;
  for (const auto& [stem, text] : internal::BuiltinImportMapSources()) {
    if (stem == name) return ParseImportMap(text, "built-in map '" + stem + "'", dataset, spec);
  }
  if (name_or_path.empty()) {
    ImportMap map;
    map.classes = {spec.name};
    return map;
  }
  std::error_code error;
  if (std::filesystem::is_regular_file(name_or_path, error)) {
    return ParseImportMap(ReadFileToString(name_or_path), name_or_path, dataset, spec);
  }
  std::string builtin;
  for (const std::string& stem : BuiltinImportMapNames())
    builtin += (builtin.empty() ? "" : ", ") + stem;
  throw InputError(name_or_path, "map",
                   "neither a built-in import map (" + builtin + ") nor a file");
}

}  // namespace viewaware
