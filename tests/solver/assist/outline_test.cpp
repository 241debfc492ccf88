#include <cmath>

#include "solver/assist/assist_test_images.h"
#include "test_util.h"
#include <doctest/doctest.h>

#include "viewaware/assist.h"
#include "viewaware/scene.h"

namespace viewaware {
namespace {

using testing::InputErrorMessage;
using testing::MaskIoU;
using testing::Paint;
using testing::Rectangle;

constexpr testing::Rgb kBackground = {200, 205, 210};
constexpr testing::Rgb kRed = {200, 40, 30};

double PolygonIoU(const Polygon2d& polygon, const Polygon2d& truth, int width, int height) {
  return MaskIoU(PolygonMask(polygon, width, height), PolygonMask(truth, width, height));
}

// The largest distance from a polygon's vertices to the nearest of `corners`.
double CornerDistance(const Polygon2d& polygon, const Polygon2d& corners) {
  double worst = 0.0;
  for (const Eigen::Vector2d& p : polygon) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& c : corners) nearest = std::min(nearest, (p - c).norm());
    worst = std::max(worst, nearest);
  }
  return worst;
}

Eigen::AlignedBox2d Box(double x0, double y0, double x1, double y1) {
  return Eigen::AlignedBox2d(Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1));
}

TEST_CASE("outline: the default options are valid, bad ones say which field") {
  std::string why;
  CHECK(OutlineOptions().IsValid(&why));
  OutlineOptions options;
  options.max_vertices = 2;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "max_vertices must be at least 3");
  options = OutlineOptions();
  options.foreground_strokes.push_back({{{1.0, 2.0}}, 0.0});
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "a stroke's radius_px must be in (0, 1000]");
}

TEST_CASE("outline: a box around a red rectangle gives the rectangle along its pixel edges") {
  Image image = testing::FlatImage(200, 150, kBackground);
  const Polygon2d truth = Rectangle(60, 40, 140, 110);
  Paint(truth, kRed, &image);
  const OutlineResult result = OutlinePart(image, Box(50, 30, 150, 120));
  REQUIRE(result.message.empty());
  CHECK(result.polygon.size() == 4);
  CHECK(SignedArea(result.polygon) > 0.0);
  // Traced 1/8 pixel inside the pixel edges: the corners within 0.2 px, every pixel right.
  CHECK(CornerDistance(result.polygon, truth) < 0.2);
  CHECK(PolygonIoU(result.polygon, truth, 200, 150) == 1.0);
  CHECK(result.region_pixels == 80 * 70);
  CHECK(result.work_scale == 1.0);
}

TEST_CASE("outline: a disc keeps to the vertex budget and still covers it") {
  Image image = testing::FlatImage(200, 200, kBackground);
  Polygon2d disc;
  for (int k = 0; k < 90; ++k) {
    disc.emplace_back(100 + 50 * std::cos(k * M_PI / 45), 100 + 50 * std::sin(k * M_PI / 45));
  }
  Paint(disc, kRed, &image);
  for (int budget : {24, 8}) {
    OutlineOptions options;
    options.max_vertices = budget;
    const OutlineResult result = OutlinePart(image, Box(40, 40, 160, 160), options);
    CAPTURE(budget);
    CHECK(static_cast<int>(result.polygon.size()) <= budget);
    CHECK(result.polygon.size() >= 6);
    // A regular octagon inscribed in the disc covers cos(22.5 deg)^2... of it: about 0.9.
    CHECK(PolygonIoU(result.polygon, disc, 200, 200) > (budget == 8 ? 0.88 : 0.98));
    CHECK(result.tolerance_px >= 1.0);
  }
}

TEST_CASE("outline: claimed pixels decide between two touching parts of one colour") {
  // Two red parts side by side, touching: a plain box around both takes both.
  Image image = testing::FlatImage(200, 120, kBackground);
  const Polygon2d left = Rectangle(40, 30, 100, 90), right = Rectangle(100, 50, 150, 80);
  Paint(left, kRed, &image);
  Paint(right, kRed, &image);
  const Eigen::AlignedBox2d box = Box(30, 20, 160, 100);
  CHECK(PolygonIoU(
            OutlinePart(image, box).polygon,
            {{40, 30}, {100, 30}, {100, 50}, {150, 50}, {150, 80}, {100, 80}, {100, 90}, {40, 90}},
            200, 120) > 0.99);
  OutlineOptions claimed;
  claimed.claimed_mask = PolygonMask(left, 200, 120);  // the left part is drawn already
  CHECK(PolygonIoU(OutlinePart(image, box, claimed).polygon, right, 200, 120) > 0.99);
  // As probable background they stay in the colour models: red is then both, and the claim
  // can be overruled.
  claimed.claimed_definite = false;
  CHECK(OutlinePart(image, box, claimed).region_pixels > 0);
}

