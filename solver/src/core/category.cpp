#include "viewaware/category.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <utility>

#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/json_text.h"
#include "viewaware/file_io.h"

namespace viewaware {

namespace internal {
// Generated from solver/data/categories/*.json (embed_specs.cmake): (stem, JSON text).
const std::vector<std::pair<std::string, std::string>>& BuiltinCategorySources();
}  // namespace internal

namespace {

using json = nlohmann::ordered_json;

const ConstraintType kAllConstraints[] = {ConstraintType::kGlobReflection,
                                          ConstraintType::kOnGround, ConstraintType::kSymmetry,
                                          ConstraintType::kOn, ConstraintType::kSide};

std::string Field(const char* list, size_t index, const char* key) {
  return std::string(list) + "[" + std::to_string(index) + "]" + (key ? "." : "") +
         (key ? key : "");
}

std::string RequireString(const json& node, const char* key, const std::string& origin,
                          const std::string& field) {
  if (!node.contains(key) || !node[key].is_string() || node[key].get<std::string>().empty()) {
    throw InputError(origin, field, "missing or not a non-empty string");
  }
  return node[key].get<std::string>();
}

std::string NormaliseName(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  std::replace(name.begin(), name.end(), '-', '_');
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return name;
}

std::string JoinBuiltinNames() {
  std::string names;
  for (const std::string& name : BuiltinCategoryNames())
    names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace

const char* ToString(ConstraintType type) {
  switch (type) {
    case ConstraintType::kGlobReflection:
      return "GlobReflection";
    case ConstraintType::kOnGround:
      return "OnGround";
    case ConstraintType::kSymmetry:
      return "Symmetry";
    case ConstraintType::kOn:
      return "On";
    case ConstraintType::kSide:
      return "Side";
  }
  return "?";
}

bool ConstraintTypeFromString(const std::string& name, ConstraintType* type) {
  for (ConstraintType candidate : kAllConstraints) {
    if (name == ToString(candidate)) {
      *type = candidate;
      return true;
    }
  }
  return false;
}

bool IsUnary(ConstraintType type) {
  return type == ConstraintType::kGlobReflection || type == ConstraintType::kOnGround;
}

const ComponentType* CategorySpec::FindType(const std::string& type_name) const {
  for (const ComponentType& type : types) {
    if (type.name == type_name) return &type;
  }
  return nullptr;
}

const std::vector<std::string>& BuiltinCategoryNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& [stem, text] : internal::BuiltinCategorySources()) list.push_back(stem);
    std::sort(list.begin(), list.end());
    return list;
  }();
  return names;
}

CategorySpec ParseCategorySpec(const std::string& json_text, const std::string& origin) {
  const json root = ParseJsonText<json>(json_text, origin);
  if (!root.is_object()) throw InputError(origin, "", "expected a JSON object");
  CategorySpec spec;
  spec.name = RequireString(root, "category", origin, "category");
  spec.base_type = RequireString(root, "base", origin, "base");

  if (!root.contains("types") || !root["types"].is_array() || root["types"].empty()) {
    throw InputError(origin, "types", "missing or empty: a category needs component types");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < root["types"].size(); ++i) {
    const json& node = root["types"][i];
    if (!node.is_object()) throw InputError(origin, Field("types", i, nullptr), "not an object");
    ComponentType type;
    type.name = RequireString(node, "name", origin, Field("types", i, "name"));
    if (type.name.find('#') != std::string::npos) {
      throw InputError(origin, Field("types", i, "name"), "'#' is reserved for instances");
    }
    if (!names.insert(type.name).second) {
      throw InputError(origin, Field("types", i, "name"), "duplicate type '" + type.name + "'");
    }
    if (node.contains("max_instances")) {
      if (!node["max_instances"].is_number_integer() || node["max_instances"].get<int>() < 0) {
        throw InputError(origin, Field("types", i, "max_instances"),
                         "expected a non-negative integer");
      }
      type.max_instances = node["max_instances"].get<int>();
    }
    if (node.contains("thin")) {
      if (!node["thin"].is_boolean()) {
        throw InputError(origin, Field("types", i, "thin"), "expected true or false");
      }
      type.thin = node["thin"].get<bool>();
    }
    if (node.contains("round")) {
      const std::string field = Field("types", i, "round");
      const std::string solids = "cylinder_x, cylinder_y, cylinder_z, ellipsoid";
      if (!node["round"].is_array()) {
        throw InputError(origin, field, "expected an array of " + solids);
      }
      for (const json& name : node["round"]) {
        ProxyShape shape;
        if (!name.is_string() || !ProxyShapeFromString(name.get<std::string>(), &shape) ||
            shape == ProxyShape::kBox) {
          throw InputError(origin, field, name.dump() + " is not a round solid (" + solids + ")");
        }
        if (std::find(type.round.begin(), type.round.end(), shape) == type.round.end()) {
          type.round.push_back(shape);
        }
      }
    }
    spec.types.push_back(type);
  }
  if (!spec.FindType(spec.base_type)) {
    throw InputError(origin, "base", "unknown type '" + spec.base_type + "'");
  }
  auto require_type = [&](const json& node, const char* key, const char* list, size_t i) {
    const std::string name = RequireString(node, key, origin, Field(list, i, key));
    if (!spec.FindType(name)) {
      throw InputError(origin, Field(list, i, key), "unknown type '" + name + "'");
    }
    return name;
  };
  auto require_constraint = [&](const json& node, const char* list, size_t i, bool unary) {
    const std::string name =
        RequireString(node, "constraint", origin, Field(list, i, "constraint"));
    ConstraintType type;
    if (!ConstraintTypeFromString(name, &type)) {
      throw InputError(origin, Field(list, i, "constraint"),
                       "unknown constraint '" + name +
                           "' (valid: GlobReflection, OnGround, Symmetry, On, Side)");
    }
    if (IsUnary(type) != unary) {
      throw InputError(origin, Field(list, i, "constraint"),
                       "'" + name + "' is a " + (unary ? "pairwise" : "unary") +
                           " constraint, listed under '" + list + "'");
    }
    return type;
  };
  if (root.contains("unary")) {
    if (!root["unary"].is_array()) throw InputError(origin, "unary", "not an array");
    for (size_t i = 0; i < root["unary"].size(); ++i) {
      const json& node = root["unary"][i];
      UnaryConstraint constraint;
      constraint.constraint = require_constraint(node, "unary", i, true);
      constraint.type = require_type(node, "type", "unary", i);
      spec.unary.push_back(constraint);
    }
  }
  if (root.contains("pairwise")) {
    if (!root["pairwise"].is_array()) throw InputError(origin, "pairwise", "not an array");
    for (size_t i = 0; i < root["pairwise"].size(); ++i) {
      const json& node = root["pairwise"][i];
      PairwiseConstraint constraint;
      constraint.constraint = require_constraint(node, "pairwise", i, false);
      constraint.a = require_type(node, "a", "pairwise", i);
      constraint.b = require_type(node, "b", "pairwise", i);
      if (constraint.constraint == ConstraintType::kSymmetry) {
        const std::string plane =
            RequireString(node, "plane", origin, Field("pairwise", i, "plane"));
        if (!PlaneFromString(plane, &constraint.plane)) {
          throw InputError(origin, Field("pairwise", i, "plane"),
                           "unknown plane '" + plane + "' (valid: yz, xz, xy)");
        }
      } else if (constraint.a == constraint.b) {
        throw InputError(
            origin, Field("pairwise", i, "b"),
            std::string(ToString(constraint.constraint)) + " needs two different types");
      }
      spec.pairwise.push_back(constraint);
    }
  }
  if (root.contains("slots")) {
    if (!root["slots"].is_array()) throw InputError(origin, "slots", "not an array");
    for (size_t i = 0; i < root["slots"].size(); ++i) {
      const json& node = root["slots"][i];
      SlotPairing slot;
      slot.host = require_type(node, "host", "slots", i);
      slot.guest = require_type(node, "guest", "slots", i);
      spec.slots.push_back(slot);
    }
  }
  return spec;
}

