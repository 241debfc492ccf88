#include "demo/demo_raster.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace viewaware::internal {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

struct ProjectedVertex {
  Vector2d pixel;
  double inverse_depth;
};

// What the depth test keeps per pixel, shaded after all triangles are drawn.
struct SurfaceSample {
  Vector3d point_in_world;
  Vector3d normal_in_world;
};

struct FrameBuffers {
  int width, height;
  std::vector<double>* depth;
  std::vector<int>* primitive_at_pixel;
  std::vector<SurfaceSample>* samples;
  std::vector<std::uint8_t>* part_mask;
};

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

void DrawTriangle(const std::array<ProjectedVertex, 3>& v,
                  const std::array<const Vector3d*, 3>& points,
                  const std::array<const Vector3d*, 3>& normals, int primitive,
                  FrameBuffers* buffers) {
  const double area = Cross(v[1].pixel - v[0].pixel, v[2].pixel - v[0].pixel);
  if (std::abs(area) < 1e-12) return;
  const double min_x = std::min({v[0].pixel.x(), v[1].pixel.x(), v[2].pixel.x()});
  const double max_x = std::max({v[0].pixel.x(), v[1].pixel.x(), v[2].pixel.x()});
  const double min_y = std::min({v[0].pixel.y(), v[1].pixel.y(), v[2].pixel.y()});
  const double max_y = std::max({v[0].pixel.y(), v[1].pixel.y(), v[2].pixel.y()});
  const int x0 = std::max(0, static_cast<int>(std::ceil(min_x - 0.5)));
  const int x1 = std::min(buffers->width - 1, static_cast<int>(std::floor(max_x - 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(min_y - 0.5)));
  const int y1 = std::min(buffers->height - 1, static_cast<int>(std::floor(max_y - 0.5)));
  const double inverse_area = 1.0 / area;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Vector2d center(x + 0.5, y + 0.5);
      const double b0 = Cross(v[2].pixel - v[1].pixel, center - v[1].pixel) * inverse_area;
      const double b1 = Cross(v[0].pixel - v[2].pixel, center - v[2].pixel) * inverse_area;
      const double b2 = 1.0 - b0 - b1;
      if (b0 < 0.0 || b1 < 0.0 || b2 < 0.0) continue;
      const size_t index = static_cast<size_t>(y) * buffers->width + x;
      (*buffers->part_mask)[index] = 255;
      // Perspective-correct weights.
      const double w0 = b0 * v[0].inverse_depth, w1 = b1 * v[1].inverse_depth,
                   w2 = b2 * v[2].inverse_depth;
      const double sum = w0 + w1 + w2;
      const double depth = 1.0 / sum;
      if (depth >= (*buffers->depth)[index]) continue;
      (*buffers->depth)[index] = depth;
      (*buffers->primitive_at_pixel)[index] = primitive;
      SurfaceSample& sample = (*buffers->samples)[index];
      sample.point_in_world = (w0 * *points[0] + w1 * *points[1] + w2 * *points[2]) / sum;
      sample.normal_in_world = (w0 * *normals[0] + w1 * *normals[1] + w2 * *normals[2]) / sum;
    }
  }
}

// A deterministic hash of a lattice cell, in [0, 1).
double CellNoise(const Vector3d& point, double period) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 3; ++i) {
    const auto cell = static_cast<std::int64_t>(std::floor(point[i] / period));
    h ^= static_cast<std::uint64_t>(cell) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
  }
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

Vector3d Albedo(const DemoMaterial& material, const Vector3d& point) {
  const double period = std::max(material.pattern_period, 1e-6);
  switch (material.pattern) {
    case DemoPattern::kPlain:
      return material.color;
    case DemoPattern::kStripes: {
      const double s = point.dot(material.pattern_axis) / period;
      return s - std::floor(s) < 0.5 ? material.color : material.second_color;
    }
    case DemoPattern::kChecker: {
      const long parity = static_cast<long>(std::floor(point.x() / period)) +
                          static_cast<long>(std::floor(point.y() / period)) +
                          static_cast<long>(std::floor(point.z() / period));
      return (parity & 1) ? material.second_color : material.color;
    }
    case DemoPattern::kWood: {
      const Vector3d& axis = material.pattern_axis;
      const double along = point.dot(axis);
      const double across = (point - along * axis).norm();
      const double s = across / period + 0.8 * std::sin(along * 9.0) + 0.3 * std::sin(along * 31.0);
      const double ring = 0.5 + 0.5 * std::sin(2.0 * M_PI * s);
      return material.color + ring * ring * (material.second_color - material.color);
    }
    case DemoPattern::kSpeckle:
      return material.color * (0.9 + 0.2 * CellNoise(point, period));
  }
  return material.color;
}

