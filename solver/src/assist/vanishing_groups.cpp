// Line segments grouped by vanishing point: first the mutually orthogonal points the segments
// support best (orthogonal_frame.cpp), then sequential RANSAC on pairs of the segments left
// (each hypothesis scored by its inliers' weights, MSAC-style), each group refined by weighted
// least squares.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <numeric>
#include <random>
#include <vector>

#include "assist/vanishing_internal.h"
#include "core/vanishing_points.h"

#include "viewaware/assist.h"
#include "viewaware/errors.h"

namespace viewaware {

namespace internal {

constexpr double kFocalGuessFactor = 1.2;  // f assumed where none is given or observable
constexpr double kMinFocalFactor = 0.3;    // plausible f, times the larger image side
constexpr double kMaxFocalFactor = 5.0;

double VanishingResidual(const LineSegment& segment, const Eigen::Vector3d& point_h) {
  const Eigen::Vector2d mid = 0.5 * (segment.from + segment.to);
  const Eigen::Vector2d towards = point_h.head<2>() - point_h.z() * mid;
  const Eigen::Vector2d along = segment.to - segment.from;
  const double norm = towards.norm();
  // A point within the segment's length of its midpoint: where chords of a curve meet.
  if (!(norm > std::abs(point_h.z()) * along.norm())) return 0.5 * along.norm();
  return 0.5 * std::abs(towards.x() * along.y() - towards.y() * along.x()) / norm;
}

double SegmentScore(const LineSegment& segment, const Eigen::Vector3d& point_h,
                    double threshold_px) {
  const double ratio = VanishingResidual(segment, point_h) / threshold_px;
  return ratio < 1.0 ? segment.weight * (1.0 - ratio * ratio) : 0.0;
}

double GroupingGeometry::FocalGuess() const {
  return options->focal_px.value_or(kFocalGuessFactor * larger_side);
}

bool GroupingGeometry::PlausibleFocal(double focal) const {
  return focal >= kMinFocalFactor * larger_side && focal <= kMaxFocalFactor * larger_side;
}

bool GroupingGeometry::Finite(const Eigen::Vector3d& point_h, Eigen::Vector2d* pixel) const {
  if (!(std::abs(point_h.z()) * 1e4 * larger_side > point_h.head<2>().norm())) return false;
  *pixel = point_h.head<2>() / point_h.z();
  return true;
}

}  // namespace internal

namespace {

constexpr char kOrigin[] = "vanishing points";
constexpr double kDegrees = 180.0 / M_PI;
constexpr int kRefinements = 3;  // least-squares refits of a group's point

Segment2d AsSegment(const LineSegment& segment) { return {segment.from, segment.to}; }

double Score(const std::vector<LineSegment>& segments, const std::vector<int>& active,
             const Eigen::Vector3d& point_h, double threshold_px) {
  double score = 0.0;
  for (int i : active) score += internal::SegmentScore(segments[i], point_h, threshold_px);
  return score;
}

std::vector<int> Inliers(const std::vector<LineSegment>& segments, const std::vector<int>& active,
                         const Eigen::Vector3d& point_h, double threshold_px) {
  std::vector<int> inliers;
  for (int i : active) {
    if (internal::VanishingResidual(segments[i], point_h) <= threshold_px) inliers.push_back(i);
  }
  return inliers;
}

// The best pair-of-segments hypothesis among the active segments (sampled by weight).
Eigen::Vector3d BestHypothesis(const std::vector<LineSegment>& segments,
                               const std::vector<int>& active, const VanishingPointOptions& options,
                               std::mt19937_64* random) {
  std::vector<double> weights;
  for (int i : active) weights.push_back(segments[i].weight);
  std::discrete_distribution<int> pick(weights.begin(), weights.end());
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_score = -1.0;
  for (int iteration = 0; iteration < options.ransac_iterations; ++iteration) {
    const int a = active[pick(*random)], b = active[pick(*random)];
    if (a == b) continue;
    const Eigen::Vector3d point_h = internal::LineThrough(AsSegment(segments[a]))
                                        .cross(internal::LineThrough(AsSegment(segments[b])));
    if (!(point_h.norm() > 1e-12)) continue;
    const double score = Score(segments, active, point_h, options.inlier_distance_px);
    if (score > best_score) {
      best_score = score;
      best = point_h.normalized();
    }
  }
  return best;
}

VanishingPointGroup MakeGroup(const std::vector<LineSegment>& segments,
                              const Eigen::Vector3d& point_h, const std::vector<int>& inliers) {
  VanishingPointGroup group;
  group.point_h = point_h.normalized();
  group.segments = inliers;
  double squares = 0.0;
  for (int i : inliers) {
    group.weight += segments[i].weight;
    squares += std::pow(internal::VanishingResidual(segments[i], point_h), 2);
  }
  group.rms_distance_px = inliers.empty() ? 0.0 : std::sqrt(squares / inliers.size());
  return group;
}

// One group from the active segments: the best hypothesis, refitted to its inliers.
bool FindGroup(const std::vector<LineSegment>& segments, const std::vector<int>& active,
               const VanishingPointOptions& options, const Eigen::Vector2d& center, double scale,
               std::mt19937_64* random, VanishingPointGroup* group) {
  Eigen::Vector3d point_h = BestHypothesis(segments, active, options, random);
  if (point_h.isZero()) return false;
  std::vector<int> inliers = Inliers(segments, active, point_h, options.inlier_distance_px);
  for (int round = 0; round < kRefinements && inliers.size() >= 2; ++round) {
    std::vector<Segment2d> lines;
    std::vector<double> weights;
    for (int i : inliers) {
      lines.push_back(AsSegment(segments[i]));
      weights.push_back(segments[i].weight);
    }
    internal::VanishingPoint refined;
    if (!internal::EstimateVanishingPoint(lines, weights, center, scale, &refined)) break;
    point_h = refined.point_h;
    inliers = Inliers(segments, active, point_h, options.inlier_distance_px);
  }
  if (static_cast<int>(inliers.size()) < options.min_segments) return false;
  *group = MakeGroup(segments, point_h, inliers);
  return true;
}

// Up to `count` groups of the active segments by sequential RANSAC, heaviest first.
std::vector<VanishingPointGroup> SequentialGroups(const std::vector<LineSegment>& segments,
                                                  std::vector<int> active, int count,
                                                  const internal::GroupingGeometry& geometry,
                                                  std::mt19937_64* random) {
  const VanishingPointOptions& options = *geometry.options;
  std::vector<VanishingPointGroup> groups;
  while (static_cast<int>(groups.size()) < count &&
         static_cast<int>(active.size()) >= std::max(2, options.min_segments)) {
    VanishingPointGroup group;
    if (!FindGroup(segments, active, options, geometry.principal_point, geometry.larger_side,
                   random, &group)) {
      break;
    }
    std::vector<int> rest;
    std::set_difference(active.begin(), active.end(), group.segments.begin(), group.segments.end(),
                        std::back_inserter(rest));
    active.swap(rest);
    groups.push_back(std::move(group));
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const auto& a, const auto& b) { return a.weight > b.weight; });
  return groups;
}

// Whether the frame's f can be trusted from its two heaviest groups: both finite, within
// max_vanishing_distance times f of the centre, where f is the smaller of the estimate and the
// guess (an estimate inflated by points running off towards infinity, the usual failure, does
// not excuse itself), and f's relative sigma at most max_focal_sigma.
bool FocalDetermined(const internal::OrthogonalFrame& frame,
                     const std::vector<VanishingPointGroup>& groups,
                     const internal::GroupingGeometry& geometry) {
  const VanishingPointOptions& options = *geometry.options;
  if (frame.focal_fixed || groups.size() < 2 ||
      !(frame.focal_relative_sigma <= options.max_focal_sigma)) {
    return false;
  }
  const double reach =
      options.max_vanishing_distance * std::min(frame.focal, geometry.FocalGuess());
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d pixel;
    if (!geometry.Finite(groups[i].point_h, &pixel) ||
        (pixel - geometry.principal_point).norm() > reach) {
      return false;
    }
  }
  return true;
}

