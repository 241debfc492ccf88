// Stand-in for the `demo` branch's dataset generator (compiled only while the solver lacks
// GenerateDemoDataset): chairs only, six box parts each, rendered with a depth buffer and
// flat Lambert shading, written as PNG + LabelMe JSON + <stem>.truth.json + category.json.
// Deterministic for the same options.
#include "viewaware/demo.h"

#if !VIEWAWARE_SOLVER_HAS_GENERATEDEMODATASET

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"

namespace viewaware {
namespace {

struct Part {
  std::string type;
  int instance = 1;
  Cuboid box;
  Eigen::Vector3d rgb;
  // Deviation from a box, so the lifted cuboids are not exact: splayed legs (bottom corners
  // pushed outwards) and a reclined back (top corners pushed to +y), world units.
  double splay = 0.0;
  double recline = 0.0;

  Eigen::Vector3d Corner(int k) const {
    Eigen::Vector3d c = box.Corner(k);
    if (!(k & 4)) {
      c.x() += (box.center.x() >= 0 ? splay : -splay);
      c.y() += (box.center.y() >= 0 ? splay : -splay);
    }
    if (k & 4) c.y() += recline;
    return c;
  }
};

Cuboid Box(double cx, double cy, double cz, double sx, double sy, double sz) {
  Cuboid c;
  c.center = {cx, cy, cz};
  c.size = {sx, sy, sz};
  return c;
}

std::vector<Part> MakeChair(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double width = 0.42 + 0.16 * u(*rng), depth = 0.42 + 0.12 * u(*rng);
  const double leg = 0.38 + 0.12 * u(*rng), thick = 0.04 + 0.025 * u(*rng);
  const double seat = 0.05 + 0.03 * u(*rng), back = 0.35 + 0.25 * u(*rng);
  const Eigen::Vector3d wood(150 + 60 * u(*rng), 90 + 50 * u(*rng), 40 + 40 * u(*rng));
  const Eigen::Vector3d cloth(40 + 180 * u(*rng), 60 + 120 * u(*rng), 60 + 160 * u(*rng));
  const double lx = 0.5 * width - 0.5 * thick, ly = 0.5 * depth - 0.5 * thick;
  std::vector<Part> parts;
  const double splay = 0.015 + 0.03 * u(*rng), recline = 0.03 + 0.08 * u(*rng);
  parts.push_back({"seat", 1, Box(0, 0, leg + 0.5 * seat, width, depth, seat), cloth});
  parts.push_back({"back", 1,
                   Box(0, ly, leg + seat + 0.5 * back, width, thick, back), cloth});
  parts.push_back({"front_leg", 1, Box(-lx, -ly, 0.5 * leg, thick, thick, leg), wood});
  parts.push_back({"front_leg", 2, Box(lx, -ly, 0.5 * leg, thick, thick, leg), wood});
  parts.push_back({"back_leg", 1, Box(-lx, ly, 0.5 * leg, thick, thick, leg), wood});
  parts.push_back({"back_leg", 2, Box(lx, ly, 0.5 * leg, thick, thick, leg), wood});
  for (size_t i = 2; i < parts.size(); ++i) parts[i].splay = splay;
  parts[1].recline = recline;
  return parts;
}

Camera LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double focal,
              int width, int height) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d r;
  r.row(0) = right.transpose(), r.row(1) = down.transpose(), r.row(2) = forward.transpose();
  Camera camera;
  camera.focal = focal;
  camera.width = width;
  camera.height = height;
  camera.euler_zyx = EulerZYXFromRotation(r);
  camera.translation = -r * eye;
  return camera;
}

