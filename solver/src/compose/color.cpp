// Colour spaces, hue-template harmony (Cohen-Or et al. 2006), themes and palettes (k-means in
// L*a*b*), the hue-shifted palette and the Reinhard transfer (§3.3 "Color Optimization").
#include "viewaware/color.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace viewaware {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWhiteX = 0.950456, kWhiteZ = 1.088754;

double LinearFromSrgb(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double SrgbFromLinear(double c) {
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}
double LabF(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }
double LabFInverse(double f) { return f > 0.206893 ? f * f * f : (f - 16.0 / 116.0) / 7.787; }

Eigen::Vector3d LabFromLinear(const Eigen::Vector3d& linear) {
  const double x = (0.412453 * linear[0] + 0.357580 * linear[1] + 0.180423 * linear[2]) / kWhiteX;
  const double y = 0.212671 * linear[0] + 0.715160 * linear[1] + 0.072169 * linear[2];
  const double z = (0.019334 * linear[0] + 0.119193 * linear[1] + 0.950227 * linear[2]) / kWhiteZ;
  const double fx = LabF(x), fy = LabF(y), fz = LabF(z);
  const double l = y > 0.008856 ? 116.0 * fy - 16.0 : 903.3 * y;
  return {l, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Eigen::Vector3d LinearFromLab(const Eigen::Vector3d& lab) {
  const double fl = (lab[0] + 16.0) / 116.0;
  const double y = lab[0] <= 8.0 ? lab[0] / 903.3 : fl * fl * fl;
  const double fy = lab[0] <= 8.0 ? 7.787 * y + 16.0 / 116.0 : (lab[0] + 16.0) / 116.0;
  const double x = kWhiteX * LabFInverse(lab[1] / 500.0 + fy);
  const double z = kWhiteZ * LabFInverse(fy - lab[2] / 200.0);
  return {3.240479 * x - 1.53715 * y - 0.498535 * z, -0.969256 * x + 1.875991 * y + 0.041556 * z,
          0.055648 * x - 0.204043 * y + 1.057311 * z};
}

// Per-pixel conversions through tables: 8-bit sRGB -> linear exactly; linear -> 8-bit sRGB
// by a 4096-step table (a step is far below one 8-bit level).
struct PixelLab {
  std::array<double, 256> linear{};
  std::array<std::uint8_t, 4097> srgb{};
  PixelLab() {
    for (int i = 0; i < 256; ++i) linear[i] = LinearFromSrgb(i / 255.0);
    for (int i = 0; i <= 4096; ++i) {
      srgb[i] = static_cast<std::uint8_t>(
          std::lround(std::clamp(SrgbFromLinear(i / 4096.0), 0.0, 1.0) * 255.0));
    }
  }
  Eigen::Vector3d Lab(const std::uint8_t* p) const {
    return LabFromLinear({linear[p[0]], linear[p[1]], linear[p[2]]});
  }
  void Rgb(const Eigen::Vector3d& lab, std::uint8_t* p) const {
    const Eigen::Vector3d l = LinearFromLab(lab);
    for (int k = 0; k < 3; ++k) {
      p[k] = srgb[static_cast<int>(std::lround(std::clamp(l[k], 0.0, 1.0) * 4096.0))];
    }
  }
};
const PixelLab& Tables() {
  static const PixelLab tables;
  return tables;
}

double WrapDeg(double d) {  // into (-180, 180]
  d = std::fmod(d, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

double LabHueDeg(const Eigen::Vector3d& lab) {
  return std::atan2(lab[2], lab[1]) * 180.0 / kPi;
}

struct Sector {
  double offset, width;  // centre relative to the rotation; width (degrees)
};
std::vector<Sector> Sectors(HueTemplate t) {
  switch (t) {
    case HueTemplate::kI1: return {{0, 18}};
    case HueTemplate::kV: return {{0, 93.6}};
    case HueTemplate::kL: return {{0, 18}, {90, 79.2}};
    case HueTemplate::kI2: return {{0, 18}, {180, 18}};
    case HueTemplate::kT: return {{0, 180}};
    case HueTemplate::kY: return {{0, 93.6}, {180, 18}};
    case HueTemplate::kX: return {{0, 93.6}, {180, 93.6}};
  }
  return {};
}
constexpr HueTemplate kTemplates[] = {HueTemplate::kI1, HueTemplate::kV, HueTemplate::kL,
                                      HueTemplate::kI2, HueTemplate::kT, HueTemplate::kY,
                                      HueTemplate::kX};

// k-means in L*a*b* (k-means++ seeding from a fixed state): centres and their shares,
// largest first.
ColorSet Cluster(const std::vector<cv::Vec3f>& samples, int k, int attempts) {
  ColorSet set;
  if (samples.empty()) return set;
  k = std::min<int>(k, static_cast<int>(samples.size()));
  cv::Mat data(static_cast<int>(samples.size()), 3, CV_32F,
               const_cast<cv::Vec3f*>(samples.data()));
  cv::Mat labels, centres;
  cv::theRNG().state = 0x5eed;
  cv::kmeans(data, k, labels,
             cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-2),
             std::max(1, attempts), cv::KMEANS_PP_CENTERS, centres);
  std::vector<int> count(k, 0);
  for (int r = 0; r < labels.rows; ++r) ++count[labels.at<int>(r)];
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return count[a] > count[b]; });
  for (int c : order) {
    if (count[c] == 0) continue;
    set.lab.emplace_back(centres.at<float>(c, 0), centres.at<float>(c, 1), centres.at<float>(c, 2));
    set.weights.push_back(static_cast<double>(count[c]) / labels.rows);
  }
  return set;
}

// The rows and columns [x0, x1) x [y0, y1) holding a mask's non-zero pixels.
struct Bounds {
  int x0, y0, x1, y1;
};
Bounds MaskBounds(const Image& mask) {
  Bounds b{mask.width, mask.height, 0, 0};
  for (int y = 0; y < mask.height; ++y) {
    const std::uint8_t* row = mask.at(0, y);
    const std::uint8_t* first = std::find_if(row, row + mask.width, [](std::uint8_t m) { return m != 0; });
    if (first == row + mask.width) continue;
    const std::uint8_t* last = row + mask.width;
    while (*(last - 1) == 0) --last;
    b.x0 = std::min<int>(b.x0, static_cast<int>(first - row));
    b.x1 = std::max<int>(b.x1, static_cast<int>(last - row));
    b.y0 = std::min(b.y0, y);
    b.y1 = y + 1;
  }
  return b;
}

// Calls visit(x, y, lab) for every pixel of `rgb` inside `mask`.
template <typename Visit>
void ForEachMaskedLab(const Image& rgb, const Image& mask, Visit visit) {
  const Bounds b = MaskBounds(mask);
  for (int y = b.y0; y < b.y1; ++y) {
    const std::uint8_t* m = mask.at(0, y);
    for (int x = b.x0; x < b.x1; ++x) {
      if (m[x] != 0) visit(x, y, Tables().Lab(rgb.at(x, y)));
    }
  }
}

}  // namespace

bool ColorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (theme_size < 1) return fail("color.theme_size: must be >= 1");
  if (palette_size < 1) return fail("color.palette_size: must be >= 1");
  if (theme_samples < theme_size) return fail("color.theme_samples: must be >= theme_size");
  if (!(hue_sigma_deg >= 0 && hue_sigma_deg <= 180)) return fail("color.hue_sigma_deg: 0..180");
  if (!(lightness_weight >= 0 && lightness_weight <= 1)) return fail("color.lightness_weight: 0..1");
  if (!(lightness_target > 0)) return fail("color.lightness_target: must be > 0");
  if (!(fidelity >= 0)) return fail("color.fidelity: must be >= 0");
  if (max_rounds < 1) return fail("color.max_rounds: must be >= 1");
  return true;
}

