// What the workbench does to its state, apart from drawing: opening annotations, dataset
// folders and traces, the built-in demo dataset, running and resetting stages, following
// solves each frame, and reading cuboids and cameras out of a trace at an iteration.
// No GL, no ImGui: scripts, tests and benchmarks call these directly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "viewaware/demo.h"

namespace viewaware::app {

// $XDG_CACHE_HOME/viewaware/demo, else ~/.cache/viewaware/demo, else ./viewaware-demo.
std::string DefaultDemoDir();
// The built-in demo the app generates: seed 1, 1 px of frame-annotation noise (so the
// residuals are not all zero), `category` ("all" or one name) and `count` images per category
// (0 = the Table 2 sizes: 132 images). A subset's files are those of the full dataset.
DemoOptions AppDemoOptions(const std::string& category = "all", int count = 0);
// True when `dir` holds the generated demo of `options` (or the full demo).
bool DemoDatasetReady(const std::string& dir, const DemoOptions& options = AppDemoOptions());
// Generates the demo of `options` (default: state->demo_options) into state->demo_dir when
// missing, then opens the folder. Synchronous in headless mode; else on a thread with
// progress in state->demo_progress (the status bar shows a progress bar with Cancel, and the
// dataset opens when done: see PollDemo).
void EnsureDemoDataset(AppState* state);
void EnsureDemoDataset(AppState* state, const DemoOptions& options);
void CancelDemo(AppState* state);  // stops after the image being written; keeps what exists
void PollDemo(AppState* state);

// Opens by kind: a folder (dataset), a .jsonl (trace), a photo (a new annotation: the
// annotate stage) or a .json (annotation). Errors become state->errors entries (InputError
// messages; "PATH: no such file" for a missing path) and leave what was open as it was (its
// unsaved edits, its undo history); returns false on error. Annotations take
// their category from state->category when set, else from category.json beside them.
bool OpenPath(AppState* state, const std::string& path);
bool OpenDataset(AppState* state, const std::string& dir);
// Closes the open annotation or trace: no image, no solver state, no status line.
void CloseDocument(AppState* state);
bool OpenAnnotation(AppState* state, const std::string& path);
bool OpenTrace(AppState* state, const std::string& path);
// Selects entry `index` of the dataset and opens it; then calibrates it.
bool SelectEntry(AppState* state, int index);
int FindEntry(const AppState& state, const std::string& stem_or_path);  // -1 when absent
// Whether the dataset filter box's text matches the entry: a case-insensitive substring of
// its stem or its category ("" matches all).
bool MatchesFilter(const DatasetEntry& entry, const std::string& filter);
// The indices of the entries the dataset list shows under its filter, in order.
std::vector<int> FilteredEntries(const AppState& state);

// The stage functions take a registered stage's name (kCalibrationStage, kProxyFitStage).
// Starts a stage on the open document (synchronously in headless mode). Errors (e.g. no
// camera yet) go to state->errors. Cancels a solve of the same stage first. When the stage
// says it is up to date (StageDescriptor::up_to_date) it posts why and does nothing.
void RunStage(AppState* state, const std::string& stage);
// Re-runs the stage now when idle, or once the running solve has stopped.
void RequestResolve(AppState* state, const std::string& stage);
void ResetStage(AppState* state, const std::string& stage);
// One iteration forward: moves the cursor, or runs the stage when it has no trace yet.
void StepStage(AppState* state, const std::string& stage);
// Moves the cursor (clamped) and stops it following a live solve.
void SetIteration(AppState* state, const std::string& stage, int iteration);

// Per frame: copies live traces, collects finished outputs (each stage's apply, then its
// `next` when run_next_stage), advances Play by `dt_s`, updates the status line.
void PollStages(AppState* state, double dt_s);
// Headless: waits for every solve and collects the outputs.
void FinishStages(AppState* state);

// The record under the slot's cursor, or null.
const IterationRecord* CurrentRecord(const StageSlot& slot);
// The slot's trace record at its cursor, decoded by its stage.
DecodedRecord DecodeCursor(const AppState& state, const StageSlot& slot);
// The camera the image view projects with: the active stage's at its cursor (calibration
// decodes one), else the latest usable camera.
std::optional<Camera> DisplayCamera(const AppState& state);
// The slot that gives the views their cuboids: the active stage when it decodes any, else the
// first registered stage that does (proxy_fit: its cursor, else its initial cuboids); null
// when none does. `cuboids` (may be null) receives them.
const StageSlot* CuboidSource(const AppState& state, std::vector<Cuboid>* cuboids);
std::vector<Cuboid> DisplayCuboids(const AppState& state);
// Component names of the open object, else of the decoded trace's parameter blocks.
std::vector<std::string> ComponentNames(const AppState& state);

// A cost below this is floating-point round-off, not a residual: "converged to round-off".
constexpr double kRoundOffCost = 1e-20;

// A message the status bar shows for kMessageSeconds (over the solver's status), kept in the
// message log (View > Messages) after that.
constexpr double kMessageSeconds = 5.0;
void PostMessage(AppState* state, const std::string& text);
// An error: the modal popup, and the message log.
void ReportError(AppState* state, const std::string& message);
// The message the status bar shows now, or null when none is recent.
const AppState::Message* RecentMessage(const AppState& state);
// Seconds until the UI changes on its own (a message expires); a window idles that long.
double NextTimedChange(const AppState& state);

// Index of a component by name in the open object, or -1.
int FindComponentByName(const AppState& state, const std::string& name);

}  // namespace viewaware::app
