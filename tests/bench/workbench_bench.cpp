// Workbench figures (printed, never asserted): headless frame time of the whole UI at
// 1280 x 800, scrubbing latency (set an iteration -> the frame that shows it), and the live
// re-solve latency after a weight change on a demo chair.
//   LP_NUM_THREADS=2 build/tests/bench/workbench_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <filesystem>

#include "app/session.h"
#include "app/stage_proxy_fit.h"
#include "app/workbench.h"

namespace viewaware::app {
namespace {

std::string BenchDemoDir() {
  return (std::filesystem::temp_directory_path() / "viewaware_bench_demo").string();
}

// A headless workbench on the demo's first chair, fitted; null (and the benchmark skipped)
// without an offscreen context.
std::unique_ptr<Workbench> ChairWorkbench(benchmark::State* bench) {
  WorkbenchOptions options;
  options.headless = true;
  options.demo_dir = BenchDemoDir();
  std::string why;
  std::unique_ptr<Workbench> workbench;
  for (const char* backend : {"egl", "osmesa"}) {
    options.backend = backend;
    if ((workbench = Workbench::Create(options, &why))) break;
  }
  if (!workbench) {
    bench->SkipWithError("no offscreen context");
    return nullptr;
  }
  AppState& state = workbench->state();
  state.demo_options = AppDemoOptions("chair", 1);
  EnsureDemoDataset(&state);
  SelectEntry(&state, 0);
  FinishStages(&state);
  state.active_stage = kProxyFitStage;
  for (int i = 0; i < 3; ++i) workbench->Frame();
  return workbench;
}

void BM_HeadlessFrame1280x800(benchmark::State& bench) {
  auto workbench = ChairWorkbench(&bench);
  if (!workbench) return;
  for (auto _ : bench) workbench->Frame();
}
BENCHMARK(BM_HeadlessFrame1280x800)->Unit(benchmark::kMillisecond)->UseRealTime();

// Scrubbing: the cursor moves, the next frame draws cuboids, bars and table from the trace.
void BM_ScrubToFrame(benchmark::State& bench) {
  auto workbench = ChairWorkbench(&bench);
  if (!workbench) return;
  AppState& state = workbench->state();
  const int count = static_cast<int>(state.slot(kProxyFitStage).trace.iterations.size());
  int iteration = 0;
  for (auto _ : bench) {
    iteration = (iteration + 1) % std::max(1, count);
    SetIteration(&state, kProxyFitStage, iteration);
    workbench->Frame();
  }
}
BENCHMARK(BM_ScrubToFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// A weight change on a demo chair: the proxy fit re-runs to convergence.
// Changes wp (3 <-> 4) and waits for the re-solve.
void ChangeWeightAndResolve(AppState* state) {
  double& pair_weight = ProxyFitState(state).options.pair_weight;
  pair_weight = pair_weight == 3.0 ? 4.0 : 3.0;
  RequestResolve(state, kProxyFitStage);
  FinishStages(state);
}

void BM_LiveResolveAfterWeightChange(benchmark::State& bench) {
  AppState state;
  state.headless = true;
  state.demo_dir = BenchDemoDir();
  state.demo_options = AppDemoOptions("chair", 1);
  EnsureDemoDataset(&state);
  SelectEntry(&state, 0);
  FinishStages(&state);
  for (auto _ : bench) ChangeWeightAndResolve(&state);
  bench.counters["iterations"] =
      static_cast<double>(state.slot(kProxyFitStage).trace.iterations.size());
}
BENCHMARK(BM_LiveResolveAfterWeightChange)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with one UI frame drawn after it (what the user waits for).
void BM_LiveResolveToFrame(benchmark::State& bench) {
  auto workbench = ChairWorkbench(&bench);
  if (!workbench) return;
  for (auto _ : bench) {
    ChangeWeightAndResolve(&workbench->state());
    workbench->Frame();
  }
}
BENCHMARK(BM_LiveResolveToFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace viewaware::app

BENCHMARK_MAIN();
