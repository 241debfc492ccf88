// Batch synthesis (§4.2, Fig. 13): a component set becomes a compose spec, a batch is cut
// into shards for an external scheduler, and the batch's histograms are drawn.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/cv_bridge.h"
#include "viewaware/synthesis.h"

namespace viewaware {

std::string ResolveModelSource(const std::string& model_path, const std::string& source) {
  const std::filesystem::path p(source);
  if (p.is_absolute()) return source;
  return (std::filesystem::path(model_path).parent_path() / p).lexically_normal().string();
}

ComposeSpec SynthesisComposeSpec(const BnModelFile& file, const std::string& model_path,
                                 const std::string& base_type, const ComponentSet& set) {
  const TrainingSet& data = file.data;
  const int L = static_cast<int>(data.types.size());
  int base = -1;
  for (int l = 0; l < L; ++l) {
    if (data.types[l] == base_type) base = set.sources[l];
  }
  for (int l = 0; l < L && base < 0; ++l) base = set.sources[l];
  ComposeSpec spec;
  spec.path = model_path;
  spec.category = data.category;
  if (base < 0) return spec;  // an empty set: no base (Compose refuses it)
  spec.base = data.observations[base].source;
  spec.base_path = ResolveModelSource(model_path, spec.base);
  nlohmann::ordered_json without = nlohmann::ordered_json::array();
  for (int l = 0; l < L; ++l) {
    const int k = set.sources[l];
    if (k < 0) {
      if (data.observations[base].types[l].count > 0) without.push_back(data.types[l]);
      continue;
    }
    if (k == base) continue;
    ComposePart part;
    part.component = data.types[l];
    part.from = data.observations[k].source;
    part.from_path = ResolveModelSource(model_path, part.from);
    spec.parts.push_back(std::move(part));
  }
  if (!without.empty()) spec.extra["without"] = without;
  return spec;
}

bool ComponentSetConnects(const CategorySpec& spec, const TrainingSet& data, const ComponentSet& set) {
  const int L = static_cast<int>(data.types.size());
  auto paired = [&](int l, int j) {
    return std::any_of(spec.slots.begin(), spec.slots.end(), [&](const SlotPairing& slot) {
      return (slot.host == data.types[l] && slot.guest == data.types[j]) ||
             (slot.host == data.types[j] && slot.guest == data.types[l]);
    });
  };
  auto touches = [&](int l, int j) {  // l's source has a contact with type j
    return data.observations[set.sources[l]].types[l].adjacency[j] > 0;
  };
  std::vector<int> present;
  for (int l = 0; l < L; ++l) {
    if (set.sources[l] >= 0) present.push_back(l);
  }
  if (present.size() <= 1) return true;
  std::vector<bool> reached(L, false);
  std::vector<int> queue = {present.front()};
  reached[present.front()] = true;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int l = queue[q];
    for (int j : present) {
      if (!reached[j] && paired(l, j) && touches(l, j) && touches(j, l)) {
        reached[j] = true;
        queue.push_back(j);
      }
    }
  }
  return queue.size() == present.size();
}

bool ParseShard(const std::string& text, int* index, int* count, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason + ", got \"" + text + "\"";
    return false;
  };
  const size_t slash = text.find('/');
  auto number = [](const std::string& digits, int* value) {
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *value = std::stoi(digits);
    return true;
  };
  int i = 0, n = 0;
  if (slash == std::string::npos || !number(text.substr(0, slash), &i) || !number(text.substr(slash + 1), &n)) {
    return fail("expected I/N, the I-th of N parts (e.g. 2/4)");
  }
  if (n < 1) return fail("N must be at least 1");
  if (i < 1 || i > n) return fail("I must be in 1.." + std::to_string(n));
  *index = i;
  *count = n;
  return true;
}

void ShardRange(int total, int index, int count, int* begin, int* end) {
  const long long t = std::max(0, total);
  *begin = static_cast<int>(t * (index - 1) / count);
  *end = static_cast<int>(t * index / count);
}

namespace {

// One bar chart of value -> number of objects, values from 1 to at least `min_max`.
void DrawHistogram(cv::Mat canvas, const std::vector<int>& values, int min_max, const std::string& title,
                   const std::string& x_label) {
  std::map<int, int> counts;
  int top = min_max;
  for (int v : values) {
    ++counts[v];
    top = std::max(top, v);
  }
  int highest = 1;
  for (const auto& [v, n] : counts) highest = std::max(highest, n);
  const cv::Scalar ink(40, 40, 40), bar(70, 110, 190), grid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const int left = 60, right = canvas.cols - 20, bottom = canvas.rows - 60, top_y = 50;
  cv::putText(canvas, title, {left, 30}, font, 0.6, ink, 1, cv::LINE_AA);
  // Horizontal grid lines at round numbers of objects.
  const int step = std::max(1, highest / 5);
  for (int n = 0; n <= highest; n += step) {
    const int y = bottom - (bottom - top_y) * n / highest;
    cv::line(canvas, {left, y}, {right, y}, grid, 1);
    cv::putText(canvas, std::to_string(n), {left - 8 - 9 * static_cast<int>(std::to_string(n).size()), y + 4},
                font, 0.4, ink, 1, cv::LINE_AA);
  }
  const int slots = top + 1;  // values 0..top
  const double width = double(right - left) / slots;
  for (int v = 0; v <= top; ++v) {
    const int x0 = left + static_cast<int>(v * width + 0.15 * width);
    const int x1 = left + static_cast<int>((v + 1) * width - 0.15 * width);
    const auto found = counts.find(v);
    const int n = found == counts.end() ? 0 : found->second;
    if (n > 0) {
      const int y = bottom - (bottom - top_y) * n / highest;
      cv::rectangle(canvas, {x0, y}, {x1, bottom}, bar, cv::FILLED);
      cv::putText(canvas, std::to_string(n), {x0, y - 5}, font, 0.4, ink, 1, cv::LINE_AA);
    }
    cv::putText(canvas, std::to_string(v), {(x0 + x1) / 2 - 4, bottom + 18}, font, 0.45, ink, 1, cv::LINE_AA);
  }
  cv::line(canvas, {left, bottom}, {right, bottom}, ink, 1);
  cv::line(canvas, {left, bottom}, {left, top_y}, ink, 1);
  cv::putText(canvas, x_label, {left + (right - left) / 2 - 60, bottom + 45}, font, 0.5, ink, 1, cv::LINE_AA);
}

}  // namespace

Image DrawSynthesisHistograms(const std::vector<int>& components_per_object,
                              const std::vector<int>& sources_per_object) {
  Image image(960, 400, 3, 255);
  cv::Mat canvas = internal::MatView(image);
  const std::string objects = " (" + std::to_string(components_per_object.size()) + " objects)";
  DrawHistogram(canvas(cv::Rect(0, 0, 480, 400)), components_per_object, 6, "components per object" + objects,
                "components");
  DrawHistogram(canvas(cv::Rect(480, 0, 480, 400)), sources_per_object, 4, "source images per object" + objects,
                "source images");
  return image;
}

}  // namespace viewaware
