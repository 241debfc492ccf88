// LabelMe JSON, as written by the `labelme` tool, read and written losslessly: fields this
// project does not use (at the top level and in each shape) are kept and written back. The
// annotations of §3.1 (component silhouettes) and App. A.1 (the coordinate frame) live here.
//
// Conventions (DESIGN.md): `polygon` shapes are component silhouettes (label = component
// type, group_id = instance, null = 1; later shapes occlude earlier ones). The coordinate
// frame: `point` shapes `origin` and `up`, `line` shapes `axis_x|y|z` (first point to second
// = positive direction), optional `line` shapes `parallel_x|y|z` and optional `linestrip`
// shapes `circle_x|y|z` (points on the image of a circle in a plane perpendicular to that
// axis, e.g. a cup's rim; an extension of this project, see calibration.h). Coordinates follow
// the pixel convention of camera.h.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace viewaware {

struct LabelMeShape {
  std::string label;
  std::string shape_type = "polygon";  // polygon, point, line, rectangle, linestrip, ...
  std::vector<Eigen::Vector2d> points;
  std::optional<int> group_id;
  // Unknown fields, kept verbatim in their order.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

struct LabelMeDocument {
  std::string path;        // the file it was read from; "" when built in memory
  std::string image_path;  // relative to the JSON file
  std::string image_data;  // base64, "" when absent (null in the file)
  int image_width = 0;
  int image_height = 0;
  std::vector<LabelMeShape> shapes;
  // Unknown top-level fields (version, flags, ...), kept in their order.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();

  // imagePath resolved against the folder of `path`.
  std::string ResolvedImagePath() const;
};

// Parses LabelMe JSON text; `origin` (normally the file path) names it in errors, which
// point at the field, e.g. "chair.json: shapes[3].points: a polygon needs 3 points, got 2".
// Rejects binary data, a missing `shapes` array, and coordinates that CheckCoordinates
// rejects (against imageWidth / imageHeight when the file gives them).
LabelMeDocument ParseLabelMe(const std::string& json_text, const std::string& origin);
LabelMeDocument ReadLabelMe(const std::string& path);

// Serialises with the known fields in LabelMe's own order, then the kept unknown ones.
std::string LabelMeToJson(const LabelMeDocument& document);
void WriteLabelMe(const std::string& path, const LabelMeDocument& document);  // atomic

// Throws InputError naming the shape and point ("shapes[2].points[5]") when a coordinate is
// not finite, or (when width and height are known, > 0) lies beyond 100 image sizes
// (100 * max(width, height)) from the origin: no later stage sees nan, inf or overflow.
void CheckCoordinates(const LabelMeDocument& document, int width, int height);

// The image of a document: imageData when present, else the file at imagePath.
// Throws InputError naming the JSON file and `imagePath` / `imageData` on failure, when
// the decoded size disagrees with imageWidth / imageHeight, and when CheckCoordinates
// rejects a point against the image's size.
// With `pixels` false only the size is read (DecodeImageHeader: an Image without pixels),
// checked alike.
struct Image;
Image LoadLabelMeImage(const LabelMeDocument& document, bool pixels = true);

std::string Base64Encode(const std::string& bytes);
// Throws InputError(origin, "", reason) on characters outside the alphabet.
std::string Base64Decode(const std::string& text, const std::string& origin);

}  // namespace viewaware
