#include "trace/instrumented_problem.h"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "viewaware/trace.h"

namespace viewaware::internal {
namespace {

// Rosenbrock as two residual blocks: 10 (y - x^2) in term "valley", (1 - x) in term "pull".
// From (-1.2, 1) with a huge trust region, LM's first Gauss-Newton-like step overshoots and is
// rejected, so traces contain rejected steps.
struct ValleyResidual {
  template <typename T>
  bool operator()(const T* const xy, T* residual) const {
    residual[0] = T(10.0) * (xy[1] - xy[0] * xy[0]);
    return true;
  }
};
struct PullResidual {
  template <typename T>
  bool operator()(const T* const xy, T* residual) const {
    residual[0] = T(1.0) - xy[0];
    return true;
  }
};

// Counts cost-only evaluations (snapshots are cost-only) of a wrapped cost function.
class CountingCost : public ceres::CostFunction {
 public:
  CountingCost(ceres::CostFunction* inner, int* cost_only_calls)
      : inner_(inner), calls_(cost_only_calls) {
    set_num_residuals(inner->num_residuals());
    *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (jacobians == nullptr) ++*calls_;
    return inner_->Evaluate(parameters, residuals, jacobians);
  }

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  int* calls_;
};

ceres::CostFunction* Valley() {
  return new ceres::AutoDiffCostFunction<ValleyResidual, 1, 2>(new ValleyResidual);
}
ceres::CostFunction* Pull() {
  return new ceres::AutoDiffCostFunction<PullResidual, 1, 2>(new PullResidual);
}

struct Rosenbrock {
  double xy[2] = {-1.2, 1.0};
  InstrumentedProblem problem;
  Rosenbrock(int* counter = nullptr) {
    const int valley = problem.AddTerm("valley", 1.0);
    const int pull = problem.AddTerm("pull", 1.0);
    problem.AddParameterBlock(xy, 2, "point", {"x", "y"});
    ceres::CostFunction* a = Valley();
    ceres::CostFunction* b = Pull();
    if (counter != nullptr) {
      a = new CountingCost(a, counter);
      b = new CountingCost(b, counter);
    }
    problem.AddResidualBlock(a, nullptr, {xy}, valley, "valley", {"point"});
    problem.AddResidualBlock(b, nullptr, {xy}, pull, "pull", {"point"});
  }
};

ceres::Solver::Options Options() {
  ceres::Solver::Options options;
  options.initial_trust_region_radius = 1e8;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  return options;
}

class StopAt : public SolverObserver {
 public:
  explicit StopAt(int iteration) : iteration_(iteration) {}
  ObserverAction OnIteration(const IterationRecord& record) override {
    ++calls;
    return record.iteration >= iteration_ ? ObserverAction::kStop : ObserverAction::kContinue;
  }
  int calls = 0;

