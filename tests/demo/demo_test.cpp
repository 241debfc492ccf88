#include "viewaware/demo.h"
#include "viewaware/evaluation.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "test_util.h"
#include "viewaware/category.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"

namespace viewaware {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::InputErrorMessage;

constexpr double kExact = 1e-9;

// Every file under `dir`, by path relative to it, with its bytes.
std::map<std::string, std::string> FilesUnder(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    files[fs::relative(entry.path(), dir).string()] = ReadFileToString(entry.path().string());
  }
  return files;
}

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t hash = 0xCBF29CE484222325ull;
  for (unsigned char c : bytes) hash = (hash ^ c) * 0x100000001B3ull;
  return hash;
}

struct GeneratedFile {
  DemoFileSummary summary;
  LabelMeDocument annotation;
  DemoTruth truth;
};

std::vector<GeneratedFile> Generate(const DemoOptions& options, const std::string& dir) {
  std::vector<GeneratedFile> files;
  for (const DemoFileSummary& summary : GenerateDemoDataset(options, dir)) {
    const std::string base = dir + "/" + summary.category + "/" + summary.stem;
    files.push_back({summary, ReadLabelMe(base + ".json"), ReadDemoTruth(base + ".truth.json")});
  }
  return files;
}

const LabelMeShape* FindShape(const LabelMeDocument& document, const std::string& label) {
  for (const LabelMeShape& shape : document.shapes) {
    if (shape.label == label) return &shape;
  }
  return nullptr;
}

// Checks of the spec's constraints on the true boxes; returns how many were checked.
int CheckConstraints(const CategorySpec& spec, const DemoTruth& truth, const std::string& stem) {
  int checked = 0;
  for (const UnaryConstraint& constraint : spec.unary) {
    for (const DemoPartTruth& part : truth.parts) {
      if (part.component != constraint.type) continue;
      INFO(stem, " ", ToString(constraint.constraint), " ", part.component, "#", part.instance);
      if (constraint.constraint == ConstraintType::kOnGround) {
        CHECK(std::abs(part.box.min_corner().z()) < kExact);
      } else {
        CHECK(std::abs(part.box.center.x()) < kExact);
      }
      ++checked;
    }
  }
  for (const PairwiseConstraint& constraint : spec.pairwise) {
    for (const DemoPartTruth& a : truth.parts) {
      for (const DemoPartTruth& b : truth.parts) {
        if (a.component != constraint.a || b.component != constraint.b) continue;
        if (&a == &b) continue;
        INFO(stem, " ", ToString(constraint.constraint), "(", a.component, "#", a.instance, ", ",
             b.component, "#", b.instance, ")");
        const Cuboid& pa = a.box;
        const Cuboid& pb = b.box;
        switch (constraint.constraint) {
          case ConstraintType::kSymmetry: {
            const int axis = PlaneNormalAxis(constraint.plane);
            Eigen::Vector3d mirrored = pa.center;
            mirrored[axis] = -mirrored[axis];
            CHECK((mirrored - pb.center).norm() < kExact);
            CHECK((pa.size - pb.size).norm() < kExact);
            CHECK(a.instance != b.instance);
            break;
          }
          case ConstraintType::kOn: {
            CHECK(std::abs(pa.min_corner().z() - pb.max_corner().z()) < kExact);
            // One footprint holds the other's centre (a seat on a leg: the leg's top centre
            // lies under the seat; a back on a seat: the back's bottom centre over the seat).
            auto holds = [](const Cuboid& outer, const Eigen::Vector3d& point) {
              return point.x() >= outer.min_corner().x() - kExact &&
                     point.x() <= outer.max_corner().x() + kExact &&
                     point.y() >= outer.min_corner().y() - kExact &&
                     point.y() <= outer.max_corner().y() + kExact;
            };
            CHECK((holds(pb, pa.center) || holds(pa, pb.center)));
            break;
          }
          case ConstraintType::kSide: {
            bool touches = false;
            for (int axis = 0; axis < 2; ++axis) {
              touches |= std::abs(pa.max_corner()[axis] - pb.min_corner()[axis]) < kExact;
              touches |= std::abs(pa.min_corner()[axis] - pb.max_corner()[axis]) < kExact;
            }
            CHECK(touches);
            break;
          }
          default:
            FAIL_CHECK("unexpected pairwise constraint");
        }
        ++checked;
      }
    }
  }
  return checked;
}

