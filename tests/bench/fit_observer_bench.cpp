// Observer overhead: the same proxy-fit-sized solve (40 parameter blocks of 6, ~100 residual
// blocks through InstrumentedProblem) with no observer and with a TraceRecorder. Prints both
// times and their ratio (target: < 1.10). Run: build/tests/bench/fit_observer_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "instrumented_problem.h"
#include "viewaware/trace.h"

namespace {

using viewaware::internal::InstrumentedProblem;

// A smooth nonlinear residual tying two 6-vectors (a stand-in for cuboid-pair terms).
struct PairCost {
  explicit PairCost(double target) : target(target) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    for (int k = 0; k < 3; ++k) {
      r[k] = a[k] - b[k] + T(target) * (a[3 + k] * b[3 + k] - T(1.0));
      r[3 + k] = ceres::sin(a[3 + k] - b[3 + k]) + T(0.1 * target);
    }
    return true;
  }
  double target;
};
struct UnaryCost {
  explicit UnaryCost(double target) : target(target) {}
  template <typename T>
  bool operator()(const T* a, T* r) const {
    for (int k = 0; k < 6; ++k) r[k] = a[k] * a[k] - T(target + 0.1 * k);
    return true;
  }
  double target;
};

struct SyntheticFit {
  std::vector<std::vector<double>> blocks, initial;
  InstrumentedProblem problem;
  void Reset() {
    for (size_t i = 0; i < blocks.size(); ++i) {
      std::copy(initial[i].begin(), initial[i].end(), blocks[i].begin());
    }
  }
  explicit SyntheticFit(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    blocks.assign(40, std::vector<double>(6));
    for (auto& block : blocks) {
      for (double& v : block) v = u(rng);
    }
    initial = blocks;
    const int fit = problem.AddTerm("fit", 0.03);
    const int pair = problem.AddTerm("pair", 3.0);
    for (size_t i = 0; i < blocks.size(); ++i) {
      problem.AddParameterBlock(blocks[i].data(), 6, "part#" + std::to_string(i),
                                {"cx", "cy", "cz", "sx", "sy", "sz"});
    }
    for (size_t i = 0; i < blocks.size(); ++i) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<UnaryCost, 6, 6>(new UnaryCost(u(rng))), nullptr,
          {blocks[i].data()}, fit, "fit", {});
    }
    for (int k = 0; k < 60; ++k) {
      const size_t i = rng() % blocks.size(), j = (i + 1 + rng() % 39) % blocks.size();
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PairCost, 6, 6, 6>(new PairCost(u(rng) - 1.0)),
          new ceres::HuberLoss(1.0), {blocks[i].data(), blocks[j].data()}, pair, "On", {});
    }
  }
};

ceres::Solver::Options Options() {
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.logging_type = ceres::SILENT;
  options.function_tolerance = 1e-12;
  options.num_threads = 1;
  return options;
}

int g_iterations = 0;

void BM_FitNoObserver(benchmark::State& state) {
  SyntheticFit fit(1);
  for (auto _ : state) {
    fit.Reset();  // a few hundred doubles: negligible next to the solve
    const viewaware::SolveSummary summary = fit.problem.Solve(Options(), "bench", "", {});
    g_iterations = summary.iterations;
    benchmark::DoNotOptimize(summary.final_cost);
  }
}
void BM_FitTraceRecorder(benchmark::State& state) {
  SyntheticFit fit(1);
  for (auto _ : state) {
    fit.Reset();
    viewaware::TraceRecorder recorder;
    const viewaware::SolveSummary summary =
        fit.problem.Solve(Options(), "bench", "", {&recorder});
    benchmark::DoNotOptimize(recorder.trace().iterations.size());
  }
}
BENCHMARK(BM_FitNoObserver)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_FitTraceRecorder)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Prints the ratio of the two benchmarks' real times after the usual report.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration) continue;  // repetitions: the last one counts
      if (run.benchmark_name().find("NoObserver") != std::string::npos) {
        plain_ = run.GetAdjustedRealTime();
      } else {
        traced_ = run.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (plain_ > 0.0 && traced_ > 0.0) {
      std::printf("observer overhead: no observer %.3f ms, TraceRecorder %.3f ms, ratio %.3f "
                  "(%d LM iterations; target < 1.10)\n",
                  plain_, traced_, traced_ / plain_, g_iterations);
    }
  }

 private:
  double plain_ = 0.0, traced_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
