// Undo and redo of the user's edits: frame-handle drags, weights and constraint toggles, the
// calibration options. Each edit pushes the state before it; undo restores it and re-solves.
#pragma once

#include <vector>

#include "viewaware/calibration.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"

namespace viewaware::app {

struct AppState;

// What an edit changes.
struct EditSnapshot {
  CoordinateFrame frame;
  CalibrationOptions calibration;
  ProxyFitOptions proxy_fit;
};

struct UndoHistory {
  std::vector<EditSnapshot> undo, redo;
};

EditSnapshot TakeSnapshot(const AppState& state);
// Before an edit: `before` on the undo stack; the redo stack is cleared.
void PushUndo(AppState* state, const EditSnapshot& before);
bool CanUndo(const AppState& state);
bool CanRedo(const AppState& state);
void Undo(AppState* state);  // restores the last pushed state and re-calibrates (and re-fits)
void Redo(AppState* state);
void ClearHistory(AppState* state);  // a new document

}  // namespace viewaware::app
