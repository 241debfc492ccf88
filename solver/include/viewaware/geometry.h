// Plain geometric types shared by every stage: polygons in the image (the silhouettes S_i
// of §3.1), axis-aligned cuboids in the world (object) frame (the proxies P_i of §3.2), the
// three coordinate planes (the reflection planes of §3.2's constraints).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace viewaware {

using Polygon2d = std::vector<Eigen::Vector2d>;

// Signed area (positive when counter-clockwise in a y-up frame, i.e. clockwise on screen).
double SignedArea(const Polygon2d& polygon);

// Area of the intersection of any simple polygon with a convex polygon (Sutherland-Hodgman,
// whose clipped area is exact even when the subject is not convex), pixels^2.
double ConvexClipArea(const Polygon2d& subject, const Polygon2d& convex_clip);
// IoU of a convex polygon and a simple polygon; 0 when either has no area.
double ConvexPolygonIoU(const Polygon2d& convex, const Polygon2d& polygon);

// Even-odd point-in-polygon test.
bool PolygonContains(const Polygon2d& polygon, const Eigen::Vector2d& point);

// The point of segment [a, b] nearest to `point`, as the fraction t in [0, 1] along it
// (a + t (b - a)); 0 for a zero-length segment.
double NearestOnSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b);
// The distance from `point` to segment [a, b].
double DistanceToSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b);

// Where the closed polygon's boundary first crosses itself (two edges that are not
// neighbours intersect, or neighbours fold back onto each other), scanning edge pairs in
// order; nullopt for a simple polygon. A self-intersecting outline is no silhouette: its
// even-odd fill has holes where the annotator meant none. A vertex repeated in a row
// (closing vertex included) counts once.
std::optional<Eigen::Vector2d> FirstSelfIntersection(const Polygon2d& polygon);

// Length of the polygon's boundary, closed.
double Perimeter(const Polygon2d& polygon);

// `count` points spaced evenly along the closed boundary, starting at vertex 0.
Polygon2d SampleBoundary(const Polygon2d& polygon, int count);

// The median of `values` (the mean of the middle two for an even count); 0 when empty.
double Median(std::vector<double> values);

// The world's coordinate planes. kYZ (x = 0) is the reflection plane of GlobReflection;
// kXY (z = 0) is the ground of OnGround.
enum class Plane { kYZ, kXZ, kXY };
const char* ToString(Plane plane);  // "yz", "xz", "xy"
bool PlaneFromString(const std::string& name, Plane* plane);
int PlaneNormalAxis(Plane plane);  // 0 for yz, 1 for xz, 2 for xy

// An axis-aligned box in the world frame: the cuboid proxy P_i of §3.2.
struct Cuboid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // full extents along x, y, z, > 0

  Eigen::Vector3d min_corner() const { return center - 0.5 * size; }
  Eigen::Vector3d max_corner() const { return center + 0.5 * size; }

  // Corner i in 0..7: bit 0 selects max x, bit 1 max y, bit 2 max z.
  Eigen::Vector3d Corner(int i) const;
  std::array<Eigen::Vector3d, 8> Corners() const;

  // The 12 edges as pairs of corner indices.
  static const std::array<std::array<int, 2>, 12>& Edges();
};

}  // namespace viewaware