Eigen::Vector3d LabFromRgb(const Eigen::Vector3d& rgb) {
  return LabFromLinear({LinearFromSrgb(rgb[0]), LinearFromSrgb(rgb[1]), LinearFromSrgb(rgb[2])});
}

Eigen::Vector3d RgbFromLab(const Eigen::Vector3d& lab) {
  const Eigen::Vector3d linear = LinearFromLab(lab);
  return {SrgbFromLinear(linear[0]), SrgbFromLinear(linear[1]), SrgbFromLinear(linear[2])};
}

Eigen::Vector3d Rgb255FromLab(const Eigen::Vector3d& lab) {
  const double l = std::clamp(lab[0], 0.0, 100.0);
  auto inside = [](const Eigen::Vector3d& rgb) {
    return (rgb.array() >= -1e-4).all() && (rgb.array() <= 1.0 + 1e-4).all();
  };
  Eigen::Vector3d rgb = RgbFromLab({l, lab[1], lab[2]});
  if (!inside(rgb)) {  // bisect the chroma scale in [0, 1]
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      (inside(RgbFromLab({l, mid * lab[1], mid * lab[2]})) ? lo : hi) = mid;
    }
    rgb = RgbFromLab({l, lo * lab[1], lo * lab[2]});
  }
  return (rgb.cwiseMax(0.0).cwiseMin(1.0) * 255.0);
}

