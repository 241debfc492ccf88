#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <set>
#include <thread>
#include <vector>

#include "app/session.h"
#include "app_test_util.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace {

// A state in headless mode (synchronous solves) on the test demo dataset.
void OpenDemoChair(AppState* state) {
  state->headless = true;
  testing::OpenTestDemo(state);
  REQUIRE(!state->dataset.empty());
  REQUIRE(SelectEntry(state, 0));
  FinishStages(state);
  REQUIRE(state->errors.empty());
}

TEST_CASE("selecting a demo chair calibrates it and fits its proxies") {
  AppState state;
  OpenDemoChair(&state);
  REQUIRE(state.camera);
  const StageSlot& fit = state.slot(kProxyFitStage);
  REQUIRE(!fit.trace.iterations.empty());
  CHECK(fit.output->usable);
  CHECK(CuboidsAt(fit.trace, 0).size() == state.object->components.size());
  CHECK(fit.trace.header.residual_blocks.size() > state.object->components.size());
}

TEST_CASE("a weight change re-solves and the trace carries the new weight") {
  AppState state;
  OpenDemoChair(&state);
  ProxyFitState(&state).options.pair_weight = 30.0;
  RequestResolve(&state, kProxyFitStage);
  FinishStages(&state);
  const Trace& trace = state.slot(kProxyFitStage).trace;
  CHECK(trace.header.terms[trace.TermIndex("pair")].weight == doctest::Approx(30.0));
}

TEST_CASE("a solve on the runner thread can be cancelled and the UI state stays usable") {
  AppState state;
  OpenDemoChair(&state);
  state.headless = false;  // the real thread path
  RunStage(&state, kProxyFitStage);
  state.slot(kProxyFitStage).runner.Cancel();
  FinishStages(&state);
  CHECK_FALSE(state.slot(kProxyFitStage).runner.running());
}

// A stage's solve on the state's document as the runner would run it, with Cancel pressed
// (the flag set) and `observers`, then applied: what a cancelled solve leaves behind.
std::unique_ptr<StageOutput> RunCancelled(AppState* state, const std::string& name,
                                          const std::vector<SolverObserver*>& observers) {
  const StageDescriptor& stage = *FindStage(name);
  std::string why;
  std::unique_ptr<StageInput> input = stage.make_input(*state, &why);
  REQUIRE_MESSAGE(input, why);
  const std::atomic<bool> cancel{true};
  input->cancel = &cancel;
  std::unique_ptr<StageOutput> output = stage.make_stage()->Run(*input, observers);
  stage.apply(state, *output);
  return output;
}

// Stops its solve at the first iteration (the runner's observer after Cancel).
struct StopObserver : SolverObserver {
  ObserverAction OnIteration(const IterationRecord&) override { return ObserverAction::kStop; }
};

TEST_CASE("a cancelled calibration stops before any solve and leaves camera, trace and result") {
  AppState state;
  OpenDemoChair(&state);
  const Camera before = *state.camera;
  const StageSlot& slot = state.slot(kCalibrationStage);
  const size_t iterations = slot.trace.iterations.size();
  REQUIRE(iterations >= 2);
  const double focal = CalibrationResult(state)->summary.camera.focal;
  // The flag alone: no observer sees anything, the quiet solves stop at once.
  const auto output = RunCancelled(&state, kCalibrationStage, {});
  const auto& calibration = As<CalibrationOutput>(*output);
  CHECK_FALSE(calibration.usable);
  CHECK(calibration.summary.solve.termination == Termination::kUserStop);
  CHECK(calibration.brief_report.rfind("calibration: USER_STOP", 0) == 0);
  CHECK(state.camera->focal == before.focal);
  CHECK(state.camera->euler_zyx == before.euler_zyx);
  CHECK(slot.trace.iterations.size() == iterations);  // the finished solve's trace is back
  CHECK(CalibrationResult(state)->summary.camera.focal == focal);
  CHECK(state.messages.back().text ==
        "calibration: cancelled; the last finished solve stays on screen");
}