TEST_CASE("default demo options are valid") {
  std::string why = "untouched";
  CHECK(DemoOptions().IsValid(&why));
  CHECK(why == "untouched");
}

TEST_CASE("invalid demo options are rejected with the option name and the reason") {
  const std::string dir = FreshDir("demo_invalid");
  auto message_for = [&](const DemoOptions& options) {
    std::string why;
    CHECK_FALSE(options.IsValid(&why));
    const std::string message = InputErrorMessage([&] { GenerateDemoDataset(options, dir); });
    CHECK(message.find(why) != std::string::npos);
    return message;
  };
  DemoOptions options;
  options.category = "sofa";
  const std::string unknown = message_for(options);
  CHECK(unknown.find("demo options: category: unknown category \"sofa\"") == 0);
  for (const char* name : {"chair", "cup", "lamp", "robot", "toy_plane"}) {
    CHECK(unknown.find(name) != std::string::npos);
  }
  options = DemoOptions();
  options.count = -1;
  CHECK(message_for(options).find("demo options: count: must be >= 0") == 0);
  options = DemoOptions();
  options.noise_px = -0.5;
  CHECK(message_for(options).find("demo options: noise_px: must be a finite number >= 0") == 0);
  options.noise_px = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_for(options).find("demo options: noise_px:") == 0);
  options = DemoOptions();
  options.width = 63;
  CHECK(message_for(options).find("demo options: width: must be in 64..4096") == 0);
  options = DemoOptions();
  options.height = 4097;
  CHECK(message_for(options).find("demo options: height: must be in 64..4096") == 0);
  CHECK(FilesUnder(dir).empty());
}

TEST_CASE("the same demo options and seed give byte-identical files, another seed other files") {
  DemoOptions options;
  options.count = 2;
  options.noise_px = 1.5;
  const std::string dir_a = FreshDir("demo_determinism_a");
  const std::string dir_b = FreshDir("demo_determinism_b");
  const std::string dir_c = FreshDir("demo_determinism_c");
  GenerateDemoDataset(options, dir_a);
  GenerateDemoDataset(options, dir_b);
  options.seed = 2;
  GenerateDemoDataset(options, dir_c);
  const auto files_a = FilesUnder(dir_a), files_b = FilesUnder(dir_b), files_c = FilesUnder(dir_c);
  // 5 categories x (category.json + 2 x (png, json, truth.json)).
  REQUIRE(files_a.size() == 5 * 7);
  REQUIRE(files_b.size() == files_a.size());
  for (const auto& [path, bytes] : files_a) {
    INFO(path);
    REQUIRE(files_b.count(path) == 1);
    CHECK(Fnv1a(bytes) == Fnv1a(files_b.at(path)));
    CHECK(bytes == files_b.at(path));
    CHECK(bytes.find(dir_a) == std::string::npos);  // no absolute paths
  }
  CHECK(files_c.size() == files_a.size());
  int differing = 0;
  for (const auto& [path, bytes] : files_a) {
    if (path.find("category.json") == std::string::npos) differing += bytes != files_c.at(path);
  }
  CHECK(differing == 5 * 2 * 3);
}

