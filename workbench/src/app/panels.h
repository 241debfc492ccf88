// The workbench's panels. Each draws one fixed-layout ImGui window (or inspector tab) from
// AppState and writes the user's edits back into it (through session.h for anything that
// re-solves); panel_registry.cpp lists them as PanelDescriptors. DrawWorkbench lays them out
// for the display size and draws the menu bar, status bar, error popup and file dialog
// around them.
#pragma once

#include <vector>

#include "app/app_state.h"
#include "app/gpu_resources.h"
#include "app/panel_registry.h"

namespace viewaware::app {

// The whole UI for one frame (between ImGuiFrame::BeginFrame and EndFrame).
void DrawWorkbench(AppState* state, GpuResources* gpu);

// Panels, each inside its own window or tab (one signature, for the panel table).
void DrawDatasetPanel(AppState* state, GpuResources* gpu);
void DrawImagePanel(AppState* state, GpuResources* gpu);
void DrawScenePanel(AppState* state, GpuResources* gpu);
void DrawSolverPanel(AppState* state, GpuResources* gpu);
void DrawEnergyPanel(AppState* state, GpuResources* gpu);
void DrawResidualsTab(AppState* state, GpuResources* gpu);
void DrawParametersTab(AppState* state, GpuResources* gpu);  // the active stage's parameters
void DrawTourPanel(AppState* state, GpuResources* gpu);

// The dataset list's thumbnail of an annotation's image (uploaded once; null when unreadable).
viz::ImageTexture* ThumbnailFor(GpuResources* gpu, const DatasetEntry& entry);

// Shared by the image view and the 3D view: components to highlight this frame (the hovered
// residual block's components, else the hovered component, else the selected one).
std::vector<int> HighlightedComponents(const AppState& state);
// The residual block highlighted this frame (mouse or script), or -1.
int HighlightedBar(const AppState& state);

}  // namespace viewaware::app
