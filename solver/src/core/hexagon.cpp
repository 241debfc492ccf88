#include "core/hexagon.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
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

constexpr double kNever = std::numeric_limits<double>::infinity();

// A 4-ary min-heap over the ids 0..n-1 keyed by (key, id), with each id's slot kept so that
// a key changes in place (O(log n)): no stale entries, one slot per id, the keys in the slots
// (a node's four children share a cache line). A key of infinity (or NaN, stored as
// infinity) means "no candidate".
class IndexedHeap {
 public:
  explicit IndexedHeap(const std::vector<double>& keys) {
    const int n = static_cast<int>(keys.size());
    heap_.resize(n);
    slot_.resize(n);
    for (int i = 0; i < n; ++i) {
      heap_[i] = {keys[i] < kNever ? keys[i] : kNever, i};
      slot_[i] = i;
    }
    for (int i = n / kArity; i >= 0 && n > 0; --i) SiftDown(i);
  }

  // The id of the least finite key; -1 when none is left.
  int Top() const { return heap_.empty() || !(heap_[0].key < kNever) ? -1 : heap_[0].id; }
  double Key(int id) const { return heap_[slot_[id]].key; }

  void Set(int id, double key) {
    if (!(key < kNever)) key = kNever;
    Entry& entry = heap_[slot_[id]];
    const double old = entry.key;
    entry.key = key;
    if (key < old) {
      SiftUp(slot_[id]);
    } else if (key > old) {
      SiftDown(slot_[id]);
    }
  }

 private:
  static constexpr int kArity = 4;
  struct Entry {
    double key;
    int id;
  };
  static bool Less(const Entry& a, const Entry& b) {
    return a.key < b.key || (a.key == b.key && a.id < b.id);
  }
  void Place(int slot, const Entry& entry) {
    heap_[slot] = entry;
    slot_[entry.id] = slot;
  }
  void SiftUp(int slot) {
    const Entry entry = heap_[slot];
    while (slot > 0) {
      const int parent = (slot - 1) / kArity;
      if (!Less(entry, heap_[parent])) break;
      Place(slot, heap_[parent]);
      slot = parent;
    }
    Place(slot, entry);
  }
  void SiftDown(int slot) {
    const int n = static_cast<int>(heap_.size());
    const Entry entry = heap_[slot];
    for (;;) {
      const int first = kArity * slot + 1;
      if (first >= n) break;
      int best = first;
      for (int c = first + 1; c < std::min(n, first + kArity); ++c) {
        if (Less(heap_[c], heap_[best])) best = c;
      }
      if (!Less(heap_[best], entry)) break;
      Place(slot, heap_[best]);
      slot = best;
    }
    Place(slot, entry);
  }

  std::vector<Entry> heap_;
  std::vector<int> slot_;
};

// Greedy minimum-area enclosing polygon, in O(n log n): the hull in a doubly linked list, the
// candidates of both kinds (remove an edge by extending its neighbours; drop a vertex) in two
// indexed min-heaps keyed by (area, vertex id). A step changes only the candidates next to
// it, whose keys are updated in place; a removed vertex's keys become infinity. Vertex ids
// keep the hull's order, so (area, id) breaks ties exactly as a scan from the first vertex
// would: the result is the one of the plain O(n^2) rescanning loop.
class GreedyOutline {
 public:
  explicit GreedyOutline(Polygon2d hull)
      : points_(std::move(hull)),
        prev_(Ring(points_.size(), -1)),
        next_(Ring(points_.size(), +1)),
        alive_(points_.size(), 1),
        count_(static_cast<int>(points_.size())),
        edges_(Keys(&GreedyOutline::EdgeArea)),
        vertices_(Keys(&GreedyOutline::VertexArea)) {}

