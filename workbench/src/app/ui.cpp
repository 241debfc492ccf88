// Layout, menu bar, status bar, error popup and the file dialog.
#include <imgui.h>

#include <algorithm>
#include <filesystem>

#include "app/annotation_document.h"
#include "app/commands.h"
#include "app/panels.h"
#include "app/session.h"
#include "app/tour.h"
#include "app/ui_util.h"

namespace viewaware::app {
namespace fs = std::filesystem;
namespace {

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                         ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoSavedSettings |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus;

bool BeginPanel(AppState* state, const PanelDescriptor& panel, const Rect& rect) {
  ImGui::SetNextWindowPos(ImVec2(rect.x, rect.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(rect.w, rect.h), ImGuiCond_Always);
  state->panels[panel.name].rect = rect;
  return ImGui::Begin(panel.title.c_str(), nullptr, kPanelFlags | panel.flags);
}

// A menu of the menu bar that Escape closes (with its sub-menus: closing a popup closes the
// ones it opened).
bool BeginBarMenu(const char* label) {
  if (!ImGui::BeginMenu(label)) return false;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) ImGui::CloseCurrentPopup();
  return true;
}

void DrawMenuBar(AppState* state) {
  if (!ImGui::BeginMainMenuBar()) return;
  // Six rows, two separators, then Quit at y = 144 (the random-input test's
  // driver clicks it there).
  if (BeginBarMenu("File")) {
    for (const char* name : {"new_annotation", "open_annotation", "open_dataset", "open_trace"}) {
      CommandMenuItem(state, name);
    }
    if (ImGui::BeginMenu("Open recent")) {
      for (const std::string& path : state->recent_files) {
        if (ImGui::MenuItem(path.c_str())) {
          const std::string chosen = path;  // OpenPath reorders the list
          UnlessUnsaved(state, "open " + fs::path(chosen).filename().string(),
                        [chosen](AppState* s) { OpenPath(s, chosen); });
          break;
        }
      }
      if (!state->recent_files.empty()) ImGui::Separator();
      CommandMenuItem(state, "open_demo");
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::BeginMenu("Save")) {
      for (const char* name : {"save_annotation", "save_annotation_as", "save_trace",
                               "save_plot_png", "save_plot_csv", "save_capture"}) {
        CommandMenuItem(state, name);
      }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    CommandMenuItem(state, "quit");
    ImGui::EndMenu();
  }
  if (BeginBarMenu("Edit")) {
    CommandMenuItem(state, "undo");
    CommandMenuItem(state, "redo");
    ImGui::Separator();
    if (ImGui::BeginMenu("Annotation tools")) {
      for (const char* name : {"tool_select", "tool_polygon", "tool_grabcut", "tool_frame",
                               "tool_line", "tool_circle"}) {
        CommandMenuItem(state, name);
      }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    CommandMenuItem(state, "reset_weights");
    ImGui::EndMenu();
  }
  if (BeginBarMenu("View")) {
    for (const PanelDescriptor& panel : Panels()) {
      ImGui::MenuItem(panel.name.c_str(), nullptr, &state->panels[panel.name].shown);
    }
    ImGui::Separator();
    ImGui::MenuItem("polygons", nullptr, &state->show_polygons);
    ImGui::MenuItem("coordinate frame", nullptr, &state->show_frame);
    ImGui::MenuItem("contact graph", nullptr, &state->show_contacts);
    ImGui::MenuItem("cuboids", nullptr, &state->show_cuboids);
    ImGui::Separator();
    for (const char* name : {"fit_view", "reset_view", "messages"}) CommandMenuItem(state, name);
    ImGui::EndMenu();
  }
  if (BeginBarMenu("Solve")) {
    for (const char* name : {"play", "previous_iteration", "next_iteration", "previous_image",
                             "next_image"}) {
      CommandMenuItem(state, name);
    }
    ImGui::EndMenu();
  }
  if (BeginBarMenu("Tour")) {
    CommandMenuItem(state, "tour");
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void DrawStatusBar(AppState* state, const Rect& rect) {
  ImGui::SetNextWindowPos(ImVec2(rect.x, rect.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(rect.w, rect.h), ImGuiCond_Always);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 4));
  ImGui::Begin("##status", nullptr, kPanelFlags | ImGuiWindowFlags_NoTitleBar |
                                        ImGuiWindowFlags_NoScrollbar);
  if (state->demo_progress && state->demo_progress->running) {
    const int total = std::max(1, state->demo_progress->total.load());
    const float fraction = static_cast<float>(state->demo_progress->done) / total;
    const std::string overlay = std::to_string(state->demo_progress->done.load()) + " / " +
                                std::to_string(total) + " images";
    ImGui::TextUnformatted("Generating the built-in demo dataset");
    ImGui::SameLine();
    ImGui::ProgressBar(fraction, ImVec2(240, 0), overlay.c_str());
    ImGui::SameLine();
    ImGui::BeginDisabled(state->demo_progress->cancel);
    if (ImGui::SmallButton("Cancel")) CancelDemo(state);
    ImGui::EndDisabled();
  } else if (const AppState::Message* message = RecentMessage(*state)) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.85f, 0.4f, 1.0f));
    ImGui::TextUnformatted(message->text.c_str());
    ImGui::PopStyleColor();
  } else {
    const std::string text = state->status.empty() ? std::string("ready") : state->status;
    ImGui::TextUnformatted(text.c_str());
    if (text.find("; E ") != std::string::npos) {
      HelpMarker("cost is what Ceres minimises, 0.5 x the sum of squared residuals; E is the "
                 "paper's energy, the sum itself: E = 2 x cost.",
                 state, "status_energy_help");
    }
  }
  if (!state->messages.empty()) {
    const std::string label = "messages (" + std::to_string(state->messages.size()) + ")";
    ImGui::SameLine(std::max(0.0f, rect.w - ImGui::CalcTextSize(label.c_str()).x - 24.0f));
    if (ImGui::SmallButton(label.c_str())) state->show_message_log = !state->show_message_log;
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

// Every message of the session, newest last, with its time.
void DrawMessageLog(AppState* state) {
  if (!state->show_message_log) return;
  const ImVec2 size = ImGui::GetMainViewport()->Size;
  ImGui::SetNextWindowSize(ImVec2(std::min(640.0f, size.x - 40), std::min(300.0f, size.y - 80)),
                           ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(size.x - 20, size.y - 40), ImGuiCond_Appearing, ImVec2(1, 1));
  if (ImGui::Begin("Messages", &state->show_message_log, ImGuiWindowFlags_NoSavedSettings)) {
    for (const AppState::Message& message : state->messages) {
      ImGui::TextDisabled("%7.1f s", message.time_s);
      ImGui::SameLine();
      ImGui::TextWrapped("%s", message.text.c_str());
    }
    if (ImGui::GetScrollY() >= ImGui::GetScrollMaxY()) ImGui::SetScrollHereY(1.0f);
  }
  ImGui::End();
}

void DrawErrorPopup(AppState* state) {
  if (state->errors.empty()) return;
  if (!ImGui::IsPopupOpen("Error")) ImGui::OpenPopup("Error");
  const ImVec2 center = ImGui::GetMainViewport()->GetCenter();
  ImGui::SetNextWindowPos(center, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(320, 0), ImVec2(720, 400));
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(700.0f);
    ImGui::TextUnformatted(state->errors.front().c_str());
    ImGui::PopTextWrapPos();
    if (state->errors.size() > 1) {
      ImGui::TextDisabled("(%d more)", static_cast<int>(state->errors.size()) - 1);
    }
    // OK, or Escape as in any dialog.
    const bool escape = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false);
    if (ImGui::Button("OK", ImVec2(120, 0)) || escape) {
      state->errors.erase(state->errors.begin());
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

// "Save annotation", "Open dataset folder": what the dialog does, in words.
std::string FileDialogTitle(const std::string& kind) {
  static const std::pair<const char*, const char*> kTitles[] = {
      {"annotation", "Open annotation or photo"}, {"image", "New annotation from image"},
      {"dataset", "Open dataset folder"},         {"trace", "Open trace"},
      {"save_annotation", "Save annotation"},     {"save_trace", "Save trace"},
      {"plot_png", "Save energy plot (PNG)"},     {"plot_csv", "Save energy plot (CSV)"},
      {"capture", "Save capture"}};
  for (const auto& [name, title] : kTitles) {
    if (kind == name) return title;
  }
  return kind;
}

void DrawFileDialog(AppState* state) {
  FileDialogState& dialog = state->file_dialog;
  if (!dialog.open) return;
  const ImVec2 center = ImGui::GetMainViewport()->GetCenter();
  ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  const std::string title = FileDialogTitle(dialog.kind) + "###file";
  if (!ImGui::Begin(title.c_str(), &dialog.open, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::End();
    return;
  }
  // Escape closes it, typing in the path field or not.
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) dialog.open = false;
  // Inside the main window whatever its size (after a shrink its buttons stay reachable).
  const ImVec2 area = ImGui::GetMainViewport()->WorkSize, corner = ImGui::GetMainViewport()->WorkPos;
  const ImVec2 size(std::min(ImGui::GetWindowWidth(), area.x), std::min(ImGui::GetWindowHeight(), area.y));
  const ImVec2 at(std::clamp(ImGui::GetWindowPos().x, corner.x, corner.x + area.x - size.x),
                  std::clamp(ImGui::GetWindowPos().y, corner.y, corner.y + area.y - size.y));
  if (size.x != ImGui::GetWindowWidth() || size.y != ImGui::GetWindowHeight()) ImGui::SetWindowSize(size);
  if (at.x != ImGui::GetWindowPos().x || at.y != ImGui::GetWindowPos().y) ImGui::SetWindowPos(at);
  ImGui::TextWrapped("%s", dialog.directory.c_str());
  if (ImGui::Button("Up")) dialog.directory = fs::path(dialog.directory).parent_path().string();
  ImGui::SameLine();
  if (dialog.kind == "dataset" && ImGui::Button("Use this folder")) {
    std::snprintf(dialog.path, sizeof(dialog.path), "%s", dialog.directory.c_str());
  }
  ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 1.5f), true);
  std::error_code error;
  std::vector<fs::directory_entry> entries;
  for (const auto& entry : fs::directory_iterator(dialog.directory, error)) entries.push_back(entry);
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.path() < b.path(); });
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory()) {
      if (ImGui::Selectable((name + "/").c_str())) dialog.directory = entry.path().string();
    } else {
      const std::string ext = entry.path().extension().string();
      const bool image = IsImagePath(name);
      const bool wanted = dialog.save || (dialog.kind == "trace"   ? ext == ".jsonl"
                                          : dialog.kind == "image" ? image
                                                                   : ext == ".json" || image);
      if (wanted && ImGui::Selectable(name.c_str())) {
        std::snprintf(dialog.path, sizeof(dialog.path), "%s", entry.path().string().c_str());
      }
    }
  }
  ImGui::EndChild();
  // Enter in the path field does what the button does.
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  const bool entered = ImGui::InputText("path", dialog.path, sizeof(dialog.path),
                                        ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (dialog.save) {
    // Enter left the path field when it warned: the next Enter, anywhere in it, replaces.
    const bool warned = !dialog.replace.empty() && dialog.replace == dialog.path;
    const bool confirmed = warned && !entered && !ImGui::GetIO().WantTextInput &&
                           ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false);
    if ((ImGui::Button(warned ? "Replace" : "Save") || entered || confirmed) && dialog.path[0] != '\0') {
      // An existing file other than the annotation's own is replaced on the second press.
      const bool own = state->annotation && dialog.path == state->annotation->labelme.path &&
                       !state->annotation->untitled;
      if (!own && fs::exists(dialog.path, error) && dialog.replace != dialog.path) {
        dialog.replace = dialog.path;
      } else {
        dialog.open = false;
        dialog.replace.clear();
        SaveAs(state, dialog.kind, dialog.path);
      }
    }
    if (warned) {
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s exists: Replace (or Enter) overwrites it",
                         fs::path(dialog.replace).filename().string().c_str());
    }
  } else if ((ImGui::Button("Open") || entered) && dialog.path[0] != '\0') {
    dialog.open = false;
    const std::string path = dialog.path, kind = dialog.kind;
    UnlessUnsaved(state, "open " + fs::path(path).filename().string(), [path, kind](AppState* s) {
      if (kind == "dataset") {
        if (OpenDataset(s, path) && !s->dataset.empty()) SelectEntry(s, 0);
      } else {
        OpenPath(s, path);
      }
    });
  }
  ImGui::End();
}