// The groups of the frame's points with min_segments inliers or more, heaviest first (at most
// max_groups), and f when FocalDetermined.
void AddOrthogonalGroups(const std::vector<LineSegment>& segments,
                         const internal::OrthogonalFrame& frame,
                         const std::array<std::vector<int>, 3>& inliers,
                         const internal::GroupingGeometry& geometry, VanishingPoints* result) {
  std::vector<VanishingPointGroup>& groups = result->groups;
  for (int i = 0; i < 3; ++i) {
    if (static_cast<int>(inliers[i].size()) < geometry.options->min_segments) continue;
    groups.push_back(MakeGroup(segments, frame.Point(i, geometry.principal_point), inliers[i]));
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const auto& a, const auto& b) { return a.weight > b.weight; });
  if (FocalDetermined(frame, groups, geometry)) {
    result->focal_px = frame.focal;
    result->focal_relative_sigma = frame.focal_relative_sigma;
  }
  groups.resize(std::min<size_t>(groups.size(), geometry.options->max_groups));
  result->orthogonal_groups = static_cast<int>(groups.size());
}

std::string Describe(const VanishingPoints& result) {
  std::string text = std::to_string(result.groups.size()) + " group(s) of";
  for (const VanishingPointGroup& group : result.groups) {
    text += " " + std::to_string(group.segments.size());
  }
  text += " segments";
  if (result.orthogonal_groups > 0) {
    text += "; the first " + std::to_string(result.orthogonal_groups) + " mutually orthogonal";
  }
  char focal[64] = "";
  if (result.focal_px) {
    std::snprintf(focal, sizeof(focal), "; f %.1f px (+- %.1f %%)", *result.focal_px,
                  100.0 * result.focal_relative_sigma);
  }
  return text + focal;
}

}  // namespace

