// The stage registry: every iterative solve the workbench runs is one StageDescriptor.
//
// A stage (annotate, calibration, proxy_fit; conjoin and em plug in the same way) lives in its own file,
// stage_<name>.h/.cpp, and is registered by one line in stage_registry.cpp. Its descriptor
// says everything the workbench needs to know about it; the solver panel, the energy plot,
// the residual bars, the scrubber, the script actions and the tour take stages from Stages()
// and name none (only a stage's own file names itself, and a stage that feeds another).
//
// Life of a solve (session.h): RunStage asks make_input for a StageInput built from the open
// document (a copy: the UI may change its state while the solve runs); the StageRunner
// (stage_runner.h) runs make_stage()->Run on a thread, recording the trace with its own
// observer; PollStages hands the finished StageOutput to apply, which writes what the stage
// produced into the app state (the camera, the initial cuboids), then runs `next` when the
// solve was usable and AppState::run_next_stage is on. Reset undoes apply.
//
// Per stage, the workbench keeps a StageSlot (app_state.h): the trace on screen, its cursor,
// the last output and the stage's own StageData (its options, its panel state), made by
// make_data. A stage's header gives typed access to its data and output.
#pragma once

#include <atomic>
#include <cassert>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/panel_registry.h"
#include "app/script_action.h"

#include "viewaware/camera.h"
#include "viewaware/geometry.h"
#include "viewaware/observer.h"

namespace viewaware::app {

struct AppState;
struct StageSlot;

// What the document must hold before a stage can run (the Run button is disabled without).
enum class StageInputKind {
  kAnnotation,     // an annotation document, complete or not (AppState::annotation): annotate
  kImageObject,    // one annotated image (AppState::object): calibration, proxy_fit
  kCompositeSpec,  // the open image as the base, parts picked from other dataset images: conjoin
  kDataset,        // every image object of the open dataset: em
};
bool InputAvailable(const AppState& state, StageInputKind kind);

// A stage's own input, output and state derive from these (stage_<name>.h).
struct StageInput {
  virtual ~StageInput() = default;
  // The runner's Cancel (set by the StageRunner; null outside it): for work of a stage that
  // no observer of its solve sees (the conjoin stage's preparation of its sources).
  const std::atomic<bool>* cancel = nullptr;
};
struct StageOutput {
  virtual ~StageOutput() = default;
  bool usable = false;       // the solve converged to something worth showing
  std::string brief_report;  // for the status bar, without the wall-clock time
  std::string error;         // an InputError message: shown in a popup
};
struct StageData {
  virtual ~StageData() = default;
};

// One solve: runs on a StageInput of its stage, reporting to `observers` (the runner's trace
// recorder, which turns Cancel into kStop). Catches InputError into StageOutput::error.
class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::unique_ptr<StageOutput> Run(const StageInput& input,
                                           const std::vector<SolverObserver*>& observers) const = 0;
};

// What one trace record shows in the image and 3D views, decoded from its parameter labels.
struct DecodedRecord {
  std::optional<Camera> camera;         // calibration: the camera at that iteration
  std::vector<Cuboid> cuboids;          // proxy_fit: one per component
  std::vector<std::string> components;  // component names of the parameter blocks
};

struct StageDescriptor {
  std::string name;  // the trace stage name, the script's and the combo's: "proxy_fit"
  StageInputKind input = StageInputKind::kImageObject;
  std::unique_ptr<Stage> (*make_stage)() = nullptr;
  std::unique_ptr<StageData> (*make_data)() = nullptr;
  // The input from the open document, or null with `why` ("run calibration first").
  std::unique_ptr<StageInput> (*make_input)(const AppState& state, std::string* why) = nullptr;
  // Writes a finished output into the app state; `reset` (may be null) withdraws it.
  void (*apply)(AppState* state, const StageOutput& output) = nullptr;
  void (*reset)(AppState* state) = nullptr;
  // May be null: true (with the reason) when a Run would only redo the solve on screen from
  // the same inputs; RunStage then posts the reason and does nothing (em: the search).
  bool (*up_to_date)(const AppState& state, std::string* why) = nullptr;
  // The record at `iteration` of the slot's trace (the slot's data gives fallbacks).
  DecodedRecord (*decode)(const AppState& state, const StageSlot& slot, int iteration) = nullptr;
  void (*options_ui)(AppState* state) = nullptr;      // the solver panel's options
  void (*parameters_tab)(AppState* state) = nullptr;  // null: one row per labelled parameter
  std::vector<PanelDescriptor> tabs;                  // inspector tabs of its own
  std::vector<ScriptAction> actions;                  // script actions of its own
  // A document kind of its own (conjoin: compose specs): OpenPath hands a file to the first
  // stage whose accepts_file says yes; open_file opens it (false, with an error, on failure).
  bool (*accepts_file)(const std::string& path) = nullptr;
  bool (*open_file)(AppState* state, const std::string& path) = nullptr;
  // While the stage is active, the image and 3D view panels draw these instead of the open
  // annotation's views (null: the app's views).
  void (*image_view)(AppState* state, GpuResources* gpu) = nullptr;
  void (*scene_view)(AppState* state, GpuResources* gpu) = nullptr;
  std::string next;  // the stage to run after a usable solve ("" = none)
  // False for a stage that runs no iterative solve (annotate): the solver panel shows its
  // options alone, without Run, Step, the scrubber and the energy plot.
  bool iterative = true;
};

// Every registered stage, in pipeline order (the order of the combo and of replay).
const std::vector<StageDescriptor>& Stages();
// The stage of that name, or null.
const StageDescriptor* FindStage(const std::string& name);
// The first registered stage that takes `kind` (kImageObject: calibration, the stage an
// opened annotation starts in).
const StageDescriptor& FirstStageTaking(StageInputKind kind);
// "calibration, proxy_fit" (for messages), joined by `separator`.
std::string StageNames(const std::string& separator = ", ");

// SolveSummary::BriefReport without the wall-clock time (captures must be deterministic) and
// with the message's first sentence only, so the status bar fits: "proxy_fit: CONVERGENCE
// after 5 iterations, cost 0.003 -> 3.6e-06: Function tolerance reached".
std::string ClockFreeReport(const std::string& stage, const SolveSummary& summary);

// The output (or input, data) as the stage's own type; asserts on a mismatch.
template <typename T, typename Base>
const T& As(const Base& base) {
  const T* typed = dynamic_cast<const T*>(&base);
  assert(typed != nullptr && "a stage was handed another stage's input, output or data");
  return *typed;
}
template <typename T, typename Base>
T& As(Base& base) {
  T* typed = dynamic_cast<T*>(&base);
  assert(typed != nullptr && "a stage was handed another stage's input, output or data");
  return *typed;
}

}  // namespace viewaware::app
