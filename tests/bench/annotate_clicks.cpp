// How many clicks a chair takes in the annotate stage, with GrabCut and the detected lines: a
// simulated user annotates each of the demo's chairs from its photo alone, through the stage's
// script actions (the same calls the mouse makes), and every interaction is counted: a key, a
// click, a drag, a pick from a list. The user:
//   1. opens the photo (Ctrl+N and a file: 2) and presses Detect lines (1);
//   2. per part, largest first (ORDER=front: front to back; GrabCut leaves what earlier
//      outlines claim out): picks its label when the stage's default is not it (2: the list
//      and the entry), drags a box around what shows of it (1); an outline whose IoU with what
//      shows is under 0.75 is redone by hand: Delete, P, the clicks of the fewest-vertex
//      outline (4 to 10) whose IoU is 0.85, Enter, G;
//   3. the frame: K, five clicks at the generator's frame points (snapped onto the detected
//      vanishing points); Add N x|y|z for each axis with detected lines (1 each); Ctrl+S (1).
// Then it prints, per chair: the interactions, the parts redone, the outlines' IoU, and f
// against the truth with its focal source. A report, not a timed benchmark: a plain main().
//   ./build/tests/bench/annotate_clicks [CHAIRS_PER_SEED (default 6)] [SEEDS (default 3)]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/annotation_document.h"
#include "app/script.h"
#include "app/session.h"
#include "app/stage_annotate.h"
#include "app/stage_calibration.h"
#include "demo/assist_measure.h"
#include "viewaware/assist.h"

namespace {

namespace fs = std::filesystem;
using namespace viewaware;
using namespace viewaware::app;
using nlohmann::json;

constexpr double kRedoBelowIoU = 0.75;
constexpr int kHandVertices = 10;

struct ChairResult {
  std::string stem;
  int interactions = 0, parts = 0, redone = 0;
  std::vector<double> ious;
  double focal_error = NAN;  // relative
  std::string focal_source;
  std::string problem;  // the first error, when it did not calibrate
  std::string lines;    // per axis with detected lines added: how many, the angle of their point to the truth's
};

json Point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

void Apply(AppState* state, const json& action) {
  ScriptInput input;
  ApplyAction(action, "", state, &input);
  FinishStages(state);
}

double IoU(const Image& a, const Image& b) {
  int both = 0, either = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    both += a.pixels[i] && b.pixels[i];
    either += a.pixels[i] || b.pixels[i];
  }
  return either == 0 ? 0.0 : static_cast<double>(both) / either;
}

Eigen::AlignedBox2d MaskBox(const Image& mask) {
  Eigen::AlignedBox2d box;
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width; ++x) {
      if (*mask.at(x, y)) box.extend(Eigen::Vector2d(x, y)), box.extend(Eigen::Vector2d(x + 1, y + 1));
    }
  }
  return box;
}

// One part: its label, a box, and a redo by hand when the outline is poor. Returns its IoU.
double OutlinePartLikeAUser(AppState* state, const Component& part, ChairResult* result) {
  AnnotateEditor& editor = AnnotateState(state).editor;
  if (editor.label != part.type || editor.instance != part.instance) {
    result->interactions += 2;
    Apply(state, {{"action", "annotate"}, {"label", part.type}, {"instance", part.instance}});
  }
  const Eigen::AlignedBox2d box = MaskBox(part.visible_mask);
  result->interactions += 1;
  Apply(state, {{"action", "annotate"}, {"tool", "grabcut"},
                {"drag", {{"from", Point(box.min().array() - 4.0)}, {"to", Point(box.max().array() + 4.0)}}}});
  const LabelMeDocument& document = state->annotation->labelme;
  const bool added = !document.shapes.empty() && document.shapes.back().label == part.type;
  const Image drawn = added ? PolygonMask(document.shapes.back().points, part.visible_mask.width,
                                          part.visible_mask.height)
                            : Image(part.visible_mask.width, part.visible_mask.height, 1, 0);
  const double iou = IoU(drawn, part.visible_mask);
  if (iou >= kRedoBelowIoU) return iou;
  // Redone by hand: what shows of it, in as few clicks as give an IoU of 0.85 (at most ten).
  ++result->redone;
  Polygon2d hand;
  for (int vertices = 4; vertices <= kHandVertices; ++vertices) {
    hand = MaskOutline(part.visible_mask, vertices);
    const Image mask = PolygonMask(hand, part.visible_mask.width, part.visible_mask.height);
    if (IoU(mask, part.visible_mask) >= 0.85) break;
  }
  json clicks = json::array();
  for (const Eigen::Vector2d& p : hand) clicks.push_back(Point(p));
  if (added) Apply(state, {{"action", "annotate"}, {"tool", "select"}, {"select", document.shapes.size() - 1}, {"key", "delete"}});
  result->interactions += (added ? 1 : 0) + 1 + static_cast<int>(hand.size()) + 1 + 1;
  Apply(state, {{"action", "annotate"}, {"tool", "polygon"}, {"label", part.type}, {"instance", part.instance},
                {"pick", 0.001}, {"clicks", clicks}, {"key", "enter"}});
  return IoU(PolygonMask(hand, part.visible_mask.width, part.visible_mask.height), part.visible_mask);
}

