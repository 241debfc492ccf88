#include "demo/demo_annotation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>
#include <utility>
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

// The visible runs of a 3D segment a -> b sampled about every 2 px: [first, last] sample
// positions in (0, 1) of each run of at least 2 visible samples.
template <typename Visible>
std::vector<std::pair<double, double>> VisibleRuns(const Camera& camera, const Vector3d& a,
                                                   const Vector3d& b, Visible visible) {
  const double image_length = (camera.Project(a) - camera.Project(b)).norm();
  const int samples = std::clamp(static_cast<int>(image_length / 2.0), 8, 400);
  std::vector<std::pair<double, double>> runs;
  int run_start = 0, run_count = 0;
  for (int i = 0; i <= samples; ++i) {
    const double t = (i + 0.5) / samples;
    if (i < samples && visible(t)) {
      if (run_count++ == 0) run_start = i;
      continue;
    }
    if (run_count >= 2) {
      runs.emplace_back((run_start + 0.5) / samples, (run_start + run_count - 0.5) / samples);
    }
    run_count = 0;
  }
  return runs;
}

// The visible stretches of one box edge, as image segments.
std::vector<ImageSegment> VisibleStretches(const Camera& camera, const DemoRender& render,
                                           int primitive, const Cuboid& box, int corner_a,
                                           int corner_b) {
  const Vector3d a = box.Corner(corner_a), b = box.Corner(corner_b);
  const int edge_axis = (corner_a ^ corner_b) == 1 ? 0 : (corner_a ^ corner_b) == 2 ? 1 : 2;
  const std::array<int, 3> bits = {corner_a & 1, (corner_a >> 1) & 1, (corner_a >> 2) & 1};
  std::vector<ImageSegment> segments;
  for (const auto& [t0, t1] : VisibleRuns(camera, a, b, [&](double t) {
         return EdgePointVisible(camera, render, primitive, box, edge_axis, bits,
                                 a + t * (b - a));
       })) {
    segments.push_back({camera.Project(a + t0 * (b - a)), camera.Project(a + t1 * (b - a))});
  }
  return segments;
}

// ---- Axis-parallel feature lines of any mesh (extrusions, lathes).

// A mesh edge parallel to a world axis that a person would see as a line: a crease (the two
// faces meet at more than kCreaseDeg) or a contour (both faces on the same side of the edge
// in the image: the silhouette generator of a cylinder, for one).
constexpr double kCreaseDeg = 30.0;

struct MeshEdge {
  int axis = -1;
  Vector3d a, b;                 // a[axis] < b[axis]
  std::vector<Vector3d> thirds;  // the adjacent triangles' third vertices
  bool contour = false;          // set by IsFeatureEdge
};

std::vector<MeshEdge> AxisParallelMeshEdges(const DemoPrimitive& primitive) {
  // Adjacency by position (extrusions repeat vertices per face).
  auto key = [](const Vector3d& p) {
    return std::array<long long, 3>{std::llround(p.x() * 1e6), std::llround(p.y() * 1e6),
                                    std::llround(p.z() * 1e6)};
  };
  std::map<std::pair<std::array<long long, 3>, std::array<long long, 3>>, MeshEdge> edges;
  for (const std::array<int, 3>& triangle : primitive.triangles) {
    for (int k = 0; k < 3; ++k) {
      Vector3d p = primitive.positions[triangle[k]];
      Vector3d q = primitive.positions[triangle[(k + 1) % 3]];
      const Vector3d third = primitive.positions[triangle[(k + 2) % 3]];
      const Vector3d d = q - p;
      const double length = d.norm();
      if (!(length > 0.0)) continue;
      int axis = 0;
      d.cwiseAbs().maxCoeff(&axis);
      if (std::abs(d[axis]) < (1.0 - 1e-9) * length) continue;  // not axis-parallel
      if (p[axis] > q[axis]) std::swap(p, q);
      MeshEdge& edge = edges[{key(p), key(q)}];
      edge.axis = axis;
      edge.a = p;
      edge.b = q;
      edge.thirds.push_back(third);
    }
  }
  std::vector<MeshEdge> out;
  for (auto& [unused, edge] : edges) out.push_back(edge);
  return out;
}

