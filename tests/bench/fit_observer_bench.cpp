// Observer overhead of InstrumentedProblem on cuboid-fit-like problems: the same solve with no
// observer and with a TraceRecorder (target: ratio < 1.10).
//
// The problems use the proxy fit's own cost functors (proxy_costs.h) and solver settings
// (LM, DENSE_QR, as FitProxies): chairs of 8 cuboids (seat, back, 4 legs, 2 arms), each with
// 16 projected-corner residuals, OnGround / GlobReflection unary terms and Symmetry / On /
// Side pair terms; targets are the initial cuboids' projected corners (as in FitProxies).
//   chair8          1 chair,  8 cuboids, DENSE_QR (the demo-chair size)
//   cuboids40       5 chairs, 40 cuboids, DENSE_QR
//   cuboids40_sparse  the same, SPARSE_NORMAL_CHOLESKY: a cheap linear solve per iteration,
//                   so the instrumentation's share is largest (the worst case)
//
// Run:
//   build/tests/bench/fit_observer_bench
//       Google Benchmark figures, then per problem one line "observer overhead <case>: ...":
//       medians of interleaved rounds (no observer / TraceRecorder alternate, each round
//       times both) and the median of the per-round ratios.
//   build/tests/bench/fit_observer_bench --rounds=N    (default 15) for the interleaved part
//   valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=/tmp/cg.%p
//       build/tests/bench/fit_observer_bench --callgrind=CASE:MODE[:SOLVES]
//       MODE = plain | traced: instruments SOLVES (default 3) solves only (one warm-up solve
//       runs first, uninstrumented) and prints the solve count; compare the "summary:" /
//       "totals:" lines of the two output files (callgrind_annotate) for the instruction
//       ratio. Instruction counts are deterministic; wall clock on a shared machine is not.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "trace/instrumented_problem.h"
#include "proxies/proxy_costs.h"
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include "viewaware/geometry.h"
#include "viewaware/proxies.h"
#include "viewaware/trace.h"

namespace {

using viewaware::Cuboid;
using viewaware::internal::InstrumentedProblem;
namespace costs = viewaware::internal;

struct Case {
  const char* name;
  int chairs;
  ceres::LinearSolverType linear_solver;
};
constexpr Case kCases[] = {{"chair8", 1, ceres::DENSE_QR},
                           {"cuboids40", 5, ceres::DENSE_QR},
                           {"cuboids40_sparse", 5, ceres::SPARSE_NORMAL_CHOLESKY}};

Cuboid Box(double cx, double cy, double cz, double sx, double sy, double sz) {
  Cuboid c;
  c.center = {cx, cy, cz};
  c.size = {sx, sy, sz};
  return c;
}

// Looking at the scene from the front-left, above; K with f = 800, centre (320, 240).
Eigen::Matrix<double, 3, 4> Projection(int chairs) {
  const double yaw = 0.6, pitch = -1.9;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  const Eigen::Vector3d look_at(0.0, 1.0 * (chairs - 1), 0.4);
  const Eigen::Vector3d t = Eigen::Vector3d(0.0, 0.0, 3.0 + 2.0 * chairs) - r * look_at;
  Eigen::Matrix3d k;
  k << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  Eigen::Matrix<double, 3, 4> rt;
  rt << r, t;
  return k * rt;
}

// A proxy fit of `chairs` chairs standing along y; parameters in the proxy fit's layout.
struct CuboidFit {
  std::vector<std::array<double, costs::kCuboidParameters>> parameters, initial;
  InstrumentedProblem problem;

