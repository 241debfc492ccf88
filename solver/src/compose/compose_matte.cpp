// The background seen through a component, cut from its masks (compose_internal.h).
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "compose/compose_internal.h"
#include "core/cv_bridge.h"

namespace viewaware::internal {
namespace {

// The backdrop is smooth when 90 % of the pixels outside every mask lie within this many
// levels, per channel, of a quadratic in (x, y) fitted to them: a studio backdrop, a product
// photo, either flat or with the gradient or vignette of its lighting (the demo's renders:
// half flat, half a vertical gradient of 10-30 levels, which a quadratic fits within 0.6).
// A photo's clutter leaves tens of levels: nothing is cut there.
constexpr int kSmoothSpread = 4;
// A mask pixel within this many levels of the backdrop's colour there (every channel) is
// backdrop-coloured (the demo's backdrop against its lightest materials: 25 and more).
constexpr int kHoleColourLevels = 12;
// Smaller enclosed regions are left: a glint, a highlight, a few anti-aliased pixels.
constexpr int kMinHolePixels = 20;
constexpr int kSampleStep = 3;  // the backdrop from every third pixel and row
constexpr int kTerms = 6;       // 1, u, v, u^2, uv, v^2

// The backdrop's colour per channel as a quadratic in the pixel's position, scaled to
// [0, 1] by the image's size so that the fit is well conditioned.
struct Backdrop {
  std::array<std::array<double, kTerms>, 3> coefficients{};
  double inverse_width = 1.0, inverse_height = 1.0;

