#include "app/commands.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/session.h"
#include "app/stage_annotate.h"
#include "app/stage_calibration.h"
#include "app/stage_proxy_fit.h"
#include "app/tour.h"
#include "app/undo.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_writers.h"
#include "viewaware/labelme.h"

namespace viewaware::app {
namespace fs = std::filesystem;
namespace {

// GLFW key codes (glfw3.h) of the keys that are not letters.
constexpr int kKeySpace = 32, kKeyRight = 262, kKeyLeft = 263, kKeyDown = 264, kKeyUp = 265;

bool HasAnnotation(const AppState& state) { return state.annotation.has_value(); }

bool Annotating(const AppState& state) {
  return state.annotation.has_value() && state.active_stage == kAnnotateStage;
}

template <AnnotateTool tool>
void UseTool(AppState* state) {
  SetTool(&AnnotateState(state).editor, tool, &state->annotation->labelme);
}

// Ctrl+S: to the annotation's own file; an untitled one (a photo) asks where.
void SaveAnnotation(AppState* state) {
  if (state->annotation && !state->annotation->untitled) {
    SaveAs(state, "save_annotation", state->annotation->labelme.path);
  } else {
    OpenFileDialog(state, "save_annotation");
  }
}
bool HasTrace(const AppState& state) { return !state.active().trace.iterations.empty(); }
bool HasDataset(const AppState& state) { return !state.dataset.empty(); }

void TogglePlay(AppState* state) {
  StageSlot& s = state->active();
  const int count = static_cast<int>(s.trace.iterations.size());
  s.playing = !s.playing;
  if (s.playing && s.iteration >= count - 1) s.iteration = 0;
  s.follow = false;
  s.play_accumulator = 0.0;
}

void StepIteration(AppState* state, int delta) {
  SetIteration(state, state->active_stage, state->active().iteration + delta);
}

// The next image in the list as filtered, `delta` rows away: hidden entries are skipped.
// From an entry the filter hides (or none), the first shown row after it (Down) or before
// it (Up).
void StepImage(AppState* state, int delta) {
  const std::vector<int> rows = FilteredEntries(*state);
  const int n = static_cast<int>(rows.size());
  if (n == 0) return;
  const int selected = state->selected_entry;
  int at = static_cast<int>(std::lower_bound(rows.begin(), rows.end(), selected) - rows.begin());
  if (selected < 0 && delta < 0) at = n;  // nothing selected: Up starts from the end
  const bool shown = at < n && rows[at] == selected;
  const int target = shown || delta < 0 ? at + delta : at + delta - 1;
  const int row = rows[std::clamp(target, 0, n - 1)];
  UnlessUnsaved(state, "open another image", [row](AppState* s) {
    SelectEntry(s, row);
    s->scroll_to_selected = true;
  });
}

void FitViews(AppState* state) {
  state->image_view.FitView();
  state->fit_scene_view = true;
}

const std::vector<Command>& MakeCommands() {
  static const std::vector<Command> commands = {
      {"open_annotation", "Open annotation...", "Ctrl+O", 'O', true, false,
       [](AppState* s) { OpenFileDialog(s, "annotation"); }},
      {"new_annotation", "New annotation from image...", "Ctrl+N", 'N', true, false,
       [](AppState* s) { OpenFileDialog(s, "image"); }},
      {"open_dataset", "Open dataset folder...", "", 0, false, false,
       [](AppState* s) { OpenFileDialog(s, "dataset"); }},
      {"open_trace", "Open trace...", "", 0, false, false,
       [](AppState* s) { OpenFileDialog(s, "trace"); }},
      {"open_demo", "Open built-in demo", "", 0, false, false,
       [](AppState* s) { UnlessUnsaved(s, "open the demo", [](AppState* t) { EnsureDemoDataset(t); }); }},
      {"save_annotation", "Save annotation", "Ctrl+S", 'S', true, false, SaveAnnotation,
       HasAnnotation},
      {"save_annotation_as", "Save annotation as...", "Ctrl+Shift+S", 'S', true, true,
       [](AppState* s) { OpenFileDialog(s, "save_annotation"); }, HasAnnotation},
      {"save_trace", "Save trace...", "", 0, false, false,
       [](AppState* s) { OpenFileDialog(s, "save_trace"); }, HasTrace},
      {"save_plot_png", "Save energy plot as PNG...", "", 0, false, false,
       [](AppState* s) { OpenFileDialog(s, "plot_png"); }, HasTrace},
      {"save_plot_csv", "Save energy plot as CSV...", "", 0, false, false,
       [](AppState* s) { OpenFileDialog(s, "plot_csv"); }, HasTrace},
      {"save_capture", "Save capture...", "", 0, false, false,
       [](AppState* s) { OpenFileDialog(s, "capture"); }},
      {"quit", "Quit", "Ctrl+Q", 'Q', true, false, RequestQuit},
      {"undo", "Undo", "Ctrl+Z", 'Z', true, false, Undo, CanUndo},
      {"redo", "Redo", "Ctrl+Shift+Z", 'Z', true, true, Redo, CanRedo},
      {"reset_weights", "Reset to the paper's weights", "", 0, false, false,
       [](AppState* s) {
         PushUndo(s, TakeSnapshot(*s));
         ResetToPaperWeights(s);
         if (s->live_resolve && s->camera) RequestResolve(s, kProxyFitStage);
       }},
      {"play", "Play / pause", "Space", kKeySpace, false, false, TogglePlay, HasTrace},
      {"previous_iteration", "Previous iteration", "Left", kKeyLeft, false, false,
       [](AppState* s) { StepIteration(s, -1); }, HasTrace},
      {"next_iteration", "Next iteration", "Right", kKeyRight, false, false,
       [](AppState* s) { StepIteration(s, 1); }, HasTrace},
      {"previous_image", "Previous image", "Up", kKeyUp, false, false,
       [](AppState* s) { StepImage(s, -1); }, HasDataset},
      {"next_image", "Next image", "Down", kKeyDown, false, false,
       [](AppState* s) { StepImage(s, 1); }, HasDataset},
      {"fit_view", "Fit view", "F", 'F', false, false, FitViews},
      {"reset_view", "Reset 3D view", "", 0, false, false,
       [](AppState* s) { s->reset_scene_view = true; }},
      {"messages", "Messages", "", 0, false, false,
       [](AppState* s) { s->show_message_log = !s->show_message_log; }},
      {"tour", "Start the guided tour", "", 0, false, false, StartTour},
      {"tool_select", "Select tool", "V", 'V', false, false, UseTool<AnnotateTool::kSelect>, Annotating},
      {"tool_polygon", "Polygon tool", "P", 'P', false, false, UseTool<AnnotateTool::kPolygon>, Annotating},
      {"tool_grabcut", "GrabCut tool", "G", 'G', false, false, UseTool<AnnotateTool::kGrabCut>, Annotating},
      {"tool_frame", "Frame tool", "K", 'K', false, false, UseTool<AnnotateTool::kFrame>, Annotating},
      {"tool_line", "Parallel line tool", "L", 'L', false, false, UseTool<AnnotateTool::kLine>, Annotating},
      {"tool_circle", "Circle arc tool", "C", 'C', false, false, UseTool<AnnotateTool::kCircle>, Annotating},
  };
  return commands;
}

// The active stage's energy per iteration: iteration, cost, accepted, one column per term.
void WritePlotCsv(const AppState& state, const std::string& path) {
  const Trace& trace = state.active().trace;
  std::string text = "iteration,cost,accepted";
  for (const TermInfo& term : trace.header.terms) text += "," + term.name;
  text += "\n";
  char number[64];
  for (const IterationRecord& record : trace.iterations) {
    std::snprintf(number, sizeof(number), "%d,%.17g,%d", record.iteration, record.cost,
                  record.accepted ? 1 : 0);
    text += number;
    for (size_t t = 0; t < trace.header.terms.size(); ++t) {
      std::snprintf(number, sizeof(number), ",%.17g",
                    t < record.terms.size() ? record.terms[t] : NAN);
      text += number;
    }
    text += "\n";
  }
  WriteFileAtomically(path, text);
}

std::string Stem(const AppState& state) {
  return state.annotation_path.empty() ? "workbench" : fs::path(state.annotation_path).stem().string();
}

}  // namespace

const std::vector<Command>& Commands() { return MakeCommands(); }

const Command* FindCommand(const std::string& name) {
  for (const Command& command : Commands()) {
    if (name == command.name) return &command;
  }
  return nullptr;
}

std::string CommandNames() {
  std::string names;
  for (const Command& command : Commands()) names += (names.empty() ? "" : ", ") + std::string(command.name);
  return names;
}

void RunCommand(AppState* state, const Command& command) {
  if (command.enabled == nullptr || command.enabled(*state)) command.run(state);
}

void CommandMenuItem(AppState* state, const char* name) {
  const Command* command = FindCommand(name);
  if (command == nullptr) return;
  const bool enabled = command->enabled == nullptr || command->enabled(*state);
  if (ImGui::MenuItem(command->label, command->shortcut[0] ? command->shortcut : nullptr, false,
                      enabled)) {
    if (std::string(name) == "quit") std::fprintf(stderr, "quit: the %s menu item\n", command->label);
    command->run(state);
  }
}

namespace {

// Ctrl+A, C, V, X, Y, Z: the text field's own (select all, copy, paste, cut, redo, undo).
bool IsTextEditingKey(int key) {
  return key == 'A' || key == 'C' || key == 'V' || key == 'X' || key == 'Y' || key == 'Z';
}

}  // namespace

void HandleShortcuts(AppState* state) {
  const ImGuiIO& io = ImGui::GetIO();
  // While a field is typed into or the file dialog is open, plain keys are its own; Ctrl ones
  // still work (Ctrl+Q quits, Ctrl+S saves) but for the field's editing keys.
  const bool typing = io.WantTextInput || state->file_dialog.open;
  for (const Command& command : Commands()) {
    if (command.key == 0 || io.KeyCtrl != command.ctrl || io.KeyShift != command.shift) continue;
    if (typing && (!command.ctrl || IsTextEditingKey(command.key))) continue;
    if (ImGui::IsKeyPressed(command.key, /*repeat=*/!command.ctrl)) {
      // Which way a quit came, for the random-input test's log (it fails on a self-quit: a Q
      // replayed with an earlier press's Ctrl was one, fixed in viz's key replay).
      if (std::string(command.name) == "quit") std::fprintf(stderr, "quit: %s shortcut\n", command.shortcut);
      RunCommand(state, command);
      return;
    }
  }
}

bool SaveAs(AppState* state, const std::string& kind, const std::string& path) {
  try {
    if (kind == "save_annotation") {
      SaveAnnotationDocument(state, path);
    } else if (kind == "save_trace") {
      std::vector<Trace> traces;
      for (const auto& slot : state->stages) {
        if (!slot->trace.iterations.empty()) traces.push_back(slot->trace);
      }
      WriteTraces(path, traces);
    } else if (kind == "plot_csv") {
      WritePlotCsv(*state, path);
    } else if (kind == "capture" || kind == "plot_png") {
      state->save_capture_requested = true;  // the frame loop writes the next frame
      state->save_capture_path = path;
      state->save_capture_panel = kind == "plot_png" ? "energy" : "";
      return true;
    }
  } catch (const InputError& e) {
    ReportError(state, e.what());
    return false;
  } catch (const std::exception& e) {
    ReportError(state, FormatInputError(path, "", e.what()));
    return false;
  }
  PostMessage(state, "saved " + path);
  return true;
}

std::string SuggestedPath(const AppState& state, const std::string& kind) {
  const fs::path folder = !state.capture_dir.empty() ? fs::path(state.capture_dir)
                          : !state.annotation_path.empty()
                              ? fs::path(state.annotation_path).parent_path()
                              : fs::current_path();
  const std::string stem = Stem(state);
  if (kind == "save_annotation" && state.annotation) {
    // Its own file (a photo's proposed one), in the capture folder when one is set.
    const fs::path own(state.annotation->labelme.path);
    return state.capture_dir.empty() ? own.string() : (folder / own.filename()).string();
  }
  if (kind == "save_annotation") return (folder / (stem + ".fit.json")).string();
  if (kind == "save_trace") return (folder / (stem + ".trace.jsonl")).string();
  if (kind == "plot_png") return (folder / (stem + "_energy.png")).string();
  if (kind == "plot_csv") return (folder / (stem + "_energy.csv")).string();
  return (folder / ("workbench_capture_" + std::to_string(state.saved_captures + 1) + ".png"))
      .string();
}

void AddRecentFile(AppState* state, const std::string& path) {
  std::error_code error;
  const std::string absolute = fs::absolute(path, error).lexically_normal().string();
  auto& recent = state->recent_files;
  recent.erase(std::remove(recent.begin(), recent.end(), absolute), recent.end());
  recent.insert(recent.begin(), absolute);
  if (recent.size() > 8) recent.resize(8);
  SaveSettings(state);  // a crash later keeps them
}

}  // namespace viewaware::app
