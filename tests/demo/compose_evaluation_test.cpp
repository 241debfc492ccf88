// The compose metrics (viewaware/compose_evaluation.h) on hand-made images.
#include <doctest/doctest.h>

#include "test_util.h"
#include "viewaware/compose_evaluation.h"

namespace viewaware {
namespace {

// An RGBA image with the rectangle [x0, x1) x [y0, y1) opaque in `rgb`, transparent elsewhere.
Image Rectangle(int x0, int y0, int x1, int y1, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image image(10, 10, 4);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = r, p[1] = g, p[2] = b, p[3] = 255;
    }
  }
  return image;
}

TEST_CASE("silhouette IoU of two overlapping rectangles") {
  // 4x4 at (0,0) and 4x4 at (2,2): intersection 2x2 = 4, union 16 + 16 - 4 = 28.
  const Image a = Rectangle(0, 0, 4, 4, 0, 0, 0), b = Rectangle(2, 2, 6, 6, 0, 0, 0);
  CHECK(SilhouetteIoU(a, b) == doctest::Approx(4.0 / 28.0));
  CHECK(SilhouetteIoU(a, a) == doctest::Approx(1.0));
  CHECK(SilhouetteIoU(Image(10, 10, 4), Image(10, 10, 4)) == doctest::Approx(1.0));
  // alpha 127 is outside, 128 inside.
  Image c = a;
  c.at(0, 0)[3] = 127;
  CHECK(SilhouetteIoU(a, c) == doctest::Approx(15.0 / 16.0));
}

TEST_CASE("label IoU matches grey levels, each image its own") {
  Image a(10, 10, 1), b(10, 10, 1);
  for (int x = 0; x < 5; ++x) *a.at(x, 0) = 40;      // 5 pixels of level 40 in a
  for (int x = 2; x < 8; ++x) *b.at(x, 0) = 200;     // 6 pixels of level 200 in b
  // Overlap x = 2..4 (3 pixels), union x = 0..7 (8 pixels).
  CHECK(LabelIoU(a, 40, b, 200) == doctest::Approx(3.0 / 8.0));
  CHECK(LabelIoU(a, 40, b, 40) == doctest::Approx(0.0));
}

TEST_CASE("pixel error inside the union of the silhouettes, black outside each") {
  // Same 2x2 place: a red (255, 0, 0), b (255, 30, 0): error 30 / 3 = 10 per pixel.
  CHECK(SilhouettePixelError(Rectangle(0, 0, 2, 2, 255, 0, 0), Rectangle(0, 0, 2, 2, 255, 30, 0)) ==
        doctest::Approx(10.0));
  // Disjoint 1x1 squares of grey 90: each pixel compares 90 with black -> 90.
  CHECK(SilhouettePixelError(Rectangle(0, 0, 1, 1, 90, 90, 90), Rectangle(5, 5, 6, 6, 90, 90, 90)) ==
        doctest::Approx(90.0));
  CHECK(SilhouettePixelError(Image(10, 10, 4), Image(10, 10, 4)) == doctest::Approx(0.0));
}

TEST_CASE("side by side: each image over white, 4 columns apart") {
  Image a = Rectangle(0, 0, 1, 1, 10, 20, 30);
  a.at(1, 0)[0] = 0, a.at(1, 0)[3] = 0;  // transparent black -> white
  const Image out = SideBySide({&a, &a});
  CHECK(out.width == 24);
  CHECK(out.height == 10);
  CHECK(out.at(0, 0)[2] == 30);
  CHECK(out.at(1, 0)[0] == 255);
  CHECK(out.at(14, 0)[1] == 20);  // the second image starts at 10 + 4
}

TEST_CASE("a truth that is incomplete is named") {
  ComposeSpec spec;
  spec.path = "case.spec.json";
  spec.extra = {{"truth", {{"image", "t.png"}}}};
  CHECK(testing::InputErrorMessage([&] { ReadCompositeTruth(spec); }) ==
        "case.spec.json: truth: missing or incomplete (image, labels_image, labels)");
}

}  // namespace
}  // namespace viewaware
