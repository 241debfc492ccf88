// Private: a ceres::Problem whose every residual block is tagged for the trace (term,
// constraint, components), solved with per-iteration reports to SolverObservers. Every
// Ceres-based stage (calibration, proxy fitting, conjoining) builds one of these, so they all
// speak the same observer and trace shape.
//
// Instrumentation follows the Ceres pitfalls of DESIGN.md: Problem::Evaluate is never called
// from the IterationCallback; with observers present, update_state_every_iteration is set and
// each residual block's cost is computed by calling its CostFunction on the current
// parameters. A rejected step is reported with accepted = false and Ceres's candidate cost,
// and the parameters/residuals of the state that was kept. After Solve() one more record is
// made of the final state (Ceres returns on convergence before reporting the last step).
// Without observers, Solve() is a plain ceres::Solve: no snapshots are computed.
//
// Cost with observers (tests/bench/fit_observer_bench.cpp, compose_bench.cpp): per record, one
// cost-only call of every CostFunction (jacobians = nullptr) and a copy of the parameters, into one record whose
// buffers are reused from iteration to iteration (no allocation after the first); observers
// receive it by const reference (a TraceRecorder makes its own copy). The header is handed to
// the observers, not copied: the last one keeps it (SolverObserver::OnStartOwning; a
// TraceRecorder moves it into its trace), so header() is the problem's until its observed
// solve (every stage solves a problem with observers once, after any quiet solves).
#pragma once

#include <cassert>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "viewaware/observer.h"

namespace viewaware::internal {

class InstrumentedProblem {
 public:
  InstrumentedProblem();

  // Terms in the order they appear in traces; weights are for the header only (the cost
  // functions already include them).
  int AddTerm(const std::string& name, double weight);

  // A parameter block of `size` doubles owned by the caller, named for the trace.
  void AddParameterBlock(double* values, int size, const std::string& name,
                         const std::vector<std::string>& labels);

  // Takes ownership of `cost` (and `loss`, may be null) as ceres::Problem does.
  ceres::ResidualBlockId AddResidualBlock(ceres::CostFunction* cost, ceres::LossFunction* loss,
                                          const std::vector<double*>& parameter_blocks, int term,
                                          const std::string& constraint,
                                          const std::vector<std::string>& components);

  ceres::Problem& problem() { return problem_; }
  // Before a solve with observers (which hands it to them).
  const TraceHeader& header() const {
    assert(!header_given_ && "InstrumentedProblem::header() after its observed solve");
    return header_;
  }

  // Current cost of every residual block (0.5 * rho(|r|^2)), of every term, and in total.
  void EvaluateBlocks(std::vector<double>* block_costs, std::vector<double>* term_costs,
                      double* total) const;
  // Snapshot of all parameter blocks concatenated in header order.
  std::vector<double> ParameterSnapshot() const;
  // Total number of doubles in all parameter blocks (the length of a snapshot).
  int parameter_count() const;
  int num_residual_blocks() const { return static_cast<int>(blocks_.size()); }

  // Solves; reports to `observers` (may be empty) with the header's stage and source.
  // `ceres_summary` may be null.
  SolveSummary Solve(ceres::Solver::Options options, const std::string& stage,
                     const std::string& source, const std::vector<SolverObserver*>& observers,
                     ceres::Solver::Summary* ceres_summary = nullptr);

 private:
  struct Block {
    ceres::ResidualBlockId id = nullptr;
    const ceres::CostFunction* cost = nullptr;
    const ceres::LossFunction* loss = nullptr;
    std::vector<double*> parameters;
    int term = 0;
  };
  struct Parameters {
    double* values = nullptr;
    int size = 0;
  };
  class Callback;

  // Fills `record` (its vectors' storage reused) for the state after `summary`.
  void MakeRecord(const ceres::IterationSummary& summary, IterationRecord* record) const;
  // Evaluates every block into `block_costs` / `term_costs`, which must already have
  // blocks_.size() / num_terms_ elements; returns the total.
  double EvaluateInto(double* block_costs, double* term_costs) const;
  void SnapshotInto(std::vector<double>* values) const;

  ceres::Problem problem_;
  TraceHeader header_;
  int num_terms_ = 0;          // header_.terms.size(), kept when the header is handed over
  bool header_given_ = false;  // to the observers of a solve
  std::vector<Block> blocks_;
  std::vector<Parameters> parameters_;
  int max_residuals_ = 0;                         // largest residual block, for the scratch
  mutable std::vector<double> residual_scratch_;  // EvaluateBlocks' residual buffer
};

}  // namespace viewaware::internal