ChairResult AnnotateChair(const assist_measure::DemoView& view, const LabelMeDocument& truth_file,
                          const std::string& dir) {
  ChairResult result;
  result.stem = view.stem;
  const std::string photo = dir + "/" + view.stem + ".png";
  WritePng(photo, view.image);
  AppState state;
  state.headless = true;
  state.category = "chair";
  result.interactions += 2;  // Ctrl+N, the file
  OpenPath(&state, photo);
  FinishStages(&state);
  result.interactions += 1;  // Detect lines
  Apply(&state, {{"action", "annotate"}, {"detect_lines", true}});
  const std::vector<Component>& parts = view.object.components;
  std::vector<int> order;
  for (int k = static_cast<int>(parts.size()) - 1; k >= 0; --k) order.push_back(k);  // front to back
  if (!(std::getenv("ORDER") && std::string(std::getenv("ORDER")) == "front")) {  // largest first
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return parts[a].visible_pixel_count > parts[b].visible_pixel_count; });
  }
  for (int k : order) {
    if (parts[k].visible_pixel_count == 0) continue;
    ++result.parts;
    result.ious.push_back(OutlinePartLikeAUser(&state, parts[k], &result));
  }
  // The frame: the generator's points (its annotator's clicks), snapped as the tool does.
  std::vector<Eigen::Vector2d> frame(5);
  for (const LabelMeShape& shape : truth_file.shapes) {
    if (shape.label == "origin") frame[0] = shape.points[0];
    if (shape.label == "up") frame[4] = shape.points[0];
    if (shape.label.rfind("axis_", 0) == 0) frame[1 + shape.label[5] - 'x'] = shape.points[1];
  }
  json clicks = json::array();
  for (const Eigen::Vector2d& p : frame) clicks.push_back(Point(p));
  result.interactions += 1 + 5;
  Apply(&state, {{"action", "annotate"}, {"tool", "frame"}, {"snap", true}, {"clicks", clicks}});
  for (int axis = 0; axis < 3; ++axis) {
    const auto& offered = AnnotateState(state).editor.offered;
    const auto line = std::find_if(offered.begin(), offered.end(), [&](const OfferedLine& l) { return l.axis == axis; });
    if (line == offered.end()) continue;
    const int n = static_cast<int>(std::count_if(offered.begin(), offered.end(), [&](const OfferedLine& l) { return l.axis == axis; }));
    const double angle = assist_measure::AxisAngleDeg(view.truth.camera, AnnotateState(state).groups[line->group].point_h, axis);
    char text[64];
    std::snprintf(text, sizeof(text), "%c %d (%.1f deg) ", 'x' + axis, n, angle);
    result.lines += text;
    result.interactions += 1;
    Apply(&state, {{"action", "annotate"}, {"add_detected", std::string(1, static_cast<char>('x' + axis))}});
  }
  result.interactions += 1;  // Ctrl+S
  Apply(&state, {{"action", "save"}, {"path", dir + "/" + view.stem + ".json"}});
  if (const CalibrationOutput* calibration = CalibrationResult(state); calibration && calibration->usable) {
    result.focal_error = calibration->summary.camera.focal / view.truth.camera.focal - 1.0;
    result.focal_source = ToString(calibration->summary.focal_source);
  } else {
    for (const AnnotationProblem& p : AnnotationProblems(state)) {
      if (p.severity == AnnotationProblem::Severity::kError) {
        result.problem = p.message;
        break;
      }
    }
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::max(1, std::atoi(argv[1])) : 6;
  const int seeds = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const fs::path root = fs::temp_directory_path() / ("viewaware_annotate_clicks_" + std::to_string(::getpid()));
  std::vector<int> interactions;
  std::vector<double> ious, focal_errors;
  int parts = 0, redone = 0;
  std::printf("%-10s %4s %12s %6s %7s %10s %10s  %-30s %s\n", "chair", "seed", "interactions", "parts",
              "redone", "IoU median", "f error", "lines added", "focal source");
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::string dir = (root / std::to_string(seed)).string();
    DemoOptions options;
    options.category = "chair";
    options.count = count;
    options.seed = static_cast<std::uint64_t>(seed);
    options.noise_px = 1.0;  // as a hand clicks the frame
    for (const DemoFileSummary& file : GenerateDemoDataset(options, dir + "/demo")) {
      const std::string stem = dir + "/demo/chair/" + file.stem;
      assist_measure::DemoView view;
      view.stem = file.stem;
      SceneOptions scene;
      scene.build_colors = false;
      view.object = LoadImageObject(stem + ".json", LoadCategorySpec("chair"), scene, nullptr);
      view.image = ReadImage(stem + ".png");
      view.truth = ReadDemoTruth(stem + ".truth.json");
      fs::create_directories(dir + "/session");
      const ChairResult r = AnnotateChair(view, ReadLabelMe(stem + ".json"), dir + "/session");
      std::printf("%-10s %4d %12d %6d %7d %10.3f %+9.1f%%  %-30s %s\n", r.stem.c_str(), seed, r.interactions,
                  r.parts, r.redone, Median(r.ious), 100.0 * r.focal_error, r.lines.c_str(),
                  (r.focal_source + r.problem).c_str());
      interactions.push_back(r.interactions);
      ious.insert(ious.end(), r.ious.begin(), r.ious.end());
      if (std::isfinite(r.focal_error)) focal_errors.push_back(std::abs(r.focal_error));
      parts += r.parts, redone += r.redone;
    }
  }
  std::vector<double> counts(interactions.begin(), interactions.end());
  std::printf("\n%zu chairs: interactions median %.0f, min %.0f, max %.0f (goal < 40); %d of %d parts "
              "redone by hand; outline IoU median %.3f; |f error| median %.1f %% over %zu calibrated\n",
              interactions.size(), Median(counts), *std::min_element(counts.begin(), counts.end()),
              *std::max_element(counts.begin(), counts.end()), redone, parts, Median(ious),
              100.0 * Median(focal_errors), focal_errors.size());
  fs::remove_all(root);
  return 0;
}