// Where each window goes, in drawing order. The tour's text takes the dataset's place and a
// little of the solver's while it runs.
struct Layout {
  std::vector<std::pair<std::string, Rect>> windows;
  Rect inspector;
};

// One column of the layout: its windows top to bottom, each with its share of the height;
// hidden ones give their share to the others (no hole).
struct Cell {
  std::string name;  // a window, or "inspector"
  float share;
  bool shown;
};

void PlaceColumn(const std::vector<Cell>& cells, float x, float top, float width, float height,
                 Layout* layout) {
  float total = 0.0f;
  for (const Cell& cell : cells) total += cell.shown ? cell.share : 0.0f;
  float y = top;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (!cells[i].shown) continue;
    const float h = std::floor(height * cells[i].share / total);
    const bool last = std::none_of(cells.begin() + i + 1, cells.end(),
                                   [](const Cell& c) { return c.shown; });
    const Rect rect{x, y, width, last ? top + height - y : h};
    if (cells[i].name == "inspector") {
      layout->inspector = rect;
    } else {
      layout->windows.push_back({cells[i].name, rect});
    }
    y += h;
  }
}

Layout ComputeLayout(const AppState& state, float top, float w, float h, float status_h) {
  const float body_h = h - top - status_h;
  const bool touring = state.shown("tour") && state.tour.active;
  bool any_tab = false;
  for (const PanelDescriptor& panel : Panels()) {
    any_tab = any_tab || (panel.place == PanelPlace::kInspectorTab && state.shown(panel.name));
  }
  // The dataset's share shows six rows of its list at 1280 x 800.
  const std::vector<Cell> left = {{touring ? "tour" : "dataset", touring ? 0.48f : 0.44f,
                                   state.shown(touring ? "tour" : "dataset")},
                                  {"solver", touring ? 0.52f : 0.56f, state.shown("solver")}};
  const std::vector<Cell> middle = {{"image", 0.56f, state.shown("image")},
                                    {"energy", 0.44f, state.shown("energy")}};
  const std::vector<Cell> right = {{"scene3d", 0.46f, state.shown("scene3d")},
                                   {"inspector", 0.54f, any_tab}};
  const auto shown = [](const std::vector<Cell>& cells) {
    return std::any_of(cells.begin(), cells.end(), [](const Cell& c) { return c.shown; });
  };
  // Column widths: an empty column's width goes to the others, in proportion.
  float share[3] = {0.19f, 0.43f, 0.38f};
  const bool has[3] = {shown(left), shown(middle), shown(right)};
  float total = 0.0f;
  for (int i = 0; i < 3; ++i) total += has[i] ? share[i] : 0.0f;
  Layout layout;
  float x = 0.0f;
  const std::vector<Cell>* columns[3] = {&left, &middle, &right};
  for (int i = 0; i < 3; ++i) {
    if (!has[i]) continue;
    const bool last = (i == 2) || (i == 1 && !has[2]) || (i == 0 && !has[1] && !has[2]);
    const float width = last ? w - x : std::floor(w * share[i] / std::max(total, 1e-3f));
    PlaceColumn(*columns[i], x, top, width, body_h, &layout);
    x += width;
  }
  return layout;
}