Eigen::Vector3d HsvFromRgb(const Eigen::Vector3d& rgb) {
  const double mx = rgb.maxCoeff(), mn = rgb.minCoeff(), c = mx - mn;
  double h = 0.0;
  if (c > 1e-12) {
    if (mx == rgb[0]) h = 60.0 * std::fmod((rgb[1] - rgb[2]) / c + 6.0, 6.0);
    else if (mx == rgb[1]) h = 60.0 * ((rgb[2] - rgb[0]) / c + 2.0);
    else h = 60.0 * ((rgb[0] - rgb[1]) / c + 4.0);
  }
  return {h, mx > 1e-12 ? c / mx : 0.0, mx};
}

const char* ToString(HueTemplate t) {
  switch (t) {
    case HueTemplate::kI1: return "i";
    case HueTemplate::kV: return "V";
    case HueTemplate::kL: return "L";
    case HueTemplate::kI2: return "I";
    case HueTemplate::kT: return "T";
    case HueTemplate::kY: return "Y";
    case HueTemplate::kX: return "X";
  }
  return "?";
}

double TemplateDistance(HueTemplate m, double rotation_deg, const std::vector<double>& hue_deg,
                        const std::vector<double>& saturation, const std::vector<double>& weight) {
  const std::vector<Sector> sectors = Sectors(m);
  double total = 0.0;
  for (size_t k = 0; k < hue_deg.size(); ++k) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Sector& s : sectors) {
      const double d = std::abs(WrapDeg(hue_deg[k] - rotation_deg - s.offset)) - 0.5 * s.width;
      nearest = std::min(nearest, std::max(0.0, d));
    }
    total += weight[k] * saturation[k] * nearest;
  }
  return total;
}

HarmonyFit FitHueTemplate(const std::vector<double>& hue_deg,
                          const std::vector<double>& saturation,
                          const std::vector<double>& weight) {
  HarmonyFit best;
  best.distance = std::numeric_limits<double>::infinity();
  double mass = 0.0;
  for (size_t k = 0; k < hue_deg.size(); ++k) mass += weight[k] * saturation[k];
  for (HueTemplate m : kTemplates) {
    // F is piecewise linear in alpha; its minima lie where some hue is on a sector border.
    for (size_t k = 0; k < hue_deg.size(); ++k) {
      for (const Sector& s : Sectors(m)) {
        for (double side : {-0.5, 0.5}) {
          const double alpha = WrapDeg(hue_deg[k] - s.offset + side * s.width);
          const double d = TemplateDistance(m, alpha, hue_deg, saturation, weight);
          if (d < best.distance - 1e-12) best = {m, alpha, d, 1.0};
        }
      }
    }
  }
  if (hue_deg.empty()) best.distance = 0.0;
  best.harmony = mass > 1e-12 ? 1.0 - best.distance / (180.0 * mass) : 1.0;
  return best;
}

namespace {

class HueTemplateModel : public CompatibilityModel {
 public:
  explicit HueTemplateModel(const ColorOptions& options)
      : lightness_weight_(options.lightness_weight), lightness_target_(options.lightness_target) {}
  // Cohen-Or's harmony weighs each colour by its saturation (HSV) and, here, its share of
  // the object. The lightness term is ours (Cohen-Or scores hue only): themes whose colours
  // all share one lightness read flat, so up to lightness_target of L* spread earns it.
  double Score(const ColorSet& theme) const override {
    std::vector<double> hue, saturation;
    double mean_l = 0.0, mass = 0.0;
    for (size_t k = 0; k < theme.lab.size(); ++k) {
      const Eigen::Vector3d hsv = HsvFromRgb(Rgb255FromLab(theme.lab[k]) / 255.0);
      hue.push_back(hsv[0]);
      saturation.push_back(hsv[1]);
      mean_l += theme.weights[k] * theme.lab[k][0];
      mass += theme.weights[k];
    }
    if (mass <= 0.0) return 1.0;
    mean_l /= mass;
    double var_l = 0.0;
    for (size_t k = 0; k < theme.lab.size(); ++k) {
      var_l += theme.weights[k] * std::pow(theme.lab[k][0] - mean_l, 2);
    }
    const double lightness = std::min(1.0, std::sqrt(var_l / mass) / lightness_target_);
    const double harmony = FitHueTemplate(hue, saturation, theme.weights).harmony;
    return (1.0 - lightness_weight_) * harmony + lightness_weight_ * lightness;
  }
  std::string Name() const override { return "hue_templates"; }

