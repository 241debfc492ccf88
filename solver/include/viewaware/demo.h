// The built-in demo dataset: procedural part-based objects of the five categories of §5
// (chair, cup, lamp, robot, toy plane), rendered by a CPU rasteriser with a depth buffer,
// written as PNG + LabelMe JSON + <stem>.truth.json (DESIGN.md). Same options and seed:
// byte-identical files. Not part of the paper (it used ~150 Internet photographs): test data
// with known cameras and boxes for §3.1, §3.2 and App. A.1.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/geometry.h"

namespace viewaware {

// Bumped whenever the generator's output changes for the same options (2: circle_* rim
// arcs; 3: families, canonical viewpoints; 4: families that fix their styles, styles' sizes
// apart; 5: compose cases swap every type, from other viewpoints; 6: families that differ in
// two types or more, teacups straight where the handle attaches, true composites keep a part
// beside its parent on the parent's side), so that caches of
// generated datasets (the workbench's demo folder) are remade.
constexpr int kDemoGeneratorVersion = 6;

struct DemoOptions {
  std::string category = "all";  // a built-in category name, or "all"
  int count = 0;                 // images per category; 0 = the sizes of Table 2
  std::uint64_t seed = 1;
  double noise_px = 0.0;  // std. dev. of Gaussian noise on frame annotations, pixels
  int width = 640;        // image size, pixels
  int height = 480;
  bool parallel_lines = true;  // write parallel_x|y|z line annotations from box-like parts
  bool circle_arcs = true;     // write circle_x|y|z linestrips along visible rims
  bool compose_cases = false;  // also write <category>/composites/ (compose specs + truth)

  bool IsValid(std::string* why) const;
};

// Ground truth of one generated image (the <stem>.truth.json file).
struct DemoPartTruth {
  std::string component;  // type
  int instance = 1;
  Cuboid box;         // its true axis-aligned bounding box, world frame
  std::string style;  // e.g. "tapered", "slatted", "turned"
};

struct DemoTruth {
  Camera camera;
  // The object's structure style R (§4.1), e.g. chair "dining" | "office" | "stool"; each
  // family has its own distribution of part styles, sizes and optional components. Empty
  // in truth files written before families (the field is optional).
  std::string family;
  std::vector<DemoPartTruth> parts;
};

struct DemoFileSummary {
  std::string category;
  std::string stem;  // e.g. "chair_07"; files are <stem>.png, .json, .truth.json
  int components = 0;
};

// Progress: called after each image with (done, total); return false to cancel.
using DemoProgress = std::function<bool(int done, int total)>;

// Writes the dataset into out_dir/<category>/ (with a category.json per folder). Returns one
// entry per image written. Throws InputError for invalid options or an unwritable folder.
std::vector<DemoFileSummary> GenerateDemoDataset(const DemoOptions& options,
                                                 const std::string& out_dir,
                                                 const DemoProgress& progress = {});

// The Table 2 image count of a category (chair 42, cup 22, lamp 30, robot 23, toy_plane 15).
int Table2ImageCount(const std::string& category);

std::string DemoTruthToJson(const DemoTruth& truth);
DemoTruth ParseDemoTruth(const std::string& json_text, const std::string& origin);
DemoTruth ReadDemoTruth(const std::string& path);

}  // namespace viewaware
