// Measurements of the annotation assistance (viewaware/assist.h) on the built-in demo against
// its truth, shared by tests/demo/assist_demo_test.cpp (which asserts on them) and
// tests/bench/assist_report.cpp (which prints them). No doctest here.
//
// Outline truth: a component's visible region, Component::visible_mask (its LabelMe polygon's
// pixels minus those of the polygons painted after it). The demo's polygons trace the boundary
// pixels' centres of each part's full render, so this truth runs about half a pixel inside
// the rendered part on every side; OutlinePart follows the pixel edges.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "solver/assist/assist_test_images.h"
#include <Eigen/Geometry>

#include "viewaware/assist.h"
#include "viewaware/camera.h"
#include "viewaware/demo.h"
#include "viewaware/image.h"
#include "viewaware/scene.h"

namespace viewaware::assist_measure {

struct DemoView {
  std::string category, stem;
  Image image;         // RGB
  ImageObject object;  // with masks (Component::visible_mask), no colours
  DemoTruth truth;
};

// Generates `count` images per category with `seed` into `dir` and loads them.
inline std::vector<DemoView> LoadDemoViews(const std::string& dir, std::uint64_t seed, int count) {
  DemoOptions options;
  options.seed = seed;
  options.count = count;
  std::vector<DemoView> views;
  for (const DemoFileSummary& file : GenerateDemoDataset(options, dir)) {
    const std::string stem = dir + "/" + file.category + "/" + file.stem;
    SceneOptions scene;
    scene.build_colors = false;
    DemoView view;
    view.category = file.category;
    view.stem = file.stem;
    view.object =
        LoadImageObject(stem + ".json", ResolveCategory(stem + ".json", ""), scene, nullptr);
    view.image = ReadImage(stem + ".png");
    view.truth = ReadDemoTruth(stem + ".truth.json");
    views.push_back(std::move(view));
  }
  return views;
}

inline double Milliseconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

// ---------------------------------------------------------------------------------------------
// Outlines

// The polygon's bounding box grown by margin_px on every side: the box a user drags.
inline Eigen::AlignedBox2d BoxAround(const Polygon2d& polygon, double margin_px) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : polygon) box.extend(p);
  return Eigen::AlignedBox2d(box.min().array() - margin_px, box.max().array() + margin_px);
}

// What the other parts claim (OutlineOptions::claimed_mask) when a part is outlined. Parts
// are outlined front to back (the reverse of the LabelMe paint order), as a user would: the
// parts in front are whole.
enum class Claimed {
  kNothing,        // a plain box
  kEarlierTrue,    // the earlier parts' true visible regions (each outline corrected by hand)
  kEarlierOutput,  // the earlier parts' outlines as OutlinePart gave them (none corrected)
  kOthersTrue,     // every other part's true visible region (the last part outlined)
};
inline const char* ToString(Claimed claimed) {
  switch (claimed) {
    case Claimed::kNothing:
      return "plain box, nothing claimed";
    case Claimed::kEarlierTrue:
      return "front to back, earlier parts' true regions claimed";
    case Claimed::kEarlierOutput:
      return "front to back, earlier outlines (uncorrected) claimed";
    case Claimed::kOthersTrue:
      return "every other part's true region claimed";
  }
  return "";
}

struct OutlineScore {
  std::string category, component;
  double iou = 0.0;
  double ceiling_iou = 0.0;  // MaskOutline of the truth itself: what the vertex budget allows
  double milliseconds = 0.0;
  int visible_pixels = 0;
  int vertices = 0;
};

inline void AddMask(const Image& mask, Image* into) {
  for (size_t i = 0; i < mask.pixels.size(); ++i) into->pixels[i] |= mask.pixels[i];
}

inline Image ClaimedMask(const DemoView& view, Claimed claimed, int part, const Image& outlined) {
  const auto& components = view.object.components;
  Image mask(view.image.width, view.image.height, 1, 0);
  for (int j = 0; j < static_cast<int>(components.size()); ++j) {
    const bool earlier = j > part;  // outlined front to back: the later-painted ones first
    if ((claimed == Claimed::kEarlierTrue && earlier) ||
        (claimed == Claimed::kOthersTrue && j != part)) {
      AddMask(components[j].visible_mask, &mask);
    }
  }
  if (claimed == Claimed::kEarlierOutput) AddMask(outlined, &mask);
  return mask;
}

