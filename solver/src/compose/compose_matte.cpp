// The background seen through a component, cut from its masks (compose_internal.h).
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <vector>

#include "compose/compose_internal.h"
#include "core/cv_bridge.h"

namespace viewaware::internal {
namespace {

// The background is uniform when 90 % of the pixels outside every mask lie within this many
// levels of their median, per channel (a studio backdrop, a product photo; the demo's
// renders spread 0). A photo's clutter spreads tens of levels: nothing is cut there.
constexpr int kUniformSpread = 4;
// A mask pixel within this many levels of the background colour (every channel) is
// background-coloured (the demo's backdrop against its lightest materials: 25 and more).
constexpr int kHoleColourLevels = 12;
// Smaller enclosed regions are left: a glint, a highlight, a few anti-aliased pixels.
constexpr int kMinHolePixels = 20;
constexpr int kSampleStep = 3;  // the background's colour from every third pixel and row

// The background's colour, or false when it is not uniform (or too little of it is seen).
bool UniformBackground(const ImageObject& object, std::array<int, 3>* colour) {
  const Image& image = object.image;
  if (image.channels != 3 || image.pixels.empty()) return false;
  std::array<std::vector<int>, 3> channels;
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
      for (int k = 0; k < 3; ++k) channels[k].push_back(p[k]);
    }
  }
  if (channels[0].size() < 100) return false;
  for (int k = 0; k < 3; ++k) {
    std::vector<int>& values = channels[k];
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    const int median = values[values.size() / 2];
    for (int& v : values) v = std::abs(v - median);
    const size_t ninety = values.size() * 9 / 10;
    std::nth_element(values.begin(), values.begin() + ninety, values.end());
    if (values[ninety] > kUniformSpread) return false;
    (*colour)[k] = median;
  }
  return true;
}

// Cuts the component's enclosed background-coloured regions; returns the pixels cut.
int CutHoles(const Image& image, const std::array<int, 3>& background, Component* component) {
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
      int distance = 0;
      for (int k = 0; k < 3; ++k) distance = std::max(distance, std::abs(p[k] - background[k]));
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
  std::array<int, 3> background{};
  if (!UniformBackground(*object, &background)) return 0;
  int cut = 0;
  for (Component& component : object->components) {
    if (component.mask.empty() || component.visible_mask.empty()) continue;
    const int cut_here = CutHoles(object->image, background, &component);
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
