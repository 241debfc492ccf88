// Annotation assistance on a photo, for the annotate stage: a part's polygon from a box dragged
// over it (GrabCut), and the photo's line segments grouped by vanishing point, which propose
// parallel_x|y|z lines, the frame's axis directions and f. Not in the paper (its annotations of
// §3.1 and App. A.1 were drawn by hand); f^2 = -(v_i - c).(v_j - c) is DESIGN.md's.
//
// Conventions: image coordinates in pixels, camera.h's (origin at the top-left corner of the
// top-left pixel, pixel (c, r) centred at (c + 0.5, r + 0.5)). A homogeneous point (x, y, w) is
// the pixel (x / w, y / w); w = 0 is the point at infinity in the image direction (x, y).
// Returned ones have unit norm, sign arbitrary. Angles in degrees.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "viewaware/geometry.h"
#include "viewaware/image.h"

namespace viewaware {

// ---- Part outlines

struct Stroke {  // a brush stroke: the pixels whose centres lie within radius_px of the polyline
  std::vector<Eigen::Vector2d> points;  // one point: a dot
  double radius_px = 3.0;
};

struct OutlineOptions {
  int max_vertices = 24;                   // the polygon's vertex budget (>= 3)
  int iterations = 3;                      // GrabCut iterations (1..20)
  double context_fraction = 0.25;          // background context around the box, of its larger side
  int max_work_pixels = 60000;             // box + context above this are downscaled for GrabCut
  std::vector<Stroke> foreground_strokes;  // surely the part
  std::vector<Stroke> background_strokes;  // surely not the part
  // Pixels other parts already claim (1 channel, image-sized, non-zero = claimed; empty:
  // none), e.g. their visible regions (scene.h: PolygonMask, Component::visible_mask).
  Image claimed_mask;
  // Claimed pixels are background and left out of the colour models (another part's colours,
  // often of the same material, say nothing of what surrounds this one); false: probable
  // background, in the models (GrabCut's usual use), for claims that may cover this part.
  bool claimed_definite = true;

  bool IsValid(std::string* why) const;
};

struct OutlineResult {
  Polygon2d polygon;        // at most max_vertices vertices, SignedArea > 0; empty: none found
  int region_pixels = 0;    // pixels of the largest connected foreground region (full size)
  double tolerance_px = 0;  // the Douglas-Peucker tolerance that met the budget (full size)
  double work_scale = 1;    // GrabCut's resolution / the image's (1: not downscaled)
  std::string message;      // why polygon is empty, else ""
};

// GrabCut in `box` (the pixels whose centres it holds are probable foreground, a context ring
// around it background), then the largest 8-connected foreground region's outer boundary along
// the pixel edges, Douglas-Peucker with the smallest tolerance (>= 1 px) meeting the budget.
// Above max_work_pixels GrabCut runs on a downscaled copy and the boundary is scaled back (no
// full-size pass). A box reaching out of the image is clipped. Throws InputError("outline",
// FIELD, ...) for an empty image, an empty, non-finite or outside box, a box covering the
// image (no background to learn), a wrong-sized claimed_mask, invalid options.
OutlineResult OutlinePart(const Image& image, const Eigen::AlignedBox2d& box,
                          const OutlineOptions& options = {});

// The same boundary and simplification for a mask's largest region (1 channel, non-zero =
// in); empty for an empty mask. `tolerance_px` (may be null) receives the tolerance used.
Polygon2d MaskOutline(const Image& mask, int max_vertices = 24, double* tolerance_px = nullptr);

// ---- Line segments and vanishing points

struct LineSegment {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();  // pixels
  double length_px = 0.0;
  double support = 0.0;  // fit quality 0..1: the fraction of samples (1 per px) where the grey
                         // gradient is >= 8 per px and within 22.5 deg of its normal
  double weight = 0.0;   // length_px * support: its weight in the grouping
};

struct LineDetectionOptions {
  double min_length_fraction = 0.03;  // shortest segment, of the image diagonal
  int max_image_side = 1280;          // larger images are downscaled for the detector (LSD)
  double min_support = 0.5;           // segments with less support are dropped

