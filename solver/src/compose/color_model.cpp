// The O'Donovan-style linear compatibility model read from a file (color.h documents the
// format). O'Donovan et al. 2011 regress a 1-5 rating on some 300 features of a 5-colour
// theme in four colour spaces; their trained weights are not ours to ship, so the feature
// groups here are the plain ones of that paper (the colours, lightness-sorted colours and
// neighbour differences, per-channel mean / std / min / max) in RGB, CIE L*a*b* and HSV, and
// a model file names the groups its weights read.
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>

#include "viewaware/color.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_text.h"

namespace viewaware {
namespace {

constexpr int kThemeColours = 5;

// The theme's colours by weight (largest first), padded with the largest or cut to five.
std::vector<Eigen::Vector3d> FiveColours(const ColorSet& theme) {
  std::vector<size_t> order(theme.lab.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return theme.weights[a] > theme.weights[b]; });
  std::vector<Eigen::Vector3d> five;
  for (size_t k = 0; k < order.size() && five.size() < kThemeColours; ++k) {
    five.push_back(theme.lab[order[k]]);
  }
  while (!five.empty() && five.size() < kThemeColours) five.push_back(five.front());
  return five;
}

Eigen::Vector3d InSpace(const Eigen::Vector3d& lab, const std::string& space) {
  if (space == "lab") return lab;
  const Eigen::Vector3d rgb = Rgb255FromLab(lab) / 255.0;
  if (space == "rgb") return rgb;
  const Eigen::Vector3d hsv = HsvFromRgb(rgb);
  return {hsv[0] / 360.0, hsv[1], hsv[2]};
}

const std::vector<std::string>& Spaces() {
  static const std::vector<std::string> spaces = {"rgb", "lab", "hsv"};
  return spaces;
}
const std::vector<std::pair<std::string, int>>& Kinds() {
  static const std::vector<std::pair<std::string, int>> kinds = {
      {"", 15}, {"_sorted", 15}, {"_diff", 12}, {"_mean", 3}, {"_std", 3}, {"_min", 3}, {"_max", 3}};
  return kinds;
}

// The length of a group's feature vector; 0 for an unknown group.
int GroupLength(const std::string& group) {
  for (const std::string& space : Spaces()) {
    for (const auto& [suffix, length] : Kinds()) {
      if (group == space + suffix) return length;
    }
  }
  return 0;
}

void AppendGroup(const std::vector<Eigen::Vector3d>& five, const std::string& group,
                 std::vector<double>* out) {
  const std::string space = group.substr(0, 3), kind = group.substr(3);
  std::vector<Eigen::Vector3d> colours;
  for (const Eigen::Vector3d& lab : five) colours.push_back(InSpace(lab, space));
  std::vector<size_t> by_lightness(five.size());
  std::iota(by_lightness.begin(), by_lightness.end(), 0);
  std::stable_sort(by_lightness.begin(), by_lightness.end(),
                   [&](size_t a, size_t b) { return five[a][0] < five[b][0]; });
  auto push = [&](const Eigen::Vector3d& v) { out->insert(out->end(), v.data(), v.data() + 3); };
  if (kind.empty()) {
    for (const Eigen::Vector3d& c : colours) push(c);
  } else if (kind == "_sorted") {
    for (size_t k : by_lightness) push(colours[k]);
  } else if (kind == "_diff") {
    for (size_t k = 1; k < by_lightness.size(); ++k) {
      push((colours[by_lightness[k]] - colours[by_lightness[k - 1]]).cwiseAbs());
    }
  } else {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), lo = colours.front(), hi = lo;
    for (const Eigen::Vector3d& c : colours) {
      mean += c / colours.size();
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : colours) var += (c - mean).cwiseAbs2() / colours.size();
    push(kind == "_mean" ? mean : kind == "_std" ? Eigen::Vector3d(var.cwiseSqrt()) : kind == "_min" ? lo : hi);
  }
}

class LinearModel : public CompatibilityModel {
 public:
  LinearModel(std::vector<std::string> groups, std::vector<double> weights, double bias,
              std::string path)
      : groups_(std::move(groups)), weights_(std::move(weights)), bias_(bias), path_(std::move(path)) {}
  double Score(const ColorSet& theme) const override {
    const std::vector<double> x = ThemeFeatures(theme, groups_);
    return std::inner_product(x.begin(), x.end(), weights_.begin(), bias_);
  }
  std::string Name() const override { return "linear:" + path_; }

 private:
  std::vector<std::string> groups_;
  std::vector<double> weights_;
  double bias_;
  std::string path_;
};

}  // namespace

std::vector<double> ThemeFeatures(const ColorSet& theme, const std::vector<std::string>& groups) {
  std::vector<double> features;
  const std::vector<Eigen::Vector3d> five = FiveColours(theme);
  for (const std::string& group : groups) {
    if (five.empty()) {
      features.resize(features.size() + GroupLength(group), 0.0);
    } else {
      AppendGroup(five, group, &features);
    }
  }
  return features;
}

std::unique_ptr<CompatibilityModel> ParseCompatibilityModel(const std::string& json_text,
                                                            const std::string& path) {
  const nlohmann::json root = ParseJsonText<nlohmann::json>(json_text, path);
  if (!root.is_object()) throw InputError(path, "", "expected a JSON object at the top level");
  if (root.value("model", std::string()) != "linear") {
    throw InputError(path, "model", "expected \"linear\"");
  }
  if (!root.contains("features") || !root["features"].is_array()) {
    throw InputError(path, "features", "expected an array of feature group names");
  }
  std::vector<std::string> groups;
  size_t length = 0;
  for (size_t k = 0; k < root["features"].size(); ++k) {
    const nlohmann::json& g = root["features"][k];
    const int n = g.is_string() ? GroupLength(g.get<std::string>()) : 0;
    if (n == 0) {
      throw InputError(path, "features[" + std::to_string(k) + "]",
                       "unknown feature group " + g.dump() +
                           " (rgb, lab, hsv, each optionally _sorted, _diff, _mean, _std, _min, _max)");
    }
    groups.push_back(g.get<std::string>());
    length += n;
  }
  if (!root.contains("weights") || !root["weights"].is_array()) {
    throw InputError(path, "weights", "expected an array of numbers");
  }
  std::vector<double> weights;
  for (const nlohmann::json& w : root["weights"]) {
    if (!w.is_number()) throw InputError(path, "weights", "expected numbers, got " + w.dump());
    weights.push_back(w.get<double>());
  }
  if (weights.size() != length) {
    throw InputError(path, "weights",
                     "expected " + std::to_string(length) + " (the features' length), got " +
                         std::to_string(weights.size()));
  }
  const nlohmann::json bias = root.value("bias", nlohmann::json(0.0));
  if (!bias.is_number()) throw InputError(path, "bias", "expected a number, got " + bias.dump());
  return std::make_unique<LinearModel>(std::move(groups), std::move(weights), bias.get<double>(),
                                       path);
}

std::unique_ptr<CompatibilityModel> ReadCompatibilityModel(const std::string& path) {
  return ParseCompatibilityModel(ReadFileToString(path), path);
}

}  // namespace viewaware
