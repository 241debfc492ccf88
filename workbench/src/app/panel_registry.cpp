// The panel table. A new inspector tab of the app: one entry; of a stage: its descriptor.
#include "app/panel_registry.h"

#include "app/panels.h"
#include "app/stage.h"

namespace viewaware::app {
namespace {

constexpr ImGuiWindowFlags kCanvas =
    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse;

std::vector<PanelDescriptor> MakePanels() {
  using P = PanelPlace;
  std::vector<PanelDescriptor> panels = {
      {"dataset", "Dataset", P::kWindow, DrawDatasetPanel},
      {"image", "Image", P::kWindow, DrawImagePanel, true, kCanvas},
      {"scene3d", "3D view", P::kWindow, DrawScenePanel, true, kCanvas},
      {"solver", "Solver", P::kWindow, DrawSolverPanel},
      {"energy", "Energy", P::kWindow, DrawEnergyPanel, true, ImGuiWindowFlags_NoScrollbar},
      {"residuals", "Residuals", P::kInspectorTab, DrawResidualsTab},
      {"parameters", "Parameters", P::kInspectorTab, DrawParametersTab},
  };
  for (const StageDescriptor& stage : Stages()) {
    panels.insert(panels.end(), stage.tabs.begin(), stage.tabs.end());
  }
  panels.push_back({"tour", "Tour", P::kWindow, DrawTourPanel, false});
  return panels;
}

}  // namespace

const std::vector<PanelDescriptor>& Panels() {
  static const std::vector<PanelDescriptor> panels = MakePanels();
  return panels;
}

const PanelDescriptor* FindPanel(const std::string& name) {
  for (const PanelDescriptor& panel : Panels()) {
    if (panel.name == name) return &panel;
  }
  return nullptr;
}

std::string PanelNames() {
  std::string names;
  for (const PanelDescriptor& panel : Panels()) names += (names.empty() ? "" : ", ") + panel.name;
  return names;
}

}  // namespace viewaware::app
