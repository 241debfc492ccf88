#include "viewaware/demo.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "demo/demo_annotation.h"
#include "demo/demo_compose.h"
#include "demo/demo_mesh.h"
#include "demo/demo_models.h"
#include "demo/demo_random.h"
#include "demo/demo_raster.h"
#include "viewaware/errors.h"
#include "viewaware/json_text.h"
#include "viewaware/json_writers.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"

namespace viewaware {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using internal::DemoObject;
using internal::DemoRandom;
using nlohmann::ordered_json;

constexpr char kOptionsOrigin[] = "demo options";
constexpr int kMinSilhouettePixels = 30;     // parts with fewer (visible) pixels: not annotated
constexpr double kMinParallelLinePx = 25.0;  // shortest parallel-line annotation
constexpr double kMinCircleRadiusPx = 15.0;  // smallest rim circle annotated (image radius)
constexpr int kMinCirclePoints = 6;          // fewest points of a rim arc annotation
constexpr double kFrameMarginPx = 6.0;       // everything annotated stays this far inside
// Independent random streams of one image.
constexpr std::uint64_t kSceneStream = 1, kNoiseStream = 2;

double Degrees(double degrees) { return degrees * M_PI / 180.0; }

// "toy plane" and "toy_plane" both name the toy plane.
std::string NormalisedCategory(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

struct OptionProblem {
  std::string field, reason;
};

std::optional<OptionProblem> FindOptionProblem(const DemoOptions& options) {
  const std::vector<std::string>& names = internal::DemoCategoryNames();
  const std::string category = NormalisedCategory(options.category);
  if (category != "all" && std::find(names.begin(), names.end(), category) == names.end()) {
    std::string valid = "all";
    for (const std::string& name : names) valid += ", " + name;
    return OptionProblem{"category", "unknown category \"" + options.category +
                                         "\"; valid: " + valid};
  }
  if (options.count < 0) {
    return OptionProblem{"count", "must be >= 0 (0 = the image counts of Table 2), got " +
                                      std::to_string(options.count)};
  }
  if (!std::isfinite(options.noise_px) || options.noise_px < 0.0) {
    return OptionProblem{"noise_px", "must be a finite number >= 0 (pixels), got " +
                                         nlohmann::json(options.noise_px).dump()};
  }
  for (const auto& [field, value] : {std::pair{"width", options.width}, {"height", options.height}}) {
    if (value < 64 || value > 4096) {
      return OptionProblem{field, "must be in 64..4096 pixels, got " + std::to_string(value)};
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Camera and lighting

struct FrameAnnotation {
  Vector2d origin, up;
  std::array<Vector2d, 3> axis_end;
};

// The points that must be visible: the object and the annotated coordinate frame.
std::vector<Vector3d> FramingPoints(const DemoObject& object, double axis_length) {
  std::vector<Vector3d> points = {Vector3d::Zero(), Vector3d::UnitZ(),
                                  axis_length * Vector3d::UnitX(),
                                  axis_length * Vector3d::UnitY(),
                                  axis_length * Vector3d::UnitZ()};
  for (const internal::DemoPart& part : object.parts) {
    for (const internal::DemoPrimitive& primitive : part.primitives) {
      points.insert(points.end(), primitive.positions.begin(), primitive.positions.end());
    }
  }
  return points;
}

// A camera at `distance` from `target`, azimuth measured from the front (-y) towards +x,
// rolled about its optical axis.
Camera LookAt(const Vector3d& target, double azimuth, double elevation, double distance,
              double roll, double focal, int width, int height) {
  const Vector3d direction(std::sin(azimuth) * std::cos(elevation),
                           -std::cos(azimuth) * std::cos(elevation), std::sin(elevation));
  return LookAtCamera(target + distance * direction, target, focal, width, height, roll);
}

bool AllInFrame(const Camera& camera, const std::vector<Vector3d>& points) {
  for (const Vector3d& point : points) {
    if (camera.Depth(point) < 0.05) return false;
    const Vector2d pixel = camera.Project(point);
    if (pixel.x() < kFrameMarginPx || pixel.y() < kFrameMarginPx ||
        pixel.x() > camera.width - kFrameMarginPx || pixel.y() > camera.height - kFrameMarginPx) {
      return false;
    }
  }
  return true;
}

Camera SampleCamera(const DemoObject& object, const std::vector<Vector3d>& framing_points,
                    int width, int height, DemoRandom* random) {
  Vector3d lo = framing_points.front(), hi = lo;
  for (const Vector3d& p : framing_points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vector3d center = 0.5 * (lo + hi);
  double radius = 0.0;
  for (const Vector3d& p : framing_points) radius = std::max(radius, (p - center).norm());
  // Three-quarter views, away from the axis-aligned ones, around a few canonical viewpoints
  // (front left, front right) as in catalogue photographs: the synthesis network's
  // P(S_l | R, V) needs several images per viewpoint cluster V (§4.1). Drawn over the wide
  // ranges of generator version 2 (azimuth 20-70 degrees, elevation 10-40, focal 500-1100 px),
  // mean shift found 9 to 17 clusters in 15 to 42 images, and BIC then kept one style per
  // type. Cups are seen from their sides, in front of or behind the handle (+y), so that the
  // handle shows beside the body.
  double azimuth = random->Uniform(32.0, 48.0);
  if (object.category == "robot") {
    azimuth = random->Uniform(22.0, 36.0);  // nearer the front: the far arm stays in view
  } else if (object.category == "cup") {
    azimuth = random->Uniform(55.0, 70.0);
    if (random->Bernoulli(0.5)) azimuth = 180.0 - azimuth;
  }
  if (random->Bernoulli(0.5)) azimuth = -azimuth;
  const double elevation = random->Uniform(18.0, 30.0);
  const double focal = random->Uniform(720.0, 880.0) * width / 640.0;
  const double roll = random->Uniform(-2.0, 2.0);
  const double fill = random->Uniform(0.82, 0.9);  // of the tightest framing
  const Vector3d target = center + 0.05 * radius * Vector3d(random->Uniform(-1, 1),
                                                            random->Uniform(-1, 1),
                                                            random->Uniform(-1, 1));
  auto camera_at = [&](double distance) {
    return LookAt(target, Degrees(azimuth), Degrees(elevation), distance, Degrees(roll), focal,
                  width, height);
  };
  auto fits = [&](double distance) { return AllInFrame(camera_at(distance), framing_points); };
  // From the bounding sphere's distance: out until it fits, in to the tightest fit, then back
  // to the sampled fill.
  double distance = focal * radius / (0.5 * std::min(width, height));
  for (int step = 0; step < 100 && !fits(distance); ++step) distance *= 1.05;
  for (int step = 0; step < 100 && fits(0.97 * distance); ++step) distance *= 0.97;
  distance /= fill;
  for (int step = 0; step < 100 && !fits(distance); ++step) distance *= 1.03;
  return camera_at(distance);
}

internal::DemoLighting SampleLighting(const Camera& camera, DemoRandom* random) {
  internal::DemoLighting lighting;
  const Vector3d eye = camera.camera_center_in_world();
  const double eye_azimuth = std::atan2(eye.x(), -eye.y());
  const double azimuth = eye_azimuth + Degrees(random->Uniform(-60.0, 60.0));
  const double elevation = Degrees(random->Uniform(35.0, 70.0));
  lighting.light_direction_in_world =
      Vector3d(std::sin(azimuth) * std::cos(elevation), -std::cos(azimuth) * std::cos(elevation),
               std::sin(elevation));
  lighting.ambient = random->Uniform(0.3, 0.45);
  const double value = random->Uniform(0.78, 0.97);
  const Vector3d tint = Vector3d(random->Uniform(0.9, 1.0), random->Uniform(0.9, 1.0),
                                 random->Uniform(0.9, 1.0));
  lighting.background_top = value * tint;
  lighting.background_bottom = lighting.background_top;
  if (random->Bernoulli(0.6)) lighting.background_bottom *= random->Uniform(0.7, 0.9);
  return lighting;
}

// ---------------------------------------------------------------------------------------------
// Annotation

LabelMeShape MakeShape(std::string label, std::string type, std::vector<Vector2d> points,
                       std::optional<int> group_id = std::nullopt) {
  LabelMeShape shape;
  shape.label = std::move(label);
  shape.shape_type = std::move(type);
  shape.points = std::move(points);
  shape.group_id = group_id;
  shape.extra["description"] = "";
  shape.extra["flags"] = nlohmann::json::object();
  return shape;
}

Vector2d Noisy(const Vector2d& point, double sigma, DemoRandom* noise) {
  if (sigma <= 0.0) return point;
  const double dx = noise->Normal(0.0, sigma);
  const double dy = noise->Normal(0.0, sigma);
  return point + Vector2d(dx, dy);
}

// Frame annotation: origin, up, the axis lines (from the annotated origin), noisy if asked.
void AddFrameShapes(const Camera& camera, double axis_length, double sigma, DemoRandom* noise,
                    LabelMeDocument* document) {
  const Vector2d origin = Noisy(camera.Project(Vector3d::Zero()), sigma, noise);
  const Vector2d up = Noisy(camera.Project(Vector3d::UnitZ()), sigma, noise);
  document->shapes.push_back(MakeShape("origin", "point", {origin}));
  document->shapes.push_back(MakeShape("up", "point", {up}));
  const char* const names[3] = {"axis_x", "axis_y", "axis_z"};
  for (int axis = 0; axis < 3; ++axis) {
    const Vector2d end =
        Noisy(camera.Project(axis_length * Vector3d::Unit(axis)), sigma, noise);
    document->shapes.push_back(MakeShape(names[axis], "line", {origin, end}));
  }
}

void AddParallelLineShapes(const std::array<std::vector<internal::ImageSegment>, 3>& edges,
                           double sigma, DemoRandom* noise, LabelMeDocument* document) {
  const char* const names[3] = {"parallel_x", "parallel_y", "parallel_z"};
  for (int axis = 0; axis < 3; ++axis) {
    if (edges[axis].size() < 2) continue;  // one line gives no vanishing point
    for (size_t i = 0; i < edges[axis].size(); ++i) {
      const Vector2d from = Noisy(edges[axis][i].from, sigma, noise);
      const Vector2d to = Noisy(edges[axis][i].to, sigma, noise);
      document->shapes.push_back(MakeShape(names[axis], "line", {from, to}));
    }
  }
}

void AddCircleArcShapes(const std::vector<internal::ImageCircleArc>& arcs, double sigma,
                        DemoRandom* noise, LabelMeDocument* document) {
  const char* const names[3] = {"circle_x", "circle_y", "circle_z"};
  for (const internal::ImageCircleArc& arc : arcs) {
    Polygon2d points;
    for (const Vector2d& point : arc.points) points.push_back(Noisy(point, sigma, noise));
    document->shapes.push_back(MakeShape(names[arc.axis], "linestrip", std::move(points)));
  }
}

int VisiblePixelCount(const internal::DemoRender& render, int part_index) {
  int count = 0;
  for (int y = 0; y < render.color.height; ++y) {
    for (int x = 0; x < render.color.width; ++x) count += render.PartAt(x, y) == part_index;
  }
  return count;
}

struct GeneratedImage {
  Image color;
  LabelMeDocument annotation;
  DemoTruth truth;
};

GeneratedImage GenerateImage(const DemoOptions& options, const std::string& category,
                             int index, const std::string& stem) {
  DemoRandom random(internal::DemoImageSeed(options.seed, category, index, kSceneStream));
  DemoRandom noise(internal::DemoImageSeed(options.seed, category, index, kNoiseStream));
  const DemoObject object = internal::BuildDemoObject(
      category, internal::StrataOfImage(options.seed, category, index), &random);
  const double axis_length = random.Uniform(0.3, 0.5);
  const Camera camera = SampleCamera(object, FramingPoints(object, axis_length), options.width,
                                     options.height, &random);
  const internal::DemoRender render =
      internal::RenderDemoObject(camera, object, SampleLighting(camera, &random));

  GeneratedImage image;
  image.color = render.color;
  image.truth.camera = camera;
  image.truth.family = object.family;
  LabelMeDocument& document = image.annotation;
  document.image_path = stem + ".png";
  document.image_width = options.width;
  document.image_height = options.height;
  document.extra["version"] = "5.2.1";
  document.extra["flags"] = nlohmann::json::object();
  for (int part_index : internal::BackToFrontOrder(camera, object, render)) {
    const internal::DemoPart& part = object.parts[part_index];
    // A part hidden (nearly) entirely behind others is not annotated either: nobody could.
    if (VisiblePixelCount(render, part_index) < kMinSilhouettePixels) continue;
    Polygon2d polygon = internal::TraceSilhouette(render.part_masks[part_index], options.width,
                                                  options.height, kMinSilhouettePixels);
    if (polygon.empty()) continue;
    document.shapes.push_back(MakeShape(part.component, "polygon", std::move(polygon),
                                        part.instance));
  }
  // The truth lists the annotated parts, in the object's own order.
  for (const internal::DemoPart& part : object.parts) {
    const bool annotated = std::any_of(
        document.shapes.begin(), document.shapes.end(), [&](const LabelMeShape& shape) {
          return shape.label == part.component && shape.group_id == part.instance;
        });
    if (annotated) image.truth.parts.push_back({part.component, part.instance, part.Bounds(),
                                                part.style});
  }
  AddFrameShapes(camera, axis_length, options.noise_px, &noise, &document);
  if (options.parallel_lines) {
    AddParallelLineShapes(internal::VisibleAxisLines(camera, object, render, kMinParallelLinePx),
                          options.noise_px, &noise, &document);
  }
  if (options.circle_arcs) {
    AddCircleArcShapes(internal::VisibleCircleArcs(camera, object, render, kMinCircleRadiusPx,
                                                   kMinCirclePoints),
                       options.noise_px, &noise, &document);
  }
  return image;
}

std::string StemOf(const std::string& category, int index, int count) {
  const int digits = std::max(2, static_cast<int>(std::to_string(count).size()));
  std::string number = std::to_string(index);
  number.insert(0, digits - number.size(), '0');
  return category + "_" + number;
}

// ---------------------------------------------------------------------------------------------
// Truth JSON

ordered_json VectorJson(const Vector3d& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

const nlohmann::json& Member(const nlohmann::json& node, const std::string& key,
                             const std::string& field, const std::string& origin) {
  if (!node.is_object() || !node.contains(key)) throw InputError(origin, field, "missing");
  return node[key];
}

double ReadNumber(const nlohmann::json& node, const std::string& field,
                  const std::string& origin) {
  if (!node.is_number()) throw InputError(origin, field, "expected a number, got " + node.dump());
  const double value = node.get<double>();
  if (!std::isfinite(value)) throw InputError(origin, field, "not a finite number");
  return value;
}

int ReadInteger(const nlohmann::json& node, const std::string& field, const std::string& origin,
                int min_value) {
  if (!node.is_number_integer()) {
    throw InputError(origin, field, "expected an integer, got " + node.dump());
  }
  const long long value = node.get<long long>();
  if (value < min_value || value > 1000000) {
    throw InputError(origin, field, "must be >= " + std::to_string(min_value) + ", got " +
                                        std::to_string(value));
  }
  return static_cast<int>(value);
}

Vector3d ReadVector3(const nlohmann::json& node, const std::string& field,
                     const std::string& origin) {
  if (!node.is_array() || node.size() != 3) {
    throw InputError(origin, field, "expected [x, y, z], got " + node.dump());
  }
  Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = ReadNumber(node[i], field + "[" + std::to_string(i) + "]", origin);
  return v;
}

std::string ReadString(const nlohmann::json& node, const std::string& field,
                       const std::string& origin) {
  if (!node.is_string()) throw InputError(origin, field, "expected a string, got " + node.dump());
  return node.get<std::string>();
}

Camera ParseTruthCamera(const nlohmann::json& node, const std::string& origin) {
  if (!node.is_object()) throw InputError(origin, "camera", "expected an object");
  Camera camera;
  camera.focal = ReadNumber(Member(node, "focal", "camera.focal", origin), "camera.focal", origin);
  if (camera.focal <= 0.0) throw InputError(origin, "camera.focal", "must be > 0");
  camera.euler_zyx =
      ReadVector3(Member(node, "euler_zyx", "camera.euler_zyx", origin), "camera.euler_zyx", origin);
  camera.translation = ReadVector3(Member(node, "translation", "camera.translation", origin),
                                   "camera.translation", origin);
  camera.width = ReadInteger(Member(node, "width", "camera.width", origin), "camera.width", origin, 1);
  camera.height =
      ReadInteger(Member(node, "height", "camera.height", origin), "camera.height", origin, 1);
  return camera;
}

DemoPartTruth ParseTruthPart(const nlohmann::json& node, const std::string& field,
                             const std::string& origin) {
  if (!node.is_object()) throw InputError(origin, field, "expected an object");
  DemoPartTruth part;
  part.component = ReadString(Member(node, "component", field + ".component", origin),
                              field + ".component", origin);
  if (part.component.empty()) throw InputError(origin, field + ".component", "empty");
  part.instance = ReadInteger(Member(node, "instance", field + ".instance", origin),
                              field + ".instance", origin, 1);
  part.box.center =
      ReadVector3(Member(node, "center", field + ".center", origin), field + ".center", origin);
  part.box.size = ReadVector3(Member(node, "size", field + ".size", origin), field + ".size", origin);
  if ((part.box.size.array() < 0.0).any()) {
    throw InputError(origin, field + ".size", "sizes must be >= 0");
  }
  part.style = ReadString(Member(node, "style", field + ".style", origin), field + ".style", origin);
  return part;
}

}  // namespace

bool DemoOptions::IsValid(std::string* why) const {
  const std::optional<OptionProblem> problem = FindOptionProblem(*this);
  if (problem && why != nullptr) *why = problem->field + ": " + problem->reason;
  return !problem;
}

int Table2ImageCount(const std::string& category) {
  const std::string name = NormalisedCategory(category);
  if (name == "chair") return 42;
  if (name == "cup") return 22;
  if (name == "lamp") return 30;
  if (name == "robot") return 23;
  if (name == "toy_plane") return 15;
  return 0;
}

std::vector<DemoFileSummary> GenerateDemoDataset(const DemoOptions& options,
                                                 const std::string& out_dir,
                                                 const DemoProgress& progress) {
  if (const std::optional<OptionProblem> problem = FindOptionProblem(options)) {
    throw InputError(kOptionsOrigin, problem->field, problem->reason);
  }
  const std::string requested = NormalisedCategory(options.category);
  std::vector<std::string> categories;
  for (const std::string& name : internal::DemoCategoryNames()) {
    if (requested == "all" || requested == name) categories.push_back(name);
  }
  auto count_of = [&](const std::string& category) {
    return options.count > 0 ? options.count : Table2ImageCount(category);
  };
  int total = 0;
  for (const std::string& category : categories) total += count_of(category);

  std::vector<DemoFileSummary> written;
  const std::string root = out_dir.empty() ? std::string(".") : out_dir;
  for (const std::string& category : categories) {
    const std::string folder = root + "/" + category;
    WriteFileAtomically(folder + "/category.json",
                        ordered_json{{"category", category}}.dump(2) + "\n");
    const int count = count_of(category);
    for (int index = 1; index <= count; ++index) {
      const std::string stem = StemOf(category, index, count);
      const GeneratedImage image = GenerateImage(options, category, index, stem);
      WritePng(folder + "/" + stem + ".png", image.color);
      WriteFileAtomically(folder + "/" + stem + ".truth.json", DemoTruthToJson(image.truth));
      WriteLabelMe(folder + "/" + stem + ".json", image.annotation);
      written.push_back({category, stem, static_cast<int>(image.truth.parts.size())});
      if (progress && !progress(static_cast<int>(written.size()), total)) return written;
    }
    if (options.compose_cases) internal::WriteDemoComposeCases(options, category, folder, written);
  }
  return written;
}

std::string DemoTruthToJson(const DemoTruth& truth) {
  ordered_json root;
  root["camera"] = CameraToJson(truth.camera);
  if (!truth.family.empty()) root["family"] = truth.family;
  ordered_json components = ordered_json::array();
  for (const DemoPartTruth& part : truth.parts) {
    components.push_back(ordered_json{{"component", part.component},
                                      {"instance", part.instance},
                                      {"center", VectorJson(part.box.center)},
                                      {"size", VectorJson(part.box.size)},
                                      {"style", part.style}});
  }
  root["components"] = std::move(components);
  return root.dump(2) + "\n";
}

DemoTruth ParseDemoTruth(const std::string& json_text, const std::string& origin) {
  const nlohmann::json root = ParseJsonText(json_text, origin);
  if (!root.is_object()) throw InputError(origin, "", "expected a JSON object at the top level");
  DemoTruth truth;
  truth.camera = ParseTruthCamera(Member(root, "camera", "camera", origin), origin);
  if (root.contains("family")) truth.family = ReadString(root["family"], "family", origin);
  const nlohmann::json& components = Member(root, "components", "components", origin);
  if (!components.is_array()) throw InputError(origin, "components", "expected an array");
  for (size_t i = 0; i < components.size(); ++i) {
    truth.parts.push_back(
        ParseTruthPart(components[i], "components[" + std::to_string(i) + "]", origin));
  }
  return truth;
}

DemoTruth ReadDemoTruth(const std::string& path) {
  return ParseDemoTruth(ReadFileToString(path), path);
}

}  // namespace viewaware