std::uint8_t ToByte(double value) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(value, 0.0, 1.0) * 255.0));
}

void Shade(const Camera& camera, const DemoLighting& lighting,
           const std::vector<SurfaceSample>& samples, const std::vector<const DemoPrimitive*>& all,
           DemoRender* render) {
  const Vector3d eye = camera.camera_center_in_world();
  const Vector3d light = lighting.light_direction_in_world.normalized();
  const int width = camera.width, height = camera.height;
  for (int y = 0; y < height; ++y) {
    const double fraction = (y + 0.5) / height;
    const Vector3d background =
        lighting.background_top + fraction * (lighting.background_bottom - lighting.background_top);
    for (int x = 0; x < width; ++x) {
      const size_t index = static_cast<size_t>(y) * width + x;
      Vector3d rgb = background;
      const int primitive = render->primitive_at_pixel[index];
      if (primitive >= 0) {
        const SurfaceSample& sample = samples[index];
        Vector3d normal = sample.normal_in_world.normalized();
        if (normal.dot(eye - sample.point_in_world) < 0.0) normal = -normal;  // two-sided
        const double lambert = std::max(0.0, normal.dot(light));
        rgb = Albedo(all[primitive]->material, sample.point_in_world) *
              (lighting.ambient + (1.0 - lighting.ambient) * lambert);
      }
      std::uint8_t* pixel = render->color.at(x, y);
      for (int c = 0; c < 3; ++c) pixel[c] = ToByte(rgb[c]);
    }
  }
}

}  // namespace

int DemoRender::PartAt(int x, int y) const {
  const int primitive = primitive_at_pixel[static_cast<size_t>(y) * color.width + x];
  return primitive < 0 ? -1 : part_of_primitive[primitive];
}

DemoRender RenderDemoObject(const Camera& camera, const DemoObject& object,
                            const DemoLighting& lighting) {
  const int width = camera.width, height = camera.height;
  const size_t pixel_count = static_cast<size_t>(width) * height;
  DemoRender render;
  render.color = Image(width, height, 3);
  render.depth.assign(pixel_count, std::numeric_limits<double>::infinity());
  render.primitive_at_pixel.assign(pixel_count, -1);
  std::vector<SurfaceSample> samples(pixel_count);
  std::vector<const DemoPrimitive*> all_primitives;
  const Eigen::Matrix3d rotation = camera.cam_from_world_rotation();
  for (size_t part = 0; part < object.parts.size(); ++part) {
    render.part_masks.emplace_back(pixel_count, 0);
    FrameBuffers buffers{width, height, &render.depth, &render.primitive_at_pixel, &samples,
                         &render.part_masks.back()};
    const std::vector<DemoPrimitive>& primitives = object.parts[part].primitives;
    for (size_t p = 0; p < primitives.size(); ++p) {
      const DemoPrimitive& primitive = primitives[p];
      const int primitive_index = static_cast<int>(all_primitives.size());
      all_primitives.push_back(&primitive);
      render.part_of_primitive.push_back(static_cast<int>(part));
      render.primitive_in_part.push_back(static_cast<int>(p));
      std::vector<ProjectedVertex> projected(primitive.positions.size());
      for (size_t i = 0; i < primitive.positions.size(); ++i) {
        const Vector3d in_cam = rotation * primitive.positions[i] + camera.translation;
        assert(in_cam.z() > 0.0 && "RenderDemoObject: a vertex is behind the camera");
        projected[i].pixel = Vector2d(camera.focal * in_cam.x() / in_cam.z() + 0.5 * width,
                                      camera.focal * in_cam.y() / in_cam.z() + 0.5 * height);
        projected[i].inverse_depth = 1.0 / in_cam.z();
      }
      for (const std::array<int, 3>& t : primitive.triangles) {
        DrawTriangle({projected[t[0]], projected[t[1]], projected[t[2]]},
                     {&primitive.positions[t[0]], &primitive.positions[t[1]],
                      &primitive.positions[t[2]]},
                     {&primitive.normals[t[0]], &primitive.normals[t[1]], &primitive.normals[t[2]]},
                     primitive_index, &buffers);
      }
    }
  }
  Shade(camera, lighting, samples, all_primitives, &render);
  return render;
}

}  // namespace viewaware::internal
