#include "app/stage_runner.h"

namespace viewaware::app {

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

void StageRunner::Start(std::unique_ptr<Stage> stage, std::unique_ptr<StageInput> input,
                        bool synchronous) {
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
  input->cancel = &cancel_;
  if (synchronous) {
    Execute(std::move(stage), std::move(input));
  } else {
    thread_ = std::thread(&StageRunner::Execute, this, std::move(stage), std::move(input));
  }
}

void StageRunner::Execute(std::unique_ptr<Stage> stage, std::unique_ptr<StageInput> input) {
  LiveObserver observer(this);
  std::unique_ptr<StageOutput> output = stage->Run(*input, {&observer});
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
  return running_ || output_ != nullptr;
}

std::unique_ptr<StageOutput> StageRunner::TakeOutput() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (running_ || !output_) return nullptr;
  std::unique_ptr<StageOutput> out = std::move(output_);
  if (thread_.joinable() && !running_) thread_.join();
  return out;
}

}  // namespace viewaware::app
