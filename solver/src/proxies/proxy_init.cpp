// Initial cuboids (§3.2, after Zheng et al. 2012).
//
// Each silhouette is approximated by an enclosing hexagon (fewer sides for thin or edge-on
// parts) whose edges are grouped by the three vanishing points of the calibrated camera. The
// lifting itself is a small least-squares fit: the box (centre, log sizes) whose projected
// outline has the same support lines as the hexagon, i.e. every hexagon edge is touched by
// the projected box, which is what the grouped edges mean in Zheng et al.'s construction,
// plus a few evenly spaced support directions that keep a box from poking out between them.
//
// A single view leaves one ambiguity per box: scaling it about the camera centre changes
// nothing in the image. It is fixed by one plane the category spec gives the part, chosen in
// this order among those that are well conditioned (the plane must cut the scaling direction
// at a fair angle): OnGround (bottom at z = 0), GlobReflection (centre on x = 0), On (bottom
// on the supports' top faces, supports first), Side (the facing side face on the partner's),
// else the plane through the world origin that is best conditioned ("origin_depth").
//
// The paper is silent on thin and edge-on parts. Thin parts (ComponentType::thin, or an
// elongated silhouette) are fitted with a square cross-section (the two short sizes tied), so
// the width seen in the image fixes both ("thin_fallback"). When the silhouette's edges point
// at only two vanishing points, the third size is unobservable; a weak prior ties it to the
// larger of the other two ("edge_on_fallback").
//
// Round parts (the paper's cuboids are silent on them): a box fitted to the outline of a
// cylinder or a sphere is too small, since the box's outline is wider than the solid's in
// every direction but its faces' (a square post seen at 45 degrees shows sqrt(2) times its
// width). So a lifted box whose type the spec lets be round (ComponentType::round) is compared
// with those solids inscribed in a box: cylinders along x, y or z, tapering or not, and the
// ellipsoid, each lifted from the box with the same gauge to the silhouette's convex hull in
// 32 directions. Their outlines' IoU with the silhouette decides: a round solid that beats
// the box, and a box fitted as they are, by kRoundGain gives its bounding box as the initial
// cuboid (ProxyInit::shape). Thin parts stay boxes: a post's and a rod's outlines differ only
// at their ends, a few pixels.
#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "core/hexagon.h"
#include "proxies/proxy_costs.h"
#include "proxies/proxy_init.h"
#include "proxies/proxy_internal.h"
#include "viewaware/errors.h"
#include "viewaware/proxies.h"

