// Private: helpers shared by the compose stage's files.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "viewaware/compose.h"

namespace viewaware::internal {

// Symmetric parts (the category's Symmetry pairs of one type, plane yz) share one conjoin
// parameter block: the second of a pair uses the block's s as is and its t mirrored in
// x = 0, so that the conjoined pair stays symmetric. Fills ComposedComponent::block and
// ::mirrored; returns the number of blocks.
int AssignConjoinBlocks(Composition* composition);

// Ray-box intersection: the nearest hit of the ray origin + l * direction (l > 0) with the
// box, i.e. the point on its visible faces. False when the ray misses.
bool IntersectRayBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                     const Cuboid& box, Eigen::Vector3d* hit);

// T_i p = s (p - c) + c + t.
inline Eigen::Vector3d TransformPoint(const ComposedComponent& part, const Eigen::Vector3d& p) {
  return part.scale.cwiseProduct(p - part.proxy.center) + part.proxy.center + part.translation;
}

inline Eigen::Vector2d ApplyAffine(const Eigen::Matrix<double, 2, 3>& a,
                                   const Eigen::Vector2d& p) {
  return a.leftCols<2>() * p + a.col(2);
}

Eigen::Vector2d Centroid(const std::vector<Eigen::Vector2d>& points);

// A slot's contact region seen by `camera`: its centre and its 8 corners halfway towards
// the centre, projected (points behind the camera dropped).
std::vector<Eigen::Vector2d> ContactRegionPx(const Cuboid& region, const Camera& camera);

// The background seen through a component (the gaps of a ladder back, the loop of a cup's
// handle), cut from its mask and visible mask (compose_matte.cpp): an annotation's polygons
// have no holes, so a component's mask covers them, and a composite painted the source's
// backdrop there. Only when the photo's background is smooth (90 % of the pixels outside
// every mask within 4 levels, per channel, of a quadratic in x and y fitted to them: flat,
// or a lighting gradient): each region of a mask within 12 levels of the backdrop's colour
// there that is enclosed by the mask (no pixel next to its outline) and has 20 pixels or
// more. A cluttered photo keeps its masks. Compositing only, after the fit (the proxies
// and the fit cache see the annotation's masks); a component with occluded pixels has them
// inpainted again from its visible pixels left (`options`). Returns the pixels cut.
int CutBackgroundHoles(const SceneOptions& options, ImageObject* object);

}  // namespace viewaware::internal