TEST_CASE("the default demo dataset has the image counts and component averages of Table 2") {
  CHECK(Table2ImageCount("chair") == 42);
  CHECK(Table2ImageCount("cup") == 22);
  CHECK(Table2ImageCount("lamp") == 30);
  CHECK(Table2ImageCount("robot") == 23);
  CHECK(Table2ImageCount("toy_plane") == 15);
  CHECK(Table2ImageCount("toy plane") == 15);
  CHECK(Table2ImageCount("sofa") == 0);
  const std::string dir = FreshDir("demo_table2");
  std::map<std::string, std::vector<DemoFileSummary>> by_category;
  for (const DemoFileSummary& file : GenerateDemoDataset(DemoOptions(), dir)) {
    by_category[file.category].push_back(file);
  }
  // Table 2: number of components / number of training data.
  const std::map<std::string, double> components_per_image = {
      {"chair", 243.0 / 42}, {"cup", 44.0 / 22}, {"lamp", 90.0 / 30},
      {"robot", 130.0 / 23}, {"toy_plane", 63.0 / 15}};
  REQUIRE(by_category.size() == 5);
  for (const auto& [category, average] : components_per_image) {
    INFO(category);
    const std::vector<DemoFileSummary>& files = by_category[category];
    REQUIRE(static_cast<int>(files.size()) == Table2ImageCount(category));
    CHECK(files.front().stem == category + "_01");
    CHECK(files.back().stem == category + "_" + std::to_string(files.size()));
    double components = 0.0;
    for (const DemoFileSummary& file : files) components += file.components;
    CHECK(components / files.size() == doctest::Approx(average).epsilon(0.05));
    CHECK(ReadFileToString(dir + "/" + category + "/category.json") ==
          "{\n  \"category\": \"" + category + "\"\n}\n");
  }
}

TEST_CASE("every demo object has a family whose share, styles and components are its own") {
  const std::string dir = FreshDir("demo_families");
  std::map<std::string, std::map<std::string, int>> images;  // category -> family -> images
  // category.family -> type -> images with it; category.family.type -> style -> parts
  std::map<std::string, std::map<std::string, int>> with_type, styles;
  for (const GeneratedFile& file : Generate(DemoOptions(), dir)) {
    const std::string category = file.summary.category, family = file.truth.family;
    ++images[category][family];
    std::set<std::string> types;
    for (const DemoPartTruth& part : file.truth.parts) {
      types.insert(part.component);
      if (part.instance == 1) ++styles[category + "." + family + "." + part.component][part.style];
    }
    for (const std::string& type : types) ++with_type[category + "." + family][type];
  }
  const std::map<std::string, std::map<std::string, double>> shares = {
      {"chair", {{"dining", 0.64}, {"office", 0.18}, {"stool", 0.18}}},
      {"cup", {{"teacup", 0.41}, {"tumbler", 0.27}, {"travel_mug", 0.32}}},
      {"lamp", {{"classic", 0.37}, {"modern", 0.3}, {"floor", 0.33}}},
      {"robot", {{"walker", 0.35}, {"android", 0.35}, {"rover", 0.3}}},
      {"toy_plane", {{"propeller", 0.33}, {"jet", 0.4}, {"cargo", 0.27}}}};
  REQUIRE(images.size() == shares.size());
  for (const auto& [category, families] : shares) {
    INFO(category);
    CHECK(images[category].size() == families.size());  // no other family name
    for (const auto& [family, share] : families) {
      INFO(family);
      // Stratified over the image index (a Weyl sequence): within two images of the share.
      CHECK(std::abs(images[category][family] - share * Table2ImageCount(category)) <= 2.0);
    }
  }
  // Components a family lacks, and one it always has.
  CHECK(with_type["chair.stool"].count("back") == 0);
  CHECK(with_type["chair.stool"].count("arm") == 0);
  CHECK(with_type["chair.office"].count("front_leg") == 0);
  CHECK(with_type["chair.office"]["base"] == images["chair"]["office"]);
  CHECK(with_type["chair.dining"].count("base") == 0);
  CHECK(with_type["cup.tumbler"].count("handle") == 0);
  CHECK(with_type["cup.teacup"].count("lid") == 0);
  CHECK(2 * with_type["cup.teacup"]["handle"] > images["cup"]["teacup"]);  // unless hidden behind the body
  CHECK(with_type["cup.travel_mug"]["lid"] == images["cup"]["travel_mug"]);
  CHECK(with_type["lamp.modern"].count("finial") == 0);
  CHECK(with_type["robot.rover"].count("leg") == 0);
  CHECK(with_type["robot.walker"].count("base") == 0);
  CHECK(with_type["toy_plane.jet"].count("propeller") == 0);
  CHECK(with_type["toy_plane.propeller"]["propeller"] == images["toy_plane"]["propeller"]);
  // Styles follow the family: a stool's seat is mostly round, which no office chair's is.
  std::map<std::string, int>& stool_seats = styles["chair.stool.seat"];
  CHECK(stool_seats["round"] > stool_seats["box"] + stool_seats["rounded"]);
  CHECK(styles["chair.office.seat"].count("round") == 0);
  CHECK(styles["chair.office.front_leg"].empty());
  std::map<std::string, int>& dining_legs = styles["chair.dining.front_leg"];
  CHECK(dining_legs["turned"] > dining_legs["straight"]);
  CHECK(styles["lamp.floor.pole"].count("turned") == 0);
  CHECK(styles["robot.rover.base"]["wheeled"] == images["robot"]["rover"]);
  // Every two families of a category differ in two types or more (generator version 6): a
  // jet's T-tail and swept wings against a propeller plane's fin and straight wings.
  CHECK(styles["toy_plane.jet.tail"]["t_tail"] == images["toy_plane"]["jet"]);
  CHECK(styles["toy_plane.propeller.tail"]["fin"] == images["toy_plane"]["propeller"]);
  CHECK(styles["cup.teacup.body"]["conical"] == images["cup"]["teacup"]);
}