bool IsFeatureEdge(const Camera& camera, MeshEdge* edge_in_out) {
  MeshEdge& edge = *edge_in_out;
  edge.contour = false;
  if (edge.thirds.size() != 2) return false;
  const Vector3d n0 = (edge.b - edge.a).cross(edge.thirds[0] - edge.a).normalized();
  const Vector3d n1 = (edge.b - edge.a).cross(edge.thirds[1] - edge.a).normalized();
  // The bend between the faces, orientation-free: 0 when they continue each other in one
  // plane (the third vertices on opposite sides), 90 degrees at a box-like crease.
  const double bend = std::acos(std::clamp(n0.dot(-n1), -1.0, 1.0)) * 180.0 / M_PI;
  if (bend > kCreaseDeg) return true;
  const Vector2d pa = camera.Project(edge.a), pb = camera.Project(edge.b);
  const Vector2d d = pb - pa;
  auto side = [&](const Vector3d& x) {
    const Vector2d w = camera.Project(x) - pa;
    return d.x() * w.y() - d.y() * w.x();
  };
  edge.contour = side(edge.thirds[0]) * side(edge.thirds[1]) > 0.0;
  return edge.contour;
}

// A point of a feature edge is visible when, about 2 px into one of its faces, the depth
// buffer shows this primitive at that face's depth.
bool FeaturePointVisible(const Camera& camera, const DemoRender& render, int primitive,
                         const MeshEdge& edge, const Vector3d& point) {
  if (edge.contour) {
    // Both faces are seen (nearly) edge-on: probe 2 px into the silhouette, across the
    // projected edge towards the faces, for this primitive at about the point's depth (a
    // curved surface 2 px inside its contour is a little nearer).
    const Vector2d pa = camera.Project(edge.a), pb = camera.Project(edge.b);
    Vector2d normal(-(pb - pa).y(), (pb - pa).x());
    if (!(normal.norm() > 0.0)) return false;
    normal.normalize();
    const Vector2d centre = camera.Project(point);
    if (normal.dot(camera.Project(edge.thirds[0]) - pa) < 0.0) normal = -normal;
    const Vector2d pixel = centre + 2.0 * normal;
    if (!InsideImage(pixel, camera.width, camera.height)) return false;
    const size_t index = static_cast<size_t>(pixel.y()) * camera.width +
                         static_cast<size_t>(pixel.x());
    const double depth = camera.Depth(point);
    return render.primitive_at_pixel[index] == primitive &&
           std::abs(render.depth[index] - depth) <= 0.03 * depth;
  }
  for (const Vector3d& third : edge.thirds) {
    const Vector3d along = (edge.b - edge.a).normalized();
    Vector3d inward = third - edge.a;
    inward -= inward.dot(along) * along;  // perpendicular to the edge, in the face
    const double pixels = (camera.Project(point + 1e-3 * inward) - camera.Project(point)).norm();
    if (!(pixels > 1e-9)) continue;
    const double step = std::min(2.0 / (pixels / 1e-3), 0.45);
    const Vector3d inside = point + step * inward;
    const Vector2d pixel = camera.Project(inside);
    if ((pixel - camera.Project(point)).norm() < 0.7) continue;
    if (!InsideImage(pixel, camera.width, camera.height)) continue;
    const size_t index = static_cast<size_t>(pixel.y()) * camera.width +
                         static_cast<size_t>(pixel.x());
    if (render.primitive_at_pixel[index] != primitive) continue;
    const double depth = camera.Depth(inside);
    const double tolerance =
        0.5 * std::abs(depth - camera.Depth(point)) + 0.002 * depth;
    if (std::abs(render.depth[index] - depth) <= tolerance) return true;
  }
  return false;
}