inline std::vector<OutlineScore> MeasureOutlines(const DemoView& view, Claimed claimed,
                                                 double margin_px, OutlineOptions options = {}) {
  const auto& components = view.object.components;
  const int width = view.image.width, height = view.image.height;
  std::vector<OutlineScore> scores;
  Image outlined(width, height, 1, 0);  // the outlines so far
  for (int k = static_cast<int>(components.size()) - 1; k >= 0; --k) {
    const Component& part = components[k];
    if (part.visible_pixel_count == 0) continue;
    options.claimed_mask =
        claimed == Claimed::kNothing ? Image() : ClaimedMask(view, claimed, k, outlined);
    const auto start = std::chrono::steady_clock::now();
    const OutlineResult result =
        OutlinePart(view.image, BoxAround(part.silhouette, margin_px), options);
    OutlineScore score;
    score.milliseconds = Milliseconds(start);
    score.category = view.category;
    score.component = part.type;
    score.visible_pixels = part.visible_pixel_count;
    score.vertices = static_cast<int>(result.polygon.size());
    score.ceiling_iou = testing::MaskIoU(
        PolygonMask(MaskOutline(part.visible_mask, options.max_vertices), width, height),
        part.visible_mask);
    if (!result.polygon.empty()) {
      const Image mask = PolygonMask(result.polygon, width, height);
      score.iou = testing::MaskIoU(mask, part.visible_mask);
      AddMask(mask, &outlined);
    }
    scores.push_back(score);
  }
  return scores;
}

// ---------------------------------------------------------------------------------------------
// Vanishing points

// The angle (degrees) between the camera-frame direction of a vanishing point, through the true
// K, and the true direction of world axis `axis` (R e_axis); both lines, so 0..90.
inline double AxisAngleDeg(const Camera& camera, const Eigen::Vector3d& point_h, int axis) {
  return testing::VanishingAngleDeg(camera, point_h, testing::TrueVanishingPoint(camera, axis));
}

struct VanishingScore {
  std::string category;
  std::array<double, 3> error_deg{};     // per world axis: the nearest returned group's angle
  std::array<bool, 3> visible{};         // its lines show: the generator annotated two or more
  std::array<int, 3> group{-1, -1, -1};  // that group
  int segments = 0;
  int orthogonal_groups = 0;
  std::optional<double> focal_px;
  double focal_sigma = 0.0;  // VanishingPoints::focal_relative_sigma
  double true_focal_px = 0.0;
  double milliseconds = 0.0;  // detection + grouping
};

inline VanishingScore MeasureVanishing(const DemoView& view,
                                       const VanishingPointOptions& options = {}) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<LineSegment> segments = DetectLineSegments(view.image);
  const VanishingPoints found =
      GroupByVanishingPoint(segments, view.image.width, view.image.height, options);
  VanishingScore score;
  score.milliseconds = Milliseconds(start);
  score.category = view.category;
  score.segments = static_cast<int>(segments.size());
  score.orthogonal_groups = found.orthogonal_groups;
  score.focal_px = found.focal_px;
  score.focal_sigma = found.focal_relative_sigma;
  score.true_focal_px = view.truth.camera.focal;
  for (int axis = 0; axis < 3; ++axis) {
    score.visible[axis] = view.object.frame.parallel[axis].size() >= 2;
    score.error_deg[axis] = 90.0;
    for (size_t g = 0; g < found.groups.size(); ++g) {
      const double angle = AxisAngleDeg(view.truth.camera, found.groups[g].point_h, axis);
      if (angle < score.error_deg[axis]) {
        score.error_deg[axis] = angle;
        score.group[axis] = static_cast<int>(g);
      }
    }
  }
  return score;
}

}  // namespace viewaware::assist_measure
