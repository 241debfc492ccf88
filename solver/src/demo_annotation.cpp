#include "demo_annotation.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace viewaware::internal {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

bool InsideImage(const Vector2d& pixel, int width, int height) {
  return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < width && pixel.y() < height;
}

// Whether the surface of `primitive` is what the camera sees at the pixel of `point`.
bool PrimitiveSeenAt(const Camera& camera, const DemoRender& render, int primitive,
                     const Vector3d& point_in_world) {
  const Vector2d pixel = camera.Project(point_in_world);
  if (!InsideImage(pixel, camera.width, camera.height)) return false;
  const size_t index = static_cast<size_t>(pixel.y()) * camera.width +
                       static_cast<size_t>(pixel.x());
  return render.primitive_at_pixel[index] == primitive;
}

// Whether the point on a box edge is visible: probed ~2 px inside an adjacent face that faces
// the camera (a convex box hides its own edges exactly when neither adjacent face does).
bool EdgePointVisible(const Camera& camera, const DemoRender& render, int primitive,
                      const Cuboid& box, int edge_axis, const std::array<int, 3>& corner_bits,
                      const Vector3d& point_in_world) {
  const Vector3d eye = camera.camera_center_in_world();
  const double probe = 2.0 * camera.Depth(point_in_world) / camera.focal;
  for (int face_axis = 0; face_axis < 3; ++face_axis) {
    if (face_axis == edge_axis) continue;
    const int inward_axis = 3 - edge_axis - face_axis;
    Vector3d normal = Vector3d::Zero();
    normal[face_axis] = corner_bits[face_axis] ? 1.0 : -1.0;
    if (normal.dot(eye - point_in_world) <= 0.0) continue;  // faces away
    const double step = std::min(probe, 0.45 * box.size[inward_axis]);
    Vector3d inside = point_in_world;
    inside[inward_axis] += corner_bits[inward_axis] ? -step : step;
    if ((camera.Project(inside) - camera.Project(point_in_world)).norm() < 0.7) continue;
    if (PrimitiveSeenAt(camera, render, primitive, inside)) return true;
  }
  return false;
}

// The longest visible stretch of one box edge, as an image segment (length 0 if none).
ImageSegment LongestVisibleStretch(const Camera& camera, const DemoRender& render, int primitive,
                                   const Cuboid& box, int corner_a, int corner_b) {
  const Vector3d a = box.Corner(corner_a), b = box.Corner(corner_b);
  const int edge_axis = (corner_a ^ corner_b) == 1 ? 0 : (corner_a ^ corner_b) == 2 ? 1 : 2;
  const std::array<int, 3> bits = {corner_a & 1, (corner_a >> 1) & 1, (corner_a >> 2) & 1};
  const double image_length = (camera.Project(a) - camera.Project(b)).norm();
  const int samples = std::clamp(static_cast<int>(image_length / 2.0), 8, 400);
  int best_start = 0, best_count = 0, run_start = 0, run_count = 0;
  for (int i = 0; i < samples; ++i) {
    const Vector3d point = a + (i + 0.5) / samples * (b - a);
    if (EdgePointVisible(camera, render, primitive, box, edge_axis, bits, point)) {
      if (run_count == 0) run_start = i;
      if (++run_count > best_count) {
        best_count = run_count;
        best_start = run_start;
      }
    } else {
      run_count = 0;
    }
  }
  ImageSegment segment;
  if (best_count < 2) return segment;
  segment.from = camera.Project(a + (best_start + 0.5) / samples * (b - a));
  segment.to = camera.Project(a + (best_start + best_count - 0.5) / samples * (b - a));
  return segment;
}

}  // namespace

Polygon2d TraceSilhouette(const std::vector<std::uint8_t>& mask, int width, int height,
                          int min_pixel_count) {
  cv::Mat image(height, width, CV_8UC1, const_cast<std::uint8_t*>(mask.data()));
  if (cv::countNonZero(image) < min_pixel_count) return {};
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(image.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const std::vector<cv::Point>* largest = nullptr;
  double largest_area = 0.0;
  for (const std::vector<cv::Point>& contour : contours) {
    const double area = cv::contourArea(contour);
    if (area > largest_area) {
      largest_area = area;
      largest = &contour;
    }
  }
  if (largest == nullptr) return {};
  std::vector<cv::Point> simplified;
  cv::approxPolyDP(*largest, simplified, 1.0, /*closed=*/true);
  if (simplified.size() < 3 || cv::contourArea(simplified) <= 0.0) return {};
  Polygon2d polygon;
  for (const cv::Point& p : simplified) polygon.emplace_back(p.x + 0.5, p.y + 0.5);
  return polygon;
}

std::vector<int> BackToFrontOrder(const Camera& camera, const DemoObject& object,
                                  const DemoRender& render) {
  const int parts = static_cast<int>(object.parts.size());
  // occludes[p][q]: pixels where p is in front and q's silhouette lies behind it.
  std::vector<std::vector<long>> occludes(parts, std::vector<long>(parts, 0));
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const int front = render.PartAt(x, y);
      if (front < 0) continue;
      const size_t index = static_cast<size_t>(y) * camera.width + x;
      for (int q = 0; q < parts; ++q) {
        if (q != front && render.part_masks[q][index]) ++occludes[front][q];
      }
    }
  }
  std::vector<double> depth(parts);
  for (int p = 0; p < parts; ++p) depth[p] = camera.Depth(object.parts[p].Bounds().center);
  std::vector<int> remaining(parts), order;
  for (int p = 0; p < parts; ++p) remaining[p] = p;
  // Farthest first among equals: stable sort by decreasing depth.
  std::stable_sort(remaining.begin(), remaining.end(),
                   [&](int a, int b) { return depth[a] > depth[b]; });
  while (!remaining.empty()) {
    auto is_behind_all = [&](int q) {
      for (int r : remaining) {
        if (r != q && occludes[q][r] > occludes[r][q]) return false;
      }
      return true;
    };
    auto next = std::find_if(remaining.begin(), remaining.end(), is_behind_all);
    if (next == remaining.end()) next = remaining.begin();  // a cycle: farthest first
    order.push_back(*next);
    remaining.erase(next);
  }
  return order;
}

std::array<std::vector<ImageSegment>, 3> VisibleBoxEdges(const Camera& camera,
                                                         const DemoObject& object,
                                                         const DemoRender& render,
                                                         double min_length_px) {
  std::array<std::vector<ImageSegment>, 3> by_axis;
  int primitive_index = 0;
  for (const DemoPart& part : object.parts) {
    for (const DemoPrimitive& primitive : part.primitives) {
      const int index = primitive_index++;
      if (!primitive.is_box) continue;
      for (const std::array<int, 2>& edge : Cuboid::Edges()) {
        const int axis = (edge[0] ^ edge[1]) == 1 ? 0 : (edge[0] ^ edge[1]) == 2 ? 1 : 2;
        const ImageSegment segment =
            LongestVisibleStretch(camera, render, index, primitive.box, edge[0], edge[1]);
        if (segment.Length() >= min_length_px) by_axis[axis].push_back(segment);
      }
    }
  }
  for (std::vector<ImageSegment>& segments : by_axis) {
    std::stable_sort(segments.begin(), segments.end(),
                     [](const ImageSegment& a, const ImageSegment& b) {
                       return a.Length() > b.Length();
                     });
  }
  return by_axis;
}

}  // namespace viewaware::internal
