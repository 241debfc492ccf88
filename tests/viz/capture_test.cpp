#include "viewaware/viz/capture.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>

namespace viewaware::viz {
namespace {

Image Checker(int width, int height) {
  Image image(width, height, 4, 255);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = image.at(x, y);
      p[0] = p[1] = p[2] = ((x + y) % 2) ? 200 : 40;
    }
  }
  return image;
}

TEST_CASE("compare passes within the channel threshold and fails on one pixel above it") {
  const Image golden = Checker(8, 8);
  Image changed = golden;
  changed.at(3, 5)[1] = static_cast<std::uint8_t>(changed.at(3, 5)[1] + 5);
  CHECK(CompareImages(golden, changed, {8, 0.0}).passed);
  changed.at(3, 5)[1] = static_cast<std::uint8_t>(changed.at(3, 5)[1] + 20);
  const CompareResult strict = CompareImages(golden, changed, {8, 0.0});
  CHECK_FALSE(strict.passed);
  CHECK(strict.differing_pixels == 1);
  CHECK(strict.max_channel_difference == 25);
  CHECK(CompareImages(golden, changed, {8, 1.0 / 64.0}).passed);  // one pixel in 64 allowed
}

TEST_CASE("compare reports a size mismatch") {
  const CompareResult result = CompareImages(Checker(8, 8), Checker(8, 9), {});
  CHECK_FALSE(result.passed);
  CHECK_FALSE(result.same_size);
  CHECK(result.message == "size differs: expected 8x8x4, got 8x9x4");
}

TEST_CASE("a failed snapshot writes the new, diff and side-by-side images") {
  namespace fs = std::filesystem;
  unsetenv("UPDATE_SNAPSHOTS");
  const fs::path root = fs::path(VIEWAWARE_TEST_OUTPUT_DIR) / "capture_test";
  fs::remove_all(root);
  SnapshotOptions options;
  options.golden_dir = (root / "golden").string();
  options.output_dir = (root / "out").string();
  options.renderer = "test";
  options.compare = {8, 0.0};
  const Image golden = Checker(8, 8);

  CHECK_FALSE(CheckSnapshot("tiny", golden, options).passed);  // no golden yet
  setenv("UPDATE_SNAPSHOTS", "1", 1);
  CHECK(CheckSnapshot("tiny", golden, options).passed);
  unsetenv("UPDATE_SNAPSHOTS");
  CHECK(fs::exists(root / "golden" / "tiny.png"));
  CHECK(fs::exists(root / "golden" / "tiny.json"));
  CHECK(CheckSnapshot("tiny", golden, options).passed);

  Image changed = golden;
  changed.at(6, 2)[0] = static_cast<std::uint8_t>(changed.at(6, 2)[0] ^ 0x80);
  const CompareResult result = CheckSnapshot("tiny", changed, options);
  CHECK_FALSE(result.passed);
  CHECK(result.differing_pixels == 1);
  for (const char* suffix : {".new.png", ".diff.png", ".side.png"}) {
    CHECK(fs::exists(root / "out" / (std::string("tiny") + suffix)));
  }
  const Image diff = ReadImage((root / "out" / "tiny.diff.png").string());
  CHECK(diff.at(6, 2)[0] == 255);
  CHECK(diff.at(6, 2)[1] == 0);
  CHECK(diff.at(0, 0)[0] < 100);  // dimmed elsewhere
  const Image side = ReadImage((root / "out" / "tiny.side.png").string());
  CHECK(side.width == 24);
  CHECK(side.height == 8);
}

}  // namespace
}  // namespace viewaware::viz
