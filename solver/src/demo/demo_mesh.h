// Private: triangle meshes of the demo's procedural parts (world frame, z up), and the
// primitive shapes they are built from: boxes, lathes (cylinders, cones, tapers, turned
// profiles, spheres), extruded convex outlines (rounded seats, wings, fins) and torus arcs.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "viewaware/geometry.h"

namespace viewaware::internal {

enum class DemoPattern { kPlain, kStripes, kChecker, kWood, kSpeckle };

// How a surface looks: albedo (RGB in 0..1) modulated by a procedural pattern evaluated at
// the world position of the pixel.
struct DemoMaterial {
  Eigen::Vector3d color = Eigen::Vector3d::Constant(0.7);
  Eigen::Vector3d second_color = Eigen::Vector3d::Constant(0.5);
  DemoPattern pattern = DemoPattern::kPlain;
  double pattern_period = 0.1;                          // world units
  Eigen::Vector3d pattern_axis = Eigen::Vector3d::UnitZ();  // stripes / grain direction
};

// A circle of a primitive that a person would see as a rim: an end ring or a crease ring of
// a circular lathe whose axis is a world axis (circle_x|y|z annotations).
struct DemoCircle {
  int axis = 2;  // the world axis the circle's plane is perpendicular to
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct DemoPrimitive {
  std::vector<Eigen::Vector3d> positions;  // world frame
  std::vector<Eigen::Vector3d> normals;    // per vertex, unit (sign does not matter)
  std::vector<std::array<int, 3>> triangles;
  DemoMaterial material;
  bool is_box = false;  // an axis-aligned box: its edges may serve as parallel lines
  Cuboid box;           // when is_box
  std::vector<DemoCircle> circles;  // rims (MakeLathe)
};

struct DemoPart {
  std::string component;  // type name of the category spec
  int instance = 1;
  std::string style;
  std::vector<DemoPrimitive> primitives;

  Cuboid Bounds() const;  // axis-aligned bounding box of all vertices: the true part box
};

// The object of one image: its parts in a fixed order (the order of the truth file).
struct DemoObject {
  std::string category;
  std::string family;  // its structure style R, e.g. "dining", "office", "stool"
  std::vector<DemoPart> parts;
};

// One cross-section of a lathe: at `t` along the axis, radius `radius`, its centre shifted by
// `offset` (along the frame's u, v directions).
struct LatheRing {
  double t = 0.0;
  double radius = 0.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
};

// The frame of a lathe: points are origin + t * axis + radius * (scale_u cos(q) u +
// scale_v sin(q) v) + offset; u, v, axis orthonormal.
struct LatheFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  double scale_u = 1.0;
  double scale_v = 1.0;
};

DemoPrimitive MakeBox(const Eigen::Vector3d& min_corner, const Eigen::Vector3d& max_corner,
                      const DemoMaterial& material);

// Smooth surface of revolution through the rings (at least 2); closes the first and last ring
// with flat caps when `cap_ends` and their radius is > 0. Records as `circles` the end rings
// and the rings where the profile bends by more than 30 degrees, when the lathe is circular
// (scale_u == scale_v) about a world axis. `segments` is a multiple of 4, so
// the extremes along u and v are vertices.
DemoPrimitive MakeLathe(const LatheFrame& frame, const std::vector<LatheRing>& rings,
                        int segments, bool cap_ends, const DemoMaterial& material);

// A z-axis cylinder or frustum from z0 (radius r0) to z1 (radius r1) centred at (x, y).
DemoPrimitive MakeVerticalFrustum(const Eigen::Vector2d& center_xy, double z0, double z1,
                                  double r0, double r1, const DemoMaterial& material);

// A convex outline (2D points in the basis axis_a, axis_b, either winding) extruded along
// axis_c from c0 to c1; the three axes orthonormal; points are origin + a axis_a + b axis_b +
// c axis_c. Flat shaded.
DemoPrimitive MakeExtrusion(const std::vector<Eigen::Vector2d>& outline,
                            const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b,
                            const Eigen::Vector3d& axis_c, double c0, double c1,
                            const DemoMaterial& material,
                            const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

// A convex rounded rectangle, centred at the origin, half sizes (hx, hy), corner radius r.
std::vector<Eigen::Vector2d> RoundedRectangle(double hx, double hy, double corner_radius);

// A tube of radius `tube_radius` along the circle arc centre + R (u cos(q) + v sin(q)),
// q from q0 to q1 radians, with flat end caps.
DemoPrimitive MakeTorusArc(const Eigen::Vector3d& center, const Eigen::Vector3d& u,
                           const Eigen::Vector3d& v, double major_radius, double tube_radius,
                           double q0, double q1, const DemoMaterial& material);

// The primitive mirrored in the plane x = 0 (exactly: x -> -x).
DemoPrimitive MirroredInX(const DemoPrimitive& primitive);
DemoPart MirroredInX(const DemoPart& part, int instance);

}  // namespace viewaware::internal
