#include "viewaware/scene.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "core/cv_bridge.h"
#include "core/mask_patch.h"
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "viewaware/color.h"  // LabFromRgb, RgbFromLab
#include "viewaware/errors.h"
#include "viewaware/json_text.h"
#include "viewaware/file_io.h"

namespace viewaware {

namespace {

using internal::MaskBounds;
using internal::MaskIn;
using internal::MatView;
using internal::Patch;
using internal::RasterisePolygon;

std::string ShapeField(int index) { return "shapes[" + std::to_string(index) + "]"; }

bool IsFrameLabel(const std::string& label) {
  return label == "origin" || label == "up" || label.rfind("axis_", 0) == 0 ||
         label.rfind("parallel_", 0) == 0 || label.rfind("circle_", 0) == 0;
}

// Axis index of "axis_x" / "parallel_y" style labels, or -1.
int AxisOfLabel(const std::string& label, const std::string& prefix) {
  if (label.size() != prefix.size() + 1 || label.compare(0, prefix.size(), prefix) != 0) return -1;
  const char axis = label.back();
  return axis >= 'x' && axis <= 'z' ? axis - 'x' : -1;
}

Segment2d ReadSegment(const LabelMeShape& shape, int index, const std::string& origin) {
  if (shape.shape_type != "line" && shape.shape_type != "linestrip") {
    throw InputError(origin, ShapeField(index) + ".shape_type",
                     "'" + shape.label + "' must be a line, got '" + shape.shape_type + "'");
  }
  if (shape.points.size() != 2) {
    throw InputError(
        origin, ShapeField(index) + ".points",
        "'" + shape.label + "' needs exactly 2 points, got " + std::to_string(shape.points.size()));
  }
  Segment2d segment{shape.points[0], shape.points[1]};
  if (segment.direction().norm() < 1e-6) {
    throw InputError(origin, ShapeField(index) + ".points",
                     "'" + shape.label + "' has zero length");
  }
  return segment;
}

// Points of a circle arc: a linestrip (or polygon, for a whole rim) of at least 5 points, the
// fewest that fix a conic.
std::vector<Eigen::Vector2d> ReadCircleArc(const LabelMeShape& shape, int index,
                                           const std::string& origin) {
  if (shape.shape_type != "linestrip" && shape.shape_type != "polygon") {
    throw InputError(origin, ShapeField(index) + ".shape_type",
                     "'" + shape.label + "' must be a linestrip of points along the circle, got '" +
                         shape.shape_type + "'");
  }
  if (shape.points.size() < 5) {
    throw InputError(origin, ShapeField(index) + ".points",
                     "'" + shape.label + "' needs at least 5 points on the circle, got " +
                         std::to_string(shape.points.size()));
  }
  return shape.points;
}

// The polygon of a shape: polygons as they are, rectangles as their four corners.
Polygon2d ShapePolygon(const LabelMeShape& shape, int index, const std::string& origin) {
  Polygon2d polygon = shape.points;
  if (shape.shape_type == "rectangle") {
    if (polygon.size() != 2) {
      throw InputError(origin, ShapeField(index) + ".points", "a rectangle needs 2 points");
    }
    const Eigen::Vector2d a = polygon[0], b = polygon[1];
    polygon = {a, {b.x(), a.y()}, b, {a.x(), b.y()}};
  }
  if (polygon.size() < 3) {
    throw InputError(origin, ShapeField(index) + ".points",
                     "polygon '" + shape.label + "' needs at least 3 points, got " +
                         std::to_string(polygon.size()));
  }
  if (std::abs(SignedArea(polygon)) < 1e-3) {
    throw InputError(origin, ShapeField(index) + ".points",
                     "polygon '" + shape.label + "' has zero area");
  }
  return polygon;
}

// The patch as an image-sized mask.
Image FullMask(const Patch& patch, int width, int height) {
  Image mask(width, height, 1, 0);
  if (!patch.roi.empty()) {
    cv::Mat target = MatView(mask)(patch.roi);
    patch.mask.copyTo(target);
  }
  return mask;
}

// Dominant colour by k-means with k = 2 (§3.1) in CIE L*a*b*, a perceptual space, on an even
// sample of at most SceneOptions::color_samples visible pixels (every stride-th in row order
// inside the visible mask's bounding box).
void ComputeMajorColor(const Image& image, const Patch& visible, const SceneOptions& options,
                       Component* component) {
  const int count = component->visible_pixel_count;
  const cv::Rect bounds = MaskBounds(visible);
  if (count == 0 || bounds.empty()) return;
  const int stride = std::max(1, (count + options.color_samples - 1) / options.color_samples);
  std::vector<cv::Vec3f> lab;
  std::vector<Eigen::Vector3d> rgb;
  int seen = 0;
  for (int y = bounds.y; y < bounds.y + bounds.height; ++y) {
    const std::uint8_t* row = visible.mask.ptr<std::uint8_t>(y - visible.roi.y) - visible.roi.x;
    for (int x = bounds.x; x < bounds.x + bounds.width; ++x) {
      if (!row[x] || seen++ % stride != 0) continue;
      const std::uint8_t* p = image.at(x, y);
      rgb.emplace_back(p[0], p[1], p[2]);
      const Eigen::Vector3d l = LabFromRgb(rgb.back() / 255.0);
      lab.emplace_back(float(l[0]), float(l[1]), float(l[2]));
    }
  }
  if (lab.size() < 2) {
    component->major_color_lab = {lab[0][0], lab[0][1], lab[0][2]};
    component->major_color_rgb = rgb[0];
    component->major_color_share = 1.0;
    return;
  }
  cv::Mat samples(static_cast<int>(lab.size()), 3, CV_32F, lab.data());
  cv::Mat labels, centres;
  cv::theRNG().state = 0x5eed;  // deterministic k-means++ seeding
  cv::kmeans(samples, 2, labels,
             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3),
             std::max(1, options.kmeans_attempts), cv::KMEANS_PP_CENTERS, centres);
  const int in_first = cv::countNonZero(labels == 0);
  const int dominant = in_first * 2 >= labels.rows ? 0 : 1;
  component->major_color_share =
      double(dominant == 0 ? in_first : labels.rows - in_first) / labels.rows;
  const Eigen::Vector3d centre(centres.at<float>(dominant, 0), centres.at<float>(dominant, 1),
                               centres.at<float>(dominant, 2));
  component->major_color_lab = centre;
  const Eigen::Vector3d centre_rgb = RgbFromLab(centre);
  for (int k = 0; k < 3; ++k) {
    component->major_color_rgb[k] = std::clamp(centre_rgb[k] * 255.0, 0.0, 255.0);
  }
}

}  // namespace