  void Basis(int x, int y, double* row) const {
    const double u = (x + 0.5) * inverse_width, v = (y + 0.5) * inverse_height;
    row[0] = 1.0;
    row[1] = u;
    row[2] = v;
    row[3] = u * u;
    row[4] = u * v;
    row[5] = v * v;
  }
  std::array<double, 3> ColourAt(int x, int y) const {
    double row[kTerms];
    Basis(x, y, row);
    std::array<double, 3> colour{};
    for (int k = 0; k < 3; ++k) {
      for (int t = 0; t < kTerms; ++t) colour[k] += coefficients[k][t] * row[t];
    }
    return colour;
  }
};

// The backdrop, or false when it is not smooth (or too little of it is seen).
bool SmoothBackdrop(const ImageObject& object, Backdrop* backdrop) {
  const Image& image = object.image;
  if (image.channels != 3 || image.pixels.empty()) return false;
  backdrop->inverse_width = 1.0 / image.width;
  backdrop->inverse_height = 1.0 / image.height;
  struct Sample {
    int x, y;
    std::array<double, 3> colour;
  };
  std::vector<Sample> samples;
  Eigen::Matrix<double, kTerms, kTerms> normal = Eigen::Matrix<double, kTerms, kTerms>::Zero();
  Eigen::Matrix<double, kTerms, 3> moments = Eigen::Matrix<double, kTerms, 3>::Zero();
  Eigen::Matrix<double, kTerms, 1> row;
  for (int y = 0; y < image.height; y += kSampleStep) {
    for (int x = 0; x < image.width; x += kSampleStep) {
      bool inside = false;
      for (const Component& c : object.components) {
        if (!c.mask.empty() && *c.mask.at(x, y) != 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      const std::uint8_t* p = image.at(x, y);
      const Sample sample{x, y, {double(p[0]), double(p[1]), double(p[2])}};
      backdrop->Basis(x, y, row.data());
      normal.selfadjointView<Eigen::Lower>().rankUpdate(row);
      for (int k = 0; k < 3; ++k) moments.col(k) += row * sample.colour[k];
      samples.push_back(sample);
    }
  }
  if (samples.size() < 100) return false;
  // The normal equations, solved by a rank-revealing decomposition: a backdrop seen only in
  // a band (an object filling the frame) leaves some terms unconstrained, and the
  // minimum-norm solution still predicts the pixels seen.
  const Eigen::Matrix<double, kTerms, kTerms> full = normal.selfadjointView<Eigen::Lower>();
  const Eigen::Matrix<double, kTerms, 3> coefficients =
      full.completeOrthogonalDecomposition().solve(moments);
  for (int k = 0; k < 3; ++k) {
    for (int t = 0; t < kTerms; ++t) backdrop->coefficients[k][t] = coefficients(t, k);
  }
  std::array<std::vector<double>, 3> spread;
  for (const Sample& sample : samples) {
    const std::array<double, 3> fitted = backdrop->ColourAt(sample.x, sample.y);
    for (int k = 0; k < 3; ++k) spread[k].push_back(std::abs(sample.colour[k] - fitted[k]));
  }
  const size_t ninety = samples.size() * 9 / 10;
  for (std::vector<double>& channel : spread) {
    std::nth_element(channel.begin(), channel.begin() + ninety, channel.end());
    if (channel[ninety] > kSmoothSpread) return false;
  }
  return true;
}

// Cuts the component's enclosed background-coloured regions; returns the pixels cut.
int CutHoles(const Image& image, const Backdrop& backdrop, Component* component) {
  cv::Mat mask = MatView(component->mask);
  cv::Rect box = cv::boundingRect(mask);
  if (box.empty()) return 0;
  // One pixel round the box, so that a region reaching the box's edge touches the outside.
  box = (box - cv::Point(1, 1) + cv::Size(2, 2)) & cv::Rect(0, 0, mask.cols, mask.rows);
  cv::Mat roi = mask(box), seen = MatView(component->visible_mask)(box);
  cv::Mat like = cv::Mat::zeros(roi.size(), CV_8U);
  for (int y = 0; y < roi.rows; ++y) {
    for (int x = 0; x < roi.cols; ++x) {
      // Only what the photo shows of the component: an occluded pixel shows the part in
      // front, which may be backdrop-coloured (a white part on a white backdrop).
      if (seen.at<std::uint8_t>(y, x) == 0) continue;
      const std::uint8_t* p = image.at(box.x + x, box.y + y);
      const std::array<double, 3> fitted = backdrop.ColourAt(box.x + x, box.y + y);
      double distance = 0.0;
      for (int k = 0; k < 3; ++k) distance = std::max(distance, std::abs(p[k] - fitted[k]));
      if (distance <= kHoleColourLevels) like.at<std::uint8_t>(y, x) = 255;
    }
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(like, labels, stats, centroids, 4, CV_32S);
  if (count <= 1) return 0;
  // A region 4-adjacent to a pixel outside the mask reaches the outline: it is the object's
  // own background-coloured part (a white base's rim), or a gap open to the outside.
  std::vector<char> keep(count, 0);
  for (int y = 0; y < roi.rows; ++y) {
    for (int x = 0; x < roi.cols; ++x) {
      const int label = labels.at<int>(y, x);
      if (label == 0 || keep[label]) continue;
      const bool outline = (x == 0 || roi.at<std::uint8_t>(y, x - 1) == 0) ||
                           (x + 1 == roi.cols || roi.at<std::uint8_t>(y, x + 1) == 0) ||
                           (y == 0 || roi.at<std::uint8_t>(y - 1, x) == 0) ||
                           (y + 1 == roi.rows || roi.at<std::uint8_t>(y + 1, x) == 0);
      if (outline || stats.at<int>(label, cv::CC_STAT_AREA) < kMinHolePixels) keep[label] = 1;
    }
  }
  int cut = 0;
  for (int y = 0; y < roi.rows; ++y) {
    for (int x = 0; x < roi.cols; ++x) {
      const int label = labels.at<int>(y, x);
      if (label == 0 || keep[label]) continue;
      roi.at<std::uint8_t>(y, x) = 0;
      if (!component->texture.empty()) {  // black outside the mask, as ComponentTexture's
        std::uint8_t* t = component->texture.at(box.x + x, box.y + y);
        t[0] = t[1] = t[2] = 0;
      }
      if (seen.at<std::uint8_t>(y, x) != 0) {
        seen.at<std::uint8_t>(y, x) = 0;
        --component->visible_pixel_count;
      }
      --component->pixel_count;
      ++cut;
    }
  }
  return cut;
}

}  // namespace

int CutBackgroundHoles(const SceneOptions& options, ImageObject* object) {
  Backdrop backdrop;
  if (!SmoothBackdrop(*object, &backdrop)) return 0;
  int cut = 0;
  for (Component& component : object->components) {
    if (component.mask.empty() || component.visible_mask.empty()) continue;
    const int cut_here = CutHoles(object->image, backdrop, &component);
    // The occluded pixels were inpainted from the backdrop in the holes too (a pale blotch
    // on a back's post behind an arm): inpainted again from what is left.
    if (cut_here > 0 && !component.texture.empty() &&
        component.visible_pixel_count < component.pixel_count) {
      component.texture = ComponentTexture(object->image, component, options);
    }
    cut += cut_here;
  }
  return cut;
}

}  // namespace viewaware::internal