  // One step; false when no candidate is left.
  bool Step() {
    const int edge = edges_.Top();
    const int vertex = vertices_.Top();
    if (edge >= 0 && (vertex < 0 || vertices_.Key(vertex) >= 0.25 * edges_.Key(edge))) {
      Eigen::Vector2d point = Eigen::Vector2d::Zero();
      EdgeRemoval(edge, &point);  // computed again: the same value as its key
      RemoveEdge(edge, point);
    } else if (vertex >= 0) {
      DropVertex(vertex);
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
  // The cyclic neighbour of every index at `step` (+1 next, -1 previous).
  static std::vector<int> Ring(size_t size, int step) {
    const int n = static_cast<int>(size);
    std::vector<int> ring(n);
    for (int i = 0; i < n; ++i) ring[i] = (i + n + step) % n;
    return ring;
  }
  std::vector<double> Keys(double (GreedyOutline::*area)(int) const) const {
    std::vector<double> keys(points_.size());
    for (size_t i = 0; i < keys.size(); ++i) keys[i] = (this->*area)(static_cast<int>(i));
    return keys;
  }

  // Removing edge (id, next) by extending edges (prev, id) and (next, next of next): the
  // area it adds and where the extended edges meet; infinity when they do not.
  double EdgeRemoval(int id, Eigen::Vector2d* x) const {
    const Eigen::Vector2d& prev = points_[prev_[id]];
    const Eigen::Vector2d& a = points_[id];
    const Eigen::Vector2d& b = points_[next_[id]];
    const Eigen::Vector2d& next = points_[next_[next_[id]]];
    if (!IntersectLines(prev, a - prev, next, b - next, x)) return kNever;
    // The meeting point must lie beyond a (along prev->a) and beyond b (along next->b).
    if ((*x - a).dot(a - prev) < 0.0 || (*x - b).dot(b - next) < 0.0) return kNever;
    return std::abs(Cross(a, *x, b)) * 0.5;
  }
  double EdgeArea(int id) const {
    Eigen::Vector2d x;
    return EdgeRemoval(id, &x);
  }
  // Dropping vertex id (loses area: the polygon no longer encloses).
  double VertexArea(int id) const {
    return std::abs(Cross(points_[prev_[id]], points_[id], points_[next_[id]])) * 0.5;
  }

  void Unlink(int id) {
    next_[prev_[id]] = next_[id];
    prev_[next_[id]] = prev_[id];
    alive_[id] = 0;
    --count_;
    edges_.Set(id, kNever);
    vertices_.Set(id, kNever);
  }

  // Recomputes the candidates whose neighbourhood includes vertex `id`: edges starting up to
  // two vertices before it and one after, vertices one either side.
  void Refresh(int id) {
    const int p = prev_[id], pp = prev_[p], n = next_[id];
    for (int e : {pp, p, id, n}) edges_.Set(e, EdgeArea(e));
    for (int v : {p, id, n}) vertices_.Set(v, VertexArea(v));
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
  std::vector<char> alive_;
  int count_ = 0;
  IndexedHeap edges_, vertices_;
};

}  // namespace

Polygon2d ConvexHull(const Polygon2d& points) {
  Polygon2d sorted = points;
  // A merge sort: an outline traced around a shape comes in x order up then down (organ-pipe
  // data), which drives std::sort's introsort into its heap-sort fallback (3x slower).
  std::stable_sort(sorted.begin(), sorted.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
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

namespace {

Polygon2d ComputeApproximatePolygon(const Polygon2d& polygon, int max_sides) {
  Polygon2d hull = ConvexHull(polygon);
  if (static_cast<int>(hull.size()) <= max_sides) return hull;
  GreedyOutline outline(std::move(hull));
  while (outline.size() > max_sides && outline.Step()) {
  }
  return outline.Polygon();
}

// The last few results for dense polygons (a mask tracer's outline): the calibration's
// silhouette rounds and the proxies' initialisation ask for the same component's outline
// several times, and at 600 000 points one greedy pass takes about a second. A hit compares
// the whole input (a memcmp, ~1 % of a pass), so the result is the one computed.
class DenseOutlineCache {
 public:
  static constexpr size_t kMinPoints = 20000;  // smaller polygons are computed each time
  static constexpr size_t kEntries = 4;

  Polygon2d Get(const Polygon2d& polygon, int max_sides) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const Entry& entry : entries_) {
        if (entry.max_sides == max_sides && entry.input.size() == polygon.size() &&
            std::memcmp(entry.input.data(), polygon.data(),
                        polygon.size() * sizeof(Eigen::Vector2d)) == 0) {
          return entry.output;
        }
      }
    }
    Polygon2d output = ComputeApproximatePolygon(polygon, max_sides);
    std::lock_guard<std::mutex> lock(mutex_);
    if (entries_.size() == kEntries) entries_.erase(entries_.begin());
    entries_.push_back({max_sides, polygon, output});
    return output;
  }

 private:
  struct Entry {
    int max_sides;
    Polygon2d input, output;
  };
  std::mutex mutex_;
  std::vector<Entry> entries_;  // oldest first
};

}  // namespace

Polygon2d ApproximatePolygon(const Polygon2d& polygon, int max_sides) {
  max_sides = std::max(3, max_sides);
  if (polygon.size() < DenseOutlineCache::kMinPoints) {
    return ComputeApproximatePolygon(polygon, max_sides);
  }
  static DenseOutlineCache cache;
  return cache.Get(polygon, max_sides);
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
