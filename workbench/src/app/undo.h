// Undo and redo of the user's edits: the annotation's shapes (polygons, the frame, lines,
// arcs), frame-handle drags, weights and constraint toggles, the calibration options, the
// conjoin weights. Each edit pushes the state before it; undo restores it and re-solves (a
// conjoin-weight edit re-composes only; a change of polygons re-builds the object first).
#pragma once

#include <optional>
#include <vector>

#include "viewaware/labelme.h"
#include "viewaware/calibration.h"
#include "viewaware/compose.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"

namespace viewaware::app {

struct AppState;

// What an edit changes.
struct EditSnapshot {
  std::vector<LabelMeShape> shapes;  // the annotation document's (empty without one)
  CoordinateFrame frame;              // the image object's, when there is no annotation document
  CalibrationOptions calibration;
  ProxyFitOptions proxy_fit;
  ConjoinWeights conjoin;      // the compose stage's wc, ws, wt
  WarpModel conjoin_warp = WarpModel::kMoments;  // and how it fits A_i
  bool conjoin_edit = false;   // an edit of those alone: undo re-composes, no re-calibration
};

struct UndoHistory {
  std::vector<EditSnapshot> undo, redo;
};

EditSnapshot TakeSnapshot(const AppState& state);
// The snapshot before a conjoin-weight edit (conjoin_edit set).
EditSnapshot TakeConjoinSnapshot(const AppState& state);
// Before an edit: `before` on the undo stack; the redo stack is cleared.
void PushUndo(AppState* state, const EditSnapshot& before);
bool CanUndo(const AppState& state);
bool CanRedo(const AppState& state);
void Undo(AppState* state);  // restores the last pushed state and re-calibrates (and re-fits)
void Redo(AppState* state);
void ClearHistory(AppState* state);  // a new document

}  // namespace viewaware::app
