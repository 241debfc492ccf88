#include "viewaware/labelme.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "viewaware/errors.h"
#include "viewaware/json_text.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"

namespace viewaware {

namespace {

using json = nlohmann::ordered_json;

// Fields of a shape and of the document that this project reads and writes itself; every
// other field is kept in `extra`.
const char* const kShapeFields[] = {"label", "points", "group_id", "shape_type"};
const char* const kDocumentFields[] = {"shapes", "imagePath", "imageData", "imageHeight",
                                       "imageWidth"};

template <size_t N>
bool IsKnown(const std::string& key, const char* const (&fields)[N]) {
  for (const char* field : fields) {
    if (key == field) return true;
  }
  return false;
}

std::string ShapeField(size_t index, const std::string& field) {
  return "shapes[" + std::to_string(index) + "]" + (field.empty() ? "" : "." + field);
}

std::string PointField(size_t shape, size_t point) {
  return ShapeField(shape, "points[" + std::to_string(point) + "]");
}

// Coordinates farther than this many image sizes from the image are typos or overflow, not
// annotations (their areas and projections would lose every digit).
constexpr double kMaxImageSizes = 100.0;

// The reason for a coordinate that is not a finite number, in every place that finds one.
std::string NotFiniteReason(const std::string& label) {
  return (label.empty() ? std::string() : "'" + label + "': ") +
         "a coordinate is not a finite number";
}

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

// The first byte offset where `text` is not UTF-8 text (a NUL or an invalid sequence), or
// npos. JSON text is UTF-8; anything else is a binary file given by mistake.
size_t FirstBinaryByte(const std::string& text) {
  for (size_t i = 0; i < text.size();) {
    const size_t length = Utf8SequenceLength(text, i);
    if (length == 0 || text[i] == '\0') return i;
    i += length;
  }
  return std::string::npos;
}

int ReadDimension(const json& root, const char* key, const std::string& origin) {
  if (!root.contains(key) || root[key].is_null()) return 0;  // optional: taken from the image
  const json& value = root[key];
  if (!value.is_number_integer() || value.get<long long>() <= 0 ||
      value.get<long long>() > 100000) {
    throw InputError(origin, key, "expected a positive integer, got " + value.dump());
  }
  return value.get<int>();
}

// The JSON of a LabelMe file, with each shape's "points" array moved out of its shape object
// as soon as it is parsed: nlohmann's ordered_json keeps an object's members in a vector,
// whose growth copies them (the keys are const), so every member after "points" would copy
// the whole array again; with a polygon of 600 000 points that was most of the read.
struct ParsedLabelMe {
  json root;
  std::map<size_t, json> points;  // by shape index
};

ParsedLabelMe ParseLabelMeJson(const std::string& text, const std::string& origin) {
  ParsedLabelMe parsed;
  std::string root_key, shape_key;  // the last key at depth 1 (the file) and 3 (a shape)
  size_t shapes_seen = 0;           // elements of "shapes" begun so far
  // Where the parser is inside a shape's "points" (for a number no double holds): the
  // shape's label when read already, and the points begun so far.
  std::string shape_label;
  bool in_points = false;
  size_t points_seen = 0;
  auto callback = [&](int depth, nlohmann::detail::parse_event_t event, json& value) {
    using Event = nlohmann::detail::parse_event_t;
    if (event == Event::key && (depth == 1 || depth == 3)) {
      (depth == 1 ? root_key : shape_key) = value.get<std::string>();
    }
    if (depth == 2 && root_key == "shapes" &&
        (event == Event::object_start || event == Event::array_start || event == Event::value)) {
      ++shapes_seen;
      shape_label.clear();
    }
    if (depth == 3 && root_key == "shapes" && event == Event::value && shape_key == "label" &&
        value.is_string()) {
      shape_label = value.get<std::string>();
    }
    if (depth == 3 && root_key == "shapes" && shape_key == "points" &&
        (event == Event::array_start || event == Event::array_end)) {
      in_points = event == Event::array_start;
      points_seen = 0;
    }
    if (depth == 4 && in_points && (event == Event::array_start || event == Event::value)) {
      ++points_seen;
    }
    if (depth == 3 && event == Event::array_end && root_key == "shapes" &&
        shape_key == "points" && shapes_seen > 0) {
      parsed.points[shapes_seen - 1] = std::move(value);
      return false;  // not kept in the shape object
    }
    return true;
  };
  try {
    parsed.root = json::parse(text, callback);
  } catch (const nlohmann::json::parse_error& error) {
    throw InputError(origin, "", "malformed JSON: " + DescribeJsonParseError(error));
  } catch (const nlohmann::json::exception& error) {  // e.g. a number beyond a double
    const std::string what = error.what();
    const std::string reason = what.substr(what.find("] ") + 2);
    if (in_points && shapes_seen > 0 && points_seen > 0) {  // a coordinate such as 1e400
      throw InputError(origin, PointField(shapes_seen - 1, points_seen - 1),
                       NotFiniteReason(shape_label) + " (" + reason + ")");
    }
    throw InputError(origin, "", "malformed JSON: " + reason);
  }
  return parsed;
}

LabelMeShape ParseShape(const json& node, const json* points_node, size_t index,
                        const std::string& origin) {
  if (!node.is_object()) throw InputError(origin, ShapeField(index, ""), "expected an object");
  LabelMeShape shape;
  if (!node.contains("label") || !node["label"].is_string()) {
    throw InputError(origin, ShapeField(index, "label"), "missing or not a string");
  }
  shape.label = node["label"].get<std::string>();
  if (node.contains("shape_type") && !node["shape_type"].is_null()) {
    if (!node["shape_type"].is_string()) {
      throw InputError(origin, ShapeField(index, "shape_type"), "not a string");
    }
    shape.shape_type = node["shape_type"].get<std::string>();
  }
  if (node.contains("group_id") && !node["group_id"].is_null()) {
    const json& group = node["group_id"];
    if (!group.is_number_integer() || group.get<long long>() < 0 ||
        group.get<long long>() > 1000000) {
      throw InputError(origin, ShapeField(index, "group_id"),
                       "expected null or a non-negative integer, got " + group.dump());
    }
    shape.group_id = group.get<int>();
  }
  if (!points_node && node.is_object() && node.contains("points")) points_node = &node["points"];
  if (!points_node || !points_node->is_array()) {
    throw InputError(origin, ShapeField(index, "points"), "missing or not an array");
  }
  const json& points = *points_node;
  shape.points.reserve(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    const json& p = points[k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      throw InputError(origin, PointField(index, k), "expected [x, y], got " + p.dump());
    }
    shape.points.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!IsKnown(it.key(), kShapeFields)) shape.extra[it.key()] = it.value();
  }
  return shape;
}

json ShapeToJson(const LabelMeShape& shape) {
  json node = json::object();
  node["label"] = shape.label;
  json points = json::array();
  for (const Eigen::Vector2d& p : shape.points) points.push_back({p.x(), p.y()});
  node["points"] = std::move(points);
  node["group_id"] = shape.group_id ? json(*shape.group_id) : json(nullptr);
  node["shape_type"] = shape.shape_type;
  if (!shape.extra.contains("flags")) node["flags"] = json::object();
  for (auto it = shape.extra.begin(); it != shape.extra.end(); ++it) node[it.key()] = it.value();
  return node;
}

}  // namespace

