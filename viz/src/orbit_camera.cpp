#include <algorithm>
#include <cmath>

#include "gl_camera.h"
#include <glm/gtc/matrix_access.hpp>

#include "viewaware/viz/scene3d.h"

namespace viewaware::viz {

namespace {

constexpr double kPi = 3.14159265358979323846;
double Radians(double degrees) { return degrees * kPi / 180.0; }

bool ReadNumber(const nlohmann::json& json, const char* key, double* value, std::string* why) {
  if (!json.contains(key)) return true;
  if (!json[key].is_number()) {
    if (why) *why = std::string("orbit_camera.") + key + ": expected a number";
    return false;
  }
  *value = json[key].get<double>();
  return true;
}

}  // namespace

Eigen::Vector3d OrbitCamera::eye() const {
  const double yaw = Radians(yaw_deg), pitch = Radians(std::clamp(pitch_deg, -89.0, 89.0));
  return target + distance * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                             std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

Eigen::Vector2d OrbitCamera::PixelFromWorld(const Eigen::Vector3d& point_in_world, int width,
                                            int height) const {
  return internal::PixelFromWorld(internal::ClipFromWorld(*this, width, height), point_in_world,
                                  std::max(1, width), std::max(1, height));
}

Eigen::Vector3d OrbitCamera::RayDirection(const Eigen::Vector2d& pixel, int width,
                                          int height) const {
  const Eigen::Vector3d on_far_plane =
      internal::WorldFromPixel(internal::ClipFromWorld(*this, width, height), pixel, 1.0,
                               std::max(1, width), std::max(1, height));
  return (on_far_plane - eye()).normalized();
}

void OrbitCamera::Orbit(double dx_px, double dy_px) {
  yaw_deg -= 0.4 * dx_px;
  pitch_deg = std::clamp(pitch_deg + 0.4 * dy_px, -89.0, 89.0);
  yaw_deg = std::fmod(yaw_deg, 360.0);
}

void OrbitCamera::Pan(double dx_px, double dy_px, int viewport_height) {
  // The view's rows are the camera's side (right) and up directions in world coordinates.
  const glm::dmat4 view = internal::ViewFromWorld(*this);
  const glm::dvec3 side(glm::row(view, 0)), up(glm::row(view, 1));
  const double units_per_px =
      2.0 * distance * std::tan(0.5 * Radians(fov_y_deg)) / std::max(1, viewport_height);
  target += internal::ToEigen(units_per_px * (-dx_px * side + dy_px * up));
}

void OrbitCamera::Zoom(double wheel_steps) {
  distance = std::clamp(distance * std::pow(0.9, wheel_steps), 1e-3, 1e4);
}

bool OrbitCamera::FitView(const Eigen::AlignedBox3d& box, double aspect, double margin) {
  if (box.isEmpty() || !box.min().allFinite() || !box.max().allFinite() || !(aspect > 0.0)) {
    return false;
  }
  // The box's bounding sphere, seen at the narrower half-angle of the view (less the margin),
  // is inside the view's pyramid, and so are the box's corners.
  const double half_height = 0.5 * Radians(fov_y_deg);
  const double half_width = std::atan(std::tan(half_height) * aspect);
  const double half_angle =
      (1.0 - std::clamp(margin, 0.0, 0.9)) * std::min(half_height, half_width);
  // A diverged solve's cuboids (1e203 once, on a degenerate frame) would put the camera at
  // infinity and draw nothing: such a box is not framed.
  const double radius = std::max(0.5 * box.diagonal().norm(), 1e-3);
  if (!std::isfinite(radius / std::sin(half_angle)) || radius > 1e9) return false;
  target = box.center();
  distance = radius / std::sin(half_angle);
  near_clip = 0.1 * (distance - radius);
  far_clip = 10.0 * (distance + radius);
  return true;
}

bool OrbitCamera::ResetView(const Eigen::AlignedBox3d& box, double aspect) {
  OrbitCamera reset = *this;
  reset.yaw_deg = OrbitCamera{}.yaw_deg;
  reset.pitch_deg = OrbitCamera{}.pitch_deg;
  if (!reset.FitView(box, aspect)) return false;
  *this = reset;
  return true;
}

nlohmann::json ToJson(const OrbitCamera& camera) {
  return {{"target", {camera.target.x(), camera.target.y(), camera.target.z()}},
          {"distance", camera.distance},
          {"yaw_deg", camera.yaw_deg},
          {"pitch_deg", camera.pitch_deg},
          {"fov_y_deg", camera.fov_y_deg},
          {"near_clip", camera.near_clip},
          {"far_clip", camera.far_clip}};
}

bool OrbitCameraFromJson(const nlohmann::json& json, OrbitCamera* camera, std::string* why) {
  if (!json.is_object()) {
    if (why) *why = "orbit_camera: expected an object";
    return false;
  }
  OrbitCamera result = *camera;
  if (json.contains("target")) {
    const auto& t = json["target"];
    if (!t.is_array() || t.size() != 3 || !t[0].is_number() || !t[1].is_number() ||
        !t[2].is_number()) {
      if (why) *why = "orbit_camera.target: expected 3 numbers";
      return false;
    }
    result.target = {t[0].get<double>(), t[1].get<double>(), t[2].get<double>()};
  }
  if (!ReadNumber(json, "distance", &result.distance, why) ||
      !ReadNumber(json, "yaw_deg", &result.yaw_deg, why) ||
      !ReadNumber(json, "pitch_deg", &result.pitch_deg, why) ||
      !ReadNumber(json, "fov_y_deg", &result.fov_y_deg, why) ||
      !ReadNumber(json, "near_clip", &result.near_clip, why) ||
      !ReadNumber(json, "far_clip", &result.far_clip, why)) {
    return false;
  }
  if (!(result.distance > 0.0)) {
    if (why) *why = "orbit_camera.distance: must be positive";
    return false;
  }
  *camera = result;
  return true;
}

}  // namespace viewaware::viz