TEST_CASE("outline: a background stroke teaches GrabCut a colour that is not the part") {
  // A red part with a blue one beside it, both inside the box: the plain box takes both.
  Image image = testing::FlatImage(200, 120, kBackground);
  const Polygon2d red = Rectangle(40, 30, 100, 90), blue = Rectangle(100, 50, 150, 80);
  Paint(red, kRed, &image);
  Paint(blue, {30, 60, 200}, &image);
  const Eigen::AlignedBox2d box = Box(30, 20, 160, 100);
  CHECK(OutlinePart(image, box).region_pixels == 60 * 60 + 50 * 30);
  OutlineOptions stroked;  // one short stroke on the blue part
  stroked.background_strokes.push_back({{{115.0, 65.0}, {135.0, 65.0}}, 3.0});
  CHECK(PolygonIoU(OutlinePart(image, box, stroked).polygon, red, 200, 120) > 0.99);
  OutlineOptions dot;  // a foreground dot keeps what it touches
  dot.foreground_strokes.push_back({{{70.0, 60.0}}, 2.0});
  CHECK(PolygonIoU(OutlinePart(image, Box(30, 20, 110, 100), dot).polygon, red, 200, 120) > 0.97);
}

TEST_CASE("outline: a large photo is outlined at a lower resolution, mapped back to its pixels") {
  Image image = testing::FlatImage(1600, 1200, kBackground);
  const Polygon2d truth = Rectangle(300, 250, 1300, 1000);
  Paint(truth, kRed, &image);
  const OutlineResult result = OutlinePart(image, Box(250, 200, 1350, 1050));
  CHECK(result.work_scale < 0.5);
  CHECK(result.polygon.size() == 4);
  // One work pixel is 1 / work_scale image pixels: the corners within that.
  CHECK(CornerDistance(result.polygon, truth) < 1.0 / result.work_scale);
  CHECK(PolygonIoU(result.polygon, truth, 1600, 1200) > 0.99);
}

TEST_CASE("outline: bad boxes, images and masks are input errors naming the field") {
  Image image = testing::FlatImage(100, 80, kBackground);
  Paint(Rectangle(30, 20, 70, 60), kRed, &image);
  CHECK(InputErrorMessage([&] { OutlinePart(image, Box(40, 40, 40.2, 60)); }) ==
        "outline: box: empty: it holds no pixel centre");
  CHECK(InputErrorMessage([&] { OutlinePart(image, Eigen::AlignedBox2d()); }) ==
        "outline: box: empty: it holds no pixel centre");
  CHECK(InputErrorMessage([&] { OutlinePart(image, Box(120, 10, 150, 40)); }) ==
        "outline: box: outside the 100x80 image");
  CHECK(InputErrorMessage([&] { OutlinePart(image, Box(0, 0, NAN, 40)); }) ==
        "outline: box: not finite");
  CHECK(InputErrorMessage([&] { OutlinePart(image, Box(-5, -5, 105, 85)); }) ==
        "outline: box: covers the whole image: nothing outside it to learn the background "
        "from (draw a smaller box or background strokes)");
  CHECK(InputErrorMessage([&] { OutlinePart(Image(), Box(0, 0, 10, 10)); }) ==
        "outline: image: empty or inconsistent image");
  OutlineOptions options;
  options.claimed_mask = Image(50, 50, 1);
  CHECK(InputErrorMessage([&] { OutlinePart(image, Box(20, 10, 80, 70), options); }) ==
        "outline: claimed_mask: must be a 1-channel 100x80 mask, got 50x50x1");
  options = OutlineOptions();
  options.iterations = 0;
  CHECK(InputErrorMessage([&] { OutlinePart(image, Box(20, 10, 80, 70), options); }) ==
        "outline: options: iterations must be in 1..20");
  // A box reaching out of the image is clipped, not an error.
  CHECK(OutlinePart(image, Box(20, 10, 180, 70)).polygon.size() == 4);
}

TEST_CASE("outline: a box over nothing but background gives no polygon and says why") {
  Image image = testing::FlatImage(100, 80, kBackground);
  Paint(Rectangle(60, 20, 90, 60), kRed, &image);
  OutlineOptions options;
  options.claimed_mask = Image(100, 80, 1, 255);
  const OutlineResult claimed = OutlinePart(image, Box(10, 10, 50, 70), options);
  CHECK(claimed.polygon.empty());
  CHECK(claimed.message ==
        "the box holds almost nothing but claimed pixels and background strokes");
}

TEST_CASE("mask outline: a mask's largest region along its pixel edges") {
  Image mask(60, 40, 1, 0);
  for (int y = 10; y < 30; ++y) {
    for (int x = 5; x < 45; ++x) mask.at(x, y)[0] = 255;
  }
  mask.at(55, 5)[0] = 255;  // a stray pixel: a smaller region
  double tolerance = 0.0;
  const Polygon2d polygon = MaskOutline(mask, 24, &tolerance);
  CHECK(polygon.size() == 4);
  CHECK(CornerDistance(polygon, Rectangle(5, 10, 45, 30)) < 0.2);
  CHECK(SignedArea(polygon) > 0.0);
  CHECK(tolerance == 1.0);
  CHECK(MaskOutline(Image(10, 10, 1, 0)).empty());
}

}  // namespace
}  // namespace viewaware
