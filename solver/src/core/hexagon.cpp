#include "core/hexagon.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace viewaware::internal {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Intersection of the lines through (p, p + r) and (q, q + s); false when parallel.
bool IntersectLines(const Eigen::Vector2d& p, const Eigen::Vector2d& r, const Eigen::Vector2d& q,
                    const Eigen::Vector2d& s, Eigen::Vector2d* x) {
  const double denom = r.x() * s.y() - r.y() * s.x();
  if (std::abs(denom) < 1e-12 * r.norm() * s.norm()) return false;
  const Eigen::Vector2d qp = q - p;
  const double t = (qp.x() * s.y() - qp.y() * s.x()) / denom;
  *x = p + t * r;
  return true;
}

// Greedy minimum-area enclosing polygon, in O(n log n): the hull in a doubly linked list, the
// candidates of both kinds (remove an edge by extending its neighbours; drop a vertex) in two
// min-heaps keyed by (area, vertex id). A step changes only the candidates next to it; the old
// heap entries of those go stale (a version counter per vertex) and are skipped when popped.
// Vertex ids keep the hull's order, so (area, id) breaks ties exactly as a scan from the
// first vertex would: the result is the one of the plain O(n^2) rescanning loop.
class GreedyOutline {
 public:
  explicit GreedyOutline(Polygon2d hull) : points_(std::move(hull)) {
    const int n = static_cast<int>(points_.size());
    count_ = n;
    prev_.resize(n);
    next_.resize(n);
    edge_version_.assign(n, 0);
    vertex_version_.assign(n, 0);
    alive_.assign(n, 1);
    for (int i = 0; i < n; ++i) {
      prev_[i] = (i + n - 1) % n;
      next_[i] = (i + 1) % n;
    }
    for (int i = 0; i < n; ++i) {
      PushEdge(i);
      PushVertex(i);
    }
  }

  // One step; false when no candidate is left.
  bool Step() {
    const Candidate* edge = Top(&edges_, edge_version_);
    const Candidate* vertex = Top(&vertices_, vertex_version_);
    if (edge && (!vertex || vertex->area >= 0.25 * edge->area)) {
      Eigen::Vector2d point;
      EdgeRemoval(edge->id, &point);  // computed again: the same value as when pushed
      RemoveEdge(edge->id, point);
    } else if (vertex) {
      DropVertex(vertex->id);
    } else {
      return false;
    }
    return true;
  }

  int size() const { return count_; }

  Polygon2d Polygon() const {
    Polygon2d out;
    out.reserve(count_);
    for (size_t i = 0; i < points_.size(); ++i) {
      if (alive_[i]) out.push_back(points_[i]);
    }
    return out;
  }

 private:
  // 16 bytes: the heaps hold a few entries per vertex (the stale ones until popped).
  struct Candidate {
    double area;
    int id;
    unsigned version;
  };
  struct Later {
    bool operator()(const Candidate& a, const Candidate& b) const {
      return a.area > b.area || (a.area == b.area && a.id > b.id);
    }
  };
  using Heap = std::priority_queue<Candidate, std::vector<Candidate>, Later>;

  // Removing edge (id, next) by extending edges (prev, id) and (next, next of next): the
  // area it adds and where the extended edges meet; infinity when they do not.
  double EdgeRemoval(int id, Eigen::Vector2d* x) const {
    const Eigen::Vector2d& prev = points_[prev_[id]];
    const Eigen::Vector2d& a = points_[id];
    const Eigen::Vector2d& b = points_[next_[id]];
    const Eigen::Vector2d& next = points_[next_[next_[id]]];
    constexpr double kNever = std::numeric_limits<double>::infinity();
    if (!IntersectLines(prev, a - prev, next, b - next, x)) return kNever;
    // The meeting point must lie beyond a (along prev->a) and beyond b (along next->b).
    if ((*x - a).dot(a - prev) < 0.0 || (*x - b).dot(b - next) < 0.0) return kNever;
    return std::abs(Cross(a, *x, b)) * 0.5;
  }

  void PushEdge(int id) {
    ++edge_version_[id];
    Eigen::Vector2d x;
    const double added = EdgeRemoval(id, &x);
    if (!(added < std::numeric_limits<double>::infinity())) return;
    edges_.push({added, id, edge_version_[id]});
  }

  // Dropping vertex id (loses area: the polygon no longer encloses).
  void PushVertex(int id) {
    ++vertex_version_[id];
    const double lost = std::abs(Cross(points_[prev_[id]], points_[id], points_[next_[id]])) * 0.5;
    if (!(lost < std::numeric_limits<double>::infinity())) return;
    vertices_.push({lost, id, vertex_version_[id]});
  }

  // The best current candidate of a heap, its stale entries discarded; null when empty.
  const Candidate* Top(Heap* heap, const std::vector<unsigned>& version) {
    while (!heap->empty()) {
      const Candidate& top = heap->top();
      if (alive_[top.id] && top.version == version[top.id]) return &top;
      heap->pop();
    }
    return nullptr;
  }

  void Unlink(int id) {
    next_[prev_[id]] = next_[id];
    prev_[next_[id]] = prev_[id];
    alive_[id] = 0;
    --count_;
  }

