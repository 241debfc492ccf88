// Colour optimisation of a composite (§3.3 "Color Optimization", Fig. 7). In a preprocessing
// stage a 5-colour theme is extracted from every image of a dataset (k-means in CIE L*a*b* on
// a bounded sample of the object's pixels) and the themes' colours are clustered again into
// a 40-colour palette. For a composite, the hue of the base component's major colour is
// assigned to the palette with variation sigma (the shifted palette); a colour of the shifted
// palette is chosen per component type for the highest compatibility; each component's
// colour statistics are then transferred (Reinhard et al. 2001, in L*a*b*, statistics inside
// its mask) so that its major colour becomes the chosen one.
//
// Compatibility. The paper uses O'Donovan et al. 2011, whose trained weights are not
// packaged. The default is a hue-template harmony score (Cohen-Or et al. 2006) with a
// lightness term; a linear model over theme features in O'Donovan's style can be read from
// a file (ReadCompatibilityModel documents the format).
//
// Where the paper is silent (each choice is commented where it is made, in
// solver/src/compose/color*.cpp): which pixels a theme samples, how hue "variation sigma"
// spreads the palette, the theme scored for a composite, a fidelity term keeping chosen
// colours near the components' own, the search (coordinate ascent), and the transfer's
// target statistics.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "viewaware/image.h"

namespace viewaware {

struct ColorOptions {
  int theme_size = 5;             // colours per image theme
  int palette_size = 40;          // colours of the dataset palette
  int theme_samples = 1500;       // object pixels sampled per image for its theme (at most)
  int kmeans_attempts = 2;        // k-means restarts (themes and palette)
  double hue_sigma_deg = 12.0;    // sigma: RMS hue spread of the shifted palette (degrees)
  double lightness_weight = 0.25; // share of the lightness term in the default score (0..1)
  double lightness_target = 10.0; // L* standard deviation of a theme that earns the full term
  double fidelity = 2.0;          // score lost per 100 delta-E a type moves, times its share
  int max_rounds = 6;             // coordinate-ascent rounds of the colour choice
  std::string model_path;         // "": hue templates; else a linear model file (JSON)