// Visible stretches of the axis-parallel feature lines of a non-box primitive: collinear
// feature edges are joined into lines, then sampled like box edges.
std::array<std::vector<ImageSegment>, 3> FeatureLineStretches(const Camera& camera,
                                                              const DemoRender& render,
                                                              int primitive_index,
                                                              const DemoPrimitive& primitive) {
  std::array<std::vector<ImageSegment>, 3> by_axis;
  std::vector<MeshEdge> edges;
  for (MeshEdge& edge : AxisParallelMeshEdges(primitive)) {
    if (IsFeatureEdge(camera, &edge)) edges.push_back(std::move(edge));
  }
  // Collinear chains: same axis and the same other two coordinates, touching end to start.
  std::sort(edges.begin(), edges.end(), [](const MeshEdge& l, const MeshEdge& r) {
    const int u = (l.axis + 1) % 3, v = (l.axis + 2) % 3;
    return std::make_tuple(l.axis, std::llround(l.a[u] * 1e6), std::llround(l.a[v] * 1e6),
                           l.a[l.axis]) <
           std::make_tuple(r.axis, std::llround(r.a[(r.axis + 1) % 3] * 1e6),
                           std::llround(r.a[(r.axis + 2) % 3] * 1e6), r.a[r.axis]);
  });
  for (size_t first = 0; first < edges.size();) {
    size_t last = first;
    while (last + 1 < edges.size() && edges[last + 1].axis == edges[first].axis &&
           (edges[last + 1].a - edges[last].b).norm() < 1e-6) {
      ++last;
    }
    const int axis = edges[first].axis;
    const Vector3d a = edges[first].a, b = edges[last].b;
    const double total = b[axis] - a[axis];
    auto visible = [&](double t) {
      const double coordinate = a[axis] + t * total;
      for (size_t k = first; k <= last; ++k) {
        if (coordinate >= edges[k].a[axis] && coordinate <= edges[k].b[axis]) {
          return FeaturePointVisible(camera, render, primitive_index, edges[k],
                                     a + t * (b - a));
        }
      }
      return false;
    };
    for (const auto& [t0, t1] : VisibleRuns(camera, a, b, visible)) {
      by_axis[axis].push_back(
          {camera.Project(a + t0 * (b - a)), camera.Project(a + t1 * (b - a))});
    }
    first = last + 1;
  }
  return by_axis;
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

std::array<std::vector<ImageSegment>, 3> VisibleAxisLines(const Camera& camera,
                                                          const DemoObject& object,
                                                          const DemoRender& render,
                                                          double min_length_px) {
  std::array<std::vector<ImageSegment>, 3> by_axis;
  int primitive_index = 0;
  for (const DemoPart& part : object.parts) {
    for (const DemoPrimitive& primitive : part.primitives) {
      const int index = primitive_index++;
      if (!primitive.is_box) {
        const auto lines = FeatureLineStretches(camera, render, index, primitive);
        for (int axis = 0; axis < 3; ++axis) {
          for (const ImageSegment& segment : lines[axis]) {
            if (segment.Length() >= min_length_px) by_axis[axis].push_back(segment);
          }
        }
        continue;
      }
      for (const std::array<int, 2>& edge : Cuboid::Edges()) {
        const int axis = (edge[0] ^ edge[1]) == 1 ? 0 : (edge[0] ^ edge[1]) == 2 ? 1 : 2;
        for (const ImageSegment& segment :
             VisibleStretches(camera, render, index, primitive.box, edge[0], edge[1])) {
          if (segment.Length() >= min_length_px) by_axis[axis].push_back(segment);
        }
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

std::vector<ImageCircleArc> VisibleCircleArcs(const Camera& camera, const DemoObject& object,
                                              const DemoRender& render, double min_radius_px,
                                              int min_points) {
  constexpr int kSamples = 32;
  std::vector<ImageCircleArc> arcs;
  for (const DemoPart& part : object.parts) {
    std::vector<DemoCircle> seen;
    for (const DemoPrimitive& primitive : part.primitives) {
      for (const DemoCircle& circle : primitive.circles) {
        const bool duplicate = std::any_of(seen.begin(), seen.end(), [&](const DemoCircle& c) {
          return c.axis == circle.axis && (c.center - circle.center).norm() < 1e-6 &&
                 std::abs(c.radius - circle.radius) < 1e-6;
        });
        if (duplicate) continue;
        seen.push_back(circle);
        const double depth = camera.Depth(circle.center);
        if (!(depth > 0.0) || circle.radius * camera.focal / depth < min_radius_px) continue;
        const Vector3d u = Vector3d::Unit((circle.axis + 1) % 3);
        const Vector3d v = Vector3d::Unit((circle.axis + 2) % 3);
        std::array<Vector2d, kSamples> pixels;
        std::array<bool, kSamples> visible{};
        for (int k = 0; k < kSamples; ++k) {
          const double q = 2.0 * M_PI * k / kSamples;
          const Vector3d point =
              circle.center + circle.radius * (std::cos(q) * u + std::sin(q) * v);
          pixels[k] = camera.Project(point);
          const double point_depth = camera.Depth(point);
          if (!(point_depth > 0.0) || !InsideImage(pixels[k], camera.width, camera.height)) {
            continue;
          }
          const size_t index = static_cast<size_t>(pixels[k].y()) * camera.width +
                               static_cast<size_t>(pixels[k].x());
          visible[k] = render.depth[index] >= point_depth * (1.0 - 0.01);
        }
        // Runs of visible samples, cyclically; a fully visible circle is one closed run.
        int start = 0;
        while (start < kSamples && visible[start]) ++start;
        if (start == kSamples) {
          ImageCircleArc arc{circle.axis, {pixels.begin(), pixels.end()}};
          arcs.push_back(std::move(arc));
          continue;
        }
        ImageCircleArc run{circle.axis, {}};
        for (int step = 1; step <= kSamples; ++step) {
          const int k = (start + step) % kSamples;
          if (visible[k]) {
            run.points.push_back(pixels[k]);
            continue;
          }
          if (static_cast<int>(run.points.size()) >= min_points) arcs.push_back(run);
          run.points.clear();
        }
      }
    }
  }
  return arcs;
}

}  // namespace viewaware::internal