TEST_CASE("demo truth boxes satisfy their category spec's constraints exactly") {
  DemoOptions options;
  options.count = 6;
  const std::string dir = FreshDir("demo_constraints");
  std::map<std::string, int> checked_by_category;
  std::map<std::string, std::set<std::string>> styles_by_type;
  for (const GeneratedFile& file : Generate(options, dir)) {
    const CategorySpec spec = LoadCategorySpec(file.summary.category);
    checked_by_category[spec.name] += CheckConstraints(spec, file.truth, file.summary.stem);
    for (const DemoPartTruth& part : file.truth.parts) {
      INFO(file.summary.stem, " ", part.component);
      CHECK(spec.FindType(part.component) != nullptr);
      CHECK((part.box.size.array() > 0.0).all());
      styles_by_type[spec.name + "." + part.component].insert(part.style);
    }
  }
  REQUIRE(checked_by_category.size() == 5);
  for (const auto& [category, checked] : checked_by_category) {
    INFO(category);
    // At least four constraints an image; cups three, as a tumbler (no handle) has only its
    // body's GlobReflection and OnGround.
    CHECK(checked >= 6 * (category == "cup" ? 3 : 4));
  }
  // Each image of a category varies: the base types come in several styles.
  for (const char* type : {"chair.seat", "chair.back", "cup.body", "lamp.shade", "robot.head",
                           "toy_plane.wing"}) {
    INFO(type);
    CHECK(styles_by_type[type].size() >= 2);
  }
}

