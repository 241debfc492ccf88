#include "gl_camera.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace viewaware::viz::internal {

namespace {

glm::dvec4 Viewport(int width, int height) { return {0.0, 0.0, width, height}; }

// [R | t] of the solver's camera: both libraries store matrices column by column.
glm::dmat4 CamFromWorld(const Camera& camera) {
  const Eigen::Matrix4d cam_from_world = camera.cam_from_world().matrix();
  static_assert(!Eigen::Matrix4d::IsRowMajor, "glm::make_mat4 reads columns");
  return glm::make_mat4(cam_from_world.data());
}

}  // namespace

glm::dmat4 ViewFromWorld(const OrbitCamera& camera) {
  return glm::lookAt(ToGlm(camera.eye()), ToGlm(camera.target), glm::dvec3(0.0, 0.0, 1.0));
}

glm::dmat4 ClipFromView(const OrbitCamera& camera, double aspect) {
  return glm::perspective(glm::radians(camera.fov_y_deg), aspect, camera.near_clip,
                          camera.far_clip);
}

glm::dmat4 ClipFromWorld(const OrbitCamera& camera, int width, int height) {
  const double aspect = static_cast<double>(std::max(1, width)) / std::max(1, height);
  return ClipFromView(camera, aspect) * ViewFromWorld(camera);
}

glm::dmat4 ClipFromWorld(const Camera& camera, double near_clip, double far_clip) {
  // The image rectangle [0, width] x [0, height] seen on the near plane: pixel x lies at
  // (x - u) near / f in GL eye space, pixel y at -(y - v) near / f (GL's y runs up).
  const Eigen::Vector2d principal = camera.principal_point();
  const double per_pixel = near_clip / camera.focal;
  const glm::dmat4 clip_from_eye = glm::frustum(
      -principal.x() * per_pixel, (camera.width - principal.x()) * per_pixel,
      -(camera.height - principal.y()) * per_pixel, principal.y() * per_pixel, near_clip, far_clip);
  // The solver's camera frame has y down and looks along +z; GL's eye frame has y up and
  // looks along -z.
  const glm::dmat4 eye_from_cam = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, -1.0, -1.0));
  return clip_from_eye * eye_from_cam * CamFromWorld(camera);
}

Eigen::Vector2d PixelFromWorld(const glm::dmat4& clip_from_world,
                               const Eigen::Vector3d& point_in_world, int width, int height) {
  const glm::dvec3 window = glm::project(ToGlm(point_in_world), glm::dmat4(1.0), clip_from_world,
                                         Viewport(width, height));
  return {window.x, height - window.y};
}

Eigen::Vector3d WorldFromPixel(const glm::dmat4& clip_from_world, const Eigen::Vector2d& pixel,
                               double depth, int width, int height) {
  const glm::dvec3 window(pixel.x(), height - pixel.y(), depth);
  return ToEigen(glm::unProject(window, glm::dmat4(1.0), clip_from_world, Viewport(width, height)));
}

GlView OrbitView(const OrbitCamera& camera, int width, int height) {
  GlView view;
  view.width = std::max(1, width);
  view.height = std::max(1, height);
  // Each factor rounded to float, then multiplied in float, as the renderer has always done:
  // the goldens stay byte-identical (rounding the double product once instead moves 8 of the
  // 307 200 pixels of scene3d_chair by one level).
  const double aspect = static_cast<double>(view.width) / view.height;
  view.clip_from_world = glm::mat4(ClipFromView(camera, aspect)) * glm::mat4(ViewFromWorld(camera));
  view.eye_in_world = camera.eye();
  return view;
}

GlView SourceCameraView(const Camera& camera, double near_clip, double far_clip) {
  GlView view;
  view.width = std::max(1, camera.width);
  view.height = std::max(1, camera.height);
  view.clip_from_world = glm::mat4(ClipFromWorld(camera, near_clip, far_clip));
  view.eye_in_world = camera.camera_center_in_world();
  return view;
}

}  // namespace viewaware::viz::internal