// Visible pixels within this distance of the component's occluded part are inpainted too:
// there the annotation's polygons and the photo's anti-aliased edges disagree by a pixel or
// two, so those pixels hold the occluder's colour, and inpainting drew it across the hole (a
// dark streak over a floor lamp's base where its pole stood, turned across the base by A_i).
constexpr int kOccluderBorderPx = 2;

// The component's pixels with its occluded part filled from its own visible pixels only:
// inside a margin around its bounding box, everything that is not visible, and the visible
// border along the occluded part, is inpainted, so the occluder's colours never bleed in.
Image ComponentTexture(const Image& image, const Component& component,
                       const SceneOptions& options) {
  Image texture(image.width, image.height, 3, 0);
  const cv::Rect bounds = MaskBounds(MatView(component.mask));
  if (bounds.empty()) return texture;
  const int margin = static_cast<int>(std::ceil(options.inpaint_radius_px)) + 2;
  const cv::Rect roi = (bounds + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) &
                       cv::Rect(0, 0, image.width, image.height);
  const cv::Mat source = MatView(image)(roi);
  const cv::Mat visible = MatView(component.visible_mask)(roi);
  const cv::Mat mask = MatView(component.mask)(roi);
  cv::Mat filled;
  const bool occluded = component.visible_pixel_count < component.pixel_count;
  if (options.inpaint_occluded && occluded && component.visible_pixel_count > 0) {
    cv::Mat unknown, occluded_part, border;
    cv::bitwise_not(visible, unknown);
    cv::bitwise_and(mask, unknown, occluded_part);
    const cv::Mat disk = cv::getStructuringElement(
        cv::MORPH_ELLIPSE, cv::Size(2 * kOccluderBorderPx + 1, 2 * kOccluderBorderPx + 1));
    cv::dilate(occluded_part, border, disk);
    cv::bitwise_or(unknown, border, border);
    // Keep the plain hole when the border would leave nothing to inpaint from.
    if (cv::countNonZero(border) < border.rows * border.cols) unknown = border;
    cv::inpaint(source, unknown, filled, options.inpaint_radius_px, cv::INPAINT_TELEA);
  } else {
    filled = source;
  }
  cv::Mat target = MatView(texture)(roi);
  filled.copyTo(target, mask);
  return texture;
}

