#include "app/workbench.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "app/panels.h"
#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/stage_em.h"
#include "app/stage_proxy_fit.h"
#include "app/tour.h"
#include "viewaware/file_io.h"
#include "viewaware/errors.h"

namespace viewaware::app {
namespace fs = std::filesystem;

std::unique_ptr<Workbench> Workbench::Create(const WorkbenchOptions& options, std::string* why) {
  std::unique_ptr<Workbench> wb(new Workbench());
  viz::ContextOptions context_options;
  context_options.width = options.width;
  context_options.height = options.height;
  context_options.vsync = !options.headless;
  wb->context_ = viz::CreateRenderContext(options.backend, context_options, why);
  if (!wb->context_) return nullptr;
  if (options.headless && !wb->context_->offscreen()) {
    *why = "--headless needs an offscreen backend (osmesa or egl), not '" + options.backend + "'";
    return nullptr;
  }
  wb->imgui_ = std::make_unique<viz::ImGuiFrame>(wb->context_.get());
  wb->gpu_ = std::make_unique<GpuResources>();
  wb->state_ = std::make_unique<AppState>();
  AppState& state = *wb->state_;
  state.headless = options.headless || wb->context_->offscreen();
  state.demo_dir = options.demo_dir.empty() ? DefaultDemoDir() : options.demo_dir;
  state.capture_dir = options.capture_dir;
  state.autosave = options.autosave;
  return wb;
}

Workbench::~Workbench() {
  if (context_) context_->MakeCurrent();
  gpu_.reset();  // GL objects go with the context current
  imgui_.reset();
  state_.reset();
}

bool Workbench::Idle() const {
  bool running = false;
  for (const auto& slot : state_->stages) running = running || slot->runner.running();
  return state_->pending_actions.empty() && !pending_capture_ && state_->wait_frames == 0 &&
         !running && !(state_->demo_progress && state_->demo_progress->running) &&
         !GalleryBusy(*state_);
}

void Workbench::ApplyDueActions() {
  AppState& state = *state_;
  if (state.wait_frames > 0 || pending_capture_) return;
  // Window mode: a solve or the demo generator runs on a thread; the next action waits for it
  // (an action may start one, e.g. `select` runs the stages: re-check after each action).
  auto busy = [&state] {
    for (const auto& slot : state.stages) {
      if (slot->runner.busy() || slot->rerun_pending) return true;
    }
    return state.demo_progress != nullptr || GalleryBusy(state);
  };
  while (!state.pending_actions.empty() && !busy()) {
    AppState::PendingAction pending = std::move(state.pending_actions.front());
    state.pending_actions.pop_front();
    const std::string base_dir = pending.action.value("__base_dir", std::string());
    const ActionEffect effect = ApplyAction(pending.action, base_dir, &state, &input_);
    if (state.headless) FinishStages(&state);
    if (effect.capture) pending_capture_ = effect;
    state.wait_frames = effect.frames;
    if (effect.frames > 0 || effect.capture) break;
  }
}

void Workbench::Frame(bool capture) {
  AppState& state = *state_;
  state.window_size = {context_->width(), context_->height()};
  // Headless frames advance by the fixed delta time; a window's by its real frame time.
  const double dt = state.headless ? 1.0 / 60.0 : 0.0;
  PollDemo(&state);
  PollTour(&state);
  // A file dropped on the window opens as File > Open would (a photo: a new annotation).
  for (const std::string& path : context_->TakeDroppedPaths()) {
    UnlessUnsaved(&state, "open " + fs::path(path).filename().string(), [path](AppState* s) { OpenPath(s, path); });
  }
  ApplyDueActions();
  PollStages(&state, dt);
  UpdateScriptInput(state, &input_);

  if (context_->width() < minimum_width_ || context_->height() < minimum_height_) {
    context_->Resize(std::max(context_->width(), minimum_width_),
                     std::max(context_->height(), minimum_height_));
  }
  const float clear[4] = {0.08f, 0.08f, 0.09f, 1.0f};
  context_->BeginFrame(clear);
  imgui_->BeginFrame(context_->width(), context_->height(), input_.input);
  if (!state.headless) {
    // A window's real frame time drives Play.
    PollStages(&state, ImGui::GetIO().DeltaTime);
  }
  state.clock_s += state.headless ? dt : ImGui::GetIO().DeltaTime;
  DrawWorkbench(&state, gpu_.get());
  imgui_->EndFrame();
  const bool take = capture || (pending_capture_ && state.wait_frames <= 1) ||
                    state.save_capture_requested;
  if (take) last_capture_ = context_->Capture();
  context_->EndFrame();
  if (state.wait_frames > 0) --state.wait_frames;

  if (pending_capture_ && state.wait_frames == 0 && take) {
    const Image image = CropToPanel(last_capture_, pending_capture_->capture_panel);
    std::string why;
    if (WriteCapture(out_dir_.empty() ? (state.capture_dir.empty() ? "." : state.capture_dir) : out_dir_,
                     *pending_capture_->capture, image, &why)) {
      ++captures_written_;
    } else {
      capture_error_ = why;
    }
    pending_capture_.reset();
  }
  if (state.save_capture_requested) SaveRequestedCapture();
  UpdateTitle();
}

// File > Save capture / Save energy plot as PNG: the frame just drawn (or a panel of it).
void Workbench::SaveRequestedCapture() {
  AppState& state = *state_;
  state.save_capture_requested = false;
  std::string path = state.save_capture_path;
  state.save_capture_path.clear();
  if (path.empty()) {
    path = (fs::path(state.capture_dir.empty() ? "." : state.capture_dir) /
            ("workbench_capture_" + std::to_string(state.saved_captures + 1) + ".png"))
               .string();
  }
  std::optional<std::string> panel;
  if (!state.save_capture_panel.empty()) panel = state.save_capture_panel;
  state.save_capture_panel.clear();
  if (panel && !state.panels[*panel].rect.valid()) {
    // Not the whole window instead of a hidden plot.
    ReportError(&state, FormatInputError(path, "", "the " + *panel + " panel is not shown"));
    return;
  }
  try {
    // Written to a temporary file beside it, then renamed (WriteFileAtomically): a failed
    // save leaves no file and an older one whole.
    WritePng(path, CropToPanel(last_capture_, panel));
  } catch (const InputError& e) {
    ReportError(&state, e.what());
    return;
  }
  ++state.saved_captures;
  PostMessage(&state, "saved " + path);
}

void Workbench::SetMinimumSize(int width, int height) {
  minimum_width_ = width, minimum_height_ = height;
  context_->SetMinimumSize(width, height);
}

// The window title names the open file, with a '*' when it has unsaved edits.
void Workbench::UpdateTitle() {
  const AppState& state = *state_;
  const std::string open = state.annotation         ? state.annotation->labelme.path
                           : !state.annotation_path.empty() ? state.annotation_path
                                                            : state.trace_path;
  const bool modified = state.annotation && state.annotation->modified();
  const std::string title =
      open.empty() ? "ViewAware Workbench"
                   : (modified ? "*" : "") + fs::path(open).filename().string() +
                         " - ViewAware Workbench (" + open + ")";
  if (title == title_) return;
  title_ = title;
  context_->SetTitle(title);
}

Image Workbench::CropToPanel(const Image& frame, const std::optional<std::string>& panel) const {
  if (!panel) return frame;
  const auto it = state_->panels.find(*panel);
  if (it == state_->panels.end() || !it->second.rect.valid()) return frame;
  const Rect& r = it->second.rect;
  const int x0 = std::clamp(static_cast<int>(r.x), 0, frame.width);
  const int y0 = std::clamp(static_cast<int>(r.y), 0, frame.height);
  const int x1 = std::clamp(static_cast<int>(r.x + r.w), x0, frame.width);
  const int y1 = std::clamp(static_cast<int>(r.y + r.h), y0, frame.height);
  Image out(x1 - x0, y1 - y0, frame.channels);
  for (int y = y0; y < y1; ++y) {
    std::copy(frame.at(x0, y), frame.at(x0, y) + (x1 - x0) * frame.channels, out.at(0, y - y0));
  }
  return out;
}

int Workbench::RunQueuedActions(const std::string& out_dir, std::string* why, int max_frames) {
  out_dir_ = out_dir;
  captures_written_ = 0;
  capture_error_.clear();
  for (int frame = 0; frame < max_frames; ++frame) {
    if (Idle() && frame > 0) break;
    Frame();
    // Errors stay in the popup (and in the captures); each is reported once on stderr.
    for (; reported_errors_ < state_->errors.size(); ++reported_errors_) {
      std::cerr << "workbench: " << state_->errors[reported_errors_] << "\n";
    }
    if (!capture_error_.empty()) {
      *why = capture_error_;
      return -1;
    }
  }
  return captures_written_;
}

bool Workbench::Animating() const {
  if (!Idle() || state_->save_capture_requested) return true;
  for (const auto& slot : state_->stages) {
    if (slot->playing || slot->rerun_pending || slot->runner.busy()) return true;
  }
  if (state_->tour.active && state_->tour.step != state_->tour.applied_step) return true;
  if (ImGui::GetCurrentContext() == nullptr || imgui_->input_pending()) return true;
  const ImGuiIO& io = ImGui::GetIO();
  for (bool down : io.MouseDown) {
    if (down) return true;
  }
  return false;
}

bool Workbench::ShouldClose(bool wait) {
  if (state_->quit_requested) return true;
  if (!PumpEvents(wait)) return false;
  // The window manager's close button: a quit as Ctrl+Q's, through the unsaved-work question.
  std::fprintf(stderr, "quit: the window's close button\n");
  context_->CancelClose();
  RequestQuit(state_.get());
  return state_->quit_requested;
}

bool Workbench::PumpEvents(bool wait) {
  // Frames to draw after an event: ImGui settles hover and popups over a couple of frames.
  constexpr int kSettleFrames = 3;
  // And after the last frame that changed something: a table that appeared in it sizes its
  // columns over the next frames; the window must not idle on the first (one-character
  // columns on screen until the next event).
  const bool animating = Animating();
  if (animating) settle_frames_ = kSettleFrames + 1;
  if (!wait || animating || settle_frames_ > 0) {
    settle_frames_ = std::max(0, settle_frames_ - 1);
    // While something moves: at most 60 frames a second (Xvfb has no vsync), waking for input.
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_frame_).count();
    last_frame_ = now;
    if (wait && since < 1.0 / 60.0) return context_->WaitEvents(1.0 / 60.0 - since);
    return context_->PollEvents();
  }
  settle_frames_ = kSettleFrames;
  // Idle: only a message on the status bar changes on its own (it fades); without one, sleep
  // until an event. No job can end unseen: a running one keeps Animating() true (its flag is
  // set on this thread before it starts), and only an event starts one.
  constexpr double kUntilAnEvent = 1e7;  // seconds (glfwWaitEventsTimeout needs a finite one)
  return context_->WaitEvents(RecentMessage(*state_) ? NextTimedChange(*state_) : kUntilAnEvent);
}