TEST_CASE("at noise 0 the demo frame annotation is the truth camera's projection of the axes") {
  DemoOptions options;
  options.count = 2;
  for (const GeneratedFile& file : Generate(options, FreshDir("demo_frame"))) {
    INFO(file.summary.stem);
    const Camera& camera = file.truth.camera;
    CHECK(camera.width == 640);
    CHECK(camera.height == 480);
    CHECK(camera.focal >= 500.0);
    CHECK(camera.focal <= 1100.0);
    const LabelMeShape* origin = FindShape(file.annotation, "origin");
    const LabelMeShape* up = FindShape(file.annotation, "up");
    REQUIRE(origin != nullptr);
    REQUIRE(up != nullptr);
    CHECK(origin->shape_type == "point");
    CHECK((origin->points[0] - camera.Project(Eigen::Vector3d::Zero())).norm() < kExact);
    CHECK((up->points[0] - camera.Project(Eigen::Vector3d::UnitZ())).norm() < kExact);
    CHECK(up->points[0].y() < origin->points[0].y());  // z points up in the image
    const char* names[3] = {"axis_x", "axis_y", "axis_z"};
    for (int axis = 0; axis < 3; ++axis) {
      const LabelMeShape* line = FindShape(file.annotation, names[axis]);
      REQUIRE(line != nullptr);
      REQUIRE(line->points.size() == 2);
      CHECK((line->points[0] - origin->points[0]).norm() < kExact);
      // The end point is the image of a point on the positive axis, 0.3..0.5 units out.
      const Eigen::Vector2d towards = line->points[1] - line->points[0];
      const Eigen::Vector2d expected =
          camera.Project(0.01 * Eigen::Vector3d::Unit(axis)) - origin->points[0];
      CHECK(towards.normalized().dot(expected.normalized()) > 1.0 - 1e-6);
      CHECK(towards.norm() > 10.0);
    }
  }
}

TEST_CASE("demo noise moves the frame annotation but not the component polygons") {
  DemoOptions options;
  options.category = "chair";
  options.count = 2;
  const auto exact = Generate(options, FreshDir("demo_noise_0"));
  options.noise_px = 2.0;
  const auto noisy = Generate(options, FreshDir("demo_noise_2"));
  REQUIRE(exact.size() == noisy.size());
  for (size_t i = 0; i < exact.size(); ++i) {
    const auto& a = exact[i].annotation.shapes;
    const auto& b = noisy[i].annotation.shapes;
    REQUIRE(a.size() == b.size());
    double frame_shift = 0.0;
    for (size_t s = 0; s < a.size(); ++s) {
      REQUIRE(a[s].label == b[s].label);
      REQUIRE(a[s].points.size() == b[s].points.size());
      for (size_t p = 0; p < a[s].points.size(); ++p) {
        const double shift = (a[s].points[p] - b[s].points[p]).norm();
        if (a[s].shape_type == "polygon") {
          CHECK(shift == 0.0);
        } else {
          frame_shift = std::max(frame_shift, shift);
        }
      }
    }
    CHECK(frame_shift > 0.5);
    CHECK(frame_shift < 2.0 * 6);
  }
}

TEST_CASE("every demo polygon has 3 or more points, an area and lies inside the image") {
  DemoOptions options;
  options.count = 3;
  for (const GeneratedFile& file : Generate(options, FreshDir("demo_polygons"))) {
    INFO(file.summary.stem);
    const LabelMeDocument& document = file.annotation;
    CHECK(document.image_path == file.summary.stem + ".png");
    CHECK(document.image_data.empty());
    CHECK(document.extra.value("version", "") == "5.2.1");
    const Image image = LoadLabelMeImage(document);
    CHECK(image.width == document.image_width);
    CHECK(image.height == document.image_height);
    int polygons = 0;
    for (const LabelMeShape& shape : document.shapes) {
      if (shape.shape_type != "polygon") continue;
      ++polygons;
      INFO(shape.label, "#", shape.group_id.value_or(1));
      CHECK(shape.points.size() >= 3);
      CHECK(std::abs(SignedArea(shape.points)) >= 30.0 / 2);
      for (const Eigen::Vector2d& p : shape.points) {
        CHECK(p.x() >= 0.0);
        CHECK(p.y() >= 0.0);
        CHECK(p.x() <= document.image_width);
        CHECK(p.y() <= document.image_height);
      }
      // One truth entry per polygon.
      int matches = 0;
      for (const DemoPartTruth& part : file.truth.parts) {
        matches += part.component == shape.label && part.instance == shape.group_id.value_or(1);
      }
      CHECK(matches == 1);
    }
    CHECK(polygons == static_cast<int>(file.truth.parts.size()));
    CHECK(polygons == file.summary.components);
  }
}

