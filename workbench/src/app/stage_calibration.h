// The calibration stage (§3.2, App. A.1): the camera from the annotated coordinate frame,
// refined with the parallel lines, circle arcs and silhouette edges (Calibrate on
// CalibrationInputOf(object), the CLI's entry point). Input: the open image object. Applies: AppState::camera. Next:
// proxy_fit. Adds the Calibration inspector tab (focal source, f with its 68 % interval, the
// seven A.1 residuals, the focal valley with the interval shaded) and the script actions "calibration" (options) and "handle" (a frame drag).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/stage.h"

#include "viewaware/calibration.h"
#include "viewaware/scene.h"
#include "viewaware/trace.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {

constexpr char kCalibrationStage[] = "calibration";

StageDescriptor CalibrationStage();

// Dragging a coordinate-frame handle on the image.
enum class FrameHandle { kNone, kOrigin, kUp, kAxisX, kAxisY, kAxisZ };

struct CalibrationOutput : StageOutput {
  CalibrationSummary summary;  // camera, focal source, residuals, fitted circles
};

// A stage's last finished solve (not cancelled): its trace and a copy of its output. A Cancel
// leaves the workbench as it was: the camera, the cuboids, and this trace back on screen.
struct FinishedSolve {
  Trace trace;
  std::shared_ptr<const StageOutput> output;  // null before the first finished solve
};
// Called by a stage's apply. A stopped solve (Cancel): puts `last`'s trace back in the slot of
// `stage`, posts "STAGE: cancelled ..." and returns true (apply then changes nothing). Else the
// slot's trace and `output` (a copy of the finished output) become `last`; returns false.
bool KeepLastFinished(AppState* state, const char* stage, bool stopped,
                      std::shared_ptr<const StageOutput> output, FinishedSolve* last);

// The stage's state in its slot: options and the calibration tab's state.
struct CalibrationData : StageData {
  CalibrationOptions options;
  bool edit_handles = true;  // draw and drag the frame handles on the image
  FrameHandle dragging = FrameHandle::kNone;
  std::vector<FocalValleyPoint> valley;  // best residual against f
  std::vector<double> valley_focals;
  std::vector<double> valley_costs;        // frame + line cost per focal, for the plot
  std::vector<double> valley_frame_costs;  // the frame alone (parallel lines dropped)
  // The calibration's 68 % interval of f (CalibrationSummary::focal_interval_68), shaded on
  // the valley: the valley's costs inside it, NaN outside; empty before a calibration.
  std::array<double, 2> valley_interval{};
  std::vector<double> valley_interval_costs;
  viz::LinePlotState valley_plot;
  bool valley_dirty = true;
  FinishedSolve finished;  // what a cancelled calibration leaves on screen
};

CalibrationData& CalibrationState(AppState* state);
const CalibrationData& CalibrationState(const AppState& state);
// The last finished calibration's output (a cancelled one's predecessor), or null.
const CalibrationOutput* CalibrationResult(const AppState& state);

// The camera of a calibration trace at an iteration (blocks focal, rotation, translation).
std::optional<Camera> CameraAt(const Trace& trace, int iteration, int width, int height);

// Recomputes the focal valley for the current frame annotation.
void UpdateFocalValley(AppState* state);

// Marks the valley stale and re-calibrates when live (after an option changed).
void CalibrationInputChanged(AppState* state);
// A frame handle was released: the frame goes into the annotation's shapes, which are checked
// and calibrated again (with no annotation document: CalibrationInputChanged).
void HandleMoved(AppState* state);

}  // namespace viewaware::app
