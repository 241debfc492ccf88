#include "viewaware/viz/capture.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::viz {

namespace {

std::array<int, 4> Rgba(const Image& image, int x, int y) {
  const std::uint8_t* p = image.at(x, y);
  switch (image.channels) {
    case 1: return {p[0], p[0], p[0], 255};
    case 3: return {p[0], p[1], p[2], 255};
    default: return {p[0], p[1], p[2], p[3]};
  }
}

}  // namespace

CompareResult CompareImages(const Image& expected, const Image& actual,
                            const CompareOptions& options) {
  CompareResult result;
  result.same_size = expected.width == actual.width && expected.height == actual.height &&
                     expected.channels == actual.channels;
  if (!result.same_size) {
    result.message = "size differs: expected " + std::to_string(expected.width) + "x" +
                     std::to_string(expected.height) + "x" + std::to_string(expected.channels) +
                     ", got " + std::to_string(actual.width) + "x" +
                     std::to_string(actual.height) + "x" + std::to_string(actual.channels);
    return result;
  }
  const long total = static_cast<long>(expected.width) * expected.height;
  for (long i = 0; i < total; ++i) {
    bool differs = false;
    for (int c = 0; c < expected.channels; ++c) {
      const int d = std::abs(int(expected.pixels[i * expected.channels + c]) -
                             int(actual.pixels[i * actual.channels + c]));
      result.max_channel_difference = std::max(result.max_channel_difference, d);
      if (d > options.channel_threshold) differs = true;
    }
    if (differs) ++result.differing_pixels;
  }
  result.differing_fraction = total > 0 ? double(result.differing_pixels) / total : 0.0;
  result.passed = result.differing_fraction <= options.max_fraction;
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "%ld of %ld pixels differ by more than %d (%.4f%%, allowed %.4f%%); largest "
                "channel difference %d",
                result.differing_pixels, total, options.channel_threshold,
                100.0 * result.differing_fraction, 100.0 * options.max_fraction,
                result.max_channel_difference);
  result.message = buffer;
  return result;
}

Image DiffImage(const Image& expected, const Image& actual, int channel_threshold) {
  Image diff(actual.width, actual.height, 4, 255);
  const bool comparable = expected.width == actual.width && expected.height == actual.height;
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      const auto a = Rgba(actual, x, y);
      bool differs = !comparable;
      if (comparable) {
        const auto e = Rgba(expected, x, y);
        for (int c = 0; c < 4; ++c) differs |= std::abs(a[c] - e[c]) > channel_threshold;
      }
      std::uint8_t* out = diff.at(x, y);
      if (differs) {
        out[0] = 255, out[1] = 0, out[2] = 0;
      } else {
        const int grey = (a[0] * 30 + a[1] * 59 + a[2] * 11) / 100;
        out[0] = out[1] = out[2] = static_cast<std::uint8_t>(grey / 3);
      }
    }
  }
  return diff;
}

Image SideBySide(const Image& expected, const Image& actual, const Image& diff) {
  const Image* parts[3] = {&expected, &actual, &diff};
  int width = 0, height = 0;
  for (const Image* part : parts) {
    width += part->width;
    height = std::max(height, part->height);
  }
  Image side(width, height, 4, 0);
  int x0 = 0;
  for (const Image* part : parts) {
    for (int y = 0; y < part->height; ++y) {
      for (int x = 0; x < part->width; ++x) {
        const auto p = Rgba(*part, x, y);
        std::uint8_t* out = side.at(x0 + x, y);
        for (int c = 0; c < 4; ++c) out[c] = static_cast<std::uint8_t>(p[c]);
      }
    }
    x0 += part->width;
  }
  return side;
}

bool UpdateSnapshotsRequested() {
  const char* value = std::getenv("UPDATE_SNAPSHOTS");
  return value != nullptr && std::string(value) == "1";
}

CompareResult CheckSnapshot(const std::string& name, const Image& actual,
                            const SnapshotOptions& options) {
  namespace fs = std::filesystem;
  const fs::path golden_png = fs::path(options.golden_dir) / (name + ".png");
  const fs::path golden_json = fs::path(options.golden_dir) / (name + ".json");
  if (options.allow_update && UpdateSnapshotsRequested()) {
    fs::create_directories(options.golden_dir);
    WritePng(golden_png.string(), actual);
    const nlohmann::json metadata = {{"renderer", options.renderer},
                                     {"width", actual.width},
                                     {"height", actual.height},
                                     {"channel_threshold", options.compare.channel_threshold},
                                     {"max_fraction", options.compare.max_fraction}};
    WriteFileAtomically(golden_json.string(), metadata.dump(2) + "\n");
    CompareResult result;
    result.passed = result.same_size = true;
    result.message = "updated " + golden_png.string();
    return result;
  }
  if (!fs::exists(golden_png)) {
    CompareResult result;
    result.message = golden_png.string() + ": no golden; run with UPDATE_SNAPSHOTS=1 to make it";
    return result;
  }
  CompareOptions compare = options.compare;
  std::string golden_renderer = "?";
  if (fs::exists(golden_json)) {
    try {
      const auto metadata = nlohmann::json::parse(ReadFileToString(golden_json.string()));
      compare.channel_threshold = metadata.value("channel_threshold", compare.channel_threshold);
      compare.max_fraction = metadata.value("max_fraction", compare.max_fraction);
      golden_renderer = metadata.value("renderer", golden_renderer);
    } catch (const nlohmann::json::exception& error) {
      CompareResult result;
      result.message = golden_json.string() + ": " + error.what();
      return result;
    }
  }
  Image expected = ReadImage(golden_png.string(), /*keep_alpha=*/true);
  if (expected.channels == 3 && actual.channels == 4) {
    Image rgba(expected.width, expected.height, 4, 255);
    for (size_t i = 0; i < size_t(expected.width) * expected.height; ++i) {
      for (int c = 0; c < 3; ++c) rgba.pixels[i * 4 + c] = expected.pixels[i * 3 + c];
    }
    expected = std::move(rgba);
  }
  CompareResult result = CompareImages(expected, actual, compare);
  result.message = name + ": " + result.message + " (golden made with " + golden_renderer + ")";
  if (!result.passed) {
    fs::create_directories(options.output_dir);
    const fs::path out = options.output_dir;
    const Image diff = DiffImage(expected, actual, compare.channel_threshold);
    WritePng((out / (name + ".new.png")).string(), actual);
    WritePng((out / (name + ".diff.png")).string(), diff);
    WritePng((out / (name + ".side.png")).string(), SideBySide(expected, actual, diff));
    result.message += "; wrote " + (out / (name + ".{new,diff,side}.png")).string();
  }
  return result;
}

}  // namespace viewaware::viz
