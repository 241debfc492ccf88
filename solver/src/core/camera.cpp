#include "viewaware/camera.h"

#include <cmath>

namespace viewaware {

Eigen::Matrix3d RotationFromEulerZYX(const Eigen::Vector3d& euler_zyx) {
  return (Eigen::AngleAxisd(euler_zyx[0], Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(euler_zyx[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(euler_zyx[2], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d EulerZYXFromRotation(const Eigen::Matrix3d& r) {
  // R = Rz(a) Ry(b) Rx(c): r20 = -sin b, r21 = cos b sin c, r22 = cos b cos c,
  // r10 = sin a cos b, r00 = cos a cos b.
  const double b = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  double a, c;
  if (std::abs(std::cos(b)) > 1e-9) {
    a = std::atan2(r(1, 0), r(0, 0));
    c = std::atan2(r(2, 1), r(2, 2));
  } else {  // gimbal lock: put everything in a
    a = std::atan2(-r(0, 1), r(1, 1));
    c = 0.0;
  }
  return {a, b, c};
}

Camera LookAtCamera(const Eigen::Vector3d& center_in_world, const Eigen::Vector3d& target_in_world,
                    double focal, int width, int height, double roll) {
  const Eigen::Vector3d forward = (target_in_world - center_in_world).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d cam_from_world;
  cam_from_world.row(0) = right.transpose();
  cam_from_world.row(1) = down.transpose();
  cam_from_world.row(2) = forward.transpose();
  cam_from_world = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                   cam_from_world;
  Camera camera;
  camera.focal = focal;
  camera.width = width;
  camera.height = height;
  camera.euler_zyx = EulerZYXFromRotation(cam_from_world);
  camera.translation = -RotationFromEulerZYX(camera.euler_zyx) * center_in_world;
  return camera;
}

double RotationErrorDegrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::AngleAxisd delta(a.transpose() * b);
  return std::abs(delta.angle()) * 180.0 / M_PI;
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 0) = k(1, 1) = focal;
  k(0, 2) = 0.5 * width;
  k(1, 2) = 0.5 * height;
  return k;
}

Eigen::Matrix3d Camera::cam_from_world_rotation() const { return RotationFromEulerZYX(euler_zyx); }

Eigen::Isometry3d Camera::cam_from_world() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = cam_from_world_rotation();
  pose.translation() = translation;
  return pose;
}

Eigen::Matrix<double, 3, 4> Camera::ProjectionMatrix() const {
  Eigen::Matrix<double, 3, 4> rt;
  rt.leftCols<3>() = cam_from_world_rotation();
  rt.col(3) = translation;
  return K() * rt;
}

Eigen::Vector3d Camera::camera_center_in_world() const {
  return -cam_from_world_rotation().transpose() * translation;
}

Eigen::Vector3d Camera::ToCamera(const Eigen::Vector3d& point_in_world) const {
  return cam_from_world_rotation() * point_in_world + translation;
}

double Camera::Depth(const Eigen::Vector3d& point_in_world) const {
  return ToCamera(point_in_world).z();
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d p = ToCamera(point_in_world);
  return Distort({focal * p.x() / p.z() + 0.5 * width, focal * p.y() / p.z() + 0.5 * height});
}

bool Camera::HasDistortion() const {
  for (double k : distortion) {
    if (k != 0.0) return true;
  }
  return false;
}

namespace {

// OpenCV's model on normalised coordinates: the tangential part and the radial factor.
void DistortionTerms(const std::array<double, 5>& d, const Eigen::Vector2d& x,
                     Eigen::Vector2d* tangential, double* radial) {
  const double r2 = x.squaredNorm();
  *radial = 1.0 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xy = x.x() * x.y();
  *tangential = {2.0 * d[2] * xy + d[3] * (r2 + 2.0 * x.x() * x.x()),
                 d[2] * (r2 + 2.0 * x.y() * x.y()) + 2.0 * d[3] * xy};
}

}  // namespace

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& pinhole_pixel) const {
  if (!HasDistortion()) return pinhole_pixel;
  const Eigen::Vector2d c = principal_point();
  const Eigen::Vector2d x = (pinhole_pixel - c) / focal;
  Eigen::Vector2d tangential;
  double radial = 1.0;
  DistortionTerms(distortion, x, &tangential, &radial);
  return c + focal * (x * radial + tangential);
}

// cv::undistortPoints's fixed-point iteration x = (x_d - tangential(x)) / radial(x), run to
// convergence (OpenCV stops after 5 steps by default) rather than linked: calib3d, where it
// lives since OpenCV 4, would load with every command. tests/bench/realdata_report checks it
// against cv::undistortPoints on the circle grid's coefficients.
Eigen::Vector2d Camera::Undistort(const Eigen::Vector2d& pixel) const {
  if (!HasDistortion()) return pixel;
  const Eigen::Vector2d c = principal_point();
  const Eigen::Vector2d distorted = (pixel - c) / focal;
  Eigen::Vector2d x = distorted;
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector2d tangential;
    double radial = 1.0;
    DistortionTerms(distortion, x, &tangential, &radial);
    const Eigen::Vector2d next = (distorted - tangential) / radial;
    const bool settled = (next - x).norm() < 1e-15;
    x = next;
    if (settled) break;
  }
  return c + focal * x;
}

Eigen::Vector3d Camera::RayDirectionInWorld(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d pinhole = Undistort(pixel);
  const Eigen::Vector3d in_cam((pinhole.x() - 0.5 * width) / focal,
                               (pinhole.y() - 0.5 * height) / focal, 1.0);
  return (cam_from_world_rotation().transpose() * in_cam).normalized();
}

bool Camera::IsFinite() const {
  for (double k : distortion) {
    if (!std::isfinite(k)) return false;
  }
  return std::isfinite(focal) && euler_zyx.allFinite() && translation.allFinite();
}

}  // namespace viewaware