  explicit CuboidFit(int chairs, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<Cuboid> boxes;
    for (int c = 0; c < chairs; ++c) {
      const double y = 2.0 * c;
      boxes.push_back(Box(0, y, 0.45, 0.5, 0.5, 0.06));           // 0 seat
      boxes.push_back(Box(0, y + 0.22, 0.755, 0.5, 0.06, 0.55));  // 1 back
      for (int l = 0; l < 4; ++l) {                               // 2..5 legs
        boxes.push_back(Box(l & 1 ? 0.2 : -0.2, y + (l & 2 ? 0.2 : -0.2), 0.21, 0.05, 0.05, 0.42));
      }
      boxes.push_back(Box(-0.27, y, 0.62, 0.04, 0.45, 0.04));  // 6, 7 arms
      boxes.push_back(Box(0.27, y, 0.62, 0.04, 0.45, 0.04));
    }
    const int n = static_cast<int>(boxes.size());
    parameters.resize(n);
    const Eigen::Matrix<double, 3, 4> m = Projection(chairs);
    const int fit = problem.AddTerm("fit", 0.03);
    const int unary = problem.AddTerm("unary", 10.0);
    const int pair = problem.AddTerm("pair", 3.0);
    const double sqrt_wf = std::sqrt(0.03), sqrt_wu = std::sqrt(10.0), sqrt_wp = std::sqrt(3.0);
    std::vector<std::string> names(n);
    for (int i = 0; i < n; ++i) {
      // The initial cuboids: the truth perturbed (as hexagon lifting would leave them).
      Cuboid& box = boxes[i];
      for (int a = 0; a < 3; ++a) {
        box.center[a] += 0.1 * noise(rng);
        box.size[a] *= std::exp(0.4 * noise(rng));
      }
      costs::CuboidToParameters(box, parameters[i].data());
      names[i] = "part#" + std::to_string(i);
      problem.AddParameterBlock(parameters[i].data(), costs::kCuboidParameters, names[i],
                                {"cx", "cy", "cz", "log_sx", "log_sy", "log_sz"});
    }
    initial = parameters;
    auto add = [&](ceres::CostFunction* cost, std::vector<int> parts, int term,
                   const char* constraint) {
      std::vector<double*> blocks;
      std::vector<std::string> components;
      for (int p : parts) {
        blocks.push_back(parameters[p].data());
        components.push_back(names[p]);
      }
      problem.AddResidualBlock(cost, nullptr, blocks, term, constraint, components);
    };
    for (int i = 0; i < n; ++i) {
      std::array<Eigen::Vector2d, 8> corners;
      for (int k = 0; k < 8; ++k) corners[k] = (m * boxes[i].Corner(k).homogeneous()).hnormalized();
      add(costs::CornerFittingCost::Create(m, corners, sqrt_wf), {i}, fit, "fit");
    }
    for (int c = 0; c < chairs; ++c) {
      const int s = 8 * c, back = s + 1, leg = s + 2, arm = s + 6;
      add(costs::GlobReflectionCost::Create(0, sqrt_wu), {s}, unary, "GlobReflection");
      add(costs::GlobReflectionCost::Create(0, sqrt_wu), {back}, unary, "GlobReflection");
      for (int l = 0; l < 4; ++l) {
        add(costs::OnGroundCost::Create(sqrt_wu), {leg + l}, unary, "OnGround");
        add(costs::OnCost::Create(sqrt_wp), {s, leg + l}, pair, "On");
      }
      add(costs::SymmetryCost::Create(0, sqrt_wp), {leg, leg + 1}, pair, "Symmetry");
      add(costs::SymmetryCost::Create(0, sqrt_wp), {leg + 2, leg + 3}, pair, "Symmetry");
      add(costs::SymmetryCost::Create(0, sqrt_wp), {arm, arm + 1}, pair, "Symmetry");
      add(costs::OnCost::Create(sqrt_wp), {back, s}, pair, "On");
      add(costs::SideCost::Create(1, 1, sqrt_wp), {back, s}, pair, "Side");
      add(costs::SideCost::Create(0, -1, sqrt_wp), {arm, s}, pair, "Side");
      add(costs::SideCost::Create(0, 1, sqrt_wp), {arm + 1, s}, pair, "Side");
    }
  }

