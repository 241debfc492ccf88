// Colour optimisation (color.h) against hand-computed values: colour spaces, the hue
// templates' distance and best fit, the default score's lightness term, the linear model
// read from a file, themes, the shifted palette and the Reinhard transfer.
#include <doctest/doctest.h>

#include <cmath>

#include "test_util.h"
#include "viewaware/color.h"
#include "viewaware/file_io.h"

namespace viewaware {
namespace {

using Eigen::Vector3d;
using testing::InputErrorMessage;

double HueOf(const Vector3d& lab) { return std::atan2(lab[2], lab[1]) * 180.0 / M_PI; }

TEST_CASE("default colour options are valid") {
  std::string why;
  CHECK(ColorOptions().IsValid(&why));
  ColorOptions bad;
  bad.hue_sigma_deg = -1;
  CHECK_FALSE(bad.IsValid(&why));
  CHECK(why == "color.hue_sigma_deg: 0..180");
}

TEST_CASE("sRGB to L*a*b* and back: white, red") {
  const Vector3d white = LabFromRgb({1, 1, 1});
  CHECK(white[0] == doctest::Approx(100.0).epsilon(1e-4));
  CHECK(std::abs(white[1]) < 0.01);
  CHECK(std::abs(white[2]) < 0.01);
  const Vector3d red = LabFromRgb({1, 0, 0});  // the textbook D65 value
  CHECK(red[0] == doctest::Approx(53.24).epsilon(1e-3));
  CHECK(red[1] == doctest::Approx(80.09).epsilon(2e-3));
  CHECK(red[2] == doctest::Approx(67.20).epsilon(2e-3));
  CHECK((RgbFromLab(red) - Vector3d(1, 0, 0)).norm() < 1e-4);
  // Out of gamut: chroma reduced at the same L*.
  const Vector3d clipped = Rgb255FromLab({50, 150, 0});
  CHECK((clipped.array() >= 0).all());
  CHECK((clipped.array() <= 255).all());
  CHECK(LabFromRgb(clipped / 255.0)[0] == doctest::Approx(50.0).epsilon(1e-2));
}

TEST_CASE("hue-template distance, by hand") {
  // Template i (one 18-degree sector) at 0: hue 0 inside; hue 30 is 30 - 9 = 21 degrees from
  // the border, weighted by saturation 0.5.
  CHECK(TemplateDistance(HueTemplate::kI1, 0.0, {0, 30}, {1, 0.5}, {1, 1}) ==
        doctest::Approx(10.5));
  // Template I (18 at 0 and at 180): hue 200 is 20 - 9 = 11 from the second sector.
  CHECK(TemplateDistance(HueTemplate::kI2, 0.0, {200}, {1}, {1}) == doctest::Approx(11.0));
  // Rotation wraps: template V (93.6) at 350 covers 303.2..36.8.
  CHECK(TemplateDistance(HueTemplate::kV, 350.0, {30, 60}, {1, 1}, {1, 1}) ==
        doctest::Approx(60 - 36.8));
}

TEST_CASE("the best hue template: complementary fits exactly, a triad is 26.4 degrees out") {
  HarmonyFit fit = FitHueTemplate({0, 180}, {1, 1}, {0.5, 0.5});
  CHECK(fit.distance == doctest::Approx(0.0));
  CHECK(fit.harmony == doctest::Approx(1.0));
  // Hues 0, 120, 240: X (two 93.6 sectors, 180 apart) leaves two hues 60 - 46.8 = 13.2 out,
  // and so does Y (its 93.6 sector between two hues, its 18 one on the third); no template
  // does better (a brute-force search over 0.1-degree rotations agrees).
  fit = FitHueTemplate({0, 120, 240}, {1, 1, 1}, {1, 1, 1});
  CHECK(fit.distance == doctest::Approx(26.4));
  const std::string name = ToString(fit.templ);
  CHECK((name == "X" || name == "Y"));
  CHECK(TemplateDistance(HueTemplate::kX, 0.0, {0, 120, 240}, {1, 1, 1}, {1, 1, 1}) ==
        doctest::Approx(26.4));
  CHECK(fit.harmony == doctest::Approx(1.0 - 26.4 / (180.0 * 3)));
}

TEST_CASE("the default score: harmony and the lightness term") {
  ColorOptions options;  // lightness_weight 0.25, lightness_target 10
  const auto model = MakeHueTemplateModel(options);
  // Greys have no saturation: harmony 1. L* 40 and 60, equal shares: std 10 -> term 1.
  ColorSet theme{"", {{40, 0, 0}, {60, 0, 0}}, {0.5, 0.5}};
  CHECK(model->Score(theme) == doctest::Approx(1.0).epsilon(1e-3));
  // L* 45 and 55: std 5 -> term 0.5 -> 0.75 + 0.25 * 0.5.
  theme.lab = {{45, 0, 0}, {55, 0, 0}};
  CHECK(model->Score(theme) == doctest::Approx(0.875).epsilon(1e-3));
  CHECK(model->Name() == "hue_templates");
}

TEST_CASE("a linear compatibility model from a file") {
  const std::string path = testing::FreshDir("color_model") + "/model.json";
  WriteFileAtomically(path, R"({"model": "linear", "bias": 1.0,
                                "features": ["lab_mean", "hsv_max"],
                                "weights": [0.01, 0, 0, 0, 0, 2.0]})");
  const auto model = ReadCompatibilityModel(path);
  // Two greys, padded to five with the larger: L* 50, 70, 50, 50, 50 -> mean 54; the
  // largest HSV value is that of L* 70's grey.
  const ColorSet theme{"", {{50, 0, 0}, {70, 0, 0}}, {0.6, 0.4}};
  const double value_max = Rgb255FromLab({70, 0, 0})[0] / 255.0;
  CHECK(model->Score(theme) == doctest::Approx(1.0 + 0.54 + 2.0 * value_max).epsilon(1e-4));
  CHECK(ThemeFeatures(theme, {"lab_diff"}).size() == 12);
  CHECK(model->Name() == "linear:" + path);
  CHECK(InputErrorMessage([&] {
          ParseCompatibilityModel(R"({"model": "linear", "features": ["lab_mean"], "weights": [1]})",
                                  "m.json");
        }) == "m.json: weights: expected 3 (the features' length), got 1");
  CHECK(InputErrorMessage([&] {
          ParseCompatibilityModel(R"({"model": "linear", "features": ["luv"], "weights": []})",
                                  "m.json");
        }).rfind("m.json: features[0]: unknown feature group \"luv\"", 0) == 0);
  CHECK(InputErrorMessage([&] { ParseCompatibilityModel(R"({"model": "mlp"})", "m.json"); }) ==
        "m.json: model: expected \"linear\"");
}

// A 40 x 20 image: left 30 columns one colour, right 10 another; the mask covers it all.
Image TwoColours(const Vector3d& a, const Vector3d& b) {
  Image image(40, 20, 3);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) {
      const Vector3d& c = x < 30 ? a : b;
      for (int k = 0; k < 3; ++k) image.at(x, y)[k] = static_cast<std::uint8_t>(c[k]);
    }
  }
  return image;
}

