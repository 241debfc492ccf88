// The workbench's UI state: one struct tree, owned by the frame loop, passed to every panel
// (no static locals in the UI code). Everything a script can set lives here, so a headless
// run and a window run of the same script show the same frames.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/annotation_document.h"
#include "app/stage.h"
#include "app/stage_runner.h"
#include "app/settings.h"
#include "app/undo.h"
#include "app/unsaved_guard.h"
#include "viewaware/category.h"
#include "viewaware/demo.h"
#include "viewaware/scene.h"
#include "viewaware/viz/image_view.h"
#include "viewaware/viz/plot.h"
#include "viewaware/viz/scene3d.h"

namespace viewaware::app {

// One annotation of the open dataset.
struct DatasetEntry {
  std::string path;      // the LabelMe JSON
  std::string stem;      // e.g. "chair_07"
  std::string category;  // the folder's category, "" when unknown
};

// One registered stage's state: the trace being shown, the cursor into it, its last output
// and its own data (options, panel state).
struct StageSlot {
  const StageDescriptor* stage = nullptr;
  std::unique_ptr<StageData> data;  // made by stage->make_data
  StageRunner runner;
  int seen_version = -1;          // runner version copied into `trace`
  Trace trace;                    // the solve being shown (live, finished or replayed)
  bool from_file = false;         // replayed from a .jsonl
  std::optional<Trace> recorded;  // the replayed file's run, kept beside a new solve of it
  int iteration = 0;              // cursor into trace.iterations
  bool follow = true;             // the cursor follows new iterations while solving
  bool playing = false;
  float play_rate = 10.0f;        // iterations per second
  double play_accumulator = 0.0;  // seconds since the last step
  std::unique_ptr<const StageOutput> output;  // the last finished solve's, until reset
  viz::LinePlotState energy_plot;
  bool rerun_pending = false;     // re-solve once the current solve has stopped
  int solves_started = 0;         // RunStage calls so far
  const std::string& name() const { return stage->name; }
};

// Screen rectangles of the last frame, for captures of one view and scripted hovers.
struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  bool valid() const { return w > 0 && h > 0; }
};

// One panel of the table (panel_registry.h) as the user set it.
struct PanelView {
  bool shown = true;
  Rect rect;  // where it was drawn in the last frame (invalid when not drawn)
};

struct FileDialogState {
  bool open = false;
  std::string kind;       // "annotation", "dataset", "trace"
  std::string directory;  // the folder being listed
  char path[1024] = {};   // the chosen path
  bool save = false;      // a save dialog (kinds save_*, capture, plot_*)
  std::string replace;    // an existing file Save was pressed on: a second press replaces it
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
  // Write <annotation>.autosave while an annotation has unsaved edits, and offer a newer one
  // back on open. Off (--no-autosave): neither, for a folder other sessions share.
  bool autosave = true;
  std::string category;        // --category / the picker: overrides category.json ("" = none)

  // The open data.
  std::vector<DatasetEntry> dataset;
  std::string dataset_dir;
  int selected_entry = -1;
  std::string annotation_path;   // "" when nothing (or only a trace) is open
  // The annotation being edited (the annotate stage's document; its shapes are the truth the
  // object is built from). Open whenever an annotation or a photo is.
  std::optional<AnnotationDocument> annotation;
  std::optional<ImageObject> object;
  std::uint64_t object_id = 0;  // a new one per opened object: textures of it key on it
  std::optional<CategorySpec> spec;
  std::vector<std::string> warnings;
  std::string trace_path;        // the last opened trace file
  std::optional<Camera> camera;  // the latest usable calibration

  // Solvers.
  std::vector<std::unique_ptr<StageSlot>> stages;  // one per registered stage, in order
  std::string active_stage;  // its name; the first registered stage at start
  bool live_resolve = true;  // weight / toggle / handle changes re-run at once
  bool run_next_stage = true;  // "fit after calibration": a stage's `next` runs after it

  // Selection and hover (component indices; -1 = none).
  int selected_component = -1;
  int hovered_component = -1;
  int hovered_bar = -1;                 // residual block under the mouse this frame
  int forced_hovered_bar = -1;          // set by a script: highlight as if hovered

  // Views.
  std::map<std::string, PanelView> panels;  // by panel name, one per entry of Panels()
  Rect bar_chart_rect;
  std::map<std::string, Rect> item_rects;  // named widgets of the last frame (the tour's buttons)
  std::map<std::string, std::string> item_tooltips;  // tooltips of named widgets shown then
  // Table cells drawn in the last frame by TableCellText, and those too narrow for their text.
  int table_cells = 0, clipped_cells = 0;
  int bar_count = 0;
  viz::ImageViewState image_view;
  viz::OrbitCamera orbit;
  bool fit_scene_view = true;  // frame the 3D view on the scene once it has bounds (on open)
  bool reset_scene_view = false;  // the reset-view action: default angles, then frame
  bool show_polygons = true, show_frame = true, show_contacts = true, show_cuboids = true;
  std::string inspector_tab = "residuals";  // the selected tab's panel name
  bool select_inspector_tab = false;

  bool bars_log_scale = false;     // residual bar chart y axis

  UndoHistory history;  // handle drags and option edits (undo.h)
  std::optional<EditSnapshot> edit_before;  // when the slider being edited was grabbed
  std::vector<std::string> recent_files;  // most recent first (File > Open recent)
  std::string settings_path;  // kept across restarts (settings.h); "" = none (headless, tests)
  WindowSize window_size;     // the window's, as last drawn (for the settings)
  char dataset_filter[128] = {};          // the dataset list's filter box
  bool scroll_to_selected = false;        // the dataset list scrolls to the selected row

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
  struct Message {
    std::string text;
    double time_s = 0.0;  // clock_s when posted
  };
  std::vector<Message> messages;  // the session's messages and errors, oldest first (PostMessage)
  bool show_message_log = false;  // the Messages window
  double clock_s = 0.0;           // seconds of frames so far (headless: 1/60 a frame)
  FileDialogState file_dialog;
  TourState tour;
  bool quit_requested = false;
  std::optional<UnsavedQuestion> unsaved;  // asked before unsaved edits are lost (unsaved_guard.h)
  bool save_capture_requested = false;  // write the next frame to save_capture_path
  std::string save_capture_path;        // "" = capture_dir/workbench_capture_N.png
  std::string save_capture_panel;       // crop to this panel ("" = the whole window)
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
  // The slot of a registered stage (asserts on an unknown name: a programming error).
  StageSlot& slot(const std::string& stage);
  const StageSlot& slot(const std::string& stage) const;
  StageSlot& active() { return slot(active_stage); }
  const StageSlot& active() const { return slot(active_stage); }
  // A stage's data and last output (null before one) as the stage's own types.
  template <typename Data>
  Data& data(const std::string& stage) { return As<Data>(*slot(stage).data); }
  template <typename Data>
  const Data& data(const std::string& stage) const { return As<Data>(*slot(stage).data); }
  template <typename Output>
  const Output* output(const std::string& stage) const {
    const StageSlot& s = slot(stage);
    return s.output ? &As<Output>(*s.output) : nullptr;
  }
  bool shown(const std::string& panel) const;
  void set_shown(const std::string& panel, bool shown) { panels[panel].shown = shown; }
};

}  // namespace viewaware::app