  // Recomputes the candidates whose neighbourhood includes vertex `id`: edges starting up to
  // two vertices before it and one after, vertices one either side.
  void Refresh(int id) {
    const int p = prev_[id], pp = prev_[p], n = next_[id];
    for (int e : {pp, p, id, n}) PushEdge(e);
    for (int v : {p, id, n}) PushVertex(v);
  }

  void RemoveEdge(int id, Eigen::Vector2d point) {
    points_[id] = point;
    Unlink(next_[id]);
    Refresh(id);
  }

  void DropVertex(int id) {
    const int p = prev_[id];
    Unlink(id);
    Refresh(p);  // edges from two before p to n, vertices p and n
  }

  Polygon2d points_;
  std::vector<int> prev_, next_;
  std::vector<unsigned> edge_version_, vertex_version_;
  std::vector<char> alive_;
  int count_ = 0;
  Heap edges_, vertices_;
};

}  // namespace

Polygon2d ConvexHull(const Polygon2d& points) {
  Polygon2d sorted = points;
  std::sort(sorted.begin(), sorted.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  if (sorted.size() < 3) return sorted;
  Polygon2d hull(2 * sorted.size());
  size_t k = 0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], sorted[i]) <= 0) --k;
    hull[k++] = sorted[i];
  }
  for (size_t i = sorted.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], sorted[i]) <= 0) --k;
    hull[k++] = sorted[i];
  }
  hull.resize(k - 1);
  return hull;
}

Polygon2d ApproximatePolygon(const Polygon2d& polygon, int max_sides) {
  max_sides = std::max(3, max_sides);
  Polygon2d hull = ConvexHull(polygon);
  if (static_cast<int>(hull.size()) <= max_sides) return hull;
  GreedyOutline outline(std::move(hull));
  while (outline.size() > max_sides && outline.Step()) {
  }
  return outline.Polygon();
}

std::array<Eigen::Vector3d, 3> VanishingPointsInImage(const Camera& camera) {
  const Eigen::Matrix3d kr = camera.K() * camera.cam_from_world_rotation();
  return {kr.col(0), kr.col(1), kr.col(2)};
}

Eigen::Vector2d DirectionTowards(const Eigen::Vector3d& vanishing, const Eigen::Vector2d& pixel) {
  Eigen::Vector2d d(vanishing.x() - vanishing.z() * pixel.x(),
                    vanishing.y() - vanishing.z() * pixel.y());
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(1.0, 0.0);
}

std::vector<GroupedEdge> GroupEdgesByVanishingPoint(const Polygon2d& convex_polygon,
                                                    const Camera& camera,
                                                    double tolerance_rad) {
  std::vector<GroupedEdge> edges;
  const auto vanishing = VanishingPointsInImage(camera);
  const int n = static_cast<int>(convex_polygon.size());
  const double orientation = SignedArea(convex_polygon) >= 0.0 ? 1.0 : -1.0;
  for (int i = 0; i < n && n >= 2; ++i) {
    GroupedEdge edge;
    edge.from = convex_polygon[i];
    edge.to = convex_polygon[(i + 1) % n];
    const Eigen::Vector2d d = edge.to - edge.from;
    const double length = d.norm();
    if (length <= 0.0) continue;
    edge.outward_normal = orientation * Eigen::Vector2d(d.y(), -d.x()) / length;
    edge.offset = edge.outward_normal.dot(edge.from);
    const Eigen::Vector2d mid = 0.5 * (edge.from + edge.to);
    double best = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector2d towards = DirectionTowards(vanishing[axis], mid);
      const double cosine = std::min(1.0, std::abs(towards.dot(d / length)));
      const double angle = std::acos(cosine);
      if (angle < best) {
        best = angle;
        edge.axis = axis;
      }
    }
    edge.angle_error_rad = best;
    if (best > tolerance_rad) edge.axis = -1;
    edges.push_back(edge);
  }
  return edges;
}

void PrincipalAxis(const Polygon2d& polygon, Eigen::Vector2d* major_axis, double* elongation) {
  // Area moments by Green's theorem.
  double a = 0.0, cx = 0.0, cy = 0.0, xx = 0.0, yy = 0.0, xy = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % n];
    const double c = p.x() * q.y() - q.x() * p.y();
    a += c;
    cx += (p.x() + q.x()) * c;
    cy += (p.y() + q.y()) * c;
    xx += (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) * c;
    yy += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * c;
    xy += (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) * c;
  }
  *major_axis = Eigen::Vector2d(1.0, 0.0);
  *elongation = 1.0;
  if (std::abs(a) < 1e-12) return;
  a *= 0.5;
  cx /= 6.0 * a;
  cy /= 6.0 * a;
  Eigen::Matrix2d cov;
  cov(0, 0) = xx / (12.0 * a) - cx * cx;
  cov(1, 1) = yy / (12.0 * a) - cy * cy;
  cov(0, 1) = cov(1, 0) = xy / (24.0 * a) - cx * cy;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
  const Eigen::Vector2d values = solver.eigenvalues().cwiseMax(0.0);
  *major_axis = solver.eigenvectors().col(1);
  *elongation = values(0) > 0.0 ? std::sqrt(values(1) / values(0))
                                : std::numeric_limits<double>::infinity();
}

}  // namespace viewaware::internal