// The inspector: one tab per shown inspector-tab panel, in table order.
void DrawInspector(AppState* state, GpuResources* gpu, const Rect& inspector) {
  if (!inspector.valid()) return;  // every tab hidden
  ImGui::SetNextWindowPos(ImVec2(inspector.x, inspector.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(inspector.w, inspector.h), ImGuiCond_Always);
  if (ImGui::Begin("Inspector", nullptr, kPanelFlags) && ImGui::BeginTabBar("inspector_tabs")) {
    for (const PanelDescriptor& panel : Panels()) {
      if (panel.place != PanelPlace::kInspectorTab || !state->shown(panel.name)) continue;
      const bool select = state->select_inspector_tab && state->inspector_tab == panel.name;
      if (ImGui::BeginTabItem(panel.title.c_str(), nullptr,
                              select ? ImGuiTabItemFlags_SetSelected : 0)) {
        if (!state->select_inspector_tab) state->inspector_tab = panel.name;
        state->panels[panel.name].rect = inspector;
        panel.draw(state, gpu);
        ImGui::EndTabItem();
      }
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
  state->select_inspector_tab = false;
}

}  // namespace

void OpenFileDialog(AppState* state, const std::string& kind) {
  FileDialogState& dialog = state->file_dialog;
  dialog.open = true;
  dialog.kind = kind;
  dialog.save = kind.rfind("save_", 0) == 0 || kind == "capture" || kind.rfind("plot_", 0) == 0;
  dialog.path[0] = '\0';
  dialog.replace.clear();
  if (dialog.save) {
    const std::string suggested = SuggestedPath(*state, kind);
    std::snprintf(dialog.path, sizeof(dialog.path), "%s", suggested.c_str());
    dialog.directory = fs::path(suggested).parent_path().string();
  } else {
    // Where the open document is, as Save does; else the dataset's folder; else here.
    dialog.directory = !state->annotation_path.empty() ? fs::path(state->annotation_path).parent_path().string()
                       : !state->dataset_dir.empty()   ? state->dataset_dir
                                                       : fs::current_path().string();
    if (dialog.directory.empty()) dialog.directory = fs::current_path().string();
  }
}

void DrawWorkbench(AppState* state, GpuResources* gpu) {
  const ImGuiIO& io = ImGui::GetIO();
  const float w = io.DisplaySize.x, h = io.DisplaySize.y;
  HandleShortcuts(state);
  DrawMenuBar(state);
  const float status_h = 26.0f;
  const Layout layout = ComputeLayout(*state, ImGui::GetFrameHeight(), w, h, status_h);
  for (auto& [name, view] : state->panels) view.rect = Rect();
  state->hovered_component = -1;
  state->item_rects.clear();
  state->item_tooltips.clear();
  state->table_cells = state->clipped_cells = 0;
  for (const auto& [name, rect] : layout.windows) {
    const PanelDescriptor* panel = FindPanel(name);
    if (!state->shown(name)) continue;
    if (BeginPanel(state, *panel, rect)) panel->draw(state, gpu);
    ImGui::End();
  }
  state->hovered_bar = -1;
  DrawInspector(state, gpu, layout.inspector);
  DrawStatusBar(state, Rect{0, h - status_h, w, status_h});
  DrawMessageLog(state);
  DrawFileDialog(state);
  DrawUnsavedQuestion(state);
  DrawErrorPopup(state);
}

}  // namespace viewaware::app