std::string LabelMeDocument::ResolvedImagePath() const {
  const std::filesystem::path image(image_path);
  if (image.is_absolute() || path.empty()) return image.string();
  return (std::filesystem::path(path).parent_path() / image).lexically_normal().string();
}

LabelMeDocument ParseLabelMe(const std::string& json_text, const std::string& origin) {
  if (const size_t at = FirstBinaryByte(json_text); at != std::string::npos) {
    // The bytes are quoted as they are; FormatInputError escapes what is not text.
    throw InputError(origin, "",
                     "not a LabelMe JSON file: binary data at byte " + std::to_string(at) +
                         " (the file starts with '" + json_text.substr(0, 8) + "')");
  }
  const ParsedLabelMe parsed = ParseLabelMeJson(json_text, origin);
  const json& root = parsed.root;
  if (!root.is_object()) {
    throw InputError(origin, "",
                     std::string("expected a JSON object with a 'shapes' array at the top level, "
                                 "got ") + root.type_name());
  }
  LabelMeDocument document;
  document.path = origin;
  if (!root.contains("shapes")) {
    throw InputError(origin, "shapes",
                     "missing: a LabelMe annotation lists its polygons, points and lines there");
  }
  if (!root["shapes"].is_array()) {
    throw InputError(origin, "shapes",
                     std::string("expected an array, got ") + root["shapes"].type_name());
  }
  if (root.contains("imagePath") && !root["imagePath"].is_null()) {
    if (!root["imagePath"].is_string()) throw InputError(origin, "imagePath", "not a string");
    document.image_path = root["imagePath"].get<std::string>();
  }
  if (root.contains("imageData") && !root["imageData"].is_null()) {
    if (!root["imageData"].is_string()) throw InputError(origin, "imageData", "not a string");
    document.image_data = root["imageData"].get<std::string>();
  }
  if (document.image_path.empty() && document.image_data.empty()) {
    throw InputError(origin, "imagePath", "no image: neither imagePath nor imageData is set");
  }
  document.image_width = ReadDimension(root, "imageWidth", origin);
  document.image_height = ReadDimension(root, "imageHeight", origin);
  const json& shapes = root["shapes"];
  for (size_t i = 0; i < shapes.size(); ++i) {
    const auto points = parsed.points.find(i);
    document.shapes.push_back(
        ParseShape(shapes[i], points == parsed.points.end() ? nullptr : &points->second, i, origin));
  }
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!IsKnown(it.key(), kDocumentFields)) document.extra[it.key()] = it.value();
  }
  CheckCoordinates(document, document.image_width, document.image_height);
  return document;
}