namespace {

// Edges of G: components whose silhouettes touch or overlap within the tolerance, with
// contact samples along the boundary stretch where they meet.
void BuildContactGraph(const SceneOptions& options, const std::vector<Patch>& masks,
                       ImageObject* object) {
  const int n = static_cast<int>(object->components.size());
  const int radius = std::max(1, static_cast<int>(std::ceil(options.contact_tolerance_px)));
  const cv::Mat disk =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  const int width = object->image.width, height = object->image.height;
  // Each mask grown by the tolerance, inside its bounding box widened by the radius (the
  // only place it can grow into): grown[i] covers roi[i] of the image.
  std::vector<cv::Mat> grown(n);
  std::vector<cv::Rect> bounds(n), roi(n);
  for (int i = 0; i < n; ++i) {
    bounds[i] = MaskBounds(masks[i]);
    bounds[i] = (bounds[i] + cv::Size(2 * radius, 2 * radius) - cv::Point(radius, radius));
    roi[i] = bounds[i] & cv::Rect(0, 0, width, height);
    cv::dilate(MaskIn(masks[i], roi[i]), grown[i], disk);
  }
  auto inside = [&](int i, const Eigen::Vector2d& p) {
    const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
    return roi[i].contains(cv::Point(x, y)) &&
           grown[i].at<std::uint8_t>(y - roi[i].y, x - roi[i].x) != 0;
  };
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const cv::Rect common = bounds[a] & bounds[b];
      if (common.empty()) continue;
      const cv::Rect clipped = common & cv::Rect(0, 0, width, height);
      if (clipped.empty()) continue;
      cv::Mat touching;
      cv::bitwise_and(grown[a](clipped - roi[a].tl()), MaskIn(masks[b], clipped), touching);
      const int overlap = cv::countNonZero(touching);
      if (overlap == 0) continue;
      ContactEdge edge;
      edge.a = a;
      edge.b = b;
      edge.overlap_pixels = overlap;
      // Dense boundary samples (~1 px apart) of each silhouette near the other one.
      std::vector<Eigen::Vector2d> shared;
      for (const auto& [self, other] : {std::pair{a, b}, std::pair{b, a}}) {
        const Polygon2d& outline = object->components[self].silhouette;
        const int dense = std::max(8, static_cast<int>(Perimeter(outline)));
        for (const Eigen::Vector2d& p : SampleBoundary(outline, dense)) {
          if (inside(other, p)) shared.push_back(p);
        }
      }
      if (shared.empty()) {  // one silhouette inside the other: use the overlap's centre
        const cv::Moments m = cv::moments(touching, true);
        if (m.m00 > 0) {
          shared.emplace_back(clipped.x + m.m10 / m.m00 + 0.5, clipped.y + m.m01 / m.m00 + 0.5);
        }
      }
      const int keep = std::min<int>(options.contact_samples, shared.size());
      for (int k = 0; k < keep; ++k) {
        edge.contact_points.push_back(shared[(static_cast<size_t>(k) * shared.size()) / keep]);
      }
      object->edges.push_back(std::move(edge));
    }
  }
}

// A polygon (or rectangle) shape as every command reads it: its polygon (ShapePolygon's
// checks), its mask and pixel count (at least options.min_polygon_pixels); a warning when it
// reaches outside the image. Nothing for other shapes (a warning unless they are part of the
// frame).
struct CheckedPolygon {
  Polygon2d polygon;
  Patch mask;
  int pixels = 0;
};

