// Private: the annotations the demo derives from its renders: component polygons traced from
// each part's full silhouette, the LabelMe paint order (back to front) and visible box edges
// for the parallel-line annotations.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "demo/demo_mesh.h"
#include "demo/demo_raster.h"
#include "viewaware/camera.h"
#include "viewaware/geometry.h"

namespace viewaware::internal {

struct ImageSegment {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double Length() const { return (to - from).norm(); }
};

// The outline of the largest blob of a 0/255 mask (cv::findContours + approxPolyDP, 1 px), in
// image coordinates through the boundary pixels' centres. Empty when the mask has fewer than
// `min_pixel_count` pixels set.
Polygon2d TraceSilhouette(const std::vector<std::uint8_t>& mask, int width, int height,
                          int min_pixel_count);

// Part indices in LabelMe paint order: a part that occludes another comes after it (counted
// from the depth buffer over the parts' full silhouettes); ties and cycles go farthest first.
std::vector<int> BackToFrontOrder(const Camera& camera, const DemoObject& object,
                                  const DemoRender& render);

// Image segments of the visible stretches of 3D lines parallel to world x, y, z that a careful
// annotator would draw: every box-primitive edge, and the axis-parallel feature lines of the
// other primitives (creases of extrusions, e.g. a straight wing's leading and trailing edges;
// contour generators of upright cylinders, e.g. a cup's or a pole's vertical outline). Each
// stretch at least `min_length_px` long; longest first.
std::array<std::vector<ImageSegment>, 3> VisibleAxisLines(const Camera& camera,
                                                          const DemoObject& object,
                                                          const DemoRender& render,
                                                          double min_length_px);

// The visible arcs of the primitives' rim circles (DemoPrimitive::circles) that a careful
// annotator would click along: each circle sampled every 11.25 degrees, a sample visible when
// nothing in the depth buffer lies in front of it; every run of at least `min_points` visible
// samples is one arc. Circles whose image is smaller than `min_radius_px` (poles, knobs) are
// skipped; a circle shared by several primitives of a part (a cup's rim) is used once.
struct ImageCircleArc {
  int axis = 2;
  std::vector<Eigen::Vector2d> points;
};
std::vector<ImageCircleArc> VisibleCircleArcs(const Camera& camera, const DemoObject& object,
                                              const DemoRender& render, double min_radius_px,
                                              int min_points);

}  // namespace viewaware::internal