  bool IsValid(std::string* why) const;
};

// LSD (cv::createLineSegmentDetector) on the grey image; longest first. Throws InputError
// ("lines", FIELD, ...) for an empty image or invalid options.
std::vector<LineSegment> DetectLineSegments(const Image& image,
                                            const LineDetectionOptions& options = {});

struct VanishingPointOptions {
  int max_groups = 3;                // groups returned (1..3)
  double inlier_distance_px = 1.0;   // a segment's end points off the line from its midpoint
                                     // to the point, at most
  int min_segments = 3;              // fewest inliers of a group
  bool prefer_orthogonal = true;     // first the mutually orthogonal points best supported
  int orthogonal_iterations = 2000;  // their hypotheses (two pairs of segments each)
  int ransac_iterations = 400;       // hypotheses (a pair of segments) per further group
  std::uint64_t seed = 1;            // RANSAC's random stream (same seed: same result)
  std::optional<Eigen::Vector2d> principal_point;  // default: the image centre
  std::optional<double> focal_px;                  // known f (then held, not estimated)
  double max_vanishing_distance = 8;  // f only when the two heaviest orthogonal points lie
                                      // within this times f (or the guess 1.2 x the larger
                                      // side, if smaller) of the centre
  double max_focal_sigma = 0.1;       // and f's relative standard deviation is at most this

  bool IsValid(std::string* why) const;
};

struct VanishingPointGroup {
  Eigen::Vector3d point_h = Eigen::Vector3d::UnitZ();  // homogeneous, unit norm
  std::vector<int> segments;     // its inliers: indices into the segments grouped
  double weight = 0.0;           // sum of the inliers' weights
  double rms_distance_px = 0.0;  // of the inliers' end points (as inlier_distance_px)
};

struct VanishingPoints {
  std::vector<VanishingPointGroup> groups;  // orthogonal ones, then others; heaviest first
  int orthogonal_groups = 0;                // the first 0, 2 or 3 groups are mutually orthogonal
  std::optional<double> focal_px;           // estimated with them, when well conditioned (above)
  double focal_relative_sigma = 0.0;        // f's standard deviation / f (first order), with f
  Eigen::Vector2d principal_point = Eigen::Vector2d::Zero();  // the one used
  std::string message;                                        // what was found, one line
};

// Groups segments of a width x height image by vanishing point: the mutually orthogonal points
// (with f, unless given) best supported by the segments' weights (RANSAC on pairs of segment
// pairs, then Levenberg-Marquardt on their three directions and f), then sequential RANSAC on
// the segments left, each group refined by weighted least squares. Throws
// InputError("vanishing points", FIELD, ...) for invalid options or size.
VanishingPoints GroupByVanishingPoint(const std::vector<LineSegment>& segments, int width,
                                      int height, const VanishingPointOptions& options = {});

// The unit image direction from `point` towards the vanishing point (an axis proposal at the
// frame's origin). A point at infinity has no side: its direction (x, y), either sign.
Eigen::Vector2d DirectionTowards(const Eigen::Vector2d& point, const Eigen::Vector3d& point_h);

struct AxisAssignment {
  std::array<int, 3> group{-1, -1, -1};  // x, y, z: an index into the groups, -1 = none
  std::array<Eigen::Vector2d, 3> direction_at_origin;  // unit; zero without a group
};

// Assigns groups to world x, y, z at the image point `origin`. Axes with a rough image
// direction (e.g. the user's drawn axis) take the groups best aligned with them (the largest
// sum of |cos| over all assignments; none beyond 45 deg) and point along them; then z without
// one takes the most vertical group left, pointing up the image; x, then y, without one take
// the heaviest left, pointing towards it.
AxisAssignment AssignAxes(const std::vector<VanishingPointGroup>& groups,
                          const Eigen::Vector2d& origin,
                          const std::array<std::optional<Eigen::Vector2d>, 3>& rough_directions);

}  // namespace viewaware
