// The workbench's UI state: one struct tree, owned by the frame loop, passed to every panel
// (no static locals in the UI code). Everything a script can set lives here, so a headless
// run and a window run of the same script show the same frames.
#pragma once

#include <array>
#include <atomic>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/stage.h"
#include "viewaware/demo.h"
#include "viewaware/viz/image_view.h"
#include "viewaware/viz/plot.h"
#include "viewaware/viz/scene3d.h"

namespace viewaware::app {

enum class Panel {
  kDataset,
  kImage,
  kScene3d,
  kSolver,
  kEnergy,
  kResiduals,
  kParameters,
  kCalibration,
  kTour,
};
constexpr int kPanelCount = 9;
// "dataset", "image", "scene3d", "solver", "energy", "residuals", "parameters",
// "calibration", "tour".
const char* ToString(Panel panel);
bool PanelFromString(const std::string& name, Panel* panel);
std::string PanelNames();  // comma-separated, for error messages

// One annotation of the open dataset.
struct DatasetEntry {
  std::string path;      // the LabelMe JSON
  std::string stem;      // e.g. "chair_07"
  std::string category;  // the folder's category, "" when unknown
};

// The per-stage UI state: the trace being shown and the cursor into it.
struct StageSlot {
  StageKind kind = StageKind::kCalibration;
  StageRunner runner;
  int seen_version = -1;          // runner version copied into `trace`
  Trace trace;                    // the solve being shown (live, finished or replayed)
  bool from_file = false;         // replayed from a .jsonl
  int iteration = 0;              // cursor into trace.iterations
  bool follow = true;             // the cursor follows new iterations while solving
  bool playing = false;
  float play_rate = 10.0f;        // iterations per second
  double play_accumulator = 0.0;  // seconds since the last step
  std::optional<StageOutput> output;
  viz::LinePlotState energy_plot;
  bool rerun_pending = false;     // re-solve once the current solve has stopped
};

// Dragging a coordinate-frame handle on the image.
enum class FrameHandle { kNone, kOrigin, kUp, kAxisX, kAxisY, kAxisZ };

struct CalibrationPanelState {
  bool edit_handles = true;          // draw and drag the frame handles on the image
  FrameHandle dragging = FrameHandle::kNone;
  std::vector<FocalValleyPoint> valley;  // best residual against f
  std::vector<double> valley_focals;
  std::vector<double> valley_costs;  // frame + line cost per focal, for the plot
  std::vector<double> valley_frame_costs;  // the frame alone (parallel lines dropped)
  viz::LinePlotState valley_plot;
  bool valley_dirty = true;
};

// Screen rectangles of the last frame, for captures of one view and scripted hovers.
struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  bool valid() const { return w > 0 && h > 0; }
};

struct FileDialogState {
  bool open = false;
  std::string kind;       // "annotation", "dataset", "trace"
  std::string directory;  // the folder being listed
  char path[1024] = {};   // the chosen path
};

struct TourStep {
  std::string title;
  std::string text;       // the energy term or constraint at work
  std::string reference;  // the paper's section / equation
  std::string capture;    // file name of its headless capture
  std::vector<std::string> actions_json;  // script actions to apply, as JSON text
};

struct TourState {
  bool active = false;
  std::vector<TourStep> steps;
  int step = 0;
  int applied_step = -1;  // the step whose actions ran
};

struct AppState {
  // Mode.
  bool headless = false;       // synchronous solves, fixed delta time, no clock text
  std::string demo_dir;        // where the built-in demo dataset lives (or is generated)
  DemoOptions demo_options;    // what "Open built-in demo" generates (see AppDemoOptions)
  std::string capture_dir;     // where "Save capture" writes ("" = the working folder)

  // The open data.
  std::vector<DatasetEntry> dataset;
  std::string dataset_dir;
  int selected_entry = -1;
  std::string annotation_path;   // "" when nothing (or only a trace) is open
  std::optional<ImageObject> object;
  std::optional<CategorySpec> spec;
  std::vector<std::string> warnings;
  std::string trace_path;        // the last opened trace file
  std::optional<Camera> camera;  // the latest usable calibration
  std::vector<Cuboid> initial_cuboids;

  // Solvers.
  std::array<StageSlot, kStageCount> stages;
  StageKind active_stage = StageKind::kCalibration;
  CalibrationOptions calibration_options;
  ProxyFitOptions proxy_fit_options;
  bool live_resolve = true;  // weight / toggle / handle changes re-run at once
  bool fit_after_calibration = true;

  // Selection and hover (component indices; -1 = none).
  int selected_component = -1;
  int hovered_component = -1;
  int hovered_bar = -1;                 // residual block under the mouse this frame
  int forced_hovered_bar = -1;          // set by a script: highlight as if hovered

  // Views.
  std::array<bool, kPanelCount> shown = {true, true, true, true, true, true, true, true, false};
  std::array<Rect, kPanelCount> panel_rects;
  Rect bar_chart_rect;
  int bar_count = 0;
  viz::ImageViewState image_view;
  viz::OrbitCamera orbit;
  bool show_polygons = true, show_frame = true, show_contacts = true, show_cuboids = true;
  CalibrationPanelState calibration_panel;
  int inspector_tab = 0;           // 0 residuals, 1 parameters, 2 calibration
  bool select_inspector_tab = false;

  bool bars_log_scale = false;     // residual bar chart y axis

  // Script actions waiting to be applied (scripts, tour steps); see script.h.
  struct PendingAction {
    nlohmann::json action;
    std::string origin;  // "tour.json: actions[3]" for messages
  };
  std::deque<PendingAction> pending_actions;
  int wait_frames = 0;  // frames to render before the next pending action

  // Messages.
  std::vector<std::string> errors;  // shown one at a time in a modal popup
  std::string status;               // the active solver's brief report
  FileDialogState file_dialog;
  TourState tour;
  bool quit_requested = false;
  bool save_capture_requested = false;
  int saved_captures = 0;

  // Demo generation progress (GUI: on a thread).
  struct DemoProgressState {
    std::atomic<int> done{0}, total{0};
    std::atomic<bool> running{false}, finished{false}, cancel{false};
    std::string error;
    std::thread thread;
  };
  std::unique_ptr<DemoProgressState> demo_progress;

  AppState();
  ~AppState();
  StageSlot& slot(StageKind kind) { return stages[static_cast<int>(kind)]; }
  const StageSlot& slot(StageKind kind) const { return stages[static_cast<int>(kind)]; }
  StageSlot& active() { return slot(active_stage); }
};

}  // namespace viewaware::app
