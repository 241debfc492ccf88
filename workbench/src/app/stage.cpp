#include "app/stage.h"

#include <cstdio>

#include "viewaware/errors.h"

namespace viewaware::app {

const char* ToString(StageKind kind) {
  switch (kind) {
    case StageKind::kCalibration: return "calibration";
    case StageKind::kProxyFit: return "proxy_fit";
  }
  return "?";
}

bool StageKindFromString(const std::string& name, StageKind* kind) {
  for (StageKind k : {StageKind::kCalibration, StageKind::kProxyFit}) {
    if (name == ToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

namespace {

// SolveSummary::BriefReport without the wall-clock time (captures must be deterministic).
std::string ClockFreeReport(const std::string& stage, const SolveSummary& s) {
  return s.BriefReport(stage, SolveSummary::ReportStyle::kClockFree);
}

class CalibrationStage : public Stage {
 public:
  StageKind kind() const override { return StageKind::kCalibration; }
  bool Ready(const StageInput& input, std::string* why) const override {
    if (input.object.image.width <= 0) {
      *why = "calibration needs an annotation with its image";
      return false;
    }
    return true;
  }
  StageOutput Run(const StageInput& input,
                  const std::vector<SolverObserver*>& observers) const override {
    StageOutput out;
    CalibrationOptions options = input.calibration;
    options.observers = observers;
    if (options.source.empty()) options.source = input.object.source_path;
    try {
      // The CLI's entry point (`viewaware calibrate` / `fit`): silhouette edges included, so
      // the workbench steps through the same solve the command line runs.
      out.usable = Calibrate(options, CalibrationInputOf(input.object), &out.calibration);
      out.brief_report = ClockFreeReport("calibration", out.calibration.solve) + "; f = " +
                         std::to_string(static_cast<int>(out.calibration.camera.focal)) +
                         " px (" + ToString(out.calibration.focal_source) + ")";
      if (out.usable) out.camera = out.calibration.camera;
    } catch (const InputError& e) {
      out.error = e.what();
      out.brief_report = "calibration: " + out.error;
    }
    return out;
  }
};

class ProxyFitStage : public Stage {
 public:
  StageKind kind() const override { return StageKind::kProxyFit; }
  bool Ready(const StageInput& input, std::string* why) const override {
    if (!input.camera) {
      *why = "proxy fitting needs a calibrated camera: run calibration first";
      return false;
    }
    if (input.object.components.empty()) {
      *why = "proxy fitting needs an annotation with components";
      return false;
    }
    return true;
  }
  StageOutput Run(const StageInput& input,
                  const std::vector<SolverObserver*>& observers) const override {
    StageOutput out;
    ProxyFitOptions options = input.proxy_fit;
    options.observers = observers;
    options.spec = &input.spec;
    options.initial = nullptr;
    ImageObject object = input.object;
    ProxyFitSummary summary;
    try {
      out.usable = FitProxies(options, *input.camera, &object, &summary);
    } catch (const InputError& e) {
      summary.message = e.what();
    }
    if (!summary.message.empty()) {
      out.error = summary.message;
      out.brief_report = "proxy_fit: " + summary.message;
    } else {
      char energies[128];
      std::snprintf(energies, sizeof(energies), "; E %.4g -> %.4g", summary.before.total(),
                    summary.after.total());
      out.brief_report = ClockFreeReport("proxy_fit", summary.solve) + energies;
    }
    for (const ProxyInit& init : summary.init) out.initial.push_back(init.cuboid);
    out.init = summary.init;
    if (out.usable) {
      for (const Component& component : object.components) {
        out.proxies.push_back(component.proxy.value_or(Cuboid()));
      }
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<Stage> MakeStage(StageKind kind) {
  switch (kind) {
    case StageKind::kCalibration: return std::make_unique<CalibrationStage>();
    case StageKind::kProxyFit: return std::make_unique<ProxyFitStage>();
  }
  return nullptr;
}

// Copies each report into the runner's trace; stops the solve when Cancel was pressed.
class StageRunner::LiveObserver : public SolverObserver {
 public:
  explicit LiveObserver(StageRunner* runner) : runner_(runner) {}
  void OnStart(const TraceHeader& header) override {
    std::lock_guard<std::mutex> lock(runner_->mutex_);
    // A stage may run several solves (e.g. several starts): keep the last one.
    runner_->trace_ = Trace();
    runner_->trace_.header = header;
    ++runner_->version_;
  }
  ObserverAction OnIteration(const IterationRecord& record) override {
    {
      std::lock_guard<std::mutex> lock(runner_->mutex_);
      runner_->trace_.iterations.push_back(record);
      ++runner_->version_;
    }
    return runner_->cancel_ ? ObserverAction::kStop : ObserverAction::kContinue;
  }
  void OnFinish(const SolveSummary& summary) override {
    std::lock_guard<std::mutex> lock(runner_->mutex_);
    runner_->trace_.summary = summary;
    ++runner_->version_;
  }

 private:
  StageRunner* runner_;
};

StageRunner::~StageRunner() {
  Cancel();
  Join();
}

void StageRunner::Start(const Stage& stage, StageInput input, bool synchronous) {
  Cancel();
  Join();
  cancel_ = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    trace_ = Trace();
    output_.reset();
    ++version_;
  }
  running_ = true;
  std::unique_ptr<Stage> copy = MakeStage(stage.kind());
  if (synchronous) {
    Execute(std::move(copy), std::move(input));
  } else {
    thread_ = std::thread(&StageRunner::Execute, this, std::move(copy), std::move(input));
  }
}

void StageRunner::Execute(std::unique_ptr<Stage> stage, StageInput input) {
  LiveObserver observer(this);
  StageOutput output = stage->Run(input, {&observer});
  {
    std::lock_guard<std::mutex> lock(mutex_);
    output_ = std::move(output);
    ++version_;
  }
  running_ = false;
}

void StageRunner::Cancel() { cancel_ = true; }

void StageRunner::Join() {
  if (thread_.joinable()) thread_.join();
}

Trace StageRunner::Snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return trace_;
}

bool StageRunner::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ || output_.has_value();
}

std::optional<StageOutput> StageRunner::TakeOutput() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_ || !output_) return std::nullopt;
  std::optional<StageOutput> out = std::move(output_);
  output_.reset();
  if (thread_.joinable() && !running_) thread_.join();
  return out;
}

}  // namespace viewaware::app
