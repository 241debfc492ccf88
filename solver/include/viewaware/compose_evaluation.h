// Composites (§3.3) against the demo's true composites (viewaware/demo.h writes, per compose
// case, <case>.truth.png and <case>.truth.labels.png with the grey level of each component in
// the spec's "truth.labels"). The paper reports no such figures; this is our measurement:
//   iou                 whole-object silhouette IoU (alpha >= 128 against the truth's)
//   component_iou       per component, matched by name (0 for a name the truth lacks)
//   contact gaps        after the 2D conjoin, distance between matched slot-point centres
//   pixel_error         mean absolute RGB error (0..255) inside the union of the silhouettes
//                       (outside its own silhouette an image counts as black)
#pragma once

#include <map>
#include <string>
#include <vector>

#include "viewaware/compose.h"
#include "viewaware/image.h"

namespace viewaware {

// IoU of the pixels with alpha >= 128 (RGBA images of one size; an image without alpha is
// all inside). 1 when both are empty.
double SilhouetteIoU(const Image& a, const Image& b);
// IoU of the pixels of grey level level_a in a and level_b in b (1-channel, one size).
double LabelIoU(const Image& a, int level_a, const Image& b, int level_b);
// Mean absolute RGB error inside the union of the two silhouettes (0 when empty).
double SilhouettePixelError(const Image& a, const Image& b);

struct CompositeTruth {
  Image rgba, labels;
  std::map<std::string, int> levels;  // component name -> grey level in `labels`
};
// Reads the spec's "truth" {image, labels_image, labels}. Throws InputError(spec, "truth", ..).
CompositeTruth ReadCompositeTruth(const ComposeSpec& spec);

struct CompositeMetrics {
  double iou = 0.0;
  std::map<std::string, double> component_iou;
  std::vector<double> contact_gaps_px;
  double pixel_error = 0.0;
  double time_s = 0.0;  // of Compose
};
// Throws InputError(spec, "truth.image", ...) when the sizes differ.
CompositeMetrics EvaluateComposite(const Composition& composition, const CompositeTruth& truth);

struct ComposeModeMedians {
  int cases = 0, failed = 0;
  double iou_median = 0, component_iou_median = 0, contact_gap_px_median = 0;
  double pixel_error_median = 0, time_s_median = 0;
};

struct ComposeCaseEvaluation {
  std::string spec;
  std::string error;  // not empty: the case failed (InputError's message)
  CompositeMetrics view_aware, direct;
  // Side by side over white: direct | view-aware | truth (when ComposeEvaluationOptions::pictures).
  Image picture;
};

struct ComposeEvaluationOptions {
  ComposeOptions compose;  // colour off by default (pixel_error is measured without it)
  bool pictures = false;   // fill ComposeCaseEvaluation::picture
  ComposeEvaluationOptions() { compose.color = false; }
};

struct ComposeDirectoryEvaluation {
  std::vector<ComposeCaseEvaluation> cases;
  // Medians over cases (component IoU and gaps over all components / slot pairs).
  ComposeModeMedians view_aware, direct;
  // The on-disk fit cache (options.compose.cache_dir): entries read and written.
  int disk_hits = 0, disk_writes = 0;
};

// Every DIR/<category>/composites/<case>.spec.json, composed view-aware and direct (each
// source fitted once per category folder, and once across runs with
// options.compose.cache_dir). Throws InputError when `dir` is not a folder or
// has no compose case.
ComposeDirectoryEvaluation EvaluateComposeDirectory(const std::string& dir,
                                                    const ComposeEvaluationOptions& options);

// The RGBA images side by side, each over white, separated by 4 white columns (RGB).
Image SideBySide(const std::vector<const Image*>& images);

}  // namespace viewaware
