// Solver stages behind one interface, and the runner that executes a stage off the UI thread.
//
// A Stage is one iterative solve of the pipeline (calibration, proxy fitting; compose and EM
// plug in later): it has a name, runs on a StageInput with observers, and returns a
// StageOutput. The StageRunner runs it on a std::thread with its own observer that copies
// every record into a mutex-guarded Trace and turns the Cancel button into kStop; the UI
// reads the trace with Snapshot() each frame and stays responsive. In headless mode the
// runner runs the stage synchronously on the calling thread (deterministic captures).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "viewaware/calibration.h"
#include "viewaware/camera.h"
#include "viewaware/category.h"
#include "viewaware/geometry.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"
#include "viewaware/trace.h"

namespace viewaware::app {

enum class StageKind { kCalibration, kProxyFit };
constexpr int kStageCount = 2;
const char* ToString(StageKind kind);  // "calibration", "proxy_fit" (the trace stage names)
bool StageKindFromString(const std::string& name, StageKind* kind);

// What a stage runs on: copies, so the UI may change its own state while a solve runs.
struct StageInput {
  ImageObject object;            // components, frame, image
  CategorySpec spec;
  std::optional<Camera> camera;  // proxy fitting needs it
  CalibrationOptions calibration;
  ProxyFitOptions proxy_fit;     // spec / initial / observers pointers are set by the stage
};

struct StageOutput {
  bool usable = false;
  std::string brief_report;        // for the status bar
  std::string error;               // an InputError message: shown in a popup
  std::optional<Camera> camera;    // calibration
  CalibrationSummary calibration;  // calibration
  std::vector<ProxyInit> init;     // proxy fitting: how each initial cuboid was lifted
  std::vector<Cuboid> initial;     // proxy fitting: the initial cuboids
  std::vector<Cuboid> proxies;     // proxy fitting: the result
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual StageKind kind() const = 0;
  const char* name() const { return ToString(kind()); }
  // False with a reason when the input lacks what the stage needs (e.g. no camera yet).
  virtual bool Ready(const StageInput& input, std::string* why) const = 0;
  // Runs the solve, reporting to `observers`. Catches InputError into StageOutput::error.
  virtual StageOutput Run(const StageInput& input,
                          const std::vector<SolverObserver*>& observers) const = 0;
};

std::unique_ptr<Stage> MakeStage(StageKind kind);

// Runs one stage at a time; Start() while running cancels and joins the previous solve.
class StageRunner {
 public:
  StageRunner() = default;
  ~StageRunner();
  StageRunner(const StageRunner&) = delete;
  StageRunner& operator=(const StageRunner&) = delete;

  // synchronous: run now on this thread (headless mode, tests, benchmarks).
  void Start(const Stage& stage, StageInput input, bool synchronous);
  void Cancel();  // asks the running solve to stop at its next iteration
  void Join();
  bool running() const { return running_; }
  // Running, or finished with an output not yet taken: the UI has not seen the result yet.
  bool busy() const;

  // Increments whenever the trace changes; Snapshot() copies it under the lock.
  int version() const { return version_; }
  Trace Snapshot() const;
  // The output once the solve has finished (and only once).
  std::optional<StageOutput> TakeOutput();

 private:
  class LiveObserver;
  void Execute(std::unique_ptr<Stage> stage, StageInput input);

  mutable std::mutex mutex_;
  Trace trace_;
  std::optional<StageOutput> output_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> cancel_{false};
  std::atomic<int> version_{0};
};

}  // namespace viewaware::app