 private:
  int iteration_;
};

}  // namespace

TEST_CASE("the header names every term, parameter block and residual block") {
  Rosenbrock r;
  const TraceHeader& header = r.problem.header();
  REQUIRE(header.terms.size() == 2);
  CHECK(header.terms[0].name == "valley");
  REQUIRE(header.parameter_blocks.size() == 1);
  CHECK(header.parameter_blocks[0].labels == std::vector<std::string>{"x", "y"});
  REQUIRE(header.residual_blocks.size() == 2);
  CHECK(header.residual_blocks[1].id == 1);
  CHECK(header.residual_blocks[1].term == "pull");
  CHECK(header.residual_blocks[1].components == std::vector<std::string>{"point"});
}

// Records what OnStart it was told through: the header copied, or handed over to keep.
class HeaderWitness : public TraceRecorder {
 public:
  void OnStart(const TraceHeader& header) override {
    ++copied;
    TraceRecorder::OnStart(header);
  }
  void OnStartOwning(TraceHeader&& header) override {
    ++owned;
    TraceRecorder::OnStartOwning(std::move(header));
  }
  int copied = 0, owned = 0;
};

TEST_CASE("every observer sees the whole header, the last one handed the problem's own") {
  Rosenbrock r;
  const TraceHeader before = r.problem.header();
  HeaderWitness first, last;
  r.problem.Solve(Options(), "test", "rosenbrock", {&first, &last});
  CHECK(first.copied == 1);
  CHECK(first.owned == 0);
  CHECK(last.copied == 0);
  CHECK(last.owned == 1);
  for (const Trace* trace : {&first.trace(), &last.trace()}) {
    CHECK(trace->header.stage == "test");
    CHECK(trace->header.source == "rosenbrock");
    REQUIRE(trace->header.residual_blocks.size() == before.residual_blocks.size());
    CHECK(trace->header.residual_blocks[1].components == before.residual_blocks[1].components);
    CHECK(trace->header.parameter_blocks[0].labels == before.parameter_blocks[0].labels);
    CHECK(trace->header.terms.size() == 2);
    // The records still carry every term (the problem keeps the count, not the header).
    REQUIRE(!trace->iterations.empty());
    CHECK(trace->iterations.back().terms.size() == 2);
    CHECK(trace->iterations.back().residuals.size() == 2);
  }
  CHECK(first.trace().iterations.size() == last.trace().iterations.size());
  // After the observed solve the problem still evaluates its blocks per term.
  std::vector<double> blocks, terms;
  double total = -1.0;
  r.problem.EvaluateBlocks(&blocks, &terms, &total);
  CHECK(terms.size() == 2);
  CHECK(total == doctest::Approx(terms[0] + terms[1]));
}

TEST_CASE("an observer sees every iteration, rejected steps marked, and the final state") {
  Rosenbrock r;
  TraceRecorder recorder;
  ceres::Solver::Summary ceres_summary;
  const SolveSummary summary =
      r.problem.Solve(Options(), "test", "rosenbrock", {&recorder}, &ceres_summary);
  const Trace& trace = recorder.trace();
  CHECK(summary.termination == Termination::kConvergence);
  CHECK(trace.header.stage == "test");
  CHECK(trace.summary.termination == summary.termination);

  // Every Ceres iteration is there, in order (plus the final-state record).
  REQUIRE(trace.iterations.size() >= ceres_summary.iterations.size());
  for (size_t i = 0; i < ceres_summary.iterations.size(); ++i) {
    CHECK(trace.iterations[i].iteration == ceres_summary.iterations[i].iteration);
  }
  CHECK(ceres_summary.num_unsuccessful_steps > 0);
  int rejected = 0;
  for (size_t i = 1; i < trace.iterations.size(); ++i) {
    const IterationRecord& record = trace.iterations[i];
    if (record.accepted) continue;
    ++rejected;
    // A rejected step keeps the previous state and reports the candidate's cost.
    CHECK(record.parameters == trace.iterations[i - 1].parameters);
    CHECK(record.cost == doctest::Approx(ceres_summary.iterations[i].cost));
  }
  CHECK(rejected == ceres_summary.num_unsuccessful_steps);

  // The last record is the final state after Solve().
  const IterationRecord& last = trace.iterations.back();
  CHECK(last.accepted);
  CHECK(last.parameters[0] == r.xy[0]);
  CHECK(last.parameters[1] == r.xy[1]);
  CHECK(last.cost == doctest::Approx(ceres_summary.final_cost).epsilon(1e-9));
  CHECK(std::abs(r.xy[0] - 1.0) < 1e-6);
}

TEST_CASE("term costs and residual block costs sum to the cost of accepted steps") {
  Rosenbrock r;
  TraceRecorder recorder;
  r.problem.Solve(Options(), "test", "rosenbrock", {&recorder});
  int accepted = 0;
  for (const IterationRecord& record : recorder.trace().iterations) {
    REQUIRE(record.terms.size() == 2);
    REQUIRE(record.residuals.size() == 2);
    CHECK(record.terms[0] == doctest::Approx(record.residuals[0]));
    if (!record.accepted) continue;
    ++accepted;
    CHECK(record.terms[0] + record.terms[1] ==
          doctest::Approx(record.cost).epsilon(1e-12).scale(1e-12));
  }
  CHECK(accepted >= 3);
  // Iteration 0 is the initial state: 0.5 * (10 (1 - 1.44))^2 + 0.5 * 2.2^2.
  CHECK(recorder.trace().iterations[0].cost == doctest::Approx(0.5 * 19.36 + 0.5 * 4.84));
}

TEST_CASE("an observer returning kStop stops the solve with USER_STOP") {
  Rosenbrock r;
  StopAt stop(2);
  TraceRecorder recorder;
  const SolveSummary summary = r.problem.Solve(Options(), "test", "rosenbrock", {&stop, &recorder});
  CHECK(summary.termination == Termination::kUserStop);
  CHECK_FALSE(summary.IsSolutionUsable());
  // Iterations 0, 1, 2 and the final state: nothing after the stop.
  CHECK(recorder.trace().iterations.size() == 4);
  CHECK(recorder.trace().iterations[2].iteration == 2);
  CHECK(recorder.trace().summary.termination == Termination::kUserStop);
}

TEST_CASE("without observers Solve computes no snapshots") {
  // Baseline: the same problem in a plain ceres::Problem.
  int plain_calls = 0;
  {
    double xy[2] = {-1.2, 1.0};
    ceres::Problem problem;
    problem.AddResidualBlock(new CountingCost(Valley(), &plain_calls), nullptr, xy);
    problem.AddResidualBlock(new CountingCost(Pull(), &plain_calls), nullptr, xy);
    ceres::Solver::Summary summary;
    ceres::Solve(Options(), &problem, &summary);
  }
  int calls = 0;
  Rosenbrock quiet(&calls);
  quiet.problem.Solve(Options(), "test", "rosenbrock", {});
  CHECK(calls == plain_calls);

  int observed_calls = 0;
  Rosenbrock observed(&observed_calls);
  TraceRecorder recorder;
  observed.problem.Solve(Options(), "test", "rosenbrock", {&recorder});
  // Two blocks evaluated per record.
  CHECK(observed_calls ==
        plain_calls + 2 * static_cast<int>(recorder.trace().iterations.size()));
}

// Remembers where each record's vectors live, and what they held.
class BufferWatcher : public SolverObserver {
 public:
  ObserverAction OnIteration(const IterationRecord& record) override {
    residual_data.push_back(record.residuals.data());
    parameter_data.push_back(record.parameters.data());
    term_data.push_back(record.terms.data());
    return ObserverAction::kContinue;
  }
  std::vector<const double*> residual_data, parameter_data, term_data;
};

TEST_CASE("records are made in reused buffers and repeat exactly across solves") {
  Rosenbrock r;
  BufferWatcher watcher;
  TraceRecorder first;
  r.problem.Solve(Options(), "test", "rosenbrock", {&watcher, &first});
  REQUIRE(watcher.residual_data.size() == first.trace().iterations.size());
  REQUIRE(watcher.residual_data.size() >= 3);
  for (size_t i = 1; i < watcher.residual_data.size(); ++i) {
    // One record for the whole solve: no allocation per iteration.
    CHECK(watcher.residual_data[i] == watcher.residual_data[0]);
    CHECK(watcher.parameter_data[i] == watcher.parameter_data[0]);
    CHECK(watcher.term_data[i] == watcher.term_data[0]);
  }
  // The recorder's copies are its own, and each holds its own iteration's state.
  const std::vector<IterationRecord>& records = first.trace().iterations;
  CHECK(records.front().parameters == std::vector<double>{-1.2, 1.0});
  CHECK(records.back().parameters == r.problem.ParameterSnapshot());
  std::vector<double> blocks, terms;
  double total = 0.0;
  r.problem.EvaluateBlocks(&blocks, &terms, &total);
  CHECK(records.back().residuals == blocks);
  CHECK(records.back().terms == terms);
  CHECK(records.back().cost == doctest::Approx(total).epsilon(1e-15));

  // Solving again from the same start reports the same records, bit for bit.
  r.xy[0] = -1.2;
  r.xy[1] = 1.0;
  TraceRecorder second;
  r.problem.Solve(Options(), "test", "rosenbrock", {&second});
  REQUIRE(second.trace().iterations.size() == records.size());
  for (size_t i = 0; i < records.size(); ++i) {
    const IterationRecord& a = records[i];
    const IterationRecord& b = second.trace().iterations[i];
    CHECK(a.iteration == b.iteration);
    CHECK(a.accepted == b.accepted);
    CHECK(a.cost == b.cost);
    CHECK(a.terms == b.terms);
    CHECK(a.parameters == b.parameters);
    CHECK(a.residuals == b.residuals);
    CHECK(a.gradient_norm == b.gradient_norm);
    CHECK(a.step_norm == b.step_norm);
  }
}

TEST_CASE("EvaluateBlocks applies the loss function") {
  double x[1] = {3.0};
  InstrumentedProblem problem;
  const int term = problem.AddTerm("robust", 1.0);
  problem.AddParameterBlock(x, 1, "x", {});
  struct Identity {
    bool operator()(const double* const v, double* r) const {
      r[0] = v[0];
      return true;
    }
  };
  problem.AddResidualBlock(new ceres::NumericDiffCostFunction<Identity, ceres::CENTRAL, 1, 1>(
                               new Identity),
                           new ceres::HuberLoss(1.0), {x}, term, "x", {});
  std::vector<double> blocks, terms;
  double total = 0.0;
  problem.EvaluateBlocks(&blocks, &terms, &total);
  // Huber(s = 9, a = 1) = 2 sqrt(s) - 1 = 5; cost = 0.5 * rho.
  CHECK(total == doctest::Approx(2.5));
  CHECK(problem.header().parameter_blocks[0].labels == std::vector<std::string>{"p0"});
}

}  // namespace viewaware::internal