 private:
  double lightness_weight_, lightness_target_;
};

}  // namespace

std::unique_ptr<CompatibilityModel> MakeHueTemplateModel(const ColorOptions& options) {
  return std::make_unique<HueTemplateModel>(options);
}

ColorSet ExtractTheme(const Image& rgb, const Image& mask, const ColorOptions& options) {
  // The paper extracts a theme "from each image": the object's pixels only (the masks), not
  // the backdrop, which a composite does not carry.
  size_t inside = 0;
  for (std::uint8_t m : mask.pixels) inside += m != 0;
  const size_t stride = std::max<size_t>(1, (inside + options.theme_samples - 1) /
                                                static_cast<size_t>(options.theme_samples));
  std::vector<cv::Vec3f> samples;
  size_t seen = 0;
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width; ++x) {
      if (*mask.at(x, y) == 0 || seen++ % stride != 0) continue;
      const Eigen::Vector3d lab = Tables().Lab(rgb.at(x, y));
      samples.emplace_back(float(lab[0]), float(lab[1]), float(lab[2]));
    }
  }
  return Cluster(samples, options.theme_size, options.kmeans_attempts);
}

ColorSet BuildPalette(const std::vector<ColorSet>& themes, const ColorOptions& options) {
  std::vector<cv::Vec3f> samples;
  for (const ColorSet& theme : themes) {
    for (const Eigen::Vector3d& c : theme.lab) samples.emplace_back(float(c[0]), float(c[1]), float(c[2]));
  }
  return Cluster(samples, options.palette_size, options.kmeans_attempts);
}

ColorSet ShiftPalette(const ColorSet& palette, const Eigen::Vector3d& base_lab, double sigma_deg) {
  // "its hue is assigned to the data-driven palette with variation sigma": we keep the
  // palette's own hue structure, standardised: the palette colour nearest the base colour
  // goes to the base hue, the others' hue offsets from it are scaled to an RMS of sigma.
  // L* and chroma are the palette's; chroma is reduced where the new hue leaves sRGB.
  ColorSet shifted = palette;
  if (palette.lab.empty()) return shifted;
  size_t ref = 0;
  for (size_t k = 1; k < palette.lab.size(); ++k) {
    if ((palette.lab[k] - base_lab).squaredNorm() < (palette.lab[ref] - base_lab).squaredNorm()) {
      ref = k;
    }
  }
  const double base_hue = LabHueDeg(base_lab), ref_hue = LabHueDeg(palette.lab[ref]);
  std::vector<double> offsets;
  double sum2 = 0.0;
  for (const Eigen::Vector3d& c : palette.lab) {
    offsets.push_back(WrapDeg(LabHueDeg(c) - ref_hue));
    sum2 += offsets.back() * offsets.back();
  }
  const double rms = std::sqrt(sum2 / offsets.size());
  for (size_t k = 0; k < palette.lab.size(); ++k) {
    const double chroma = palette.lab[k].tail<2>().norm();
    const double hue = (base_hue + (rms > 1e-9 ? sigma_deg * offsets[k] / rms : 0.0)) * kPi / 180.0;
    const Eigen::Vector3d lab(palette.lab[k][0], chroma * std::cos(hue), chroma * std::sin(hue));
    shifted.lab[k] = LabFromRgb(Rgb255FromLab(lab) / 255.0);
  }
  return shifted;
}

LabStatistics MaskedLabStatistics(const Image& rgb, const Image& mask) {
  LabStatistics stats;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  ForEachMaskedLab(rgb, mask, [&](int, int, const Eigen::Vector3d& lab) {
    sum += lab;
    sum2 += lab.cwiseProduct(lab);
    ++stats.count;
  });
  if (stats.count == 0) return stats;
  stats.mean = sum / stats.count;
  stats.stddev = (sum2 / stats.count - stats.mean.cwiseProduct(stats.mean)).cwiseMax(0.0).cwiseSqrt();
  return stats;
}

Image TransferLabStatistics(const Image& rgb, const Image& mask, const LabStatistics& from,
                            const LabStatistics& to) {
  Image out = rgb;
  Eigen::Vector3d ratio;
  for (int k = 0; k < 3; ++k) ratio[k] = from.stddev[k] > 1e-9 ? to.stddev[k] / from.stddev[k] : 1.0;
  ForEachMaskedLab(rgb, mask, [&](int x, int y, const Eigen::Vector3d& lab) {
    Tables().Rgb((lab - from.mean).cwiseProduct(ratio) + to.mean, out.at(x, y));
  });
  return out;
}

}  // namespace viewaware
