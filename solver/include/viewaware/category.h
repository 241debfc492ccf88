// Category specs: which component types an object of a category has, its base type, the
// structural constraints of §3.2 by type, and the slot pairings of §3.3.
//
// A spec is JSON (solver/data/categories/*.json are the built-in ones: chair, cup, lamp,
// robot, toy_plane):
//   {"category": "chair", "base": "seat",
//    "types": [{"name": "seat", "max_instances": 1, "round": ["cylinder_z"]}, ...],
//    "unary": [{"constraint": "OnGround", "type": "front_leg"}, ...],
//    "pairwise": [{"constraint": "On", "a": "seat", "b": "front_leg"},
//                 {"constraint": "Symmetry", "a": "front_leg", "b": "front_leg", "plane": "yz"},
//                 ...],
//    "slots": [{"host": "seat", "guest": "front_leg"}, ...]}
// Pairwise constraints read "a <constraint> b": On(a, b) means a rests on top of b,
// Side(a, b) a stands beside b, Symmetry(a, b, plane) a and b mirror each other in plane.
// A type's "round" lists the round solids its parts may be (ProxyShape; default none).
#pragma once

#include <string>
#include <vector>

#include "viewaware/geometry.h"

namespace viewaware {

enum class ConstraintType { kGlobReflection, kOnGround, kSymmetry, kOn, kSide };
const char* ToString(ConstraintType type);
bool ConstraintTypeFromString(const std::string& name, ConstraintType* type);
bool IsUnary(ConstraintType type);

// The solid a component's initial cuboid is lifted by; the cuboid is its bounding box. A box's
// outline across a cylinder or a sphere is wider than theirs (a square post seen at 45 degrees
// is sqrt(2) times its width), so a box fitted to a round silhouette comes out 20-50 % too
// small. A round part's proxy is instead the box around the inscribed cylinder (along x, y or
// z, tapering or not) or ellipsoid whose outline fits the silhouette. Among the box and
// the type's `round` solids, each image's part takes the one whose outline fits best
// (proxy_init.cpp); thin parts, whose outline cannot tell, stay boxes.
enum class ProxyShape { kBox, kCylinderX, kCylinderY, kCylinderZ, kEllipsoid };
const char* ToString(ProxyShape shape);  // "box", "cylinder_x", "cylinder_y", "cylinder_z", "ellipsoid"
bool ProxyShapeFromString(const std::string& name, ProxyShape* shape);

struct ComponentType {
  std::string name;       // e.g. "front_leg"
  int max_instances = 0;  // 0 = unbounded
  bool thin = false;      // legs, poles: proxies need the thin-part fallback (§3.2)
  std::vector<ProxyShape> round;  // the round solids its parts may be (never kBox)
};

struct UnaryConstraint {
  ConstraintType constraint = ConstraintType::kOnGround;
  std::string type;
};

struct PairwiseConstraint {
  ConstraintType constraint = ConstraintType::kOn;
  std::string a, b;
  Plane plane = Plane::kYZ;  // Symmetry only
};

struct SlotPairing {
  std::string host, guest;
};

struct CategorySpec {
  std::string name;
  std::string base_type;  // the largest component type, e.g. "seat"
  std::vector<ComponentType> types;
  std::vector<UnaryConstraint> unary;
  std::vector<PairwiseConstraint> pairwise;
  std::vector<SlotPairing> slots;

  const ComponentType* FindType(const std::string& name) const;  // nullptr if unknown
};

// Names of the built-in specs: chair, cup, lamp, robot, toy_plane.
const std::vector<std::string>& BuiltinCategoryNames();

// Parses a spec from JSON text. `origin` names it in errors. Rejects unknown types or
// constraints, a missing base, duplicate types, with InputError(origin, field, reason).
CategorySpec ParseCategorySpec(const std::string& json_text, const std::string& origin);

// A built-in name ("toy plane" and "toy_plane" both work) or a path to a JSON file.
// Throws InputError listing the built-in names when neither.
CategorySpec LoadCategorySpec(const std::string& name_or_path);

// The JSON text of a spec (round-trips through ParseCategorySpec).
std::string CategorySpecToJson(const CategorySpec& spec);

}  // namespace viewaware
