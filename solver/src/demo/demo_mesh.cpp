#include "demo/demo_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace viewaware::internal {

namespace {

// cos and sin of 2 pi k / n, exact at the quarter turns (so extremes land on the axes).
Eigen::Vector2d UnitCircle(int k, int n) {
  if (n % 4 == 0 && k % (n / 4) == 0) {
    switch ((k / (n / 4)) % 4) {
      case 0: return {1.0, 0.0};
      case 1: return {0.0, 1.0};
      case 2: return {-1.0, 0.0};
      default: return {0.0, -1.0};
    }
  }
  const double angle = 2.0 * M_PI * k / n;
  return {std::cos(angle), std::sin(angle)};
}

void AddQuad(DemoPrimitive* primitive, int a, int b, int c, int d) {
  primitive->triangles.push_back({a, b, c});
  primitive->triangles.push_back({a, c, d});
}

// A flat polygon (fan from its first point) with one normal.
void AddFlatFan(DemoPrimitive* primitive, const std::vector<Eigen::Vector3d>& points,
                const Eigen::Vector3d& normal) {
  const int first = static_cast<int>(primitive->positions.size());
  for (const Eigen::Vector3d& point : points) {
    primitive->positions.push_back(point);
    primitive->normals.push_back(normal);
  }
  for (int i = 1; i + 1 < static_cast<int>(points.size()); ++i) {
    primitive->triangles.push_back({first, first + i, first + i + 1});
  }
}

}  // namespace

Cuboid DemoPart::Bounds() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const DemoPrimitive& primitive : primitives) {
    for (const Eigen::Vector3d& point : primitive.positions) {
      lo = lo.cwiseMin(point);
      hi = hi.cwiseMax(point);
    }
  }
  Cuboid box;
  box.center = 0.5 * (lo + hi);
  box.size = hi - lo;
  return box;
}

DemoPrimitive MakeBox(const Eigen::Vector3d& min_corner, const Eigen::Vector3d& max_corner,
                      const DemoMaterial& material) {
  DemoPrimitive box;
  box.material = material;
  box.is_box = true;
  box.box.center = 0.5 * (min_corner + max_corner);
  box.box.size = max_corner - min_corner;
  const std::array<Eigen::Vector3d, 2> bounds = {min_corner, max_corner};
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      std::vector<Eigen::Vector3d> face;
      for (const auto& [ia, ib] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        Eigen::Vector3d corner;
        corner[axis] = bounds[side][axis];
        corner[a] = bounds[ia][a];
        corner[b] = bounds[ib][b];
        face.push_back(corner);
      }
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[axis] = side == 0 ? -1.0 : 1.0;
      AddFlatFan(&box, face, normal);
    }
  }
  return box;
}

namespace {

// The rims of a lathe (MakeLathe's contract): end rings and profile creases over 30 degrees.
void RecordRimCircles(const LatheFrame& frame, const std::vector<LatheRing>& rings,
                      DemoPrimitive* lathe) {
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(frame.axis[k]) - 1.0) < 1e-12) axis = k;
  }
  if (axis < 0 || std::abs(frame.scale_u - frame.scale_v) > 1e-12) return;
  const int ring_count = static_cast<int>(rings.size());
  auto profile_direction = [&](int from, int to) {
    return Eigen::Vector2d(rings[to].t - rings[from].t, rings[to].radius - rings[from].radius)
        .normalized();
  };
  for (int i = 0; i < ring_count; ++i) {
    const LatheRing& ring = rings[i];
    if (!(ring.radius > 0.0)) continue;
    bool rim = i == 0 || i == ring_count - 1;
    if (!rim) {
      const double cosine = profile_direction(i - 1, i).dot(profile_direction(i, i + 1));
      rim = cosine < std::cos(30.0 * M_PI / 180.0);
    }
    if (!rim) continue;
    DemoCircle circle;
    circle.axis = axis;
    circle.center = frame.origin + ring.t * frame.axis + ring.offset.x() * frame.u +
                    ring.offset.y() * frame.v;
    circle.radius = ring.radius * frame.scale_u;
    lathe->circles.push_back(circle);
  }
}

}  // namespace

