#include "viewaware/scene.h"

#include <doctest/doctest.h>

#include "test_util.h"
#include "viewaware/file_io.h"

namespace viewaware {
namespace {

using testing::InputErrorMessage;

LabelMeShape Polygon(const std::string& label, std::optional<int> group,
                     std::vector<Eigen::Vector2d> points) {
  LabelMeShape shape;
  shape.label = label;
  shape.group_id = group;
  shape.points = std::move(points);
  return shape;
}

LabelMeShape Box(const std::string& label, std::optional<int> group, double x0, double y0,
                 double x1, double y1) {
  return Polygon(label, group, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

LabelMeShape Point(const std::string& label, Eigen::Vector2d p) {
  LabelMeShape shape;
  shape.label = label;
  shape.shape_type = "point";
  shape.points = {p};
  return shape;
}

LabelMeShape Line(const std::string& label, Eigen::Vector2d a, Eigen::Vector2d b) {
  LabelMeShape shape;
  shape.label = label;
  shape.shape_type = "line";
  shape.points = {a, b};
  return shape;
}

void AddFrame(LabelMeDocument* doc) {
  doc->shapes.push_back(Point("origin", {50, 90}));
  doc->shapes.push_back(Point("up", {50, 40}));
  doc->shapes.push_back(Line("axis_x", {50, 90}, {80, 95}));
  doc->shapes.push_back(Line("axis_y", {50, 90}, {30, 80}));
  doc->shapes.push_back(Line("axis_z", {50, 90}, {50, 60}));
}

// A 100x100 chair-like layout: a seat, a leg under it touching it, a far-away part, and a
// back painted over the top of the seat.
LabelMeDocument ChairDocument() {
  LabelMeDocument doc;
  doc.path = "chair.json";
  doc.image_path = "chair.png";
  doc.image_width = doc.image_height = 100;
  doc.shapes.push_back(Box("seat", std::nullopt, 20, 40, 80, 50));  // 60 x 10 px
  doc.shapes.push_back(Box("front_leg", 1, 22, 50, 26, 90));        // touches the seat
  doc.shapes.push_back(Box("front_leg", 2, 90, 80, 95, 95));        // touches nothing
  doc.shapes.push_back(Box("back", std::nullopt, 20, 10, 80, 44));  // covers seat rows 40..43
  AddFrame(&doc);
  return doc;
}

// Seat pixels: 70 % blue-ish, 30 % red; elsewhere grey.
Image ChairImage() {
  Image image(100, 100, 3, 128);
  for (int y = 40; y < 50; ++y) {
    for (int x = 20; x < 80; ++x) {
      std::uint8_t* p = image.at(x, y);
      const bool red = x >= 62;  // the last 18 of 60 columns
      p[0] = red ? 220 : 30;
      p[1] = red ? 20 : 60;
      p[2] = red ? 20 : 200;
    }
  }
  return image;
}

ImageObject BuildChair(std::vector<std::string>* warnings = nullptr) {
  return BuildImageObject(ChairDocument(), ChairImage(), LoadCategorySpec("chair"),
                          SceneOptions(), warnings);
}

TEST_CASE("default scene options are valid") {
  std::string why;
  CHECK(SceneOptions().IsValid(&why));
  SceneOptions bad;
  bad.contact_samples = 0;
  CHECK_FALSE(bad.IsValid(&why));
  CHECK(why == "contact_samples must be at least 1");
}

TEST_CASE("components keep paint order, names and pixel counts") {
  const ImageObject object = BuildChair();
  REQUIRE(object.components.size() == 4);
  CHECK(object.components[0].name() == "seat#1");
  CHECK(object.components[1].name() == "front_leg#1");
  CHECK(object.components[2].name() == "front_leg#2");
  CHECK(object.components[3].name() == "back#1");
  CHECK(object.FindComponent("back#1") == 3);
  CHECK(object.FindComponent("arm#1") == -1);
  // Pixel centres inside [20, 80) x [40, 50): 60 x 10.
  CHECK(object.components[0].pixel_count == 600);
  CHECK(object.components[1].pixel_count == 4 * 40);
}

TEST_CASE("later shapes occlude earlier ones in the visible mask") {
  const ImageObject object = BuildChair();
  const Component& seat = object.components[0];
  // The back covers seat rows 40..43: 4 of the 10 rows are hidden.
  CHECK(seat.visible_pixel_count == 600 - 4 * 60);
  CHECK(*seat.visible_mask.at(30, 42) == 0);
  CHECK(*seat.visible_mask.at(30, 45) == 255);
  CHECK(*seat.mask.at(30, 42) == 255);
  // The back is painted last, so nothing hides it.
  CHECK(object.components[3].visible_pixel_count == object.components[3].pixel_count);
}

TEST_CASE("textures are built only when asked for, and then as ComponentTexture computes them") {
  const ImageObject lazy = BuildChair();
  CHECK(lazy.components[0].texture.empty());
  SceneOptions options;
  options.build_textures = true;
  const ImageObject eager =
      BuildImageObject(ChairDocument(), ChairImage(), LoadCategorySpec("chair"), options, nullptr);
  for (size_t i = 0; i < eager.components.size(); ++i) {
    CHECK(eager.components[i].texture.pixels ==
          ComponentTexture(lazy.image, lazy.components[i], options).pixels);
  }
}

TEST_CASE("occluded texture pixels are inpainted from the component's own pixels") {
  const ImageObject object = BuildChair();
  Component seat = object.components[0];
  seat.texture = ComponentTexture(object.image, seat, SceneOptions());
  // Row 41 is hidden behind the back; its fill must come from the seat (blue), not the
  // back's grey.
  const std::uint8_t* filled = seat.texture.at(30, 41);
  CHECK(filled[2] > 150);
  CHECK(filled[0] < 80);
  // Outside the mask the texture is black.
  CHECK(seat.texture.at(10, 10)[2] == 0);
}

TEST_CASE("the visible border along an occluder is inpainted too: its colour does not streak") {
  // The photo's edge of the back lies a pixel below its polygon: seat row 44, visible by the
  // annotation, holds the back's dark grey. Inpainting from it would draw the grey over the
  // hidden rows; they and row 44 come from the seat's own blue rows below.
  Image image = ChairImage();
  for (int x = 20; x < 62; ++x) {
    std::uint8_t* p = image.at(x, 44);
    p[0] = p[1] = p[2] = 60;
  }
  const ImageObject object =
      BuildImageObject(ChairDocument(), image, LoadCategorySpec("chair"), SceneOptions(), nullptr);
  const Component& seat = object.components[0];
  const Image texture = ComponentTexture(object.image, seat, SceneOptions());
  for (int y : {41, 43, 44}) {
    CAPTURE(y);
    CHECK(texture.at(30, y)[2] > 150);  // blue, not the grey's 60
    CHECK(texture.at(30, y)[0] < 80);
  }
  CHECK(texture.at(30, 47)[2] == 200);  // the seat's own pixels away from the border kept
}

TEST_CASE("the major colour is the dominant k-means cluster") {
  const ImageObject object = BuildChair();
  const Component& seat = object.components[0];
  // Visible seat rows 44..49: 44 blue columns against 18 red ones, 360 pixels in all.
  CHECK(seat.major_color_rgb.x() == doctest::Approx(30).epsilon(0.05));
  CHECK(seat.major_color_rgb.y() == doctest::Approx(60).epsilon(0.05));
  CHECK(seat.major_color_rgb.z() == doctest::Approx(200).epsilon(0.05));
  CHECK(seat.major_color_share == doctest::Approx(42.0 / 60.0).epsilon(0.01));
  CHECK(seat.major_color_lab.x() > 20.0);  // L* of a mid blue
}

TEST_CASE("the major colour's L*a*b* is CIE's (D65) and converts back to the same sRGB") {
  // A uniform seat of pure red and one of a mid blue: L*a*b* from the CIE formulas
  // (sRGB red = 53.24, 80.09, 67.20; (30, 60, 200) = 33.30, 42.26, -74.72), as OpenCV's
  // cv::COLOR_RGB2Lab gives them.
  for (const auto& [rgb, lab] :
       {std::pair{Eigen::Vector3d(255, 0, 0), Eigen::Vector3d(53.24, 80.09, 67.20)},
        std::pair{Eigen::Vector3d(30, 60, 200), Eigen::Vector3d(33.30, 42.26, -74.72)}}) {
    Image image(100, 100, 3, 0);
    for (int y = 0; y < 100; ++y) {
      for (int x = 0; x < 100; ++x) {
        for (int c = 0; c < 3; ++c) image.at(x, y)[c] = static_cast<std::uint8_t>(rgb[c]);
      }
    }
    const ImageObject object =
        BuildImageObject(ChairDocument(), image, LoadCategorySpec("chair"), SceneOptions(), nullptr);
    const Component& seat = object.components[0];
    CHECK((seat.major_color_lab - lab).cwiseAbs().maxCoeff() < 0.02);
    CHECK((seat.major_color_rgb - rgb).cwiseAbs().maxCoeff() < 0.01);
  }
}

TEST_CASE("a polygon with thousands of redundant points gives the same object as the plain one") {
  // Each side of every component polygon split into 2 000 collinear points (a mask tracer's
  // output): the same masks, pixel for pixel, the same colours and the same contact graph.
  LabelMeDocument dense = ChairDocument();
  for (LabelMeShape& shape : dense.shapes) {
    if (shape.shape_type != "polygon") continue;
    Polygon2d points;
    for (size_t i = 0; i < shape.points.size(); ++i) {
      const Eigen::Vector2d a = shape.points[i], b = shape.points[(i + 1) % shape.points.size()];
      for (int k = 0; k < 2000; ++k) points.push_back(a + (b - a) * (k / 2000.0));
    }
    shape.points = points;
  }
  const ImageObject plain = BuildChair();
  const ImageObject object =
      BuildImageObject(dense, ChairImage(), LoadCategorySpec("chair"), SceneOptions(), nullptr);
  REQUIRE(object.components.size() == plain.components.size());
  for (size_t i = 0; i < plain.components.size(); ++i) {
    CAPTURE(i);
    CHECK(object.components[i].silhouette.size() == 4 * 2000);
    CHECK(object.components[i].mask.pixels == plain.components[i].mask.pixels);
    CHECK(object.components[i].visible_mask.pixels == plain.components[i].visible_mask.pixels);
    CHECK(object.components[i].major_color_rgb == plain.components[i].major_color_rgb);
  }
  REQUIRE(object.edges.size() == plain.edges.size());
  for (size_t e = 0; e < plain.edges.size(); ++e) {
    CHECK(object.edges[e].a == plain.edges[e].a);
    CHECK(object.edges[e].b == plain.edges[e].b);
    CHECK(object.edges[e].overlap_pixels == plain.edges[e].overlap_pixels);
  }
}

TEST_CASE("touching silhouettes are joined by an edge with contact points between them") {
  const ImageObject object = BuildChair();
  // seat-leg#1 touch (shared boundary y = 50); seat-back overlap; leg#2 is alone.
  REQUIRE(object.edges.size() == 2);
  const ContactEdge& seat_leg = object.edges[0];
  CHECK(seat_leg.a == 0);
  CHECK(seat_leg.b == 1);
  REQUIRE_FALSE(seat_leg.contact_points.empty());
  for (const Eigen::Vector2d& p : seat_leg.contact_points) {
    CHECK(p.y() == doctest::Approx(50).epsilon(0.05));
    CHECK(p.x() >= 20);
    CHECK(p.x() <= 28);
  }
  CHECK(object.edges[1].a == 0);
  CHECK(object.edges[1].b == 3);
  CHECK(object.Neighbours(2).empty());
  CHECK(object.Neighbours(0) == std::vector<int>{1, 3});
}

TEST_CASE("the contact tolerance decides whether a gap is a contact") {
  LabelMeDocument doc = ChairDocument();
  doc.shapes[1] = Box("front_leg", 1, 22, 53, 26, 90);  // a 3 px gap under the seat
  SceneOptions options;
  options.contact_tolerance_px = 2.0;
  const CategorySpec chair = LoadCategorySpec("chair");
  CHECK(BuildImageObject(doc, ChairImage(), chair, options, nullptr).Neighbours(1).empty());
  options.contact_tolerance_px = 4.0;
  CHECK(BuildImageObject(doc, ChairImage(), chair, options, nullptr).Neighbours(1) ==
        std::vector<int>{0});
}

TEST_CASE("the coordinate frame is read from points and lines") {
  const CoordinateFrame frame = ExtractCoordinateFrame(ChairDocument());
  CHECK(frame.origin == Eigen::Vector2d(50, 90));
  CHECK(frame.up == Eigen::Vector2d(50, 40));
  CHECK(frame.axes[0].to == Eigen::Vector2d(80, 95));
  CHECK(frame.axes[2].direction() == Eigen::Vector2d(0, -30));
  CHECK(frame.parallel[0].empty());
  LabelMeDocument doc = ChairDocument();
  doc.shapes.push_back(Line("parallel_y", {0, 0}, {10, 3}));
  doc.shapes.push_back(Line("parallel_y", {0, 9}, {10, 11}));
  CHECK(ExtractCoordinateFrame(doc).parallel[1].size() == 2);
  // Circle arcs: linestrips of at least 5 points; the wrong type or too few named.
  LabelMeShape arc = Line("circle_z", {0, 0}, {10, 3});
  arc.shape_type = "linestrip";
  arc.points = {{0, 0}, {5, 2}, {10, 3}, {15, 2}, {20, 0}};
  doc.shapes.push_back(arc);
  const CoordinateFrame with_arc = ExtractCoordinateFrame(doc);
  REQUIRE(with_arc.circles[2].size() == 1);
  CHECK(with_arc.circles[2][0].size() == 5);
  CHECK(with_arc.circles[0].empty());
  const int index = static_cast<int>(doc.shapes.size()) - 1;
  doc.shapes.back().points.resize(4);
  CHECK(InputErrorMessage([&] { ExtractCoordinateFrame(doc); }) ==
        "chair.json: shapes[" + std::to_string(index) +
            "].points: 'circle_z' needs at least 5 points on the circle, got 4");
  doc.shapes.back().shape_type = "point";
  CHECK(InputErrorMessage([&] { ExtractCoordinateFrame(doc); }) ==
        "chair.json: shapes[" + std::to_string(index) +
            "].shape_type: 'circle_z' must be a linestrip of points along the circle, got "
            "'point'");
}

TEST_CASE("a document without any frame shape says so once, with what to do") {
  LabelMeDocument frameless = ChairDocument();
  frameless.shapes.resize(4);  // the polygons alone, as `viewaware import` writes them
  frameless.shapes.push_back(Line("parallel_x", {0, 0}, {10, 3}));  // not a frame shape
  const std::string expected =
      "chair.json: no coordinate frame: add one in the workbench (origin, axes, up)";
  CHECK(InputErrorMessage([&] { ExtractCoordinateFrame(frameless); }) == expected);
  CHECK(InputErrorMessage([&] {
          BuildImageObject(frameless, ChairImage(), LoadCategorySpec("chair"), SceneOptions(),
                           nullptr);
        }) == expected);
  // A partial frame names what is missing, as before.
  LabelMeDocument only_up = frameless;
  only_up.shapes.push_back(Point("up", {50, 40}));
  CHECK(InputErrorMessage([&] { ExtractCoordinateFrame(only_up); })
            .rfind("chair.json: shapes: no 'origin' point: the coordinate frame is missing", 0) ==
        0);
}

TEST_CASE("labels outside the category are warned about and only occlude") {
  LabelMeDocument doc = ChairDocument();
  doc.shapes.insert(doc.shapes.begin() + 1, Box("cushion", std::nullopt, 20, 45, 80, 50));
  std::vector<std::string> warnings;
  const ImageObject object = BuildImageObject(doc, ChairImage(), LoadCategorySpec("chair"),
                                              SceneOptions(), &warnings);
  CHECK(object.components.size() == 4);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] ==
        "chair.json: shapes[1]: label 'cushion' is not a type of category 'chair'; it only "
        "occludes (label it 'occluder' to say so)");
  // The cushion hides the seat's lower rows 45..49, the back rows 40..43: one row left.
  CHECK(object.components[0].visible_pixel_count == 60);
  // Labelled 'occluder': the same occlusion, no warning.
  doc.shapes[1].label = kOccluderLabel;
  warnings.clear();
  const ImageObject occluded = BuildImageObject(doc, ChairImage(), LoadCategorySpec("chair"),
                                                SceneOptions(), &warnings);
  CHECK(warnings.empty());
  CHECK(occluded.components.size() == 4);
  CHECK(occluded.components[0].visible_pixel_count == 60);
}

TEST_CASE("degenerate annotations are rejected with the shape index and reason") {
  const CategorySpec chair = LoadCategorySpec("chair");
  const Image image = ChairImage();
  auto build = [&](const LabelMeDocument& doc) {
    BuildImageObject(doc, image, chair, SceneOptions(), nullptr);
  };
  LabelMeDocument two_points = ChairDocument();
  two_points.shapes[0].points.resize(2);
  CHECK(InputErrorMessage([&] { build(two_points); }) ==
        "chair.json: shapes[0].points: polygon 'seat' needs at least 3 points, got 2");

  LabelMeDocument flat = ChairDocument();
  flat.shapes[1] = Polygon("front_leg", 1, {{10, 10}, {20, 20}, {30, 30}});
  CHECK(InputErrorMessage([&] { build(flat); }) ==
        "chair.json: shapes[1].points: polygon 'front_leg' has zero area");

  LabelMeDocument duplicate = ChairDocument();
  duplicate.shapes[2].group_id = 1;
  CHECK(InputErrorMessage([&] { build(duplicate); }) ==
        "chair.json: shapes[2].group_id: component 'front_leg#1' is already shapes[1] (give "
        "each instance its own group_id)");

  LabelMeDocument no_origin = ChairDocument();
  no_origin.shapes.erase(no_origin.shapes.begin() + 4);
  CHECK(InputErrorMessage([&] { build(no_origin); })
            .rfind("chair.json: shapes: no 'origin' point: the coordinate frame is missing", 0) ==
        0);

  LabelMeDocument short_axis = ChairDocument();
  short_axis.shapes[7].points.pop_back();
  CHECK(InputErrorMessage([&] { build(short_axis); }) ==
        "chair.json: shapes[7].points: 'axis_y' needs exactly 2 points, got 1");

  LabelMeDocument up_on_origin = ChairDocument();
  up_on_origin.shapes[5].points[0] = {50, 90};
  CHECK(InputErrorMessage([&] { build(up_on_origin); }) ==
        "chair.json: shapes[5]: 'up' lies on 'origin'");

  LabelMeDocument tiny = ChairDocument();
  tiny.shapes[2] = Box("front_leg", 2, 90.2, 80.2, 90.4, 80.4);
  CHECK(InputErrorMessage([&] { build(tiny); }) ==
        "chair.json: shapes[2].points: polygon 'front_leg' covers 0 pixels (fewer than 4)");

  LabelMeDocument nothing = ChairDocument();
  nothing.shapes.erase(nothing.shapes.begin(), nothing.shapes.begin() + 4);
  CHECK(InputErrorMessage([&] { build(nothing); }) ==
        "chair.json: shapes: no component polygons of category 'chair'");
}

TEST_CASE("without masks and colours the object is built from the image's size, the same") {
  const ImageObject full = BuildChair();
  Image size_only;
  size_only.width = size_only.height = 100;
  size_only.channels = 3;
  const SceneOptions geometry = SceneOptions::GeometryOnly();
  const ImageObject object =
      BuildImageObject(ChairDocument(), size_only, LoadCategorySpec("chair"), geometry, nullptr);
  CHECK(object.image.width == 100);
  CHECK(object.image.pixels.empty());
  REQUIRE(object.components.size() == full.components.size());
  for (size_t i = 0; i < full.components.size(); ++i) {
    CAPTURE(i);
    CHECK(object.components[i].mask.empty());
    CHECK(object.components[i].visible_mask.empty());
    CHECK(object.components[i].pixel_count == full.components[i].pixel_count);
    CHECK(object.components[i].visible_pixel_count == full.components[i].visible_pixel_count);
    CHECK(object.components[i].major_color_share == 0.0);
  }
  REQUIRE(object.edges.size() == full.edges.size());
  for (size_t e = 0; e < full.edges.size(); ++e) {
    CHECK(object.edges[e].a == full.edges[e].a);
    CHECK(object.edges[e].b == full.edges[e].b);
    CHECK(object.edges[e].overlap_pixels == full.edges[e].overlap_pixels);
    CHECK(object.edges[e].contact_points == full.edges[e].contact_points);
  }
  // Colours need the pixels; textures need the masks.
  SceneOptions colours = geometry;
  colours.build_colors = true;
  CHECK(InputErrorMessage([&] {
          BuildImageObject(ChairDocument(), size_only, LoadCategorySpec("chair"), colours,
                           nullptr);
        }) == "chair.json: imagePath: the image is empty or not RGB");
  SceneOptions textures = SceneOptions();
  textures.build_masks = false;
  textures.build_textures = true;
  std::string why;
  CHECK_FALSE(textures.IsValid(&why));
  CHECK(why == "build_textures needs build_masks");
}

TEST_CASE("a polygon reaching outside the image is masked inside it only, at its own box") {
  LabelMeDocument doc = ChairDocument();
  doc.shapes[2] = Box("front_leg", 2, 90, 80, 130, 140);  // 10 x 20 px inside the image
  const ImageObject object =
      BuildImageObject(doc, ChairImage(), LoadCategorySpec("chair"), SceneOptions(), nullptr);
  const Component& leg = object.components[2];
  CHECK(leg.pixel_count == 10 * 20);
  CHECK(leg.mask.width == 100);
  CHECK(*leg.mask.at(99, 99) == 255);
  CHECK(*leg.mask.at(89, 99) == 0);
  CHECK(*leg.mask.at(95, 79) == 0);
}

TEST_CASE("the category comes from category.json beside the annotation") {
  const std::string dir = testing::FreshDir("resolve_category");
  WriteFileAtomically(dir + "/category.json", R"({"category": "cup"})");
  CHECK(ResolveCategory(dir + "/a.json", "").name == "cup");
  CHECK(ResolveCategory(dir + "/a.json", "lamp").name == "lamp");
  WriteFileAtomically(dir + "/category.json", R"({"category": "sofa"})");
  CHECK(InputErrorMessage([&] { ResolveCategory(dir + "/a.json", ""); })
            .rfind(dir + "/category.json: category: neither a built-in category", 0) == 0);
  const std::string empty = testing::FreshDir("resolve_category_none");
  CHECK(InputErrorMessage([&] { ResolveCategory(empty + "/a.json", ""); }) ==
        empty + "/a.json: category: unknown category: no category.json beside the file and no "
                "--category");
}

TEST_CASE("PolygonMask: a W x H box covers W x H pixels, clipped to the image") {
  const Image mask = PolygonMask({{10, 20}, {30, 20}, {30, 25}, {10, 25}}, 40, 30);
  REQUIRE(mask.width == 40);
  REQUIRE(mask.channels == 1);
  int inside = 0;
  for (std::uint8_t v : mask.pixels) inside += v == 255;
  CHECK(inside == 20 * 5);
  CHECK(mask.at(10, 20)[0] == 255);
  CHECK(mask.at(29, 24)[0] == 255);
  CHECK(mask.at(30, 24)[0] == 0);
  const Image clipped = PolygonMask({{-10, -10}, {5, -10}, {5, 5}, {-10, 5}}, 40, 30);
  inside = 0;
  for (std::uint8_t v : clipped.pixels) inside += v == 255;
  CHECK(inside == 25);
  CHECK(PolygonMask({}, 8, 4).pixels == std::vector<std::uint8_t>(32, 0));
}

}  // namespace
}  // namespace viewaware