  void Reset() { std::copy(initial.begin(), initial.end(), parameters.begin()); }
};

ceres::Solver::Options Options(ceres::LinearSolverType linear_solver) {
  // FitProxies's settings, with the linear solver of the case.
  ceres::Solver::Options options =
      viewaware::internal::ProxyFitSolverOptions(viewaware::ProxyFitOptions());
  options.linear_solver_type = linear_solver;
  return options;
}

struct Outcome {
  int iterations = 0;
  size_t records = 0;
  int rejected = 0;
};

// One solve from the initial state; with `record`, through a TraceRecorder (created and
// destroyed inside, as a caller would).
// `outcome` (may be null) is filled outside of what a caller would pay for.
void SolveOnce(CuboidFit* fit, const ceres::Solver::Options& options, bool record,
               Outcome* outcome = nullptr) {
  fit->Reset();
  if (record) {
    viewaware::TraceRecorder recorder;
    const int iterations = fit->problem.Solve(options, "bench", "", {&recorder}).iterations;
    benchmark::DoNotOptimize(recorder.trace().iterations.size());
    if (outcome != nullptr) {
      outcome->iterations = iterations;
      outcome->records = recorder.trace().iterations.size();
      for (const auto& r : recorder.trace().iterations) outcome->rejected += r.accepted ? 0 : 1;
    }
  } else {
    const int iterations = fit->problem.Solve(options, "bench", "", {}).iterations;
    if (outcome != nullptr) outcome->iterations = iterations;
  }
  benchmark::DoNotOptimize(fit->parameters[0][0]);
}

void BM_Fit(benchmark::State& state, const Case& c, bool record) {
  CuboidFit fit(c.chairs);
  const ceres::Solver::Options options = Options(c.linear_solver);
  for (auto _ : state) SolveOnce(&fit, options, record);
}

using viewaware::Median;

// Interleaved rounds: each round times `solves` plain and `solves` traced solves (the order
// alternating between rounds), so load changes on a shared machine hit both alike.
void Interleaved(const Case& c, int rounds) {
  CuboidFit fit(c.chairs);
  const ceres::Solver::Options options = Options(c.linear_solver);
  using Clock = std::chrono::steady_clock;
  auto time = [&](bool record, int solves) {
    const Clock::time_point start = Clock::now();
    for (int i = 0; i < solves; ++i) SolveOnce(&fit, options, record);
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count() / solves;
  };
  // About 50 ms of solving per half-round.
  const double warm = time(false, 3);
  const int solves = std::max(1, static_cast<int>(50.0 / std::max(warm, 1e-3)));
  time(true, solves);
  std::vector<double> plain, traced, ratio;
  for (int r = 0; r < rounds; ++r) {
    double p, t;
    if (r % 2 == 0) {
      p = time(false, solves);
      t = time(true, solves);
    } else {
      t = time(true, solves);
      p = time(false, solves);
    }
    plain.push_back(p);
    traced.push_back(t);
    ratio.push_back(t / p);
  }
  Outcome o;
  SolveOnce(&fit, options, true, &o);
  std::printf(
      "observer overhead %-16s: no observer %.3f ms, TraceRecorder %.3f ms (medians of "
      "%d rounds x %d solves), ratio of medians %.3f, median ratio %.3f "
      "[min %.3f, max %.3f] (%d iterations, %zu records, %d rejected; target < 1.10)\n",
      c.name, Median(plain), Median(traced), rounds, solves, Median(traced) / Median(plain),
      Median(ratio), *std::min_element(ratio.begin(), ratio.end()),
      *std::max_element(ratio.begin(), ratio.end()), o.iterations, o.records, o.rejected);
  std::fflush(stdout);
}

// --callgrind=CASE:MODE[:SOLVES]: instruments exactly SOLVES solves of one kind.
int RunCallgrind(const std::string& spec) {
  const size_t a = spec.find(':');
  const size_t b = spec.find(':', a == std::string::npos ? a : a + 1);
  const std::string name = spec.substr(0, a);
  const std::string mode = a == std::string::npos ? "" : spec.substr(a + 1, b - a - 1);
  const int solves = b == std::string::npos ? 3 : std::atoi(spec.c_str() + b + 1);
  const Case* c = nullptr;
  for (const Case& k : kCases) c = name == k.name ? &k : c;
  if (c == nullptr || (mode != "plain" && mode != "traced") || solves < 1) {
    std::fprintf(stderr,
                 "--callgrind=CASE:MODE[:SOLVES], CASE one of chair8, cuboids40, "
                 "cuboids40_sparse; MODE plain or traced\n");
    return 2;
  }
  const bool record = mode == "traced";
  CuboidFit fit(c->chairs);
  const ceres::Solver::Options options = Options(c->linear_solver);
  SolveOnce(&fit, options, record);  // warm-up: first-use costs stay out of the count
  Outcome o;
  CALLGRIND_ZERO_STATS;
  CALLGRIND_START_INSTRUMENTATION;
  for (int i = 0; i < solves; ++i) SolveOnce(&fit, options, record);
  CALLGRIND_STOP_INSTRUMENTATION;
  CALLGRIND_DUMP_STATS_AT(("fit_observer_bench " + spec).c_str());
  SolveOnce(&fit, options, record, &o);  // the same solve again, for the printed counts
  std::printf("callgrind %s %s: %d solves, %d iterations, %zu records each\n", c->name,
              mode.c_str(), solves, o.iterations, o.records);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int rounds = 15;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--callgrind=", 12) == 0) return RunCallgrind(argv[i] + 12);
    if (std::strncmp(argv[i], "--rounds=", 9) == 0) {
      rounds = std::max(1, std::atoi(argv[i] + 9));
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      --i;
    }
  }
  for (const Case& c : kCases) {
    benchmark::RegisterBenchmark((std::string("BM_Fit/") + c.name + "/no_observer").c_str(), BM_Fit,
                                 c, false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((std::string("BM_Fit/") + c.name + "/trace_recorder").c_str(),
                                 BM_Fit, c, true)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (const Case& c : kCases) Interleaved(c, rounds);
  return 0;
}
