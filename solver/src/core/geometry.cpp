#include "viewaware/geometry.h"

#include <algorithm>
#include <cmath>

namespace viewaware {

double SignedArea(const Polygon2d& polygon) {
  double twice = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % n];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

double ConvexClipArea(const Polygon2d& subject, const Polygon2d& convex_clip) {
  if (subject.size() < 3 || convex_clip.size() < 3) return 0.0;
  const double orientation = SignedArea(convex_clip) >= 0.0 ? 1.0 : -1.0;
  Polygon2d output = subject;
  const size_t n = convex_clip.size();
  for (size_t i = 0; i < n && !output.empty(); ++i) {
    const Eigen::Vector2d a = convex_clip[i], b = convex_clip[(i + 1) % n];
    // Inside: on the left of a -> b for a positively oriented clip polygon.
    auto side = [&](const Eigen::Vector2d& p) {
      return orientation * ((b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x()));
    };
    Polygon2d input;
    input.swap(output);
    for (size_t k = 0; k < input.size(); ++k) {
      const Eigen::Vector2d p = input[k], q = input[(k + 1) % input.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0.0) output.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) {
        const double t = sp / (sp - sq);
        output.push_back(p + t * (q - p));
      }
    }
  }
  return output.size() < 3 ? 0.0 : std::abs(SignedArea(output));
}

double ConvexPolygonIoU(const Polygon2d& convex, const Polygon2d& polygon) {
  const double a = std::abs(SignedArea(convex)), b = std::abs(SignedArea(polygon));
  if (!(a > 0.0) || !(b > 0.0)) return 0.0;
  const double intersection = ConvexClipArea(polygon, convex);
  return intersection / (a + b - intersection);
}

bool PolygonContains(const Polygon2d& polygon, const Eigen::Vector2d& point) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y()) &&
        point.x() < (b.x() - a.x()) * (point.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

double Perimeter(const Polygon2d& polygon) {
  double length = 0.0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    length += (polygon[(i + 1) % polygon.size()] - polygon[i]).norm();
  }
  return length;
}

Polygon2d SampleBoundary(const Polygon2d& polygon, int count) {
  Polygon2d samples;
  const double total = Perimeter(polygon);
  if (polygon.empty() || count <= 0) return samples;
  if (total <= 0.0) return Polygon2d(count, polygon.front());
  const double spacing = total / count;
  double next = 0.0, walked = 0.0;
  for (size_t i = 0; i < polygon.size() && static_cast<int>(samples.size()) < count; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const double length = (b - a).norm();
    while (next <= walked + length && static_cast<int>(samples.size()) < count) {
      const double t = length > 0.0 ? (next - walked) / length : 0.0;
      samples.push_back(a + t * (b - a));
      next += spacing;
    }
    walked += length;
  }
  while (static_cast<int>(samples.size()) < count) samples.push_back(polygon.front());
  return samples;
}

const char* ToString(Plane plane) {
  switch (plane) {
    case Plane::kYZ:
      return "yz";
    case Plane::kXZ:
      return "xz";
    case Plane::kXY:
      return "xy";
  }
  return "?";
}

bool PlaneFromString(const std::string& name, Plane* plane) {
  if (name == "yz") {
    *plane = Plane::kYZ;
    return true;
  }
  if (name == "xz") {
    *plane = Plane::kXZ;
    return true;
  }
  if (name == "xy") {
    *plane = Plane::kXY;
    return true;
  }
  return false;
}

int PlaneNormalAxis(Plane plane) {
  switch (plane) {
    case Plane::kYZ:
      return 0;
    case Plane::kXZ:
      return 1;
    case Plane::kXY:
      return 2;
  }
  return 0;
}

Eigen::Vector3d Cuboid::Corner(int i) const {
  const Eigen::Vector3d lo = min_corner(), hi = max_corner();
  return {(i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()};
}

std::array<Eigen::Vector3d, 8> Cuboid::Corners() const {
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) corners[i] = Corner(i);
  return corners;
}

const std::array<std::array<int, 2>, 12>& Cuboid::Edges() {
  static const std::array<std::array<int, 2>, 12> edges = {{{0, 1},
                                                            {2, 3},
                                                            {4, 5},
                                                            {6, 7},  // along x
                                                            {0, 2},
                                                            {1, 3},
                                                            {4, 6},
                                                            {5, 7},  // along y
                                                            {0, 4},
                                                            {1, 5},
                                                            {2, 6},
                                                            {3, 7}}};  // along z
  return edges;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace viewaware
