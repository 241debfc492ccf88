// The compose stage (§3.3, registered as "conjoin"): puts components of other images of the
// dataset into the open (base) image through Compose (compose.h): slots, the 3D conjoin
// wc Ec + ws Es + wt Et (the stage's trace), warps, the BFS 2D conjoin, colour, layering.
// Input: the open image as the base, the parts picked from other dataset images (a compose
// spec opened with `workbench SPEC.json` or the "open" action fills the picks). The sources
// are calibrated and fitted once per session (SourceCache). While it is the active stage the
// image view shows the composite (panel_conjoin.cpp) and the 3D view the conjoined proxies
// with their slots; it adds the inspector tabs "conjoin" (picks, slot-pair bars, the
// components' s_i, t_i) and "colour" (themes, palette, chosen colours), and the script
// actions "compose" (weights, options), "pick" (swap a component in) and "compose_view".
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/stage.h"

#include "viewaware/compose.h"
#include "viewaware/trace.h"

namespace viewaware::app {

constexpr char kConjoinStage[] = "conjoin";

StageDescriptor ConjoinStage();

struct ConjoinOutput : StageOutput {
  // Null when the spec was bad and nothing was composed before; a failed re-compose keeps the
  // previous one (kept_previous, its picks in `parts`) with the error beside it.
  std::shared_ptr<const Composition> composition;
  Image composite_before_color;  // the composite without the colour transfer (colour on only)
  std::vector<ComposePart> parts;  // the picks `composition` was composed from
  bool kept_previous = false;
};

// What the image view shows while the stage is active.
enum class ComposeView {
  kComposite,    // the composite with targets, slot points and the BFS order
  kBeforeColor,  // the composite before the colour transfer
  kWarp,         // one component: its source with the reference points | the base's targets
};
const char* ToString(ComposeView view);  // "composite", "before_colour", "warp"
bool ComposeViewFromString(const std::string& name, ComposeView* view);

// The stage's state in its slot.
struct ConjoinData : StageData {
  ComposeOptions options;           // observers are set by the stage
  std::vector<ComposePart> parts;   // the picks: from_path absolute, every instance of a type
  std::string spec_path;            // the opened spec ("" when the picks were made here)
  nlohmann::ordered_json spec_extra = nlohmann::ordered_json::object();  // its unknown fields
  std::shared_ptr<SourceCache> cache = std::make_shared<SourceCache>();  // the worker's only
  std::uint64_t output_version = 0;  // increments with every output (texture keys)
  // The image view.
  ComposeView view = ComposeView::kComposite;
  int warp_component = 0;    // kWarp: index into Composition::components
  int bfs_steps = -1;        // the BFS scrubber: the first bfs_steps steps applied; -1 = all
  bool show_targets = true, show_slot_points = true, show_bfs = true;
  bool ghosts_beside = true;  // 3D view: the source proxies beside the conjoined ones
  // The last output, shown while a re-solve runs (a weight drag does not blank the views).
  std::shared_ptr<const ConjoinOutput> shown;
  bool frame_next = true;     // the 3D view frames the next composition it shows (after a reset)
  bool tabs_offered = false;  // its inspector tabs were shown once, when it was first active
  // The picker: per component type, the dataset's images that have it (by annotation path).
  std::string types_dataset;  // the dataset_dir they were read from
  std::map<std::string, std::vector<std::string>> images_with_type;
};

ConjoinData& ConjoinState(AppState* state);
const ConjoinData& ConjoinState(const AppState& state);
// The last finished composition, or null.
const ConjoinOutput* ConjoinResult(const AppState& state);
// What the views show: the last finished output, or while a re-solve runs the one before it.
const ConjoinOutput* DisplayedConjoin(const AppState& state);

// True when `path` is a compose spec (a JSON object with "base" and "parts"): what
// `workbench SPEC.json` and the open action hand to OpenComposeSpec.
bool IsComposeSpecFile(const std::string& path);
// Opens the spec's base in its dataset folder (calibrated and fitted like any image), takes
// its parts as the picks and runs the stage. Errors go to state->errors.
bool OpenComposeSpec(AppState* state, const std::string& path);
// The same for a spec in memory (the BN gallery's synthesised sets); paths absolute.
bool OpenComposeSpec(AppState* state, const ComposeSpec& spec);

// The picks as a compose spec on the open image (the spec the stage runs).
ComposeSpec PickedSpec(const AppState& state);
// Swaps `type` in from `from` (an annotation path or stem of the dataset); "" = back to the
// base's own. Re-composites when live. False with `why` when the image lacks the type.
bool PickPart(AppState* state, const std::string& type, const std::string& from, std::string* why);

// s_i and t_i of every component at an iteration of the conjoin trace (the components'
// blocks decoded; mirrored parts mirror t): conjoined cuboids. Empty without a trace.
std::vector<Cuboid> ConjoinedAt(const Composition& composition, const Trace& trace,
                                int iteration, std::vector<Eigen::Vector3d>* scales = nullptr,
                                std::vector<Eigen::Vector3d>* translations = nullptr);

// Per slot pair k, the summed cost of its residual blocks (contact_point#k, size#k,
// partner_size#k) at the record.
std::vector<double> SlotPairCosts(const Trace& trace, const IterationRecord& record, int pairs);

// The panels of the stage (panel_conjoin.cpp).
void DrawConjoinImageView(AppState* state, GpuResources* gpu);
void DrawConjoinSceneView(AppState* state, GpuResources* gpu);
void DrawConjoinTab(AppState* state, GpuResources* gpu);
void DrawColourTab(AppState* state, GpuResources* gpu);

}  // namespace viewaware::app
