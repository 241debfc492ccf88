// The image object of §3.1: the graph G = {V, E}. Each node is a component
// C_i = {X_i, S_i, mc, P_i} (pixels, silhouette, major colour, cuboid proxy); an edge joins
// two components whose silhouettes touch or overlap in the image and stores contact sample
// points along the shared boundary. The camera and the coordinate-frame annotation belong to
// the image object.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "viewaware/camera.h"
#include "viewaware/category.h"
#include "viewaware/geometry.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"

namespace viewaware {

struct Segment2d {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  Eigen::Vector2d direction() const { return to - from; }
};

// The annotated coordinate frame (App. A.1 inputs), the optional parallel lines and the
// optional circle arcs.
struct CoordinateFrame {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // image of world (0, 0, 0)
  Eigen::Vector2d up = Eigen::Vector2d::Zero();      // image of world (0, 0, 1)
  std::array<Segment2d, 3> axes;                     // x, y, z: from -> to = positive
  std::array<std::vector<Segment2d>, 3> parallel;    // images of lines parallel to x, y, z
  // Points on the image of one scene circle each (a rim, a base), the circle in a plane
  // perpendicular to x, y, z (`circle_x|y|z` linestrips, at least 5 points).
  std::array<std::vector<std::vector<Eigen::Vector2d>>, 3> circles;
};

struct Component {
  std::string type;      // a type of the category spec, e.g. "front_leg"
  int instance = 1;      // LabelMe group_id
  int shape_index = -1;  // index of its polygon in the LabelMe shapes
  Polygon2d silhouette;  // S_i, image pixels
  Image mask;            // X_i: 1 channel, image-sized, 255 inside the silhouette; empty
                         // unless SceneOptions::build_masks
  Image visible_mask;    // X_i minus what later shapes cover (as mask)
  int pixel_count = 0;
  int visible_pixel_count = 0;
  Image texture;  // RGB, image-sized: the component's pixels, occluded ones inpainted,
                  // black outside the mask; empty unless SceneOptions::build_textures
                  // (ComponentTexture computes it on demand)
  // Zero (share 0) unless SceneOptions::build_colors.
  Eigen::Vector3d major_color_rgb = Eigen::Vector3d::Zero();  // mc, 0..255
  Eigen::Vector3d major_color_lab = Eigen::Vector3d::Zero();  // CIE L*a*b*
  double major_color_share = 0.0;  // fraction of visible pixels in the dominant cluster
  std::optional<Cuboid> proxy;     // P_i, filled by proxy fitting
  ProxyShape proxy_shape = ProxyShape::kBox;  // the solid P_i bounds (ProxyInit::shape)

  std::string name() const;  // "type#instance"
};

struct ContactEdge {
  int a = -1, b = -1;                           // component indices, a < b
  std::vector<Eigen::Vector2d> contact_points;  // samples along the shared boundary
  int overlap_pixels = 0;                       // pixels of mask a within tolerance of mask b
};

struct ImageObject {
  std::string source_path;  // the LabelMe file
  std::string category;
  Image image;  // RGB; only its size (no pixels) when built without SceneOptions::NeedsPixels
  CoordinateFrame frame;
  std::vector<Component> components;  // in LabelMe paint order
  std::vector<ContactEdge> edges;
  std::optional<Camera> camera;  // filled by calibration

  int FindComponent(const std::string& name) const;  // -1 when absent
  std::vector<int> Neighbours(int component) const;
};

struct SceneOptions {
  double contact_tolerance_px = 2.0;  // masks closer than this touch (pixels)
  int contact_samples = 16;           // contact sample points per edge (at most)
  // What is built besides the geometry (silhouettes, pixel counts, the contact graph, all
  // computed at each polygon's bounding box): a consumer that needs only the geometry
  // (calibration, proxy fitting, the evaluation) clears build_masks and build_colors, and
  // then LoadImageObject reads only the image's size (ImageObject::image has no pixels).
  bool build_masks = true;            // Component::mask and visible_mask (image-sized)
  bool build_colors = true;           // Component::major_color_* (needs the pixels)
  bool build_textures = false;        // fill Component::texture (costly: an inpaint per part;
                                      // needs the pixels and build_masks)
  bool inpaint_occluded = true;       // fill occluded texture pixels (OpenCV photo::inpaint)
  double inpaint_radius_px = 3.0;
  int kmeans_attempts = 3;     // k-means restarts for the major colour (k = 2)
  int color_samples = 2000;   // visible pixels (at most, evenly spread) clustered for it
  int min_polygon_pixels = 4;  // a silhouette covering fewer pixels is an error

  bool IsValid(std::string* why) const;
  bool NeedsPixels() const { return build_colors || build_textures; }
  // The options of a consumer of the geometry only (build_masks and build_colors off).
  static SceneOptions GeometryOnly();
};

// The label of a polygon that is no component but hides part of one (a table leg in front of a
// chair, a hand on a mug): it only occludes, as any label outside the category does, but
// without a warning.
constexpr char kOccluderLabel[] = "occluder";

// The coordinate frame of a document. Throws InputError naming the missing or malformed
// shape (e.g. "chair.json: shapes: no 'origin' point: the coordinate frame is missing").
CoordinateFrame ExtractCoordinateFrame(const LabelMeDocument& document);

// Builds G from a LabelMe document and its image. Appends a line per oddity to `warnings`
// (may be null): a label not in the spec (kOccluderLabel aside), an instance above max_instances, a component
// fully occluded. Throws InputError for degenerate polygons, a missing frame, a missing image.
// `image` may be only a size (no pixels) when !options.NeedsPixels(). The rvalue overload
// moves the image into the object instead of copying it.
ImageObject BuildImageObject(const LabelMeDocument& document, const Image& image,
                             const CategorySpec& spec, const SceneOptions& options,
                             std::vector<std::string>* warnings);
ImageObject BuildImageObject(const LabelMeDocument& document, Image&& image,
                             const CategorySpec& spec, const SceneOptions& options,
                             std::vector<std::string>* warnings);

// Component::texture of `component` of an object built from `image`: its pixels, the
// occluded ones and the visible ones within 2 px of them (where polygon and photo disagree,
// the occluder's colour) inpainted from its own other visible pixels, black outside its mask.
Image ComponentTexture(const Image& image, const Component& component,
                       const SceneOptions& options);

// Every polygon and rectangle shape of a document (not only the category's components),
// read and checked exactly as BuildImageObject checks its components' (at least 3 points,
// non-zero area, at least options.min_polygon_pixels pixels in the image; warnings the
// same): for a command that needs silhouettes without a category (`calibrate`).
std::vector<Polygon2d> ReadAnnotationPolygons(const LabelMeDocument& document,
                                              const Image& image, const SceneOptions& options,
                                              std::vector<std::string>* warnings);

// A polygon's pixels as a width x height mask (1 channel, 255 inside), by the rule of
// Component::mask: a pixel is inside when its centre is (even-odd rule, camera.h's pixel
// convention), so abutting polygons share no pixel. Parts outside the image are clipped.
Image PolygonMask(const Polygon2d& polygon, int width, int height);

// ReadLabelMe + LoadLabelMeImage (its size only unless options.NeedsPixels()) +
// BuildImageObject.
ImageObject LoadImageObject(const std::string& labelme_path, const CategorySpec& spec,
                            const SceneOptions& options, std::vector<std::string>* warnings);

// The category of an annotation: `override_name` when not empty, else category.json in the
// annotation's folder ({"category": NAME} or a full spec), else an InputError saying so.
CategorySpec ResolveCategory(const std::string& labelme_path, const std::string& override_name);

}  // namespace viewaware