template <typename Warn>
std::optional<CheckedPolygon> ReadPolygonShape(const LabelMeDocument& document, int i,
                                               const Image& image, const SceneOptions& options,
                                               const Warn& warn) {
  const std::string& origin = document.path;
  const LabelMeShape& shape = document.shapes[i];
  if (shape.shape_type != "polygon" && shape.shape_type != "rectangle") {
    if (!IsFrameLabel(shape.label)) {
      warn(ShapeField(i) + ": " + shape.shape_type + " '" + shape.label +
           "' is not part of the coordinate frame; ignored");
    }
    return std::nullopt;
  }
  if (IsFrameLabel(shape.label)) {
    throw InputError(origin, ShapeField(i) + ".shape_type",
                     "'" + shape.label + "' is a frame label but the shape is a polygon");
  }
  CheckedPolygon checked;
  checked.polygon = ShapePolygon(shape, i, origin);
  for (const Eigen::Vector2d& p : checked.polygon) {
    if (p.x() < -0.5 || p.y() < -0.5 || p.x() > image.width + 0.5 || p.y() > image.height + 0.5) {
      warn(ShapeField(i) + ": polygon '" + shape.label + "' reaches outside the " +
           std::to_string(image.width) + "x" + std::to_string(image.height) + " image; clipped");
      break;
    }
  }
  checked.mask = RasterisePolygon(checked.polygon, image.width, image.height);
  checked.pixels = checked.mask.roi.empty() ? 0 : cv::countNonZero(checked.mask.mask);
  if (checked.pixels < options.min_polygon_pixels) {
    throw InputError(origin, ShapeField(i) + ".points",
                     "polygon '" + shape.label + "' covers " + std::to_string(checked.pixels) +
                         " pixels (fewer than " + std::to_string(options.min_polygon_pixels) +
                         ")");
  }
  return checked;
}

// An RGB image, or (unless `pixels`) only the size of one.
void CheckImage(const std::string& origin, const Image& image, bool pixels) {
  const size_t size = static_cast<size_t>(std::max(0, image.width)) * std::max(0, image.height) * 3;
  const bool has_pixels = size > 0 && image.pixels.size() == size;
  if (size == 0 || image.channels != 3 || !(has_pixels || (!pixels && image.pixels.empty()))) {
    throw InputError(origin, "imagePath", "the image is empty or not RGB");
  }
}

}  // namespace

std::string Component::name() const { return type + "#" + std::to_string(instance); }