DemoPrimitive MakeLathe(const LatheFrame& frame, const std::vector<LatheRing>& rings,
                        int segments, bool cap_ends, const DemoMaterial& material) {
  assert(rings.size() >= 2 && segments % 4 == 0 && "a lathe needs 2 rings, 4k segments");
  DemoPrimitive lathe;
  lathe.material = material;
  const int ring_count = static_cast<int>(rings.size());
  auto point_at = [&](const LatheRing& ring, const Eigen::Vector2d& cs) -> Eigen::Vector3d {
    return frame.origin + ring.t * frame.axis +
           (ring.radius * frame.scale_u * cs.x() + ring.offset.x()) * frame.u +
           (ring.radius * frame.scale_v * cs.y() + ring.offset.y()) * frame.v;
  };
  for (int i = 0; i < ring_count; ++i) {
    const LatheRing& before = rings[std::max(i - 1, 0)];
    const LatheRing& after = rings[std::min(i + 1, ring_count - 1)];
    // Profile tangent (dr, dt) -> profile normal (dt, -dr).
    const Eigen::Vector2d profile_normal =
        Eigen::Vector2d(after.t - before.t, -(after.radius - before.radius)).normalized();
    for (int k = 0; k < segments; ++k) {
      const Eigen::Vector2d cs = UnitCircle(k, segments);
      const Eigen::Vector3d radial =
          (cs.x() / frame.scale_u * frame.u + cs.y() / frame.scale_v * frame.v).normalized();
      lathe.positions.push_back(point_at(rings[i], cs));
      lathe.normals.push_back(
          (profile_normal.x() * radial + profile_normal.y() * frame.axis).normalized());
    }
  }
  for (int i = 0; i + 1 < ring_count; ++i) {
    for (int k = 0; k < segments; ++k) {
      const int k1 = (k + 1) % segments;
      AddQuad(&lathe, i * segments + k, i * segments + k1, (i + 1) * segments + k1,
              (i + 1) * segments + k);
    }
  }
  RecordRimCircles(frame, rings, &lathe);
  if (cap_ends) {
    for (int end : {0, ring_count - 1}) {
      if (rings[end].radius <= 0.0) continue;
      std::vector<Eigen::Vector3d> cap;
      for (int k = 0; k < segments; ++k) cap.push_back(point_at(rings[end], UnitCircle(k, segments)));
      AddFlatFan(&lathe, cap, frame.axis);
    }
  }
  return lathe;
}

DemoPrimitive MakeVerticalFrustum(const Eigen::Vector2d& center_xy, double z0, double z1,
                                  double r0, double r1, const DemoMaterial& material) {
  LatheFrame frame;
  frame.origin = Eigen::Vector3d(center_xy.x(), center_xy.y(), 0.0);
  return MakeLathe(frame, {{z0, r0, {0, 0}}, {z1, r1, {0, 0}}}, 32, true, material);
}

DemoPrimitive MakeExtrusion(const std::vector<Eigen::Vector2d>& outline,
                            const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b,
                            const Eigen::Vector3d& axis_c, double c0, double c1,
                            const DemoMaterial& material, const Eigen::Vector3d& origin) {
  std::vector<Eigen::Vector2d> ccw = outline;
  double twice_area = 0.0;
  for (size_t i = 0; i < ccw.size(); ++i) {
    const Eigen::Vector2d& p = ccw[i];
    const Eigen::Vector2d& q = ccw[(i + 1) % ccw.size()];
    twice_area += p.x() * q.y() - q.x() * p.y();
  }
  if (twice_area < 0.0) std::reverse(ccw.begin(), ccw.end());
  auto to_world = [&](const Eigen::Vector2d& p, double c) -> Eigen::Vector3d {
    return origin + p.x() * axis_a + p.y() * axis_b + c * axis_c;
  };
  DemoPrimitive extrusion;
  extrusion.material = material;
  std::vector<Eigen::Vector3d> bottom, top;
  for (const Eigen::Vector2d& p : ccw) {
    bottom.push_back(to_world(p, c0));
    top.push_back(to_world(p, c1));
  }
  AddFlatFan(&extrusion, bottom, -axis_c);
  AddFlatFan(&extrusion, top, axis_c);
  for (size_t i = 0; i < ccw.size(); ++i) {
    const size_t j = (i + 1) % ccw.size();
    const Eigen::Vector2d edge = ccw[j] - ccw[i];
    const Eigen::Vector3d normal = (edge.y() * axis_a - edge.x() * axis_b).normalized();
    AddFlatFan(&extrusion, {bottom[i], bottom[j], top[j], top[i]}, normal);
  }
  return extrusion;
}

