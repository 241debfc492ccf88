#include "viewaware/labelme.h"

#include <cmath>
#include <filesystem>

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

int ReadDimension(const json& root, const char* key, const std::string& origin) {
  if (!root.contains(key) || root[key].is_null()) return 0;  // optional: taken from the image
  const json& value = root[key];
  if (!value.is_number_integer() || value.get<long long>() <= 0 ||
      value.get<long long>() > 100000) {
    throw InputError(origin, key, "expected a positive integer, got " + value.dump());
  }
  return value.get<int>();
}

LabelMeShape ParseShape(const json& node, size_t index, const std::string& origin) {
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
  if (!node.contains("points") || !node["points"].is_array()) {
    throw InputError(origin, ShapeField(index, "points"), "missing or not an array");
  }
  const json& points = node["points"];
  for (size_t k = 0; k < points.size(); ++k) {
    const json& p = points[k];
    const std::string field = ShapeField(index, "points[" + std::to_string(k) + "]");
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      throw InputError(origin, field, "expected [x, y], got " + p.dump());
    }
    const Eigen::Vector2d point(p[0].get<double>(), p[1].get<double>());
    if (!point.allFinite()) throw InputError(origin, field, "not a finite number");
    shape.points.push_back(point);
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
  const json root = ParseJsonText<json>(json_text, origin);
  if (!root.is_object()) throw InputError(origin, "", "expected a JSON object at the top level");
  LabelMeDocument document;
  document.path = origin;
  if (!root.contains("shapes") || !root["shapes"].is_array()) {
    throw InputError(origin, "shapes", "missing or not an array");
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
    document.shapes.push_back(ParseShape(shapes[i], i, origin));
  }
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!IsKnown(it.key(), kDocumentFields)) document.extra[it.key()] = it.value();
  }
  return document;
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

Image LoadLabelMeImage(const LabelMeDocument& document) {
  Image image;
  if (!document.image_data.empty()) {
    image = DecodeImage(Base64Decode(document.image_data, document.path + ": imageData"),
                        document.path + ": imageData");
  } else {
    const std::string path = document.ResolvedImagePath();
    try {
      image = ReadImage(path);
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
