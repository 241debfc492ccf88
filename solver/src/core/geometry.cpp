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

double NearestOnSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double length2 = d.squaredNorm();
  if (length2 <= 0.0) return 0.0;
  return std::clamp((point - a).dot(d) / length2, 0.0, 1.0);
}

double DistanceToSegment(const Eigen::Vector2d& point, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  return (a + NearestOnSegment(point, a, b) * (b - a) - point).norm();
}

namespace {

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

// The crossing of segments [p, p + r] and [q, q + s] (proper or touching; collinear
// overlaps give the start of the overlap), or nullopt.
std::optional<Eigen::Vector2d> SegmentCrossing(const Eigen::Vector2d& p, const Eigen::Vector2d& r,
                                               const Eigen::Vector2d& q, const Eigen::Vector2d& s) {
  const double denominator = Cross(r, s);
  const Eigen::Vector2d qp = q - p;
  const double scale = std::max(1.0, r.norm() * s.norm());
  if (std::abs(denominator) <= 1e-12 * scale) {
    if (std::abs(Cross(qp, r)) > 1e-9 * std::max(1.0, r.norm())) return std::nullopt;  // parallel
    const double rr = r.squaredNorm();
    if (rr <= 0.0) return std::nullopt;
    const double t0 = qp.dot(r) / rr, t1 = t0 + s.dot(r) / rr;
    const double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(1.0, std::max(t0, t1));
    if (lo > hi) return std::nullopt;
    return Eigen::Vector2d(p + lo * r);
  }
  const double t = Cross(qp, s) / denominator, u = Cross(qp, r) / denominator;
  if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return Eigen::Vector2d(p + t * r);
}

}  // namespace

std::optional<Eigen::Vector2d> FirstSelfIntersection(const Polygon2d& outline) {
  // A vertex repeated in a row (a double click's second press; other tools write them) is
  // one corner: its zero-length edge would make its two neighbours meet at a shared vertex
  // without being neighbours, a crossing that is not there.
  Polygon2d polygon;
  for (const Eigen::Vector2d& p : outline) {
    if (polygon.empty() || p != polygon.back()) polygon.push_back(p);
  }
  while (polygon.size() > 1 && polygon.back() == polygon.front()) polygon.pop_back();
  const size_t n = polygon.size();
  if (n < 3) return std::nullopt;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d r = polygon[(i + 1) % n] - a;
    for (size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector2d& b = polygon[j];
      const Eigen::Vector2d s = polygon[(j + 1) % n] - b;
      const bool next = j == i + 1, wraps = i == 0 && j == n - 1;
      if (next || wraps) {
        // Neighbours share a vertex; they cross only by folding back along each other.
        const Eigen::Vector2d out = next ? r : s, back = next ? -s : -r;
        if (std::abs(Cross(out, back)) <= 1e-9 * std::max(1.0, out.norm() * back.norm()) &&
            out.dot(back) > 0.0) {
          return Eigen::Vector2d(next ? b : a);
        }
        continue;
      }
      if (const auto at = SegmentCrossing(a, r, b, s)) return at;
    }
  }
  return std::nullopt;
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