std::vector<Eigen::Vector2d> RoundedRectangle(double hx, double hy, double corner_radius) {
  const double r = std::min({corner_radius, hx, hy});
  const int arc_steps = 5;
  const std::array<Eigen::Vector2d, 4> corner_centers = {
      Eigen::Vector2d(hx - r, hy - r), Eigen::Vector2d(-(hx - r), hy - r),
      Eigen::Vector2d(-(hx - r), -(hy - r)), Eigen::Vector2d(hx - r, -(hy - r))};
  std::vector<Eigen::Vector2d> outline;
  for (int corner = 0; corner < 4; ++corner) {
    for (int step = 0; step <= arc_steps; ++step) {
      const Eigen::Vector2d cs = UnitCircle(corner * arc_steps + step, 4 * arc_steps);
      outline.push_back(corner_centers[corner] + r * cs);
    }
  }
  // Drop repeated points when r == 0 or the arcs meet.
  std::vector<Eigen::Vector2d> unique;
  for (const Eigen::Vector2d& p : outline) {
    if (unique.empty() || (p - unique.back()).norm() > 1e-12) unique.push_back(p);
  }
  if (unique.size() > 1 && (unique.front() - unique.back()).norm() <= 1e-12) unique.pop_back();
  return unique;
}

DemoPrimitive MakeTorusArc(const Eigen::Vector3d& center, const Eigen::Vector3d& u,
                           const Eigen::Vector3d& v, double major_radius, double tube_radius,
                           double q0, double q1, const DemoMaterial& material) {
  const int arc_steps = 24, tube_steps = 16;
  const Eigen::Vector3d w = u.cross(v);
  DemoPrimitive torus;
  torus.material = material;
  for (int i = 0; i <= arc_steps; ++i) {
    const double q = q0 + (q1 - q0) * i / arc_steps;
    const Eigen::Vector3d radial = std::cos(q) * u + std::sin(q) * v;
    for (int k = 0; k < tube_steps; ++k) {
      const Eigen::Vector2d cs = UnitCircle(k, tube_steps);
      const Eigen::Vector3d normal = cs.x() * radial + cs.y() * w;
      torus.positions.push_back(center + major_radius * radial + tube_radius * normal);
      torus.normals.push_back(normal);
    }
  }
  for (int i = 0; i < arc_steps; ++i) {
    for (int k = 0; k < tube_steps; ++k) {
      const int k1 = (k + 1) % tube_steps;
      AddQuad(&torus, i * tube_steps + k, i * tube_steps + k1, (i + 1) * tube_steps + k1,
              (i + 1) * tube_steps + k);
    }
  }
  for (int end : {0, arc_steps}) {
    const double q = end == 0 ? q0 : q1;
    std::vector<Eigen::Vector3d> cap(torus.positions.begin() + end * tube_steps,
                                     torus.positions.begin() + (end + 1) * tube_steps);
    AddFlatFan(&torus, cap, -std::sin(q) * u + std::cos(q) * v);
  }
  return torus;
}

DemoPrimitive MirroredInX(const DemoPrimitive& primitive) {
  DemoPrimitive mirrored = primitive;
  for (Eigen::Vector3d& p : mirrored.positions) p.x() = -p.x();
  for (Eigen::Vector3d& n : mirrored.normals) n.x() = -n.x();
  for (std::array<int, 3>& triangle : mirrored.triangles) std::swap(triangle[1], triangle[2]);
  mirrored.box.center.x() = -mirrored.box.center.x();
  for (DemoCircle& circle : mirrored.circles) circle.center.x() = -circle.center.x();
  mirrored.material.pattern_axis.x() = -mirrored.material.pattern_axis.x();
  return mirrored;
}

DemoPart MirroredInX(const DemoPart& part, int instance) {
  DemoPart mirrored = part;
  mirrored.instance = instance;
  for (DemoPrimitive& primitive : mirrored.primitives) primitive = MirroredInX(primitive);
  return mirrored;
}

}  // namespace viewaware::internal