Polygon2d Hull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Polygon2d hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// Fills a screen triangle into colour and depth buffers (depth = camera z, interpolated
// linearly in the image: fine for small flat faces).
void RasterTriangle(const std::array<Eigen::Vector3d, 3>& v, const Eigen::Vector3d& rgb,
                    Image* image, std::vector<float>* depth) {
  const double min_x = std::max(0.0, std::floor(std::min({v[0].x(), v[1].x(), v[2].x()})));
  const double max_x = std::min(image->width - 1.0, std::ceil(std::max({v[0].x(), v[1].x(), v[2].x()})));
  const double min_y = std::max(0.0, std::floor(std::min({v[0].y(), v[1].y(), v[2].y()})));
  const double max_y = std::min(image->height - 1.0, std::ceil(std::max({v[0].y(), v[1].y(), v[2].y()})));
  const double area = (v[1].x() - v[0].x()) * (v[2].y() - v[0].y()) -
                      (v[2].x() - v[0].x()) * (v[1].y() - v[0].y());
  if (std::abs(area) < 1e-12) return;
  for (int y = static_cast<int>(min_y); y <= static_cast<int>(max_y); ++y) {
    for (int x = static_cast<int>(min_x); x <= static_cast<int>(max_x); ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double w0 = ((v[1].x() - px) * (v[2].y() - py) - (v[2].x() - px) * (v[1].y() - py)) / area;
      const double w1 = ((v[2].x() - px) * (v[0].y() - py) - (v[0].x() - px) * (v[2].y() - py)) / area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const float z = static_cast<float>(w0 * v[0].z() + w1 * v[1].z() + w2 * v[2].z());
      float& stored = (*depth)[static_cast<size_t>(y) * image->width + x];
      if (z >= stored) continue;
      stored = z;
      std::uint8_t* p = image->at(x, y);
      for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(std::clamp(rgb[c], 0.0, 255.0));
    }
  }
}

void RenderBox(const Camera& camera, const Part& part, Image* image, std::vector<float>* depth) {
  // Faces as corner quads (bit 0 = x, bit 1 = y, bit 2 = z), with outward normals.
  static constexpr int kFaces[6][4] = {{0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  const Eigen::Vector3d normals[6] = {-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(),
                                      -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                      -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.5, 1.0).normalized();
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) corners[k] = part.Corner(k);
  for (int f = 0; f < 6; ++f) {
    const double shade = 0.45 + 0.55 * std::max(0.0, normals[f].dot(light));
    std::array<Eigen::Vector3d, 4> q;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& corner = corners[kFaces[f][k]];
      const Eigen::Vector2d p = camera.Project(corner);
      q[k] = Eigen::Vector3d(p.x(), p.y(), camera.Depth(corner));
    }
    RasterTriangle({q[0], q[1], q[2]}, shade * part.rgb, image, depth);
    RasterTriangle({q[0], q[2], q[3]}, shade * part.rgb, image, depth);
  }
}

LabelMeShape Shape(const std::string& label, const std::string& type,
                   std::vector<Eigen::Vector2d> points, std::optional<int> group = {}) {
  LabelMeShape shape;
  shape.label = label;
  shape.shape_type = type;
  shape.points = std::move(points);
  shape.group_id = group;
  return shape;
}

nlohmann::json CuboidJson(const Cuboid& c) {
  return {{"center", {c.center.x(), c.center.y(), c.center.z()}},
          {"size", {c.size.x(), c.size.y(), c.size.z()}}};
}

}  // namespace

bool DemoOptions::IsValid(std::string* why) const {
  if (count < 0 || width < 64 || height < 64 || noise_px < 0.0) {
    if (why != nullptr) *why = "count >= 0, width and height >= 64, noise_px >= 0";
    return false;
  }
  return true;
}

