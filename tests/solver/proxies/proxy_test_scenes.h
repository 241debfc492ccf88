// Test helper: a hand-built chair with known boxes seen by a known camera; silhouettes are
// the convex hulls of the projected corners (hexagons for a generic view).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/hexagon.h"
#include "viewaware/camera.h"
#include "viewaware/category.h"
#include "viewaware/scene.h"

namespace viewaware::testing {

inline Camera ChairCamera() {
  return LookAtCamera({1.5, -2.6, 1.6}, {0.0, 0.0, 0.5}, 800.0, 640, 480);
}

struct TruePart {
  std::string type;
  int instance;
  Cuboid box;
};

inline Cuboid Box(double cx, double cy, double cz, double sx, double sy, double sz) {
  Cuboid c;
  c.center = {cx, cy, cz};
  c.size = {sx, sy, sz};
  return c;
}

// Seat bottom at 0.45 on legs 0.45 high, a back on the seat.
inline std::vector<TruePart> ChairParts() {
  return {{"seat", 1, Box(0.0, 0.0, 0.48, 0.5, 0.5, 0.06)},
          {"back", 1, Box(0.0, 0.22, 0.76, 0.5, 0.06, 0.5)},
          {"front_leg", 1, Box(-0.21, -0.21, 0.225, 0.05, 0.05, 0.45)},
          {"front_leg", 2, Box(0.21, -0.21, 0.225, 0.05, 0.05, 0.45)},
          {"back_leg", 1, Box(-0.21, 0.21, 0.225, 0.05, 0.05, 0.45)},
          {"back_leg", 2, Box(0.21, 0.21, 0.225, 0.05, 0.05, 0.45)}};
}

inline CategorySpec ChairSpec() {
  CategorySpec spec;
  spec.name = "chair";
  spec.base_type = "seat";
  spec.types = {{"seat", 1, false, {}}, {"back", 1, false, {}}, {"front_leg", 2, true, {}},
                {"back_leg", 2, true, {}}};
  using C = ConstraintType;
  spec.unary = {{C::kGlobReflection, "seat"}, {C::kGlobReflection, "back"},
                {C::kOnGround, "front_leg"}, {C::kOnGround, "back_leg"}};
  spec.pairwise = {{C::kOn, "seat", "front_leg", Plane::kYZ},
                   {C::kOn, "seat", "back_leg", Plane::kYZ},
                   {C::kOn, "back", "seat", Plane::kYZ},
                   {C::kSymmetry, "front_leg", "front_leg", Plane::kYZ},
                   {C::kSymmetry, "back_leg", "back_leg", Plane::kYZ}};
  return spec;
}

inline Polygon2d ProjectedHull(const Camera& camera, const Cuboid& box) {
  Polygon2d corners;
  for (const auto& corner : box.Corners()) corners.push_back(camera.Project(corner));
  return internal::ConvexHull(corners);
}

inline ImageObject MakeObject(const Camera& camera, const std::vector<TruePart>& parts) {
  ImageObject object;
  object.source_path = "synthetic_chair.json";
  object.category = "chair";
  for (const TruePart& part : parts) {
    Component component;
    component.type = part.type;
    component.instance = part.instance;
    component.silhouette = ProjectedHull(camera, part.box);
    object.components.push_back(component);
  }
  return object;
}

}  // namespace viewaware::testing