namespace viewaware {
namespace {

using internal::ComponentName;
using internal::LiftGauge;
using internal::SupportLine;

constexpr double kPi = 3.14159265358979323846;
constexpr int kUniformDirections = 16;
constexpr double kUniformWeight = 0.3;    // relative to a hexagon edge
constexpr double kThinTieWeight = 5.0;    // pixels per unit log-size difference
constexpr double kEdgeOnPriorWeight = 0.5;
constexpr double kMinGaugeConditioning = 0.25;
constexpr double kStartDepthFactors[] = {1.0, 0.85, 1.15, 0.7, 1.35};
constexpr int kOutlineDirections = 32;  // the outline comparison's support directions
constexpr int kRimPoints = 24;          // samples of a round rim (0.9 % short of the support)
constexpr int kEllipsoidRings = 7;      // latitude rings between an ellipsoid's poles
// A round solid replaces the box when its outline's IoU with the silhouette is this much
// higher than the box's.
constexpr double kRoundGain = 0.02;
constexpr double kRoundTieWeight = 0.5;  // weak prior: a round cross-section
// A cylinder may taper (a lamp's conical shade, a cup, a fuselage from its nose to its tail):
// the radius of its rim at the axis's + end over the - end's, from a cone's frustum to its
// inverse.
constexpr double kTapers[] = {0.25, 0.5, 0.75, 1.0, 1.0 / 0.75, 2.0, 4.0};

struct GaugeCandidate {
  LiftGauge gauge;
  std::string name;       // ProxyInit::gauge
  int side_partner = -1;  // >= 0: a Side partner's index; the gauge is chosen once lifted
};

// Cosine between the gauge's plane normal and the direction in which the box would slide
// along the ray (camera centre -> point): 0 means the plane does not fix the depth.
double GaugeConditioning(const LiftGauge& gauge, const Eigen::Vector3d& camera_center,
                         const Eigen::Vector3d& point) {
  const Eigen::Vector3d ray = point - camera_center;
  const double n = ray.norm();
  return n > 0.0 ? std::abs(ray[gauge.axis]) / n : 0.0;
}

// Intersection of the ray through `pixel` with the plane x[axis] = value; false when it lies
// behind the camera or the ray is parallel to the plane.
bool IntersectRayPlane(const Camera& camera, const Eigen::Vector2d& pixel, int axis, double value,
                       Eigen::Vector3d* point) {
  const Eigen::Vector3d origin = camera.camera_center_in_world();
  const Eigen::Vector3d direction = camera.RayDirectionInWorld(pixel);
  if (std::abs(direction[axis]) < 1e-9) return false;
  const double t = (value - origin[axis]) / direction[axis];
  if (t <= 0.0) return false;
  *point = origin + t * direction;
  return true;
}

Eigen::Vector2d Centroid(const Polygon2d& polygon) {
  double a = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    const double cross = p.x() * q.y() - q.x() * p.y();
    a += cross;
    c += (p + q) * cross;
  }
  if (std::abs(a) < 1e-12) {
    for (const auto& p : polygon) c += p;
    return c / std::max<size_t>(1, polygon.size());
  }
  return c / (3.0 * a);
}

// Components in an order where On and Side partners come before the parts that rest on or
// stand beside them (Kahn's algorithm, component order breaking ties; cycles in order).
std::vector<int> ProcessingOrder(const CategorySpec& spec, const ImageObject& object) {
  const int n = static_cast<int>(object.components.size());
  std::vector<std::vector<int>> after(n);
  std::vector<int> pending(n, 0);
  for (const PairwiseConstraint& pair : spec.pairwise) {
    if (pair.constraint != ConstraintType::kOn && pair.constraint != ConstraintType::kSide) {
      continue;
    }
    for (int a : internal::ComponentsOfType(object, pair.a)) {
      for (int b : internal::ComponentsOfType(object, pair.b)) {
        if (a == b) continue;
        after[b].push_back(a);
        ++pending[a];
      }
    }
  }
  std::vector<int> order;
  std::vector<bool> done(n, false);
  while (static_cast<int>(order.size()) < n) {
    int next = -1;
    for (int i = 0; i < n && next < 0; ++i) {
      if (!done[i] && pending[i] == 0) next = i;
    }
    if (next < 0) {  // a cycle: take the first remaining part
      for (int i = 0; i < n && next < 0; ++i) {
        if (!done[i]) next = i;
      }
    }
    done[next] = true;
    order.push_back(next);
    for (int a : after[next]) --pending[a];
  }
  return order;
}

struct LiftProblem {
  Eigen::Matrix<double, 3, 4> m;
  std::vector<SupportLine> lines;
  int rms_lines = 0;      // the first lines, which the RMS counts: the hexagon's, or all
  LiftGauge gauge;
  std::vector<Eigen::Vector3d> unit_points = internal::UnitBoxCorners();  // the solid
  int thin_axis = -1;     // >= 0: tie the other two sizes
  int round_axis = -1;    // >= 0: weakly tie the other two sizes (a round cross-section)
  int unseen_axis = -1;   // >= 0: weak prior to the larger other size
  int unseen_reference = -1;
};

bool FiniteParameters(const double* p) {
  return std::all_of(p, p + internal::kCuboidParameters, [](double v) { return std::isfinite(v); });
}

// The axis a round solid is round about: a cylinder's, z for the ellipsoid (its horizontal
// sizes are the ones weakly tied).
int RoundAxis(ProxyShape shape) {
  return shape == ProxyShape::kCylinderX ? 0 : shape == ProxyShape::kCylinderY ? 1 : 2;
}

// RMS of the first `lift.rms_lines` support residuals of the solid at p (pixels).
double SupportRms(const LiftProblem& lift, const double* p) {
  std::vector<double> residuals(lift.lines.size());
  internal::LiftSupportCost cost(lift.m, lift.lines, lift.gauge, lift.unit_points);
  cost.Evaluate(p, residuals.data());
  double sum = 0.0;
  for (int e = 0; e < lift.rms_lines; ++e) sum += residuals[e] * residuals[e];
  return lift.rms_lines > 0 ? std::sqrt(sum / lift.rms_lines) : 0.0;
}

// Fits the box; returns the RMS of the hexagon-line residuals (pixels).
// The gauge coordinate of p is ignored by the costs (its Jacobian column is zero, so LM
// leaves it alone) and written from the gauge at the end. Sizes are bounded below by
// `min_log_size` so that a thin box cannot collapse to zero in a local minimum.
double SolveLift(const LiftProblem& lift, int max_iterations, double min_log_size, double* p) {
  ceres::Problem problem;
  problem.AddParameterBlock(p, internal::kCuboidParameters);
  for (int a = 0; a < 3; ++a) {
    p[3 + a] = std::max(p[3 + a], min_log_size + 1e-6);
    problem.SetParameterLowerBound(p, 3 + a, min_log_size);
  }
  problem.AddResidualBlock(
      internal::LiftSupportCost::Create(lift.m, lift.lines, lift.gauge, lift.unit_points), nullptr,
      p);
  for (auto [axis, weight] : {std::pair<int, double>{lift.thin_axis, kThinTieWeight},
                              {lift.round_axis, kRoundTieWeight}}) {
    if (axis < 0) continue;
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    problem.AddResidualBlock(internal::LogSizePriorCost::Create(b, c, 0.0, weight), nullptr, p);
  }
  if (lift.unseen_axis >= 0) {
    problem.AddResidualBlock(internal::LogSizePriorCost::Create(
                                 lift.unseen_axis, lift.unseen_reference, 0.0, kEdgeOnPriorWeight),
                             nullptr, p);
  }
  ceres::Solver::Options options;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  // Write the gauge coordinate.
  const double size = std::exp(p[3 + lift.gauge.axis]);
  p[lift.gauge.axis] = lift.gauge.value + 0.5 * lift.gauge.sign * size;
  return SupportRms(lift, p);
}

// Image length of a unit world step along `axis` at `point`, and its image direction.
Eigen::Vector2d AxisImageStep(const Camera& camera, const Eigen::Vector3d& point, int axis,
                              double step) {
  Eigen::Vector3d moved = point;
  moved[axis] += step;
  return (camera.Project(moved) - camera.Project(point)) / step;
}

// Parts of a Symmetry pair whose depth came from a weak gauge (`weak`: a Side partner or the
// origin's depth) are rescaled about the camera centre, which leaves their images unchanged, by the
// factors (l_i, l_j) that make them mirror images: min |rf(C + l_i (c_i - C)) - (C + l_j
// (c_j - C))|^2, a 3 x 2 linear least-squares problem. Skipped when ill-conditioned.
void MirrorWeaklyGaugedPairs(const CategorySpec& spec, const ImageObject& object,
                             const Eigen::Vector3d& camera_center, const std::vector<bool>& weak,
                             std::vector<ProxyInit>* results) {
  std::vector<bool> moved(results->size(), false);
  for (const PairwiseConstraint& pair : spec.pairwise) {
    if (pair.constraint != ConstraintType::kSymmetry) continue;
    const int axis = PlaneNormalAxis(pair.plane);
    for (int i : internal::ComponentsOfType(object, pair.a)) {
      if (!weak[i] || moved[i]) continue;
      int best = -1;
      double best_distance = std::numeric_limits<double>::infinity();
      Eigen::Vector3d mirrored = (*results)[i].cuboid.center;
      mirrored[axis] = -mirrored[axis];
      for (int j : internal::ComponentsOfType(object, pair.b)) {
        if (j == i || moved[j]) continue;
        const double d = (mirrored - (*results)[j].cuboid.center).norm();
        if (d < best_distance) {
          best_distance = d;
          best = j;
        }
      }
      if (best < 0) continue;
      Eigen::Vector3d reflected_camera = camera_center;
      reflected_camera[axis] = -reflected_camera[axis];
      Eigen::Vector3d di = (*results)[i].cuboid.center - camera_center;
      di[axis] = -di[axis];
      const Eigen::Vector3d dj = (*results)[best].cuboid.center - camera_center;
      // rf(C) + l_i rf(d_i) - C - l_j d_j = 0.
      Eigen::Matrix<double, 3, 2> a;
      a.col(0) = di;
      a.col(1) = -dj;
      const Eigen::Vector3d b = camera_center - reflected_camera;
      Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>> svd(a, Eigen::ComputeFullU |
                                                               Eigen::ComputeFullV);
      if (svd.singularValues()(1) < 0.05 * svd.singularValues()(0)) continue;
      const Eigen::Vector2d scale = svd.solve(b);
      const bool j_weak = weak[best];
      // A strongly gauged partner keeps its depth: solve for l_i alone.
      const double li = j_weak ? scale(0) : di.dot(b + dj) / di.squaredNorm();
      const double lj = j_weak ? scale(1) : 1.0;
      if (!(li > 0.3 && li < 3.0 && lj > 0.3 && lj < 3.0)) continue;
      for (auto [k, l] : {std::pair<int, double>{i, li}, {best, lj}}) {
        Cuboid& box = (*results)[k].cuboid;
        box.center = camera_center + l * (box.center - camera_center);
        box.size *= l;
        (*results)[k].gauge = "symmetry:" + (*results)[k == i ? best : i].component;
        moved[k] = true;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------
// Lifting one component (§3.2's initial cuboids): its silhouette approximation, the gauge
// candidates from the spec, one lift per gauge, the gauge that stands.

// What every lift shares: the options and the calibrated camera.
struct LiftContext {
  const ProxyInitOptions& options;
  const Camera& camera;
  Eigen::Matrix<double, 3, 4> m;
  Eigen::Vector3d camera_center;
  double origin_depth = 0.0;
};

// One component's silhouette approximation, its vanishing-point groups and its shape.
struct Silhouette {
  Polygon2d polygon;                         // at most options.max_sides sides
  Polygon2d hull;                            // the convex hull of the whole silhouette
  std::vector<internal::GroupedEdge> edges;  // the polygon's edges, grouped by axis
  std::array<int, 3> edges_per_axis = {0, 0, 0};
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  Eigen::Vector2d major_axis = Eigen::Vector2d::UnitX();
  bool thin = false;  // ComponentType::thin or elongated: a square cross-section
  std::vector<ProxyShape> round;  // ComponentType::round: the round solids it may be
  // A point on the centroid's ray standing for the box until a gauge plane gives a better one
  // (first at the world origin's depth; a Side partner's provisional fit moves it).
  Eigen::Vector3d provisional = Eigen::Vector3d::Zero();
};

Silhouette ApproximateSilhouette(const LiftContext& c, const CategorySpec& spec,
                                 const Component& component) {
  Silhouette s;
  s.polygon = internal::ApproximatePolygon(component.silhouette, c.options.max_sides);
  s.hull = internal::ConvexHull(component.silhouette);
  s.edges = internal::GroupEdgesByVanishingPoint(s.polygon, c.camera,
                                                 c.options.vp_tolerance_deg * kPi / 180.0);
  for (const auto& edge : s.edges) {
    if (edge.axis >= 0) ++s.edges_per_axis[edge.axis];
  }
  double elongation = 1.0;
  internal::PrincipalAxis(component.silhouette, &s.major_axis, &elongation);
  const ComponentType* type = internal::FindComponentType(spec, component.type);
  s.thin = (type && type->thin) || elongation > c.options.thin_elongation;
  if (type) s.round = type->round;
  s.centroid = Centroid(component.silhouette);
  const Eigen::Vector3d ray = c.camera.RayDirectionInWorld(s.centroid);
  const Eigen::Vector3d cam_axis = c.camera.cam_from_world_rotation().row(2).transpose();
  const double along = std::max(1e-6, ray.dot(cam_axis));
  s.provisional = c.camera_center + ray * (c.origin_depth / along);
  return s;
}

// The lift's support lines: the hexagon's edges, then kUniformDirections evenly spaced
// directions that keep a box from poking out between them.
// The polygon's support lines (its extent) in `directions` even directions, each of `weight`.
std::vector<SupportLine> EvenSupportLines(const Polygon2d& polygon, int directions, double weight) {
  std::vector<SupportLine> lines;
  for (int d = 0; d < directions; ++d) {
    const double angle = 2.0 * kPi * d / directions;
    const Eigen::Vector2d normal(std::cos(angle), std::sin(angle));
    double support = -std::numeric_limits<double>::infinity();
    for (const auto& v : polygon) support = std::max(support, normal.dot(v));
    lines.push_back({normal, support, weight});
  }
  return lines;
}

LiftProblem MakeLiftProblem(const LiftContext& c, const Silhouette& s, const LiftGauge& gauge) {
  LiftProblem lift;
  lift.m = c.m;
  lift.gauge = gauge;
  for (const auto& edge : s.edges) lift.lines.push_back({edge.outward_normal, edge.offset, 1.0});
  lift.rms_lines = static_cast<int>(lift.lines.size());
  const std::vector<SupportLine> uniform = EvenSupportLines(s.polygon, kUniformDirections, kUniformWeight);
  lift.lines.insert(lift.lines.end(), uniform.begin(), uniform.end());
  return lift;
}

// The start: the centroid's ray on the gauge plane (when it cuts the ray well), sizes from the
// silhouette's extent along each axis's image direction over the image length of a unit
// step, halved (each extent also holds the other axes' share).
void InitialParameters(const LiftContext& c, const Silhouette& s, const LiftGauge& gauge,
                       double* p) {
  Eigen::Vector3d center = s.provisional;
  Eigen::Vector3d on_plane;
  if (GaugeConditioning(gauge, c.camera_center, s.provisional) > kMinGaugeConditioning &&
      IntersectRayPlane(c.camera, s.centroid, gauge.axis, gauge.value, &on_plane)) {
    center = on_plane;
  }
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector2d step = AxisImageStep(c.camera, center, a, 1e-3);
    const double length = step.norm();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& v : s.polygon) {
      const double t = step.dot(v) / std::max(length, 1e-12);
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    const double extent = length > 1e-9 ? 0.5 * (hi - lo) / length : 0.1;
    p[a] = center[a];
    p[3 + a] = std::log(std::max(extent, 1e-4));
  }
}

// The paper's silent cases: a thin part ties its two short sizes (its long axis the one whose
// image follows the silhouette's major axis); an edge-on part, whose edges point at fewer
// than three vanishing points, ties its unseen size to the larger of the other two.
void ConfigurePriors(const LiftContext& c, const Silhouette& s, const double* p,
                     LiftProblem* lift) {
  const Eigen::Vector3d center(p[0], p[1], p[2]);
  std::array<double, 3> image_length;
  for (int a = 0; a < 3; ++a) {
    image_length[a] = AxisImageStep(c.camera, center, a, 1e-3).norm() * std::exp(p[3 + a]);
  }
  if (s.thin) {
    double best = -1.0;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector2d step = AxisImageStep(c.camera, center, a, 1e-3);
      const double score = std::abs(step.normalized().dot(s.major_axis)) * step.norm();
      if (score > best) {
        best = score;
        lift->thin_axis = a;
      }
    }
    return;
  }
  int seen = 0, unseen = -1;
  for (int a = 0; a < 3; ++a) {
    if (s.edges_per_axis[a] > 0) {
      ++seen;
    } else if (unseen < 0 || image_length[a] < image_length[unseen]) {
      unseen = a;
    }
  }
  if (seen < 3 && unseen >= 0) {
    lift->unseen_axis = unseen;
    const int b = (unseen + 1) % 3, d = (unseen + 2) % 3;
    lift->unseen_reference = image_length[b] >= image_length[d] ? b : d;
  }
}

// Lifts the box with `gauge` from several starts along the centroid's ray (the max in the
// support residuals makes the fit piecewise smooth, with local minima); the lowest
// support-line RMS wins. Writes the box to p and how it was lifted to *method.
double LiftWithGauge(const LiftContext& c, const Silhouette& s, const LiftGauge& gauge, double* p,
                     InitMethod* method) {
  double start[internal::kCuboidParameters];
  InitialParameters(c, s, gauge, start);
  LiftProblem lift = MakeLiftProblem(c, s, gauge);
  ConfigurePriors(c, s, start, &lift);
  const Eigen::Vector3d first(start[0], start[1], start[2]);
  const double depth = std::max(1e-6, c.camera.Depth(first));
  // Sizes of at least half a pixel at the part's depth.
  const double min_log_size = std::log(0.5 * depth / c.camera.focal);
  double best = std::numeric_limits<double>::infinity();
  for (double factor : kStartDepthFactors) {
    double q[internal::kCuboidParameters];
    std::copy(start, start + internal::kCuboidParameters, q);
    const Eigen::Vector3d center = c.camera_center + factor * (first - c.camera_center);
    for (int a = 0; a < 3; ++a) {
      q[a] = center[a];
      q[3 + a] += std::log(factor);
    }
    const double rms = SolveLift(lift, c.options.max_iterations, min_log_size, q);
    if (rms < best && FiniteParameters(q)) {
      best = rms;
      std::copy(q, q + internal::kCuboidParameters, p);
    }
  }
  *method = lift.thin_axis >= 0     ? InitMethod::kThinFallback
            : lift.unseen_axis >= 0 ? InitMethod::kEdgeOnFallback
                                    : InitMethod::kHexagon;
  return best;
}

// ---------------------------------------------------------------------------------------
// Round parts: the solid inscribed in the box whose outline fits the silhouette.

// Points on `shape` inscribed in the unit box [-1/2, 1/2]^3: a cylinder's two rims (the one
// at the axis's + end `taper` times the - end's in radius, the wider filling the box), an
// ellipsoid's poles and latitude rings.
std::vector<Eigen::Vector3d> RoundShapePoints(ProxyShape shape, double taper = 1.0) {
  std::vector<Eigen::Vector3d> points;
  if (shape == ProxyShape::kEllipsoid) {
    points.emplace_back(0.0, 0.0, -0.5);
    points.emplace_back(0.0, 0.0, 0.5);
    for (int r = 1; r <= kEllipsoidRings; ++r) {
      const double latitude = kPi * r / (kEllipsoidRings + 1) - 0.5 * kPi;
      for (int k = 0; k < kRimPoints; ++k) {
        const double longitude = 2.0 * kPi * k / kRimPoints;
        points.emplace_back(0.5 * std::cos(latitude) * std::cos(longitude),
                            0.5 * std::cos(latitude) * std::sin(longitude),
                            0.5 * std::sin(latitude));
      }
    }
    return points;
  }
  const int axis = RoundAxis(shape);
  const double bottom = 0.5 / std::max(1.0, taper), top = bottom * taper;
  for (double end : {-0.5, 0.5}) {
    const double radius = end < 0.0 ? bottom : top;
    for (int k = 0; k < kRimPoints; ++k) {
      const double angle = 2.0 * kPi * k / kRimPoints;
      Eigen::Vector3d point;
      point[axis] = end;
      point[(axis + 1) % 3] = radius * std::cos(angle);
      point[(axis + 2) % 3] = radius * std::sin(angle);
      points.push_back(point);
    }
  }
  return points;
}

// IoU of the outline of the solid at p (its points' projections' hull) with the silhouette.
double OutlineIoU(const LiftContext& c, const LiftProblem& lift, const double* p,
                  const Polygon2d& silhouette) {
  const Cuboid box = internal::CuboidFromParameters(p);
  Polygon2d projected;
  for (const Eigen::Vector3d& u : lift.unit_points) {
    projected.push_back(c.camera.Project(box.center + box.size.cwiseProduct(u)));
  }
  return ConvexPolygonIoU(internal::ConvexHull(projected), silhouette);
}

// Compares the lifted box at p with the round solids lifted from it (same gauge, fitted to the
// silhouette's hull in kOutlineDirections), by their outlines' IoU with the silhouette; a
// round solid that fits clearly better (kRoundGain) replaces the box by its bounding box.
// Writes the choice and its outline IoU to *result.
void ChooseShape(const LiftContext& c, const Silhouette& s, const Polygon2d& silhouette,
                 const LiftGauge& gauge, double* p, ProxyInit* result) {
  LiftProblem outline;
  outline.m = c.m;
  outline.lines = EvenSupportLines(s.hull, kOutlineDirections, 1.0);
  outline.rms_lines = static_cast<int>(outline.lines.size());
  outline.gauge = gauge;
  const double box_iou = OutlineIoU(c, outline, p, silhouette);
  result->shape = ProxyShape::kBox;
  result->outline_iou = box_iou;
  if (s.thin || s.round.empty() || s.hull.size() < 3) return;
  const double depth = std::max(1e-6, c.camera.Depth(Eigen::Vector3d(p[0], p[1], p[2])));
  const double min_log_size = std::log(0.5 * depth / c.camera.focal);
  // The bar: the better of the lifted box and a box fitted to the hull as the round solids
  // are, so that a round solid wins by its shape and not by its fit (the hexagon's lines trade
  // the outline for the vanishing points). The lifted box stays the box's proxy.
  double refit[internal::kCuboidParameters];
  std::copy(p, p + internal::kCuboidParameters, refit);
  SolveLift(outline, c.options.max_iterations, min_log_size, refit);
  const bool refit_finite = FiniteParameters(refit);
  double best_iou =
      std::max(box_iou, refit_finite ? OutlineIoU(c, outline, refit, silhouette) : 0.0) + kRoundGain;
  double best[internal::kCuboidParameters] = {};  // written before it is read (GCC cannot tell)
  struct Candidate {
    ProxyShape shape;
    double taper;
  };
  std::vector<Candidate> candidates;
  for (ProxyShape shape : s.round) {
    if (shape == ProxyShape::kEllipsoid) {
      candidates.push_back({shape, 1.0});
    } else {
      for (double taper : kTapers) candidates.push_back({shape, taper});
    }
  }
  for (const auto& [shape, taper] : candidates) {
    LiftProblem round = outline;
    round.unit_points = RoundShapePoints(shape, taper);
    // A cylinder's cross-section, an ellipsoid's horizontal sizes, weakly tied.
    round.round_axis = RoundAxis(shape);
    double q[internal::kCuboidParameters];
    std::copy(p, p + internal::kCuboidParameters, q);
    SolveLift(round, c.options.max_iterations, min_log_size, q);
    if (!FiniteParameters(q)) continue;
    const double iou = OutlineIoU(c, round, q, silhouette);
    if (iou > best_iou) {
      best_iou = iou;
      std::copy(q, q + internal::kCuboidParameters, best);
      result->shape = shape;
      result->taper = taper;
    }
  }
  if (result->shape == ProxyShape::kBox) return;
  std::copy(best, best + internal::kCuboidParameters, p);
  result->outline_iou = best_iou;
}

// The coordinate plane through `point` (its coordinate values) that best fixes the depth.
LiftGauge BestConditionedPlane(const Eigen::Vector3d& camera_center, const Eigen::Vector3d& point,
                               const Eigen::Vector3d& plane_values) {
  LiftGauge best_gauge{0, plane_values.x(), 0};
  double best = -1.0;
  for (int a = 0; a < 3; ++a) {
    const LiftGauge g{a, plane_values[a], 0};
    const double cond = GaugeConditioning(g, camera_center, point);
    if (cond > best) {
      best = cond;
      best_gauge = g;
    }
  }
  return best_gauge;
}

// Gauge candidates of one component, in the spec's order of preference: OnGround,
// GlobReflection, then On (the supports' mean top) and Side partners already lifted.
std::vector<GaugeCandidate> GaugeCandidates(const CategorySpec& spec, const ImageObject& object,
                                            int index, const std::vector<bool>& done,
                                            const std::vector<ProxyInit>& results) {
  const Component& component = object.components[index];
  std::vector<GaugeCandidate> candidates;
  if (internal::HasUnary(spec, component.type, ConstraintType::kOnGround)) {
    candidates.push_back({{2, 0.0, 1}, "ground"});
  }
  if (internal::HasUnary(spec, component.type, ConstraintType::kGlobReflection)) {
    candidates.push_back({{0, 0.0, 0}, "reflection"});
  }
  for (const PairwiseConstraint& pair : spec.pairwise) {
    if (pair.a != component.type) continue;
    if (pair.constraint != ConstraintType::kOn && pair.constraint != ConstraintType::kSide) {
      continue;
    }
    std::vector<int> partners;
    for (int b : internal::ComponentsOfType(object, pair.b)) {
      if (b != index && done[b]) partners.push_back(b);
    }
    if (partners.empty()) continue;
    if (pair.constraint == ConstraintType::kOn) {
      double top = 0.0;
      for (int b : partners) top += results[b].cuboid.max_corner().z();
      candidates.push_back(
          {{2, top / partners.size(), 1}, "support:" + results[partners[0]].component});
    } else {
      // Side: its facing face is chosen after a provisional fit (SideGauge).
      candidates.push_back({{}, "side:" + results[partners[0]].component, partners[0]});
    }
  }
  return candidates;
}

// A Side candidate's plane: a provisional lift on the partner's centre plane that best fixes
// the depth, then the facing faces, along the horizontal axis in which the boxes are most
// separated. The provisional box's centre becomes the silhouette's provisional point.
LiftGauge SideGauge(const LiftContext& c, const Cuboid& partner, Silhouette* s) {
  const LiftGauge centre_plane =
      BestConditionedPlane(c.camera_center, partner.center, partner.center);
  double q[internal::kCuboidParameters];
  InitMethod unused;
  LiftWithGauge(c, *s, centre_plane, q, &unused);
  const Cuboid guess = internal::CuboidFromParameters(q);
  int axis = 0;
  double separation = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < 2; ++a) {
    const double gap =
        std::abs(guess.center[a] - partner.center[a]) - 0.5 * (guess.size[a] + partner.size[a]);
    if (gap > separation) {
      separation = gap;
      axis = a;
    }
  }
  const int sign = guess.center[axis] >= partner.center[axis] ? 1 : -1;
  s->provisional = guess.center;
  return {axis, partner.center[axis] + sign * 0.5 * partner.size[axis], sign};
}

// Lifts component `index` with the first well-conditioned gauge candidate; failing that, an
// ill-conditioned spec candidate still beats an arbitrary plane, else the coordinate plane
// through the world origin that best fixes the depth ("origin_depth"). *weak: the depth came
// from a weak gauge (a Side partner or the origin), which MirrorWeaklyGaugedPairs may redo.
bool LiftComponent(const LiftContext& c, const CategorySpec& spec, const ImageObject& object,
                   int index, const std::vector<bool>& done, std::vector<ProxyInit>* results,
                   bool* weak, std::string* why) {
  const Component& component = object.components[index];
  ProxyInit& result = (*results)[index];
  result.component = ComponentName(component);
  const std::string field = "components[" + result.component + "]";
  const double area = std::abs(SignedArea(component.silhouette));
  if (component.silhouette.size() < 3 || !(area >= c.options.min_polygon_area_px) || area <= 0.0) {
    std::ostringstream reason;
    reason << "silhouette too small to fit a cuboid: area " << area << " px^2 with "
           << component.silhouette.size() << " points (needs >= " << c.options.min_polygon_area_px
           << " px^2, min_polygon_area_px)";
    *why = FormatInputError(object.source_path, field, reason.str());
    return false;
  }
  Silhouette s = ApproximateSilhouette(c, spec, component);
  result.sides = static_cast<int>(s.polygon.size());
  result.edges_per_axis = s.edges_per_axis;

  std::vector<GaugeCandidate> candidates = GaugeCandidates(spec, object, index, done, *results);
  double p[internal::kCuboidParameters];
  LiftGauge used_gauge;
  bool lifted = false;
  for (GaugeCandidate& candidate : candidates) {
    if (candidate.side_partner >= 0) {
      candidate.gauge = SideGauge(c, (*results)[candidate.side_partner].cuboid, &s);
    }
    if (GaugeConditioning(candidate.gauge, c.camera_center, s.provisional) <
        kMinGaugeConditioning) {
      continue;
    }
    result.fit_rms_px = LiftWithGauge(c, s, candidate.gauge, p, &result.init_method);
    used_gauge = candidate.gauge;
    result.gauge = candidate.name;
    *weak = candidate.side_partner >= 0;
    lifted = true;
    break;
  }
  if (!lifted) {
    LiftGauge gauge = BestConditionedPlane(c.camera_center, s.provisional, Eigen::Vector3d::Zero());
    if (!candidates.empty() &&
        GaugeConditioning(candidates.front().gauge, c.camera_center, s.provisional) > 0.05) {
      gauge = candidates.front().gauge;
      result.gauge = candidates.front().name;
      *weak = candidates.front().side_partner >= 0;
    } else {
      result.gauge = "origin_depth";
      *weak = true;
    }
    result.fit_rms_px = LiftWithGauge(c, s, gauge, p, &result.init_method);
    used_gauge = gauge;
  }
  ChooseShape(c, s, component.silhouette, used_gauge, p, &result);
  result.cuboid = internal::CuboidFromParameters(p);
  if (!result.cuboid.center.allFinite() || !result.cuboid.size.allFinite()) {
    *why = FormatInputError(object.source_path, field,
                            "the cuboid lifted from the silhouette is not finite (is the part "
                            "behind the camera?)");
    return false;
  }
  return true;
}

}  // namespace

const char* ToString(InitMethod method) {
  switch (method) {
    case InitMethod::kHexagon:
      return "hexagon";
    case InitMethod::kThinFallback:
      return "thin_fallback";
    case InitMethod::kEdgeOnFallback:
      return "edge_on_fallback";
    case InitMethod::kGiven:
      return "given";
  }
  return "?";
}

bool InitMethodFromString(const std::string& name, InitMethod* method) {
  for (InitMethod m : {InitMethod::kHexagon, InitMethod::kThinFallback, InitMethod::kEdgeOnFallback,
                       InitMethod::kGiven}) {
    if (name == ToString(m)) {
      *method = m;
      return true;
    }
  }
  return false;
}

bool ProxyInitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (max_sides < 4 || max_sides > 12) return fail("init.max_sides must be in 4..12");
  if (!(vp_tolerance_deg > 0.0 && vp_tolerance_deg < 45.0)) {
    return fail("init.vp_tolerance_deg must be in (0, 45)");
  }
  if (!(thin_elongation > 1.0)) return fail("init.thin_elongation must be > 1");
  if (!(min_polygon_area_px >= 0.0)) return fail("init.min_polygon_area_px must be >= 0");
  if (max_iterations < 1) return fail("init.max_iterations must be >= 1");
  return true;
}

