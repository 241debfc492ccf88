// Synthetic photos for the annotation-assistance tests, painted with PolygonMask (no OpenCV in
// the tests): flat shapes on a plain background, and boxes seen by a camera with a grey per
// face orientation, whose edges meet at the camera's true vanishing points.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "viewaware/camera.h"
#include "viewaware/geometry.h"
#include "viewaware/image.h"
#include "viewaware/scene.h"

namespace viewaware::testing {

using Rgb = std::array<std::uint8_t, 3>;

inline Image FlatImage(int width, int height, Rgb colour) {
  Image image(width, height, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = colour[i % 3];
  return image;
}

inline void Paint(const Polygon2d& polygon, Rgb colour, Image* image) {
  const Image mask = PolygonMask(polygon, image->width, image->height);
  for (size_t p = 0; p < mask.pixels.size(); ++p) {
    if (mask.pixels[p] == 0) continue;
    for (int c = 0; c < 3; ++c) image->pixels[3 * p + c] = colour[c];
  }
}

inline Polygon2d Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// The IoU of two masks of one size (non-zero = in); 0 when both are empty.
inline double MaskIoU(const Image& a, const Image& b) {
  long both = 0, either = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    both += a.pixels[i] && b.pixels[i];
    either += a.pixels[i] || b.pixels[i];
  }
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

// Axis-aligned boxes painted far to near; each face towards the camera grey by its normal's
// axis (x 90, y 150, z 210) on a background of 40.
inline Image RenderBoxes(const Camera& camera, std::vector<Cuboid> boxes) {
  Image image = FlatImage(camera.width, camera.height, {40, 40, 40});
  const Eigen::Vector3d eye = camera.camera_center_in_world();
  std::sort(boxes.begin(), boxes.end(), [&](const Cuboid& a, const Cuboid& b) {
    return (a.center - eye).norm() > (b.center - eye).norm();
  });
  constexpr std::uint8_t kGrey[3] = {90, 150, 210};
  for (const Cuboid& box : boxes) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        Eigen::Vector3d normal = Eigen::Vector3d::Zero();
        normal[axis] = side == 0 ? -1.0 : 1.0;
        const Eigen::Vector3d face_center = box.center + 0.5 * box.size.cwiseProduct(normal);
        if (normal.dot(eye - face_center) <= 0.0) continue;
        // The face's corners in order around it: the other two axes' bits 00, 10, 11, 01.
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        Polygon2d face;
        for (const auto& [bu, bv] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
          const int corner = (side << axis) | (bu << u) | (bv << v);
          face.push_back(camera.Project(box.Corner(corner)));
        }
        Paint(face, {kGrey[axis], kGrey[axis], kGrey[axis]}, &image);
      }
    }
  }
  return image;
}

// The true vanishing point of world axis `axis`, K R e_axis, homogeneous.
inline Eigen::Vector3d TrueVanishingPoint(const Camera& camera, int axis) {
  return (camera.K() * camera.cam_from_world_rotation().col(axis)).normalized();
}

// The angle (degrees, 0..90) between the camera-frame directions of two vanishing points.
inline double VanishingAngleDeg(const Camera& camera, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b) {
  const Eigen::Matrix3d k_inverse = camera.K().inverse();
  const double cosine = std::abs((k_inverse * a).normalized().dot((k_inverse * b).normalized()));
  return std::acos(std::min(1.0, cosine)) * 180.0 / M_PI;
}

}  // namespace viewaware::testing