void WriteStateReport(const std::string& path, const Workbench& workbench) {
  const AppState& state = workbench.state();
  nlohmann::json messages = nlohmann::json::array();
  for (const AppState::Message& message : state.messages) messages.push_back(message.text);
  nlohmann::json solves = nlohmann::json::object();
  for (const auto& slot : state.stages) solves[slot->name()] = slot->solves_started;
  nlohmann::json shown = nlohmann::json::object();
  for (const auto& [name, view] : state.panels) shown[name] = view.shown;
  const ProxyFitOptions& fit = ProxyFitState(state).options;
  const CalibrationOptions& calibration = CalibrationState(state).options;
  const nlohmann::json report = {
      {"title", workbench.title()},
      {"framebuffer", {workbench.context().width(), workbench.context().height()}},
      {"annotation", state.annotation_path},
      {"recent_files", state.recent_files},
      {"panels_shown", shown},
      {"document", state.annotation ? state.annotation->labelme.path : ""},
      {"modified", state.annotation && state.annotation->modified()},
      {"active_stage", state.active_stage},
      {"orbit", viz::ToJson(state.orbit)},
      {"image_view", {{"offset", {state.image_view.view.offset.x(), state.image_view.view.offset.y()}},
                      {"zoom", state.image_view.view.zoom}}},
      {"errors", state.errors},
      {"messages", messages},
      {"solves_started", solves},
      {"focal_prior", calibration.focal_prior},
      {"focal_prior_weight", calibration.focal_prior_weight},
      {"distortion", calibration.distortion},
      {"weights", {fit.fit_weight, fit.unary_weight, fit.pair_weight}},
      {"undo", state.history.undo.size()},
      {"selected_entry", state.selected_entry},
      {"tour_step", state.tour.active ? state.tour.step : -1},
      {"table_cells", state.table_cells},
      {"clipped_cells", state.clipped_cells}};
  WriteFileAtomically(path, report.dump(2) + "\n");
}

bool WriteCapture(const std::string& out_dir, const std::string& name, const Image& image,
                  std::string* why) {
  std::string reason;
  if (!ValidCaptureName(name, &reason)) {
    *why = name + ": " + reason;
    return false;
  }
  const fs::path path = fs::path(out_dir) / name;
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  try {
    WritePng(path.string(), image);
  } catch (const InputError& e) {
    *why = e.what();
    return false;
  }
  return true;
}

}  // namespace viewaware::app
