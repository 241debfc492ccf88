// The workbench: render context + Dear ImGui + GL resources + AppState, and the one frame
// function both modes share. A window (glfw) takes input from GLFW; offscreen contexts
// (osmesa, egl) take the script's input and a fixed delta time, so a headless run renders
// the same UI code path deterministically.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "app/app_state.h"
#include "app/gpu_resources.h"
#include "app/script.h"
#include "viewaware/image.h"
#include "viewaware/viz/imgui_frame.h"
#include "viewaware/viz/render_context.h"

namespace viewaware::app {

struct WorkbenchOptions {
  std::string backend = "auto";  // glfw, osmesa, egl, auto (viz::ContextNames())
  int width = 1280;              // framebuffer size, pixels
  int height = 800;
  bool headless = false;         // synchronous solves; backend must be offscreen
  std::string demo_dir;          // "" = DefaultDemoDir()
  std::string capture_dir;       // Save capture target ("" = working folder)
  bool autosave = true;          // AppState::autosave
};

class Workbench {
 public:
  // nullptr with `why` when the context cannot be created.
  static std::unique_ptr<Workbench> Create(const WorkbenchOptions& options, std::string* why);
  ~Workbench();

  AppState& state() { return *state_; }
  const AppState& state() const { return *state_; }
  viz::RenderContext& context() { return *context_; }
  const viz::RenderContext& context() const { return *context_; }

  // One frame: polls solves, applies the next queued action when due, draws the UI and
  // renders it. `capture`: also read the frame back (before a window swaps).
  void Frame(bool capture = false);
  const Image& last_capture() const { return last_capture_; }
  // The last captured frame cropped to a panel's rectangle (whole frame when none).
  Image CropToPanel(const Image& frame, const std::optional<std::string>& panel) const;

  // Runs every queued action to the end (headless), writing captures into out_dir.
  // Returns the number of captures written; errors (a bad capture path) go to `why`.
  int RunQueuedActions(const std::string& out_dir, std::string* why, int max_frames = 100000);
  bool Idle() const;  // no queued action, no running solve, no pending capture

  // Handles the window's events; true once the user quit (File > Quit, Ctrl+Q, the window's
  // close button) and nothing unsaved stood in the way or the user said to discard it
  // (unsaved_guard.h: otherwise the question is asked and the window stays).
  // `wait`: when nothing moves (no solve, playback, demo generation, queued action, drag or
  // timed message), sleeps until an event arrives instead of drawing frames: an idle window
  // uses no CPU. A few frames follow each event so that ImGui's hover state settles.
  bool ShouldClose(bool wait = false);
  // Something changes without input: a solve, playback, the demo generator, a queued action
  // or capture, or a mouse button held down.
  bool Animating() const;
  const std::string& title() const { return title_; }  // the window's, as last set
  // The smallest window: a hint to the window manager, and enforced by the frame loop itself
  // (Frame resizes a smaller window back up; with no window manager nothing else would).
  void SetMinimumSize(int width, int height);

 private:
  bool PumpEvents(bool wait);  // ShouldClose's event handling: true on a close request
  Workbench() = default;
  void ApplyDueActions();
  void SaveRequestedCapture();
  void UpdateTitle();

  std::unique_ptr<viz::RenderContext> context_;
  std::unique_ptr<viz::ImGuiFrame> imgui_;
  std::unique_ptr<GpuResources> gpu_;
  std::unique_ptr<AppState> state_;
  ScriptInput input_;
  std::optional<ActionEffect> pending_capture_;
  std::string out_dir_;
  Image last_capture_;
  int captures_written_ = 0;
  std::string capture_error_;
  size_t reported_errors_ = 0;
  int settle_frames_ = 3;  // frames still to draw after the last event (and at the start)
  std::string title_;      // the window title last set
  int minimum_width_ = 0, minimum_height_ = 0;  // SetMinimumSize
  std::chrono::steady_clock::time_point last_frame_;  // when ShouldClose last let a frame run
};

// The smallest window the layout fits in (the window cannot be made smaller).
constexpr int kMinimumWidth = 640, kMinimumHeight = 400;

// What a test of a real window reads back: the options, the window title, the messages and
// errors, and how many solves each stage started.
void WriteStateReport(const std::string& path, const Workbench& workbench);

// Writes `image` to out_dir/name (folders created). False with `why` on failure.
bool WriteCapture(const std::string& out_dir, const std::string& name, const Image& image,
                  std::string* why);

}  // namespace viewaware::app