// Calls visit(file, shape) for every shape whose label starts with `prefix` in the files
// generated with `options`; returns how many.
template <typename Visit>
int ForEachLabelled(const DemoOptions& options, const std::string& dir, const std::string& prefix,
                    Visit visit) {
  int count = 0;
  for (const GeneratedFile& file : Generate(options, FreshDir(dir))) {
    for (const LabelMeShape& shape : file.annotation.shapes) {
      if (shape.label.rfind(prefix, 0) != 0) continue;
      INFO(file.summary.stem, " ", shape.label);
      visit(file, shape);
      ++count;
    }
  }
  return count;
}

TEST_CASE("demo parallel-line annotations are images of box edges parallel to their axis") {
  DemoOptions options;
  options.count = 4;
  options.category = "chair";
  int lines = 0;
  for (const GeneratedFile& file : Generate(options, FreshDir("demo_parallel"))) {
    const Camera& camera = file.truth.camera;
    const Eigen::Matrix3d k = camera.K();
    const Eigen::Matrix3d r = camera.cam_from_world_rotation();
    std::map<std::string, int> per_axis;
    for (const LabelMeShape& shape : file.annotation.shapes) {
      if (shape.label.rfind("parallel_", 0) != 0) continue;
      INFO(file.summary.stem, " ", shape.label);
      REQUIRE(shape.points.size() == 2);
      const int axis = shape.label.back() - 'x';
      REQUIRE((axis >= 0 && axis < 3));
      // The plane through the camera centre and the image line contains the axis direction.
      const Eigen::Vector3d line = shape.points[0].homogeneous().cross(shape.points[1].homogeneous());
      const Eigen::Vector3d plane_normal = (k.transpose() * line).normalized();
      CHECK(std::abs(plane_normal.dot(r.col(axis))) < 1e-6);
      CHECK((shape.points[1] - shape.points[0]).norm() >= 25.0);
      ++per_axis[shape.label];
      ++lines;
    }
    for (const auto& [label, count] : per_axis) CHECK(count >= 2);
  }
  CHECK(lines > 0);
  options.parallel_lines = false;
  CHECK(ForEachLabelled(options, "demo_no_parallel", "parallel_", [](auto&, auto&) {}) == 0);
}

TEST_CASE("demo circle arcs are images of rim circles perpendicular to their axis") {
  // Back-projected with the true camera onto the plane w = 1 of calibration_costs.h (the
  // world-aligned plane one unit from the camera centre along the arc's axis), the points of
  // an arc lie on one circle: fitted exactly through three of them, every other point is on
  // it to 1e-3 of the radius.
  DemoOptions options;
  options.count = 3;
  options.category = "cup";
  const int arcs = ForEachLabelled(
      options, "demo_circles", "circle_", [](const GeneratedFile& file, const LabelMeShape& shape) {
        CHECK(shape.shape_type == "linestrip");
        REQUIRE(shape.points.size() >= 6);
        REQUIRE(shape.label == "circle_z");  // the cups' rims are horizontal
        const Camera& camera = file.truth.camera;
        const Eigen::Matrix3d world_from_cam = camera.cam_from_world_rotation().transpose();
        const Eigen::Matrix3d k_inv = camera.K().inverse();
        std::vector<Eigen::Vector2d> plane;
        for (const Eigen::Vector2d& p : shape.points) {
          const Eigen::Vector3d d = world_from_cam * k_inv * p.homogeneous();
          plane.emplace_back(d.x() / d.z(), d.y() / d.z());
        }
        const size_t n = plane.size();
        const Eigen::Vector2d a = plane[0], b = plane[n / 2], c = plane[n - 1];
        Eigen::Matrix2d m;
        m << 2 * (b - a).transpose(), 2 * (c - a).transpose();
        const Eigen::Vector2d centre =
            m.inverse() * Eigen::Vector2d(b.squaredNorm() - a.squaredNorm(),
                                          c.squaredNorm() - a.squaredNorm());
        const double radius = (a - centre).norm();
        for (const Eigen::Vector2d& p : plane) {
          CHECK(std::abs((p - centre).norm() / radius - 1.0) < 1e-3);
        }
      });
  CHECK(arcs >= 6);
  options.circle_arcs = false;
  CHECK(ForEachLabelled(options, "demo_no_circles", "circle_", [](auto&, auto&) {}) == 0);
}

