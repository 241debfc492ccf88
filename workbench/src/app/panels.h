// The workbench's panels. Each draws one fixed-layout ImGui window from AppState and writes
// the user's edits back into it (through session.h for anything that re-solves).
// DrawWorkbench lays them out for the display size and draws the menu bar, status bar,
// error popup and file dialog around them.
#pragma once

#include "app/app_state.h"
#include "app/gpu_resources.h"

namespace viewaware::app {

// The whole UI for one frame (between ImGuiFrame::BeginFrame and EndFrame).
void DrawWorkbench(AppState* state, GpuResources* gpu);

// Panels, each inside its own window; `rect` is where the layout puts it.
void DrawDatasetPanel(AppState* state, GpuResources* gpu);
void DrawImagePanel(AppState* state, GpuResources* gpu);
void DrawScenePanel(AppState* state, GpuResources* gpu);
void DrawSolverPanel(AppState* state);
void DrawEnergyPanel(AppState* state);
void DrawResidualsTab(AppState* state);
void DrawParametersTab(AppState* state);
void DrawCalibrationTab(AppState* state);
void DrawTourPanel(AppState* state);

// Shared by the image view and the 3D view: components to highlight this frame (the hovered
// residual block's components, else the hovered component, else the selected one).
std::vector<int> HighlightedComponents(const AppState& state);
// The residual block highlighted this frame (mouse or script), or -1.
int HighlightedBar(const AppState& state);

}  // namespace viewaware::app
