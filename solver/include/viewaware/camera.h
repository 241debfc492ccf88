// The pinhole camera of App. A.1: x ~ K [R | t] X with K = [[f,0,u],[0,f,v],[0,0,1]].
//
// Pixel convention (the one place it is stated): image coordinates are continuous, origin at
// the top-left corner of the top-left pixel, x to the right, y down. Pixel (c, r) covers
// [c, c+1) x [r, r+1), so its centre is (c + 0.5, r + 0.5). The principal point (u, v) is the
// image centre (width / 2, height / 2). LabelMe coordinates are read in this convention.
//
// Rotation: R = Rz(a) Ry(b) Rx(c), the ZYX Euler angles (a, b, c) of App. A.1, in radians.
// R and t map the world (object) frame into the camera frame: point_in_cam = R X + t; the
// camera looks along +z_cam, with x_cam right and y_cam down in the image.
#pragma once

#include <Eigen/Core>
#include <array>
#include <Eigen/Geometry>

namespace viewaware {

struct Camera {
  double focal = 1.0;                                     // f, pixels
  Eigen::Vector3d euler_zyx = Eigen::Vector3d::Zero();    // (a, b, c), radians
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // t, world units
  int width = 0;                                          // image size, pixels
  int height = 0;
  // Lens distortion, OpenCV's model and order (k1, k2, p1, p2, k3) in coordinates
  // normalised by f, about the principal point; all zero (the default): a pinhole.
  std::array<double, 5> distortion{};

  Eigen::Vector2d principal_point() const { return {0.5 * width, 0.5 * height}; }
  Eigen::Matrix3d K() const;
  Eigen::Matrix3d cam_from_world_rotation() const;       // R
  Eigen::Isometry3d cam_from_world() const;              // [R | t]
  Eigen::Matrix<double, 3, 4> ProjectionMatrix() const;  // M = K [R | t]
  Eigen::Vector3d camera_center_in_world() const;        // -R^T t

  Eigen::Vector3d ToCamera(const Eigen::Vector3d& point_in_world) const;
  // Pixel position of a world point, through the distortion. Undefined (non-finite) at depth
  // 0; check Depth first.
  Eigen::Vector2d Project(const Eigen::Vector3d& point_in_world) const;
  bool HasDistortion() const;
  // A pinhole pixel (the image of the ray without distortion) through the distortion, and
  // back (OpenCV's iterative cv::undistortPoints). Identity without distortion.
  Eigen::Vector2d Distort(const Eigen::Vector2d& pinhole_pixel) const;
  Eigen::Vector2d Undistort(const Eigen::Vector2d& pixel) const;
  double Depth(const Eigen::Vector3d& point_in_world) const;  // z in the camera frame
  // The ray through a (distorted) pixel, in world coordinates: origin = camera centre, unit
  // direction.
  Eigen::Vector3d RayDirectionInWorld(const Eigen::Vector2d& pixel) const;

  bool IsFinite() const;
};

// A camera at `center_in_world` looking at `target_in_world`, world z up in the image (x_cam
// right, y_cam down), then rolled by `roll` radians about its optical axis. The returned Euler
// angles are the truth: t is derived from them. Undefined when looking straight up or down.
Camera LookAtCamera(const Eigen::Vector3d& center_in_world, const Eigen::Vector3d& target_in_world,
                    double focal, int width, int height, double roll = 0.0);

// R = Rz(a) Ry(b) Rx(c) and back (b in [-pi/2, pi/2]).
Eigen::Matrix3d RotationFromEulerZYX(const Eigen::Vector3d& euler_zyx);
Eigen::Vector3d EulerZYXFromRotation(const Eigen::Matrix3d& rotation);

// Angle of R_a^T R_b, degrees.
double RotationErrorDegrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace viewaware