TEST_CASE("the demo truth JSON round-trips and names the field it cannot read") {
  DemoTruth truth;
  truth.camera.focal = 812.5;
  truth.camera.euler_zyx = {0.1, -0.2, 1.9};
  truth.camera.translation = {0.01, 0.2, 3.5};
  truth.camera.width = 640;
  truth.camera.height = 480;
  DemoPartTruth leg;
  leg.component = "front_leg";
  leg.instance = 2;
  leg.box.center = {0.2, -0.18, 0.22};
  leg.box.size = {0.04, 0.04, 0.44};
  leg.style = "tapered";
  truth.parts.push_back(leg);
  truth.family = "stool";
  const std::string text = DemoTruthToJson(truth);
  CHECK(text.find("\"family\": \"stool\"") != std::string::npos);
  CHECK(text.find("\"camera\"") < text.find("\"components\""));
  CHECK(text.find("\"focal\"") < text.find("\"euler_zyx\""));
  CHECK(text.find("\"euler_zyx\"") < text.find("\"translation\""));
  CHECK(text.find("\"component\"") < text.find("\"instance\""));
  CHECK(text.find("\"center\"") < text.find("\"size\""));
  const DemoTruth parsed = ParseDemoTruth(text, "a.truth.json");
  CHECK(parsed.camera.focal == truth.camera.focal);
  CHECK(parsed.camera.euler_zyx == truth.camera.euler_zyx);
  CHECK(parsed.camera.translation == truth.camera.translation);
  CHECK(parsed.camera.width == 640);
  CHECK(parsed.camera.height == 480);
  REQUIRE(parsed.parts.size() == 1);
  CHECK(parsed.parts[0].component == "front_leg");
  CHECK(parsed.parts[0].instance == 2);
  CHECK(parsed.parts[0].box.center == leg.box.center);
  CHECK(parsed.parts[0].box.size == leg.box.size);
  CHECK(parsed.parts[0].style == "tapered");
  CHECK(parsed.family == "stool");
  CHECK(DemoTruthToJson(parsed) == text);
  // Truth files from before the families have none: optional, and written back without it.
  DemoTruth without_family = truth;
  without_family.family.clear();
  const std::string old_text = DemoTruthToJson(without_family);
  CHECK(old_text.find("family") == std::string::npos);
  CHECK(ParseDemoTruth(old_text, "a.truth.json").family.empty());

  auto error_for = [](const std::string& json) {
    return InputErrorMessage([&] { ParseDemoTruth(json, "b.truth.json"); });
  };
  CHECK(error_for("{").find("b.truth.json: malformed JSON") == 0);
  CHECK(error_for(R"({"components": []})") == "b.truth.json: camera: missing");
  std::string bad_family = text;
  bad_family.replace(bad_family.find("\"stool\""), 7, "3");
  CHECK(error_for(bad_family) == "b.truth.json: family: expected a string, got 3");
  CHECK(error_for(R"({"camera": {"focal": "x"}, "components": []})") ==
        "b.truth.json: camera.focal: expected a number, got \"x\"");
  std::string bad_size = text;
  bad_size.replace(bad_size.find("0.04,"), 5, "\"w\",");
  CHECK(error_for(bad_size).find("b.truth.json: components[0].size[0]: expected a number") == 0);
  CHECK(InputErrorMessage([] { ReadDemoTruth("/nonexistent/x.truth.json"); })
            .find("/nonexistent/x.truth.json") == 0);
}

