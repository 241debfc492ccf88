// Private: small helpers shared by proxy_init.cpp, proxy_fit.cpp and evaluation.cpp.
#pragma once

#include <string>
#include <vector>

#include "viewaware/category.h"
#include "viewaware/scene.h"

namespace viewaware::internal {

inline std::string ComponentName(const std::string& type, int instance) {
  return type + "#" + std::to_string(instance);
}
inline std::string ComponentName(const Component& component) {
  return ComponentName(component.type, component.instance);
}

inline const ComponentType* FindComponentType(const CategorySpec& spec, const std::string& name) {
  for (const ComponentType& type : spec.types) {
    if (type.name == name) return &type;
  }
  return nullptr;
}

inline bool HasUnary(const CategorySpec& spec, const std::string& type, ConstraintType c) {
  for (const UnaryConstraint& u : spec.unary) {
    if (u.type == type && u.constraint == c) return true;
  }
  return false;
}

// Indices of the components of `type`.
inline std::vector<int> ComponentsOfType(const ImageObject& object, const std::string& type) {
  std::vector<int> found;
  for (size_t i = 0; i < object.components.size(); ++i) {
    if (object.components[i].type == type) found.push_back(static_cast<int>(i));
  }
  return found;
}

}  // namespace viewaware::internal
