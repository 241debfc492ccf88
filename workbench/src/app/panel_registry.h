// The workbench's panels as a table: each is one PanelDescriptor (its script name, its title,
// where it sits, how it draws). The View menu, the script's show / hide / capture views and
// the inspector's tab bar iterate the table; a stage adds inspector tabs of its own through
// its StageDescriptor::tabs. Adding an inspector tab is one entry.
#pragma once

#include <string>
#include <vector>

#include <imgui.h>

namespace viewaware::app {

struct AppState;
struct GpuResources;

enum class PanelPlace {
  kWindow,        // a fixed window of the layout (ui.cpp places it)
  kInspectorTab,  // a tab of the inspector window, in table order
};

struct PanelDescriptor {
  std::string name;   // for scripts and the View menu: "residuals"
  std::string title;  // the window's or the tab's title: "Residuals"
  PanelPlace place = PanelPlace::kWindow;
  void (*draw)(AppState* state, GpuResources* gpu) = nullptr;
  bool shown = true;           // shown when the workbench starts
  ImGuiWindowFlags flags = 0;  // extra window flags (windows only)
};

// The app's panels and every registered stage's tabs, in menu order: dataset, image, scene3d,
// solver, energy, residuals, parameters, the stages' tabs (calibration), tour.
const std::vector<PanelDescriptor>& Panels();
const PanelDescriptor* FindPanel(const std::string& name);  // null when unknown
std::string PanelNames();                                   // comma-separated, for error messages

}  // namespace viewaware::app
