// Comparing captures (RenderContext::Capture, Scene3dRenderer::Capture return the pixels)
// and golden-image snapshots. A golden NAME.png lives in a captures folder with NAME.json:
// {"renderer": GL renderer string, "width", "height", "channel_threshold", "max_fraction"}.
#pragma once

#include <string>

#include "viewaware/image.h"

namespace viewaware::viz {

struct CompareOptions {
  int channel_threshold = 8;     // a pixel differs when a channel differs by more than this
  double max_fraction = 0.002;   // passes when at most this fraction of pixels differ
};

struct CompareResult {
  bool passed = false;
  bool same_size = false;
  long differing_pixels = 0;
  double differing_fraction = 0.0;
  int max_channel_difference = 0;
  std::string message;           // one line, e.g. "12 of 307200 pixels differ (0.004%) ..."
};

// Compares two images of the same channel count (1, 3 or 4).
CompareResult CompareImages(const Image& expected, const Image& actual,
                            const CompareOptions& options);

// RGBA: a dimmed grey copy of `actual` with differing pixels (above the threshold) in red.
Image DiffImage(const Image& expected, const Image& actual, int channel_threshold);
// RGBA: expected | actual | diff, side by side.
Image SideBySide(const Image& expected, const Image& actual, const Image& diff);

struct SnapshotOptions {
  std::string golden_dir;        // e.g. SOURCE_DIR/captures
  std::string output_dir;        // where NAME.new.png, NAME.diff.png, NAME.side.png go
  std::string renderer;          // stored in NAME.json when updating
  CompareOptions compare;        // stored when updating; NAME.json's values win when reading
  bool allow_update = true;      // false: never rewrite the golden (e.g. comparing egl to
                                 // the osmesa golden)
};

// True when UPDATE_SNAPSHOTS=1 is set in the environment.
bool UpdateSnapshotsRequested();

// Compares `actual` with golden_dir/NAME.png. On failure writes the three files into
// output_dir. With UpdateSnapshotsRequested() and allow_update, writes the golden and its
// metadata instead and passes. A missing golden fails with a message saying how to make it.
CompareResult CheckSnapshot(const std::string& name, const Image& actual,
                            const SnapshotOptions& options);

}  // namespace viewaware::viz