std::vector<DemoFileSummary> GenerateDemoDataset(const DemoOptions& options,
                                                 const std::string& out_dir,
                                                 const DemoProgress& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("DemoOptions", "", why);
  if (options.category != "all" && options.category != "chair") {
    throw InputError("DemoOptions", "category",
                     "the app's stand-in generator makes chairs only, not '" +
                         options.category + "'");
  }
  const int count = options.count > 0 ? options.count : 42;
  const std::filesystem::path folder = std::filesystem::path(out_dir) / "chair";
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw InputError(folder.string(), "", "cannot create folder: " + error.message());
  WriteFileAtomically((folder / "category.json").string(), "{\"category\": \"chair\"}\n");

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, std::max(options.noise_px, 1e-12));
  std::vector<DemoFileSummary> written;
  for (int index = 0; index < count; ++index) {
    const std::vector<Part> parts = MakeChair(&rng);
    const double yaw = (-70.0 + 140.0 * (count > 1 ? index / (count - 1.0) : 0.5) +
                        10.0 * (u(rng) - 0.5)) * M_PI / 180.0;
    const double distance = 2.6 + 0.6 * u(rng), height = 1.1 + 0.8 * u(rng);
    const Eigen::Vector3d eye(distance * std::sin(yaw), -distance * std::cos(yaw), height);
    const Camera camera = LookAt(eye, {0.0, 0.0, 0.45}, 700.0 + 250.0 * u(rng),
                                 options.width, options.height);
    Image image(options.width, options.height, 3);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const auto g = static_cast<std::uint8_t>(236 - 40.0 * y / image.height);
        std::uint8_t* p = image.at(x, y);
        p[0] = g, p[1] = g, p[2] = static_cast<std::uint8_t>(std::min(255, g + 8));
      }
    }
    std::vector<float> depth(static_cast<size_t>(image.width) * image.height, 1e30f);
    for (const Part& part : parts) RenderBox(camera, part, &image, &depth);

    char stem_buffer[32];
    std::snprintf(stem_buffer, sizeof(stem_buffer), "chair_%02d", index + 1);
    const std::string stem = stem_buffer;
    LabelMeDocument document;
    document.image_path = stem + ".png";
    document.image_width = image.width;
    document.image_height = image.height;
    // Paint order: far parts first, so later (nearer) shapes occlude earlier ones.
    std::vector<int> order(parts.size());
    for (size_t i = 0; i < parts.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return camera.Depth(parts[a].box.center) > camera.Depth(parts[b].box.center);
    });
    for (int i : order) {
      std::vector<Eigen::Vector2d> corners;
      for (int k = 0; k < 8; ++k) corners.push_back(camera.Project(parts[i].Corner(k)));
      document.shapes.push_back(Shape(parts[i].type, "polygon", Hull(corners), parts[i].instance));
    }
    const auto jitter = [&](Eigen::Vector2d p) {
      if (options.noise_px > 0.0) p += Eigen::Vector2d(noise(rng), noise(rng));
      return p;
    };
    const Eigen::Vector2d origin = camera.Project(Eigen::Vector3d::Zero());
    document.shapes.push_back(Shape("origin", "point", {jitter(origin)}));
    document.shapes.push_back(
        Shape("up", "point", {jitter(camera.Project(Eigen::Vector3d::UnitZ()))}));
    const char* axes[3] = {"axis_x", "axis_y", "axis_z"};
    for (int a = 0; a < 3; ++a) {
      document.shapes.push_back(Shape(
          axes[a], "line",
          {jitter(origin), jitter(camera.Project(0.35 * Eigen::Vector3d::Unit(a)))}));
    }
    if (options.parallel_lines) {
      // The seat's top edges along x and y, away from the origin.
      const Cuboid& seat = parts[0].box;
      const Eigen::Vector3d top_x0(seat.min_corner().x(), seat.max_corner().y(), seat.max_corner().z());
      const Eigen::Vector3d top_x1(seat.max_corner().x(), seat.max_corner().y(), seat.max_corner().z());
      const Eigen::Vector3d top_y0(seat.max_corner().x(), seat.min_corner().y(), seat.max_corner().z());
      const Eigen::Vector3d top_y1(seat.max_corner().x(), seat.max_corner().y(), seat.max_corner().z());
      document.shapes.push_back(Shape("parallel_x", "line",
                                      {jitter(camera.Project(top_x0)), jitter(camera.Project(top_x1))}));
      document.shapes.push_back(Shape("parallel_y", "line",
                                      {jitter(camera.Project(top_y0)), jitter(camera.Project(top_y1))}));
    }
    WritePng((folder / (stem + ".png")).string(), image);
    WriteLabelMe((folder / (stem + ".json")).string(), document);

    nlohmann::json truth;
    truth["camera"] = {{"focal", camera.focal},
                       {"euler_zyx", {camera.euler_zyx.x(), camera.euler_zyx.y(), camera.euler_zyx.z()}},
                       {"translation", {camera.translation.x(), camera.translation.y(), camera.translation.z()}},
                       {"width", camera.width},
                       {"height", camera.height}};
    truth["components"] = nlohmann::json::array();
    for (const Part& part : parts) {
      nlohmann::json entry = CuboidJson(part.box);
      entry["component"] = part.type;
      entry["instance"] = part.instance;
      entry["style"] = "box";
      truth["components"].push_back(entry);
    }
    WriteFileAtomically((folder / (stem + ".truth.json")).string(), truth.dump(2) + "\n");
    written.push_back({"chair", stem, static_cast<int>(parts.size())});
    if (progress && !progress(index + 1, count)) break;
  }
  return written;
}

}  // namespace viewaware

#endif  // !VIEWAWARE_SOLVER_HAS_GENERATEDEMODATASET