TEST_CASE("a theme is the k-means centres of the masked pixels, largest first") {
  const Image image = TwoColours({200, 40, 40}, {30, 60, 200});
  const Image mask(40, 20, 1, 255);
  ColorOptions options;
  options.theme_size = 2;
  const ColorSet theme = ExtractTheme(image, mask, options);
  REQUIRE(theme.lab.size() == 2);
  CHECK(theme.weights[0] == doctest::Approx(0.75));
  CHECK((theme.lab[0] - LabFromRgb(Vector3d(200, 40, 40) / 255.0)).norm() < 0.05);
  CHECK((theme.lab[1] - LabFromRgb(Vector3d(30, 60, 200) / 255.0)).norm() < 0.05);
  // The palette of two themes: each distinct colour once.
  options.palette_size = 3;
  const ColorSet other{"", {LabFromRgb(Vector3d(0.5, 0.5, 0.5))}, {1.0}};
  CHECK(BuildPalette({theme, other}, options).lab.size() == 3);
}

TEST_CASE("the shifted palette: the nearest colour takes the base hue, the rest spread by sigma") {
  const ColorSet palette{"", {{50, 40, 0}, {60, 0, 40}, {40, -40, 0}}, {0.4, 0.3, 0.3}};
  // Hue offsets from the first (nearest the base): 0, 90, 180 -> RMS sqrt((0+8100+32400)/3).
  const Vector3d base(50, 0, -30);  // hue -90
  const ColorSet shifted = ShiftPalette(palette, base, 10.0);
  const double rms = std::sqrt((8100.0 + 32400.0) / 3.0);
  CHECK(HueOf(shifted.lab[0]) == doctest::Approx(-90.0).epsilon(0.01));
  CHECK(HueOf(shifted.lab[1]) == doctest::Approx(-90.0 + 10.0 * 90.0 / rms).epsilon(0.01));
  CHECK(HueOf(shifted.lab[2]) == doctest::Approx(-90.0 + 10.0 * 180.0 / rms).epsilon(0.01));
  for (size_t k = 0; k < 3; ++k) CHECK(shifted.lab[k][0] == doctest::Approx(palette.lab[k][0]).epsilon(0.01));
}

TEST_CASE("the Reinhard transfer moves a patch's mean and std to the target's") {
  // A patch of varied colours; the mask leaves out its first column.
  Image image(16, 16, 3);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = static_cast<std::uint8_t>(90 + 5 * x);
      p[1] = static_cast<std::uint8_t>(60 + 3 * y);
      p[2] = static_cast<std::uint8_t>(40 + 2 * ((x + y) % 7));
    }
  }
  Image mask(16, 16, 1, 255);
  for (int y = 0; y < 16; ++y) *mask.at(0, y) = 0;
  const LabStatistics from = MaskedLabStatistics(image, mask);
  CHECK(from.count == 15 * 16);
  LabStatistics to;
  to.mean = {55, -10, 20};
  to.stddev = {4, 3, 2};
  const Image out = TransferLabStatistics(image, mask, from, to);
  const LabStatistics got = MaskedLabStatistics(out, mask);
  for (int k = 0; k < 3; ++k) {
    CHECK(got.mean[k] == doctest::Approx(to.mean[k]).epsilon(0.02));
    CHECK(got.stddev[k] == doctest::Approx(to.stddev[k]).epsilon(0.1));
  }
  // Outside the mask: untouched.
  for (int y = 0; y < 16; ++y) CHECK(out.at(0, y)[0] == image.at(0, y)[0]);
}

}  // namespace
}  // namespace viewaware
