// Private: a small CPU triangle rasteriser for the demo images. Pixels are sampled at their
// centres (c + 0.5, r + 0.5) (camera.h); a depth buffer keeps the nearest surface; shading is
// Lambert + ambient with procedural patterns, on a plain or vertical-gradient background.
// Besides the colour image it returns which primitive covers each pixel and every part's own
// full silhouette (drawn without occlusion by the other parts).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "demo/demo_mesh.h"
#include "viewaware/camera.h"
#include "viewaware/image.h"

namespace viewaware::internal {

struct DemoLighting {
  Eigen::Vector3d light_direction_in_world = Eigen::Vector3d(0.3, -0.5, 0.8);  // towards it
  double ambient = 0.4;                                                        // 0..1
  Eigen::Vector3d background_top = Eigen::Vector3d::Constant(0.92);            // RGB 0..1
  Eigen::Vector3d background_bottom = Eigen::Vector3d::Constant(0.8);
};

struct DemoRender {
  Image color;                            // RGB
  std::vector<double> depth;              // camera-frame z per pixel; +inf on the background
  std::vector<int> primitive_at_pixel;    // primitive index (parts in order, then their
                                          // primitives in order); -1 = background
  std::vector<int> part_of_primitive;     // primitive index -> part index
  std::vector<int> primitive_in_part;     // primitive index -> index within its part
  std::vector<std::vector<std::uint8_t>> part_masks;  // per part, 0 / 255, full silhouette

  int PartAt(int x, int y) const;  // -1 on the background
};

// Renders all parts of `object`. Every vertex must be in front of the camera (depth > 0).
DemoRender RenderDemoObject(const Camera& camera, const DemoObject& object,
                            const DemoLighting& lighting);

}  // namespace viewaware::internal
