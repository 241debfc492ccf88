// Layout, menu bar, status bar, error popup and the file dialog.
#include <imgui.h>

#include <algorithm>
#include <filesystem>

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

bool BeginPanel(AppState* state, Panel panel, const char* title, const Rect& rect,
                ImGuiWindowFlags extra = 0) {
  ImGui::SetNextWindowPos(ImVec2(rect.x, rect.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(rect.w, rect.h), ImGuiCond_Always);
  state->panel_rects[static_cast<int>(panel)] = rect;
  return ImGui::Begin(title, nullptr, kPanelFlags | extra);
}

void OpenFileDialog(AppState* state, const std::string& kind) {
  FileDialogState& dialog = state->file_dialog;
  dialog.open = true;
  dialog.kind = kind;
  if (dialog.directory.empty()) {
    dialog.directory = state->dataset_dir.empty() ? fs::current_path().string() : state->dataset_dir;
  }
  dialog.path[0] = '\0';
}

void DrawMenuBar(AppState* state) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open annotation...")) OpenFileDialog(state, "annotation");
    if (ImGui::MenuItem("Open dataset folder...")) OpenFileDialog(state, "dataset");
    if (ImGui::MenuItem("Open trace...")) OpenFileDialog(state, "trace");
    if (ImGui::MenuItem("Open built-in demo")) EnsureDemoDataset(state);
    ImGui::Separator();
    if (ImGui::MenuItem("Save capture")) state->save_capture_requested = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) state->quit_requested = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    for (int i = 0; i < kPanelCount; ++i) {
      ImGui::MenuItem(ToString(static_cast<Panel>(i)), nullptr, &state->shown[i]);
    }
    ImGui::Separator();
    ImGui::MenuItem("polygons", nullptr, &state->show_polygons);
    ImGui::MenuItem("coordinate frame", nullptr, &state->show_frame);
    ImGui::MenuItem("contact graph", nullptr, &state->show_contacts);
    ImGui::MenuItem("cuboids", nullptr, &state->show_cuboids);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Tour")) {
    if (ImGui::MenuItem("Start the guided tour")) StartTour(state);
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
  } else {
    const std::string text = state->status.empty() ? std::string("ready") : state->status;
    ImGui::TextUnformatted(text.c_str());
  }
  ImGui::End();
  ImGui::PopStyleVar();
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
    if (ImGui::Button("OK", ImVec2(120, 0))) {
      state->errors.erase(state->errors.begin());
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void DrawFileDialog(AppState* state) {
  FileDialogState& dialog = state->file_dialog;
  if (!dialog.open) return;
  const ImVec2 center = ImGui::GetMainViewport()->GetCenter();
  ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
  const std::string title = "Open " + dialog.kind + "###open";
  if (!ImGui::Begin(title.c_str(), &dialog.open, ImGuiWindowFlags_NoSavedSettings)) {
    ImGui::End();
    return;
  }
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
      const bool wanted = dialog.kind == "trace" ? ext == ".jsonl" : ext == ".json";
      if (wanted && ImGui::Selectable(name.c_str())) {
        std::snprintf(dialog.path, sizeof(dialog.path), "%s", entry.path().string().c_str());
      }
    }
  }
  ImGui::EndChild();
  ImGui::InputText("path", dialog.path, sizeof(dialog.path));
  ImGui::SameLine();
  if (ImGui::Button("Open") && dialog.path[0] != '\0') {
    dialog.open = false;
    if (dialog.kind == "dataset") {
      if (OpenDataset(state, dialog.path) && !state->dataset.empty()) SelectEntry(state, 0);
    } else {
      OpenPath(state, dialog.path);
    }
  }
  ImGui::End();
}

}  // namespace