bool VanishingPointOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (max_groups < 1 || max_groups > 3) return fail("max_groups must be in 1..3");
  if (!(inlier_distance_px > 0.0 && inlier_distance_px <= 50.0)) {
    return fail("inlier_distance_px must be in (0, 50]");
  }
  if (ransac_iterations < 1) return fail("ransac_iterations must be at least 1");
  if (orthogonal_iterations < 1) return fail("orthogonal_iterations must be at least 1");
  if (min_segments < 2) return fail("min_segments must be at least 2");
  if (principal_point && !principal_point->allFinite()) {
    return fail("principal_point must be finite");
  }
  if (focal_px && !(*focal_px > 0.0 && std::isfinite(*focal_px))) {
    return fail("focal_px must be a finite number > 0");
  }
  if (!(max_vanishing_distance >= 0.0)) return fail("max_vanishing_distance must be >= 0");
  if (!(max_focal_sigma > 0.0)) return fail("max_focal_sigma must be > 0");
  return true;
}

VanishingPoints GroupByVanishingPoint(const std::vector<LineSegment>& segments, int width,
                                      int height, const VanishingPointOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(kOrigin, "options", why);
  if (width <= 0 || height <= 0) {
    throw InputError(kOrigin, "size",
                     "the image size must be positive, got " + std::to_string(width) + "x" +
                         std::to_string(height));
  }
  VanishingPoints result;
  result.principal_point =
      options.principal_point.value_or(Eigen::Vector2d(0.5 * width, 0.5 * height));
  const internal::GroupingGeometry geometry{result.principal_point,
                                            static_cast<double>(std::max(width, height)), &options};
  std::mt19937_64 random(options.seed);
  internal::OrthogonalFrame frame;
  std::array<std::vector<int>, 3> inliers;
  if (options.prefer_orthogonal && options.max_groups >= 2 &&
      internal::FindOrthogonalFrame(segments, geometry, &random, &frame, &inliers)) {
    AddOrthogonalGroups(segments, frame, inliers, geometry, &result);
  }
  std::vector<bool> used(segments.size(), false);
  for (const VanishingPointGroup& group : result.groups) {
    for (int i : group.segments) used[i] = true;
  }
  std::vector<int> rest;
  for (int i = 0; i < static_cast<int>(segments.size()); ++i) {
    if (!used[i]) rest.push_back(i);
  }
  for (VanishingPointGroup& group : SequentialGroups(
           segments, rest, options.max_groups - result.groups.size(), geometry, &random)) {
    result.groups.push_back(std::move(group));
  }
  result.message = Describe(result);
  return result;
}

