#include "app/undo.h"

#include "app/app_state.h"
#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/stage_conjoin.h"
#include "app/stage_annotate.h"
#include "app/stage_proxy_fit.h"

namespace viewaware::app {
namespace {

void Restore(AppState* state, const EditSnapshot& snapshot) {
  ConjoinState(state).options.weights = snapshot.conjoin;
  ConjoinState(state).options.warp = snapshot.conjoin_warp;
  if (snapshot.conjoin_edit) {
    if (state->live_resolve && InputAvailable(*state, StageInputKind::kCompositeSpec)) {
      RequestResolve(state, kConjoinStage);
    }
    return;
  }
  CalibrationState(state).options = snapshot.calibration;
  ProxyFitState(state).options = snapshot.proxy_fit;
  if (state->annotation) {
    // The shapes are the truth: the object is built from them again (its frame too), then
    // calibrated and fitted; the editor lets go of what pointed into the old shapes.
    state->annotation->labelme.shapes = snapshot.shapes;
    RestoreEditorAfterUndo(state);
    AnnotationChanged(state);
    return;
  }
  if (state->object) state->object->frame = snapshot.frame;
  CalibrationInputChanged(state);  // re-calibrates, and re-fits after it
}

// Moves the top of `from` into effect, the current state onto `to`.
void Swap(AppState* state, std::vector<EditSnapshot>* from, std::vector<EditSnapshot>* to) {
  if (from->empty() || !(state->object || state->annotation)) return;
  to->push_back(from->back().conjoin_edit ? TakeConjoinSnapshot(*state) : TakeSnapshot(*state));
  const EditSnapshot snapshot = from->back();
  from->pop_back();
  Restore(state, snapshot);
}

}  // namespace

EditSnapshot TakeSnapshot(const AppState& state) {
  EditSnapshot snapshot;
  if (state.annotation) snapshot.shapes = state.annotation->labelme.shapes;
  if (state.object) snapshot.frame = state.object->frame;
  snapshot.calibration = CalibrationState(state).options;
  snapshot.proxy_fit = ProxyFitState(state).options;
  snapshot.conjoin = ConjoinState(state).options.weights;
  snapshot.conjoin_warp = ConjoinState(state).options.warp;
  return snapshot;
}

EditSnapshot TakeConjoinSnapshot(const AppState& state) {
  EditSnapshot snapshot = TakeSnapshot(state);
  snapshot.conjoin_edit = true;
  return snapshot;
}

void PushUndo(AppState* state, const EditSnapshot& before) {
  state->history.undo.push_back(before);
  state->history.redo.clear();
}

bool CanUndo(const AppState& state) {
  return !state.history.undo.empty() && (state.object || state.annotation);
}
bool CanRedo(const AppState& state) {
  return !state.history.redo.empty() && (state.object || state.annotation);
}

void Undo(AppState* state) {
  if (!CanUndo(*state)) return;
  Swap(state, &state->history.undo, &state->history.redo);
  PostMessage(state, "undone");
}

void Redo(AppState* state) {
  if (!CanRedo(*state)) return;
  Swap(state, &state->history.redo, &state->history.undo);
  PostMessage(state, "redone");
}

void ClearHistory(AppState* state) { state->history = UndoHistory(); }

}  // namespace viewaware::app