namespace internal {

bool InitialCuboids(const ProxyInitOptions& options, const Camera& camera, const CategorySpec& spec,
                    const ImageObject& object, std::vector<ProxyInit>* init, std::string* why) {
  assert(init != nullptr && why != nullptr && "InitialCuboids needs its outputs");
  init->clear();
  std::string reason;
  if (!options.IsValid(&reason)) {
    *why = "ProxyInitOptions: " + reason;
    return false;
  }
  if (!camera.IsFinite() || camera.focal <= 0.0) {
    *why =
        FormatInputError(object.source_path, "camera", "not calibrated (non-finite or focal <= 0)");
    return false;
  }
  const LiftContext context{options, camera, camera.ProjectionMatrix(),
                            camera.camera_center_in_world(), camera.Depth(Eigen::Vector3d::Zero())};
  const int n = static_cast<int>(object.components.size());
  std::vector<ProxyInit> results(n);
  std::vector<bool> done(n, false), weak(n, false);
  for (int index : ProcessingOrder(spec, object)) {
    bool weak_gauge = false;
    if (!LiftComponent(context, spec, object, index, done, &results, &weak_gauge, why)) {
      return false;
    }
    weak[index] = weak_gauge;
    done[index] = true;
  }
  MirrorWeaklyGaugedPairs(spec, object, context.camera_center, weak, &results);
  *init = std::move(results);
  return true;
}

}  // namespace internal
}  // namespace viewaware