TEST_CASE("returning false from the demo progress callback stops after complete files") {
  DemoOptions options;
  options.category = "cup";
  options.count = 4;
  const std::string dir = FreshDir("demo_cancel");
  std::vector<std::pair<int, int>> calls;
  const auto written = GenerateDemoDataset(options, dir, [&](int done, int total) {
    calls.emplace_back(done, total);
    return done < 2;
  });
  CHECK(calls == std::vector<std::pair<int, int>>{{1, 4}, {2, 4}});
  REQUIRE(written.size() == 2);
  for (const DemoFileSummary& file : written) {
    const std::string base = dir + "/cup/" + file.stem;
    CHECK_NOTHROW(ReadLabelMe(base + ".json"));
    CHECK_NOTHROW(ReadDemoTruth(base + ".truth.json"));
    CHECK(ReadImage(base + ".png").width == 640);
  }
  CHECK_FALSE(fs::exists(dir + "/cup/cup_03.json"));
  CHECK_FALSE(fs::exists(dir + "/cup/cup_03.png"));
  for (const auto& [path, bytes] : FilesUnder(dir)) CHECK(path.find(".tmp") == std::string::npos);
}

TEST_CASE("a demo output folder that cannot be created gives an InputError naming it") {
  const std::string dir = FreshDir("demo_unwritable");
  WriteFileAtomically(dir + "/blocker", "a file, not a folder");
  DemoOptions options;
  options.category = "lamp";
  options.count = 1;
  const std::string message =
      InputErrorMessage([&] { GenerateDemoDataset(options, dir + "/blocker/out"); });
  CHECK(message.find(dir + "/blocker/out/lamp") == 0);
}

}  // namespace
TEST_CASE("calibration on a small noisy demo subset: circles fix the cups, no blow-ups") {
  // 3 chairs (box parts: parallel lines and silhouette edges) and 3 cups (turned bodies: rim
  // arcs, few straight lines) at the issue's 1.5 px noise. Measured (seed 1): chairs f 9.4 /
  // 2.2 / 6.7 %, cups 7.8 / 14.3 / 6.6 %, rotation all below 2.5 deg. Before the circle arcs
  // the cups came out at 32.8 / 33.0 / 35.3 % (two from the prior); before the MAP prior,
  // single images drifted to +300 % along flat valleys. The dataset's medians are
  // `viewaware evaluate`'s job; these bounds guard the mechanisms.
  const std::string dir = FreshDir("demo_noisy_regression");
  for (const std::string category : {"chair", "cup"}) {
    DemoOptions options;
    options.category = category;
    options.count = 3;
    options.noise_px = 1.5;
    GenerateDemoDataset(options, dir);
  }
  const DatasetEvaluation evaluation = EvaluateDirectory(dir, EvaluationOptions());
  REQUIRE(evaluation.overall.images == 6);
  CHECK(evaluation.overall.failed == 0);
  for (const ImageEvaluation& image : evaluation.images) {
    INFO(image.annotation, ": f ", image.focal_error_pct, " %, rotation ", image.rotation_error_deg,
         " deg, from ", ToString(image.focal_source));
    CHECK(image.focal_error_pct < 20.0);
    CHECK(image.rotation_error_deg < 3.0);
    if (image.category == "cup") CHECK(HasCue(image.focal_source, FocalSource::kCircles));
  }
  CHECK(evaluation.overall.focal_error_pct < 10.0);
  CHECK(evaluation.overall.rotation_error_deg < 2.0);
}

}  // namespace viewaware
