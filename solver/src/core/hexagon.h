// Private: silhouette polygons reduced to the few lines a box's outline is made of (§3.2,
// after Zheng et al. 2012). The convex hull of an axis-aligned box seen by a generic camera
// is a hexagon whose edges point, in pairs, at the three vanishing points of the world axes.
//
//   ConvexHull                     the hull of any polygon (counter-clockwise in a y-down
//                                  image, i.e. positive SignedArea)
//   ApproximatePolygon             a convex polygon of at most `max_sides` sides that
//                                  encloses the silhouette (greedy minimum added area)
//   VanishingPointsInImage         v_i ~ K R e_i, homogeneous (w = 0 at infinity)
//   GroupEdgesByVanishingPoint     each edge labelled with the axis whose vanishing point
//                                  it points at, or -1 when none is within the tolerance
//
// Also used by the calibration for a silhouette focal source: keep it free of proxy types.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/geometry.h"

namespace viewaware::internal {

// Andrew's monotone chain; collinear points dropped. Fewer than 3 distinct points: returned
// as they are (deduplicated).
Polygon2d ConvexHull(const Polygon2d& points);

// Encloses `polygon` (any simple polygon) by a convex polygon of at most `max_sides` sides
// (>= 3): starting from the hull, repeatedly removes the edge whose removal (extending its
// neighbours to meet) adds the least area. Edges that cannot be removed that way (neighbours
// diverge) are removed by dropping a vertex instead. Same orientation as ConvexHull.
Polygon2d ApproximatePolygon(const Polygon2d& polygon, int max_sides = 6);

// The images of the x, y, z axis directions: homogeneous 3-vectors K R e_i.
std::array<Eigen::Vector3d, 3> VanishingPointsInImage(const Camera& camera);

// Direction in the image from `pixel` towards homogeneous point `vanishing` (unit; its sign
// is arbitrary for points at infinity).
Eigen::Vector2d DirectionTowards(const Eigen::Vector3d& vanishing, const Eigen::Vector2d& pixel);

struct GroupedEdge {
  Eigen::Vector2d from, to;      // polygon vertices i and i+1
  Eigen::Vector2d outward_normal;  // unit, pointing out of the convex polygon
  double offset = 0.0;           // outward_normal . from: the support value of this edge
  int axis = -1;                 // 0, 1, 2 = x, y, z; -1 = no vanishing point close enough
  double angle_error_rad = 0.0;  // angle to the chosen vanishing direction (or the best one)
};

// Labels each edge of a convex polygon (from ApproximatePolygon) with the axis whose vanishing
// point the edge's line passes closest to, in angle at the edge's midpoint.
std::vector<GroupedEdge> GroupEdgesByVanishingPoint(const Polygon2d& convex_polygon,
                                                    const Camera& camera,
                                                    double tolerance_rad = 0.17);

// Principal axis of a polygon's area (unit) and the ratio of its standard deviations along
// the major and minor axes (>= 1; large for thin parts).
void PrincipalAxis(const Polygon2d& polygon, Eigen::Vector2d* major_axis, double* elongation);

}  // namespace viewaware::internal