void CheckCoordinates(const LabelMeDocument& document, int width, int height) {
  const double limit = kMaxImageSizes * std::max(width, height);
  for (size_t i = 0; i < document.shapes.size(); ++i) {
    const LabelMeShape& shape = document.shapes[i];
    for (size_t k = 0; k < shape.points.size(); ++k) {
      const Eigen::Vector2d& p = shape.points[k];
      if (!p.allFinite()) {
        throw InputError(document.path, PointField(i, k), NotFiniteReason(shape.label));
      }
      if (limit > 0.0 && (std::abs(p.x()) > limit || std::abs(p.y()) > limit)) {
        throw InputError(document.path, PointField(i, k),
                         "'" + shape.label + "': (" + FormatNumber(p.x()) + ", " +
                             FormatNumber(p.y()) + ") lies beyond " +
                             FormatNumber(kMaxImageSizes) + " image widths of the " +
                             std::to_string(width) + "x" + std::to_string(height) + " image");
      }
    }
  }
}

LabelMeDocument ReadLabelMe(const std::string& path) {
  return ParseLabelMe(ReadFileToString(path), path);
}

std::string LabelMeToJson(const LabelMeDocument& document) {
  json root = json::object();
  // LabelMe's own order: version, flags, shapes, imagePath, imageData, imageHeight, imageWidth.
  root["version"] = document.extra.contains("version") ? document.extra["version"] : json("5.2.1");
  root["flags"] = document.extra.contains("flags") ? document.extra["flags"] : json::object();
  json shapes = json::array();
  for (const LabelMeShape& shape : document.shapes) shapes.push_back(ShapeToJson(shape));
  root["shapes"] = std::move(shapes);
  root["imagePath"] = document.image_path;
  root["imageData"] = document.image_data.empty() ? json(nullptr) : json(document.image_data);
  // 0 = not given (taken from the image): null, which reads back as 0 (0 itself is rejected).
  root["imageHeight"] = document.image_height > 0 ? json(document.image_height) : json(nullptr);
  root["imageWidth"] = document.image_width > 0 ? json(document.image_width) : json(nullptr);
  for (auto it = document.extra.begin(); it != document.extra.end(); ++it) {
    root[it.key()] = it.value();
  }
  return root.dump(2) + "\n";
}

void WriteLabelMe(const std::string& path, const LabelMeDocument& document) {
  WriteFileAtomically(path, LabelMeToJson(document));
}

Image LoadLabelMeImage(const LabelMeDocument& document, bool pixels) {
  Image image;
  if (!document.image_data.empty()) {
    const std::string origin = document.path + ": imageData";
    const std::string bytes = Base64Decode(document.image_data, origin);
    image = pixels ? DecodeImage(bytes, origin) : DecodeImageHeader(bytes, origin);
  } else {
    const std::string path = document.ResolvedImagePath();
    try {
      image = pixels ? ReadImage(path) : ReadImageHeader(path);
    } catch (const InputError& e) {
      throw InputError(document.path, "imagePath",
                       "image '" + document.image_path + "': " + e.reason());
    }
  }
  if ((document.image_width && document.image_width != image.width) ||
      (document.image_height && document.image_height != image.height)) {
    throw InputError(document.path, "imageWidth",
                     "the annotation says " + std::to_string(document.image_width) + "x" +
                         std::to_string(document.image_height) + " but the image is " +
                         std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  CheckCoordinates(document, image.width, image.height);
  return image;
}

std::string Base64Encode(const std::string& bytes) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63],
            kAlphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {kAlphabet[v >> 18], kAlphabet[(v >> 12) & 63], kAlphabet[(v >> 6) & 63], '='};
  }
  return out;
}

std::string Base64Decode(const std::string& text, const std::string& origin) {
  auto value_of = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '=') break;
    if (c == '\n' || c == '\r' || c == ' ') continue;
    const int v = value_of(c);
    if (v < 0) {
      throw InputError(
          origin, "",
          "not base64: character " + std::to_string(i) + " is '" + std::string(1, c) + "'");
    }
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((buffer >> bits) & 0xFF));
    }
  }
  return out;
}

}  // namespace viewaware