Eigen::Vector2d DirectionTowards(const Eigen::Vector2d& point, const Eigen::Vector3d& point_h) {
  Eigen::Vector2d towards = point_h.head<2>() - point_h.z() * point;
  if (point_h.z() < 0.0) towards = -towards;  // (x / w, y / w) - p has the sign of w
  const double norm = towards.norm();
  return norm > 0.0 ? Eigen::Vector2d(towards / norm) : Eigen::Vector2d::Zero();
}

namespace {

constexpr double kMaxHintAngleDeg = 45.0;  // a rough direction takes no group farther off

// The groups for the hinted axes maximising the sum of |cos| between hint and direction (each
// group once, an axis may stay without one), by exhaustive search (at most 4^3 assignments).
void AssignHinted(const std::vector<Eigen::Vector2d>& directions,
                  const std::array<std::optional<Eigen::Vector2d>, 3>& hints, int axis,
                  std::array<int, 3>* current, double score, std::array<int, 3>* best,
                  double* best_score) {
  if (axis == 3) {
    if (score > *best_score) {
      *best_score = score;
      *best = *current;
    }
    return;
  }
  AssignHinted(directions, hints, axis + 1, current, score, best, best_score);  // none
  if (!hints[axis] || hints[axis]->norm() == 0.0) return;
  const Eigen::Vector2d hint = hints[axis]->normalized();
  for (int g = 0; g < static_cast<int>(directions.size()); ++g) {
    if (std::find(current->begin(), current->end(), g) != current->end()) continue;
    const double cosine = std::abs(hint.dot(directions[g]));
    if (cosine < std::cos(kMaxHintAngleDeg / kDegrees)) continue;
    (*current)[axis] = g;
    AssignHinted(directions, hints, axis + 1, current, score + cosine, best, best_score);
    (*current)[axis] = -1;
  }
}

// The unused group with the largest key, -1 when none is left.
template <typename Key>
int BestUnused(const std::array<int, 3>& used, int count, Key key) {
  int best = -1;
  for (int g = 0; g < count; ++g) {
    if (std::find(used.begin(), used.end(), g) != used.end()) continue;
    if (best < 0 || key(g) > key(best)) best = g;
  }
  return best;
}

}  // namespace

AxisAssignment AssignAxes(const std::vector<VanishingPointGroup>& groups,
                          const Eigen::Vector2d& origin,
                          const std::array<std::optional<Eigen::Vector2d>, 3>& rough_directions) {
  std::vector<Eigen::Vector2d> directions;
  for (const VanishingPointGroup& group : groups) {
    directions.push_back(DirectionTowards(origin, group.point_h));
  }
  AxisAssignment out;
  std::array<int, 3> current{-1, -1, -1};
  double best_score = -1.0;
  AssignHinted(directions, rough_directions, 0, &current, 0.0, &out.group, &best_score);
  const int count = static_cast<int>(groups.size());
  const bool z_hinted = rough_directions[2].has_value();
  if (!z_hinted && out.group[2] < 0) {
    out.group[2] = BestUnused(out.group, count, [&](int g) { return std::abs(directions[g].y()); });
  }
  for (int axis : {0, 1}) {
    if (rough_directions[axis] || out.group[axis] >= 0) continue;
    out.group[axis] = BestUnused(out.group, count, [&](int g) { return groups[g].weight; });
  }
  for (int axis = 0; axis < 3; ++axis) {
    out.direction_at_origin[axis] = Eigen::Vector2d::Zero();
    if (out.group[axis] < 0) continue;
    Eigen::Vector2d direction = directions[out.group[axis]];
    const bool flip = rough_directions[axis] ? direction.dot(*rough_directions[axis]) < 0.0
                                             : axis == 2 && direction.y() > 0.0;  // z: up
    out.direction_at_origin[axis] = flip ? Eigen::Vector2d(-direction) : direction;
  }
  return out;
}

}  // namespace viewaware