CategorySpec LoadCategorySpec(const std::string& name_or_path) {
  const std::string normalised = NormaliseName(name_or_path);
  for (const auto& [stem, text] : internal::BuiltinCategorySources()) {
    if (stem == normalised) return ParseCategorySpec(text, "built-in category '" + stem + "'");
  }
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_path, ec)) {
    return ParseCategorySpec(ReadFileToString(name_or_path), name_or_path);
  }
  throw InputError(name_or_path, "category",
                   "neither a built-in category (" + JoinBuiltinNames() + ") nor a spec file");
}

const char* ToString(ProxyShape shape) {
  switch (shape) {
    case ProxyShape::kBox:
      return "box";
    case ProxyShape::kCylinderX:
      return "cylinder_x";
    case ProxyShape::kCylinderY:
      return "cylinder_y";
    case ProxyShape::kCylinderZ:
      return "cylinder_z";
    case ProxyShape::kEllipsoid:
      return "ellipsoid";
  }
  return "?";
}

bool ProxyShapeFromString(const std::string& name, ProxyShape* shape) {
  for (ProxyShape s : {ProxyShape::kBox, ProxyShape::kCylinderX, ProxyShape::kCylinderY,
                       ProxyShape::kCylinderZ, ProxyShape::kEllipsoid}) {
    if (name == ToString(s)) {
      *shape = s;
      return true;
    }
  }
  return false;
}

std::string CategorySpecToJson(const CategorySpec& spec) {
  json root = json::object();
  root["category"] = spec.name;
  root["base"] = spec.base_type;
  json types = json::array();
  for (const ComponentType& type : spec.types) {
    json node = {{"name", type.name}, {"max_instances", type.max_instances}, {"thin", type.thin}};
    if (!type.round.empty()) {
      json round = json::array();
      for (ProxyShape shape : type.round) round.push_back(ToString(shape));
      node["round"] = round;
    }
    types.push_back(node);
  }
  root["types"] = types;
  json unary = json::array();
  for (const UnaryConstraint& c : spec.unary) {
    unary.push_back({{"constraint", ToString(c.constraint)}, {"type", c.type}});
  }
  root["unary"] = unary;
  json pairwise = json::array();
  for (const PairwiseConstraint& c : spec.pairwise) {
    json node = {{"constraint", ToString(c.constraint)}, {"a", c.a}, {"b", c.b}};
    if (c.constraint == ConstraintType::kSymmetry) node["plane"] = ToString(c.plane);
    pairwise.push_back(node);
  }
  root["pairwise"] = pairwise;
  json slots = json::array();
  for (const SlotPairing& s : spec.slots) slots.push_back({{"host", s.host}, {"guest", s.guest}});
  root["slots"] = slots;
  return root.dump(2) + "\n";
}

}  // namespace viewaware