TEST_CASE("a cancelled proxy fit leaves the finished fit's trace, cuboids and result") {
  AppState state;
  OpenDemoChair(&state);
  const StageSlot& slot = state.slot(kProxyFitStage);
  const std::vector<Cuboid> cuboids = CuboidsAt(slot.trace, 1 << 20);
  const size_t iterations = slot.trace.iterations.size();
  REQUIRE(ProxyFitResult(state)->usable);
  StopObserver stop;
  const auto output = RunCancelled(&state, kProxyFitStage, {&stop});
  CHECK(As<ProxyFitOutput>(*output).stopped);
  CHECK_FALSE(output->usable);
  CHECK(slot.trace.iterations.size() == iterations);
  const std::vector<Cuboid> after = CuboidsAt(slot.trace, 1 << 20);
  REQUIRE(after.size() == cuboids.size());
  for (size_t i = 0; i < after.size(); ++i) CHECK(after[i].center == cuboids[i].center);
  // The result the panels show is the finished fit (the slot holds the cancelled output only
  // once the runner collects it; ProxyFitResult looks past a stopped one).
  CHECK(ProxyFitResult(state)->usable);
  CHECK(state.messages.back().text == "proxy_fit: cancelled; the last finished solve stays on screen");
}

TEST_CASE("a trace opened without its image keeps every panel that needs no image") {
  AppState state;
  OpenDemoChair(&state);
  Trace trace = state.slot(kProxyFitStage).trace;
  trace.header.source = "elsewhere/missing_chair.json";
  const std::string dir = testing::FreshDir("app_trace_no_image");
  const std::string path = dir + "/fit.jsonl";
  WriteTraces(path, {trace});
  AppState replay;
  replay.headless = true;
  REQUIRE(OpenTrace(&replay, path));
  CHECK_FALSE(replay.object);
  CHECK(replay.slot(kProxyFitStage).trace.iterations.size() == trace.iterations.size());
  CHECK(DisplayCuboids(replay).size() == CuboidsAt(trace, 0).size());
  CHECK(ComponentNames(replay).size() == trace.header.parameter_blocks.size());
}

TEST_CASE("the demo generates on a thread with progress, and Cancel stops it") {
  AppState state;
  state.demo_dir = testing::FreshDir("app_demo_cancel");
  state.demo_options = AppDemoOptions("cup", 3);
  EnsureDemoDataset(&state);  // not headless: on a thread
  REQUIRE(state.demo_progress);
  CancelDemo(&state);
  while (!state.demo_progress->finished) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  PollDemo(&state);
  CHECK_FALSE(state.demo_progress);
  CHECK_FALSE(DemoDatasetReady(state.demo_dir, state.demo_options));
  CHECK(state.errors.empty());
  // Uncancelled, the same subset completes and opens.
  EnsureDemoDataset(&state);
  REQUIRE(state.demo_progress);
  while (!state.demo_progress->finished) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  CHECK(state.demo_progress->done == 3);
  CHECK(state.demo_progress->total == 3);
  PollDemo(&state);
  CHECK(DemoDatasetReady(state.demo_dir, state.demo_options));
  CHECK(state.dataset.size() == 3);
  CHECK(state.dataset[0].category == "cup");
}

TEST_CASE("the test demo holds all five categories") {
  AppState state;
  state.headless = true;
  testing::OpenTestDemo(&state);
  std::set<std::string> categories;
  for (const DatasetEntry& entry : state.dataset) categories.insert(entry.category);
  CHECK(categories == std::set<std::string>{"chair", "cup", "lamp", "robot", "toy_plane"});
}

TEST_CASE("a bad file becomes an error message, not a crash") {
  AppState state;
  state.headless = true;
  const std::string dir = testing::FreshDir("app_bad_files");
  WriteFileAtomically(dir + "/broken.json", "{\"shapes\": [");
  WriteFileAtomically(dir + "/broken.jsonl", "{\"trace\": \"viewaware\"}\nnot json\n");
  CHECK_FALSE(OpenPath(&state, dir + "/broken.json"));
  CHECK_FALSE(OpenPath(&state, dir + "/broken.jsonl"));
  CHECK_FALSE(OpenPath(&state, dir + "/absent.json"));
  REQUIRE(state.errors.size() == 3);
  for (const std::string& error : state.errors) CHECK(error.find(dir) != std::string::npos);
}

}  // namespace
}  // namespace viewaware::app
