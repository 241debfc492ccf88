// The runner that executes one stage off the UI thread.
//
// The StageRunner runs a Stage on a std::thread with its own observer that copies every
// record into a mutex-guarded Trace and turns the Cancel button into kStop; the UI reads the
// trace with Snapshot() each frame and stays responsive. In headless mode the runner runs the
// stage synchronously on the calling thread (deterministic captures).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include "app/stage.h"

#include "viewaware/trace.h"

namespace viewaware::app {

// Runs one stage at a time; Start() while running cancels and joins the previous solve.
class StageRunner {
 public:
  StageRunner() = default;
  ~StageRunner();
  StageRunner(const StageRunner&) = delete;
  StageRunner& operator=(const StageRunner&) = delete;

  // synchronous: run now on this thread (headless mode, tests, benchmarks).
  void Start(std::unique_ptr<Stage> stage, std::unique_ptr<StageInput> input, bool synchronous);
  void Cancel();  // asks the running solve to stop at its next iteration
  void Join();
  bool running() const { return running_; }
  // Running, or finished with an output not yet taken: the UI has not seen the result yet.
  bool busy() const;

  // Increments whenever the trace changes; Snapshot() copies it under the lock.
  int version() const { return version_; }
  Trace Snapshot() const;
  // The output once the solve has finished (and only once); null before.
  std::unique_ptr<StageOutput> TakeOutput();

 private:
  class LiveObserver;
  void Execute(std::unique_ptr<Stage> stage, std::unique_ptr<StageInput> input);

  mutable std::mutex mutex_;
  Trace trace_;
  std::unique_ptr<StageOutput> output_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> cancel_{false};
  std::atomic<int> version_{0};
};

}  // namespace viewaware::app