int ImageObject::FindComponent(const std::string& component_name) const {
  for (size_t i = 0; i < components.size(); ++i) {
    if (components[i].name() == component_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> ImageObject::Neighbours(int component) const {
  std::vector<int> neighbours;
  for (const ContactEdge& edge : edges) {
    if (edge.a == component) neighbours.push_back(edge.b);
    if (edge.b == component) neighbours.push_back(edge.a);
  }
  return neighbours;
}

bool SceneOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (!(contact_tolerance_px >= 0.0 && contact_tolerance_px <= 50.0)) {
    return fail("contact_tolerance_px must be in [0, 50]");
  }
  if (contact_samples < 1) return fail("contact_samples must be at least 1");
  if (!(inpaint_radius_px > 0.0 && inpaint_radius_px <= 50.0)) {
    return fail("inpaint_radius_px must be in (0, 50]");
  }
  if (kmeans_attempts < 1) return fail("kmeans_attempts must be at least 1");
  if (color_samples < 2) return fail("color_samples must be at least 2");
  if (min_polygon_pixels < 1) return fail("min_polygon_pixels must be at least 1");
  if (build_textures && !build_masks) return fail("build_textures needs build_masks");
  return true;
}

SceneOptions SceneOptions::GeometryOnly() {
  SceneOptions options;
  options.build_masks = false;
  options.build_colors = false;
  return options;
}

CoordinateFrame ExtractCoordinateFrame(const LabelMeDocument& document) {
  const std::string& origin_name = document.path;
  CoordinateFrame frame;
  int origin_shape = -1, up_shape = -1;
  std::array<int, 3> axis_shape = {-1, -1, -1};
  for (int i = 0; i < static_cast<int>(document.shapes.size()); ++i) {
    const LabelMeShape& shape = document.shapes[i];
    if (shape.label == "origin" || shape.label == "up") {
      int& seen = shape.label == "origin" ? origin_shape : up_shape;
      if (seen >= 0) {
        throw InputError(
            origin_name, ShapeField(i),
            "a second '" + shape.label + "' point (the first is " + ShapeField(seen) + ")");
      }
      if (shape.shape_type != "point" || shape.points.size() != 1) {
        throw InputError(origin_name, ShapeField(i),
                         "'" + shape.label + "' must be a point with exactly one coordinate");
      }
      seen = i;
      (shape.label == "origin" ? frame.origin : frame.up) = shape.points[0];
    } else if (const int axis = AxisOfLabel(shape.label, "axis_"); axis >= 0) {
      if (axis_shape[axis] >= 0) {
        throw InputError(origin_name, ShapeField(i),
                         "a second '" + shape.label + "' line (the first is " +
                             ShapeField(axis_shape[axis]) + ")");
      }
      axis_shape[axis] = i;
      frame.axes[axis] = ReadSegment(shape, i, origin_name);
    } else if (const int parallel = AxisOfLabel(shape.label, "parallel_"); parallel >= 0) {
      frame.parallel[parallel].push_back(ReadSegment(shape, i, origin_name));
    } else if (const int circle = AxisOfLabel(shape.label, "circle_"); circle >= 0) {
      frame.circles[circle].push_back(ReadCircleArc(shape, i, origin_name));
    }
  }
  // A file without any frame shape (e.g. one `viewaware import` wrote): one message that says
  // what to do; a partial frame is named shape by shape below.
  if (origin_shape < 0 && up_shape < 0 &&
      std::all_of(axis_shape.begin(), axis_shape.end(), [](int shape) { return shape < 0; })) {
    throw InputError(origin_name, "",
                     "no coordinate frame: add one in the workbench (origin, axes, up)");
  }
  const char* const kMissing =
      "the coordinate frame is missing (DESIGN.md: 'origin' and "
      "'up' points, 'axis_x|y|z' lines)";
  if (origin_shape < 0)
    throw InputError(origin_name, "shapes", std::string("no 'origin' point: ") + kMissing);
  if (up_shape < 0)
    throw InputError(origin_name, "shapes", std::string("no 'up' point: ") + kMissing);
  for (int axis = 0; axis < 3; ++axis) {
    if (axis_shape[axis] < 0) {
      throw InputError(origin_name, "shapes",
                       std::string("no 'axis_") + char('x' + axis) + "' line: " + kMissing);
    }
  }
  if ((frame.up - frame.origin).norm() < 1e-6) {
    throw InputError(origin_name, ShapeField(up_shape), "'up' lies on 'origin'");
  }
  return frame;
}

ImageObject BuildImageObject(const LabelMeDocument& document, const Image& image,
                             const CategorySpec& spec, const SceneOptions& options,
                             std::vector<std::string>* warnings) {
  return BuildImageObject(document, Image(image), spec, options, warnings);
}

ImageObject BuildImageObject(const LabelMeDocument& document, Image&& image_in,
                             const CategorySpec& spec, const SceneOptions& options,
                             std::vector<std::string>* warnings) {
  const std::string& origin = document.path;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(origin, "options", why);
  CheckImage(origin, image_in, options.NeedsPixels());
  auto warn = [&](const std::string& text) {
    if (warnings) warnings->push_back(FormatInputError(origin, "", text));
  };

  ImageObject object;
  object.source_path = document.path;
  object.category = spec.name;
  object.image = std::move(image_in);
  const Image& image = object.image;
  object.frame = ExtractCoordinateFrame(document);

  // Paint order: every polygon occludes the ones before it, known type or not.
  struct Painted {
    Patch mask;
    int component;  // its index in object.components, -1 for a shape that only occludes
  };
  std::vector<Painted> painted;
  std::map<std::string, int> first_shape_of_name;
  for (int i = 0; i < static_cast<int>(document.shapes.size()); ++i) {
    const LabelMeShape& shape = document.shapes[i];
    std::optional<CheckedPolygon> checked = ReadPolygonShape(document, i, image, options, warn);
    if (!checked) continue;
    const ComponentType* type = spec.FindType(shape.label);
    if (!type) {
      if (shape.label != kOccluderLabel) {
        warn(ShapeField(i) + ": label '" + shape.label + "' is not a type of category '" +
             spec.name + "'; it only occludes (label it '" + kOccluderLabel + "' to say so)");
      }
      painted.push_back({std::move(checked->mask), -1});
      continue;
    }
    Component component;
    component.type = shape.label;
    component.instance = shape.group_id.value_or(1);
    component.shape_index = i;
    component.silhouette = std::move(checked->polygon);
    component.pixel_count = checked->pixels;
    const std::string name = component.name();
    if (const auto it = first_shape_of_name.find(name); it != first_shape_of_name.end()) {
      throw InputError(origin, ShapeField(i) + ".group_id",
                       "component '" + name + "' is already " + ShapeField(it->second) +
                           " (give each instance its own group_id)");
    }
    first_shape_of_name[name] = i;
    if (type->max_instances > 0 && component.instance > type->max_instances) {
      warn(ShapeField(i) + ": '" + name + "' exceeds max_instances " +
           std::to_string(type->max_instances) + " of type '" + type->name + "'");
    }
    painted.push_back({std::move(checked->mask), static_cast<int>(object.components.size())});
    object.components.push_back(std::move(component));
  }
  if (object.components.empty()) {
    throw InputError(origin, "shapes", "no component polygons of category '" + spec.name + "'");
  }

  // Visible masks: each component's minus every shape painted after it (where their
  // bounding boxes meet); last to first, as the warnings have always come.
  const int n = static_cast<int>(object.components.size());
  std::vector<Patch> masks(n), visible(n);
  for (size_t k = painted.size(); k-- > 0;) {
    const int c = painted[k].component;
    if (c < 0) continue;
    Component& component = object.components[c];
    masks[c] = painted[k].mask;
    visible[c] = {masks[c].roi, masks[c].mask.clone()};
    for (size_t later = k + 1; later < painted.size(); ++later) {
      const Patch& cover = painted[later].mask;
      const cv::Rect common = visible[c].roi & cover.roi;
      if (common.empty()) continue;
      visible[c].mask(common - visible[c].roi.tl()).setTo(0, cover.mask(common - cover.roi.tl()));
    }
    component.visible_pixel_count = cv::countNonZero(visible[c].mask);
    if (component.visible_pixel_count == 0) {
      warn(ShapeField(component.shape_index) + ": '" + component.name() +
           "' is fully occluded by later shapes");
    }
  }

  for (int c = 0; c < n; ++c) {
    Component& component = object.components[c];
    if (options.build_colors) ComputeMajorColor(image, visible[c], options, &component);
    if (options.build_masks) {
      component.mask = FullMask(masks[c], image.width, image.height);
      component.visible_mask = FullMask(visible[c], image.width, image.height);
    }
    if (options.build_textures) component.texture = ComponentTexture(image, component, options);
  }
  BuildContactGraph(options, masks, &object);
  return object;
}

std::vector<Polygon2d> ReadAnnotationPolygons(const LabelMeDocument& document,
                                              const Image& image, const SceneOptions& options,
                                              std::vector<std::string>* warnings) {
  CheckImage(document.path, image, /*pixels=*/false);
  auto warn = [&](const std::string& text) {
    if (warnings) warnings->push_back(FormatInputError(document.path, "", text));
  };
  std::vector<Polygon2d> polygons;
  for (int i = 0; i < static_cast<int>(document.shapes.size()); ++i) {
    if (auto checked = ReadPolygonShape(document, i, image, options, warn)) {
      polygons.push_back(std::move(checked->polygon));
    }
  }
  return polygons;
}

Image PolygonMask(const Polygon2d& polygon, int width, int height) {
  if (polygon.empty() || width <= 0 || height <= 0) {
    return Image(std::max(0, width), std::max(0, height), 1, 0);
  }
  return FullMask(RasterisePolygon(polygon, width, height), width, height);
}

ImageObject LoadImageObject(const std::string& labelme_path, const CategorySpec& spec,
                            const SceneOptions& options, std::vector<std::string>* warnings) {
  const LabelMeDocument document = ReadLabelMe(labelme_path);
  return BuildImageObject(document, LoadLabelMeImage(document, options.NeedsPixels()), spec,
                          options, warnings);
}

CategorySpec ResolveCategory(const std::string& labelme_path, const std::string& override_name) {
  if (!override_name.empty()) return LoadCategorySpec(override_name);
  const std::filesystem::path spec_path =
      std::filesystem::path(labelme_path).parent_path() / "category.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(spec_path, ec)) {
    throw InputError(labelme_path, "category",
                     "unknown category: no category.json beside the file and no --category");
  }
  const std::string text = ReadFileToString(spec_path.string());
  const nlohmann::json root = ParseJsonText(text, spec_path.string());
  if (root.is_object() && root.size() == 1 && root.contains("category") &&
      root["category"].is_string()) {
    try {
      return LoadCategorySpec(root["category"].get<std::string>());
    } catch (const InputError& e) {
      throw InputError(spec_path.string(), "category", e.reason());
    }
  }
  return ParseCategorySpec(text, spec_path.string());
}

}  // namespace viewaware