  bool IsValid(std::string* why) const;
};

// sRGB (D65) <-> CIE L*a*b* with OpenCV's constants; rgb in 0..1 (RgbFromLab not clamped).
Eigen::Vector3d LabFromRgb(const Eigen::Vector3d& rgb);
Eigen::Vector3d RgbFromLab(const Eigen::Vector3d& lab);
// HSV of an sRGB colour (0..1): hue in degrees [0, 360), saturation and value 0..1.
Eigen::Vector3d HsvFromRgb(const Eigen::Vector3d& rgb);
// 0..255, clamped, the sRGB gamut reached by reducing chroma at fixed L* and hue.
Eigen::Vector3d Rgb255FromLab(const Eigen::Vector3d& lab);

// Colours with weights (shares summing to 1), largest first.
struct ColorSet {
  std::string source;                 // the image a theme came from ("" for palettes)
  std::vector<Eigen::Vector3d> lab;
  std::vector<double> weights;
};

// ---- Compatibility ------------------------------------------------------------------------
// Cohen-Or et al. 2006's hue templates, sectors on the HSV hue wheel (degrees of width, the
// second sector's centre offset): i (18), V (93.6), L (18 + 79.2 at 90), I (18 + 18 at 180),
// T (180), Y (93.6 + 18 at 180), X (93.6 + 93.6 at 180).
enum class HueTemplate { kI1, kV, kL, kI2, kT, kY, kX };
const char* ToString(HueTemplate t);  // "i", "V", "L", "I", "T", "Y", "X"

// F(X, (m, alpha)) = sum_k weight_k * saturation_k * arc(hue_k, nearest sector border of
// template m rotated by alpha), 0 inside a sector; degrees.
double TemplateDistance(HueTemplate m, double rotation_deg, const std::vector<double>& hue_deg,
                        const std::vector<double>& saturation, const std::vector<double>& weight);

struct HarmonyFit {
  HueTemplate templ = HueTemplate::kT;
  double rotation_deg = 0.0;
  double distance = 0.0;  // TemplateDistance at the optimum
  double harmony = 1.0;   // 1 - distance / (180 * sum_k weight_k * saturation_k), in [0, 1]
};
// The template and rotation of least distance (exact: F is piecewise linear in alpha and
// least where a hue lies on a sector border).
HarmonyFit FitHueTemplate(const std::vector<double>& hue_deg,
                          const std::vector<double>& saturation,
                          const std::vector<double>& weight);

// Scores a theme (L*a*b* colours, weights): higher is more compatible.
class CompatibilityModel {
 public:
  virtual ~CompatibilityModel() = default;
  virtual double Score(const ColorSet& theme) const = 0;
  virtual std::string Name() const = 0;
};

// The default: (1 - w) * harmony + w * min(1, stddev(L*) / target), w = lightness_weight;
// harmony from FitHueTemplate on the colours' HSV hue and saturation, weighted.
std::unique_ptr<CompatibilityModel> MakeHueTemplateModel(const ColorOptions& options);

// An O'Donovan-style linear model: score = bias + sum weights[k] * feature[k] over the
// features of the theme padded to 5 colours (the largest repeated) or cut to its 5 largest.
//   {"model": "linear", "bias": 2.5,
//    "features": ["lab_mean", "lab_std"],      // groups, concatenated in this order
//    "weights": [0.01, 0, 0, 0.02, 0, 0]}     // one per feature value
// Groups, for each space S of "rgb" (0..1), "lab", "hsv" (hue 0..1, s, v 0..1):
//   S (15: the 5 colours in theme order), S_sorted (15: sorted by L*), S_diff (12: absolute
//   differences of lightness-sorted neighbours), S_mean, S_std, S_min, S_max (3 each).
// Throws InputError(path, field, reason): unknown group, weights of the wrong length.
std::unique_ptr<CompatibilityModel> ReadCompatibilityModel(const std::string& path);
std::unique_ptr<CompatibilityModel> ParseCompatibilityModel(const std::string& json_text,
                                                            const std::string& path);
// The feature vector a linear model with these groups reads (for tests and the workbench).
std::vector<double> ThemeFeatures(const ColorSet& theme, const std::vector<std::string>& groups);

// ---- Themes and palettes ------------------------------------------------------------------
// k-means (k = min(theme_size, samples)) in L*a*b* over at most theme_samples pixels of
// `rgb` inside `mask` (evenly spread in row order); deterministic.
ColorSet ExtractTheme(const Image& rgb, const Image& mask, const ColorOptions& options);
// k-means (k = min(palette_size, colours)) over every theme's colours; weights = cluster
// sizes' shares.
ColorSet BuildPalette(const std::vector<ColorSet>& themes, const ColorOptions& options);
// The palette with every hue moved to base_hue + sigma * d_k / rms(d): d_k its hue offset
// from the palette colour nearest `base_lab`. L* and chroma kept (chroma reduced into sRGB).
ColorSet ShiftPalette(const ColorSet& palette, const Eigen::Vector3d& base_lab,
                      double sigma_deg);

// ---- Transfer -----------------------------------------------------------------------------
struct LabStatistics {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d stddev = Eigen::Vector3d::Zero();
  int count = 0;
};
LabStatistics MaskedLabStatistics(const Image& rgb, const Image& mask);
// Reinhard: every pixel inside `mask` becomes (lab - from.mean) * to.stddev / from.stddev +
// to.mean per channel (ratio 1 where from.stddev is 0), back to sRGB; outside, a copy.
Image TransferLabStatistics(const Image& rgb, const Image& mask, const LabStatistics& from,
                            const LabStatistics& to);

}  // namespace viewaware