void DrawWorkbench(AppState* state, GpuResources* gpu) {
  const ImGuiIO& io = ImGui::GetIO();
  const float w = io.DisplaySize.x, h = io.DisplaySize.y;
  DrawMenuBar(state);
  const float top = ImGui::GetFrameHeight();
  const float status_h = 26.0f;
  const float body_h = h - top - status_h;
  const float col_a = std::floor(0.19f * w), col_b = std::floor(0.43f * w);
  const float col_c = w - col_a - col_b;
  const float top_h = std::floor(0.56f * body_h);
  const float dataset_h = std::floor(0.36f * body_h);
  const float scene_h = std::floor(0.46f * body_h);

  const Rect dataset{0, top, col_a, dataset_h};
  const Rect solver{0, top + dataset_h, col_a, body_h - dataset_h};
  const Rect image{col_a, top, col_b, top_h};
  const Rect energy{col_a, top + top_h, col_b, body_h - top_h};
  const Rect scene{col_a + col_b, top, col_c, scene_h};
  const Rect inspector{col_a + col_b, top + scene_h, col_c, body_h - scene_h};

  state->panel_rects.fill(Rect());
  state->hovered_component = -1;
  const auto shown = [state](Panel p) { return state->shown[static_cast<int>(p)]; };
  if (shown(Panel::kDataset) && !(state->tour.active && shown(Panel::kTour))) {
    if (BeginPanel(state, Panel::kDataset, "Dataset", dataset)) DrawDatasetPanel(state, gpu);
    ImGui::End();
  }
  const bool touring = shown(Panel::kTour) && state->tour.active;
  if (touring) {
    // The tour's text takes the dataset's place and a little of the solver's.
    const Rect tour{dataset.x, dataset.y, dataset.w, dataset.h + 0.12f * body_h};
    if (BeginPanel(state, Panel::kTour, "Tour", tour)) DrawTourPanel(state);
    ImGui::End();
  }
  // One fixed window per shown panel.
  const auto panel = [&](Panel p, const char* title, const Rect& rect, ImGuiWindowFlags flags,
                         const auto& draw) {
    if (!shown(p)) return;
    if (BeginPanel(state, p, title, rect, flags)) draw();
    ImGui::End();
  };
  constexpr ImGuiWindowFlags kCanvas = ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse;
  Rect solver_rect = solver;
  if (touring) solver_rect.y += 0.12f * body_h, solver_rect.h -= 0.12f * body_h;
  panel(Panel::kSolver, "Solver", solver_rect, 0, [&] { DrawSolverPanel(state); });
  panel(Panel::kImage, "Image", image, kCanvas, [&] { DrawImagePanel(state, gpu); });
  panel(Panel::kEnergy, "Energy", energy, ImGuiWindowFlags_NoScrollbar,
        [&] { DrawEnergyPanel(state); });
  panel(Panel::kScene3d, "3D view", scene, kCanvas, [&] { DrawScenePanel(state, gpu); });
  const bool any_tab = shown(Panel::kResiduals) || shown(Panel::kParameters) ||
                       shown(Panel::kCalibration);
  state->hovered_bar = -1;
  if (any_tab) {
    ImGui::SetNextWindowPos(ImVec2(inspector.x, inspector.y), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(inspector.w, inspector.h), ImGuiCond_Always);
    if (ImGui::Begin("Inspector", nullptr, kPanelFlags)) {
      if (ImGui::BeginTabBar("inspector_tabs")) {
        const Panel tabs[3] = {Panel::kResiduals, Panel::kParameters, Panel::kCalibration};
        const char* titles[3] = {"Residuals", "Parameters", "Calibration"};
        for (int t = 0; t < 3; ++t) {
          if (!shown(tabs[t])) continue;
          const ImGuiTabItemFlags flags =
              state->select_inspector_tab && state->inspector_tab == t ? ImGuiTabItemFlags_SetSelected
                                                                       : 0;
          if (ImGui::BeginTabItem(titles[t], nullptr, flags)) {
            if (!state->select_inspector_tab) state->inspector_tab = t;
            state->panel_rects[static_cast<int>(tabs[t])] = inspector;
            if (t == 0) DrawResidualsTab(state);
            if (t == 1) DrawParametersTab(state);
            if (t == 2) DrawCalibrationTab(state);
            ImGui::EndTabItem();
          }
        }
        ImGui::EndTabBar();
      }
    }
    ImGui::End();
    state->select_inspector_tab = false;
  }
  DrawStatusBar(state, Rect{0, h - status_h, w, status_h});
  DrawFileDialog(state);
  DrawErrorPopup(state);
}

}  // namespace viewaware::app
