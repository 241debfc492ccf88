// Private: the GL side's camera math, in GLM (glm::lookAt, glm::perspective, glm::frustum,
// glm::project); the solver's stays in Eigen. This is the one place where the two meet:
// Eigen vectors and the solver's pinhole Camera (x ~ K [R | t] X, camera.h) become GLM
// matrices here, and nothing else in viz converts between them.
//
// Frames: world (z up, DESIGN.md); GL eye space (x right, y up, looking along -z); OpenGL
// clip space (depth -1 on the near plane, +1 on the far plane). Pixels as camera.h states
// them: origin at the top-left corner of the viewport, y down, pixel (c, r) covers
// [c, c+1) x [r, r+1). GL's viewport transform uses the same edges (its y runs up), so a
// pixel here is the pixel GL rasterizes.
#pragma once

#include <Eigen/Core>
#include <glm/glm.hpp>

#include "viewaware/camera.h"
#include "viewaware/viz/scene3d.h"

namespace viewaware::viz::internal {

inline glm::dvec3 ToGlm(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d ToEigen(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// The orbit camera: glm::lookAt from eye() to the target with world z up, and
// glm::perspective with its vertical field of view and clip planes.
glm::dmat4 ViewFromWorld(const OrbitCamera& camera);
glm::dmat4 ClipFromView(const OrbitCamera& camera, double aspect);
// ClipFromView * ViewFromWorld for a width x height viewport (sizes below 1 count as 1).
glm::dmat4 ClipFromWorld(const OrbitCamera& camera, int width, int height);

// The solver's camera as a GL projection: on a camera.width x camera.height viewport a world
// point X in front of the camera lands on the pixel camera.Project(X), between the clip
// planes (distances along the optical axis, world units).
glm::dmat4 ClipFromWorld(const Camera& camera, double near_clip, double far_clip);

// Where clip_from_world draws a world point on a width x height viewport, in pixels (y down),
// and the world point drawn at a pixel at normalized depth `depth` (0 near, 1 far).
Eigen::Vector2d PixelFromWorld(const glm::dmat4& clip_from_world,
                               const Eigen::Vector3d& point_in_world, int width, int height);
Eigen::Vector3d WorldFromPixel(const glm::dmat4& clip_from_world, const Eigen::Vector2d& pixel,
                               double depth, int width, int height);

// What the renderer uploads (glm::value_ptr of clip_from_world) and sorts translucent
// geometry by (eye_in_world).
struct GlView {
  glm::mat4 clip_from_world;
  Eigen::Vector3d eye_in_world;
  int width = 1, height = 1;  // the viewport, pixels
};
GlView OrbitView(const OrbitCamera& camera, int width, int height);
GlView SourceCameraView(const Camera& camera, double near_clip, double far_clip);

}  // namespace viewaware::viz::internal
