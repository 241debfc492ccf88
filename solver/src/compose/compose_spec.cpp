// The compose spec: reading, validating, writing back (unknown fields kept).
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "viewaware/compose.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_text.h"

namespace viewaware {
namespace {

using nlohmann::ordered_json;

std::string TakeString(ordered_json* node, const std::string& key, const std::string& field,
                       const std::string& path) {
  if (!node->contains(key)) throw InputError(path, field, "missing");
  const ordered_json& value = (*node)[key];
  if (!value.is_string()) throw InputError(path, field, "expected a string, got " + value.dump());
  std::string text = value.get<std::string>();
  if (text.empty()) throw InputError(path, field, "empty");
  node->erase(key);
  return text;
}

std::string Resolve(const std::string& spec_path, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  const std::filesystem::path folder = std::filesystem::path(spec_path).parent_path();
  return (folder / p).lexically_normal().string();
}

}  // namespace

ComposeSpec ParseComposeSpec(const std::string& json_text, const std::string& path) {
  ordered_json root = ParseJsonText<ordered_json>(json_text, path);
  if (!root.is_object()) throw InputError(path, "", "expected a JSON object at the top level");
  ComposeSpec spec;
  spec.path = path;
  spec.category = TakeString(&root, "category", "category", path);
  spec.base = TakeString(&root, "base", "base", path);
  spec.base_path = Resolve(path, spec.base);
  if (!root.contains("parts")) throw InputError(path, "parts", "missing");
  ordered_json parts = root["parts"];
  root.erase("parts");
  if (!parts.is_array()) throw InputError(path, "parts", "expected an array, got " + parts.dump());
  for (size_t k = 0; k < parts.size(); ++k) {
    const std::string field = "parts[" + std::to_string(k) + "]";
    ordered_json node = parts[k];
    if (!node.is_object()) throw InputError(path, field, "expected an object, got " + node.dump());
    ComposePart part;
    part.component = TakeString(&node, "component", field + ".component", path);
    part.from = TakeString(&node, "from", field + ".from", path);
    part.from_path = Resolve(path, part.from);
    const size_t hash = part.component.find('#');
    if (hash == 0) throw InputError(path, field + ".component", "no type before '#'");
    if (hash != std::string::npos) {
      const std::string instance = part.component.substr(hash + 1);
      // Digits, not all zeros (no std::stoi: it throws out_of_range past INT_MAX).
      const bool digits = !instance.empty() &&
                          instance.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || instance.find_first_not_of('0') == std::string::npos) {
        throw InputError(path, field + ".component",
                         "instance after '#' must be an integer >= 1, got \"" + instance + "\"");
      }
    }
    part.extra = std::move(node);
    spec.parts.push_back(std::move(part));
  }
  spec.extra = std::move(root);
  return spec;
}

ComposeSpec ReadComposeSpec(const std::string& path) {
  return ParseComposeSpec(ReadFileToString(path), path);
}

std::string ComposeSpecToJson(const ComposeSpec& spec) {
  ordered_json root;
  root["category"] = spec.category;
  root["base"] = spec.base;
  ordered_json parts = ordered_json::array();
  for (const ComposePart& part : spec.parts) {
    ordered_json node;
    node["component"] = part.component;
    node["from"] = part.from;
    for (auto it = part.extra.begin(); it != part.extra.end(); ++it) node[it.key()] = it.value();
    parts.push_back(std::move(node));
  }
  root["parts"] = std::move(parts);
  for (auto it = spec.extra.begin(); it != spec.extra.end(); ++it) root[it.key()] = it.value();
  return root.dump(2) + "\n";
}

bool ParseConjoinWeights(const std::string& text, ConjoinWeights* weights, std::string* why) {
  ConjoinWeights parsed = *weights;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const size_t eq = item.find('=');
    const std::string name = item.substr(0, eq);
    double* target = name == "c"   ? &parsed.contact
                     : name == "s" ? &parsed.scale
                     : name == "t" ? &parsed.translation
                     : name == "l" ? &parsed.size
                                   : nullptr;
    if (target == nullptr || eq == std::string::npos) {
      if (why) *why = "unknown weight \"" + item + "\"; expected c=, s=, t=, l=";
      return false;
    }
    const std::string number = item.substr(eq + 1);
    char* end = nullptr;
    const double value = std::strtod(number.c_str(), &end);
    if (number.empty() || end == nullptr || *end != '\0' || !std::isfinite(value)) {
      if (why) *why = name + ": not a number: \"" + number + "\"";
      return false;
    }
    if (value < 0.0) {
      if (why) *why = name + ": must be >= 0, got " + number;
      return false;
    }
    *target = value;
  }
  *weights = parsed;
  return true;
}

const char* WarpModelName(WarpModel model) {
  return model == WarpModel::kMoments ? "moments" : "least-squares";
}

bool ParseWarpModel(const std::string& name, WarpModel* model) {
  for (WarpModel m : {WarpModel::kMoments, WarpModel::kLeastSquares}) {
    if (name == WarpModelName(m)) {
      *model = m;
      return true;
    }
  }
  return false;
}

bool ComposeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (!(weights.contact >= 0 && weights.scale >= 0 && weights.translation >= 0 &&
        weights.size >= 0)) {
    return fail("weights: must be >= 0");
  }
  if (reference_points < 3) return fail("reference_points: must be >= 3");
  if (!(corner_weight >= 0)) return fail("corner_weight: must be >= 0");
  if (bfs_iterations < 0) return fail("bfs_iterations: must be >= 0");
  if (!(feather_px >= 0)) return fail("feather_px: must be >= 0");
  if (max_iterations < 1) return fail("max_iterations: must be >= 1");
  if (!color_options.IsValid(why)) return false;
  return true;
}

}  // namespace viewaware
