#include "trace/instrumented_problem.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace viewaware::internal {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Termination TerminationOf(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
      return Termination::kConvergence;
    case ceres::NO_CONVERGENCE:
      return Termination::kNoConvergence;
    case ceres::USER_SUCCESS:  // our callback stops with SOLVER_TERMINATE_SUCCESSFULLY
      return Termination::kUserStop;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
    default:
      return Termination::kFailure;
  }
}

}  // namespace

// Reports each Ceres iteration to the observers. Never calls Problem::Evaluate (forbidden
// during Solve); the parameters it reads are the user state, which Ceres updates before the
// callbacks run because update_state_every_iteration is set whenever this callback exists.
class InstrumentedProblem::Callback : public ceres::IterationCallback {
 public:
  Callback(const InstrumentedProblem* problem, const std::vector<SolverObserver*>* observers,
           Clock::time_point start)
      : problem_(problem), observers_(observers), start_(start) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    problem_->MakeRecord(summary, &record_);
    record_.time_s = SecondsSince(start_);
    last_iteration_ = summary.iteration;
    if (NotifyIteration(*observers_, record_) == ObserverAction::kStop) {
      stopped_ = true;
      // TERMINATE_SUCCESSFULLY keeps the current state (ABORT would roll it back).
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

  int last_iteration() const { return last_iteration_; }
  bool stopped() const { return stopped_; }
  // The one record every report is made in: its vectors keep their storage between
  // iterations, so reporting allocates nothing after the first record.
  IterationRecord* record() { return &record_; }

 private:
  const InstrumentedProblem* problem_;
  const std::vector<SolverObserver*>* observers_;
  Clock::time_point start_;
  IterationRecord record_;
  int last_iteration_ = -1;
  bool stopped_ = false;
};

InstrumentedProblem::InstrumentedProblem() = default;

int InstrumentedProblem::AddTerm(const std::string& name, double weight) {
  assert(!header_given_ && "AddTerm after the observed solve");
  header_.terms.push_back({name, weight});
  return num_terms_++;
}

void InstrumentedProblem::AddParameterBlock(double* values, int size, const std::string& name,
                                            const std::vector<std::string>& labels) {
  assert(values != nullptr && size > 0 && "AddParameterBlock needs a block of size > 0");
  for (const Parameters& existing : parameters_) {
    assert(existing.values != values && "AddParameterBlock: block added twice");
    (void)existing;
  }
  problem_.AddParameterBlock(values, size);
  parameters_.push_back({values, size});
  ParameterBlockInfo info;
  info.name = name;
  info.labels = labels;
  // Labels always match the size, so trace readers can check parameter counts.
  for (int i = static_cast<int>(info.labels.size()); i < size; ++i) {
    info.labels.push_back("p" + std::to_string(i));
  }
  info.labels.resize(size);
  header_.parameter_blocks.push_back(std::move(info));
}

ceres::ResidualBlockId InstrumentedProblem::AddResidualBlock(
    ceres::CostFunction* cost, ceres::LossFunction* loss,
    const std::vector<double*>& parameter_blocks, int term, const std::string& constraint,
    const std::vector<std::string>& components) {
  assert(term >= 0 && term < num_terms_ && "AddResidualBlock: add the term with AddTerm first");
  assert(!header_given_ && "AddResidualBlock after the observed solve");
  // Blocks the caller did not name are registered under a generated name, so that every
  // parameter the solver moves appears in the snapshots.
  const std::vector<int32_t>& sizes = cost->parameter_block_sizes();
  for (size_t i = 0; i < parameter_blocks.size(); ++i) {
    bool known = false;
    for (const Parameters& existing : parameters_) known |= existing.values == parameter_blocks[i];
    if (!known) {
      AddParameterBlock(parameter_blocks[i], sizes[i],
                        "block#" + std::to_string(parameters_.size()), {});
    }
  }
  Block block;
  block.id = problem_.AddResidualBlock(cost, loss, parameter_blocks);
  block.cost = cost;
  block.loss = loss;
  block.parameters = parameter_blocks;
  block.term = term;
  blocks_.push_back(block);
  max_residuals_ = std::max(max_residuals_, cost->num_residuals());

  ResidualBlockInfo info;
  info.id = static_cast<int>(blocks_.size()) - 1;
  info.term = header_.terms[term].name;
  info.constraint = constraint;
  info.components = components;
  header_.residual_blocks.push_back(std::move(info));
  return block.id;
}

void InstrumentedProblem::EvaluateBlocks(std::vector<double>* block_costs,
                                         std::vector<double>* term_costs, double* total) const {
  if (block_costs != nullptr) block_costs->assign(blocks_.size(), 0.0);
  if (term_costs != nullptr) term_costs->assign(num_terms_, 0.0);
  const double sum = EvaluateInto(block_costs != nullptr ? block_costs->data() : nullptr,
                                  term_costs != nullptr ? term_costs->data() : nullptr);
  if (total != nullptr) *total = sum;
}

double InstrumentedProblem::EvaluateInto(double* block_costs, double* term_costs) const {
  residual_scratch_.resize(max_residuals_);  // no allocation after the first call
  double* residuals = residual_scratch_.data();
  double sum = 0.0;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const Block& block = blocks_[i];
    double cost = 0.0;
    // Cost only: jacobians = nullptr (AutoDiffCostFunction then runs the functor on doubles).
    if (!block.cost->Evaluate(block.parameters.data(), residuals, nullptr)) {
      cost = std::numeric_limits<double>::quiet_NaN();
    } else {
      const int count = block.cost->num_residuals();
      double squared = 0.0;
      for (int k = 0; k < count; ++k) squared += residuals[k] * residuals[k];
      if (block.loss != nullptr) {
        double rho[3];
        block.loss->Evaluate(squared, rho);
        squared = rho[0];
      }
      cost = 0.5 * squared;
    }
    if (block_costs != nullptr) block_costs[i] = cost;
    if (term_costs != nullptr) term_costs[block.term] += cost;
    sum += cost;
  }
  return sum;
}

std::vector<double> InstrumentedProblem::ParameterSnapshot() const {
  std::vector<double> values;
  SnapshotInto(&values);
  return values;
}

void InstrumentedProblem::SnapshotInto(std::vector<double>* values) const {
  values->resize(parameter_count());  // keeps the storage of a reused record
  double* out = values->data();
  for (const Parameters& block : parameters_)
    out = std::copy(block.values, block.values + block.size, out);
}

int InstrumentedProblem::parameter_count() const {
  int count = 0;
  for (const Parameters& block : parameters_) count += block.size;
  return count;
}

void InstrumentedProblem::MakeRecord(const ceres::IterationSummary& summary,
                                     IterationRecord* record) const {
  record->iteration = summary.iteration;
  // Iteration 0 is the initial state: Ceres marks it unsuccessful, but it is the state kept.
  record->accepted = summary.iteration == 0 || summary.step_is_successful;
  record->gradient_norm = summary.gradient_norm;
  record->step_norm = summary.step_norm;
  record->trust_region_radius = summary.trust_region_radius;
  // Every element of both is written (terms accumulate from zero); sizes are fixed per
  // problem, so a reused record keeps its storage.
  record->residuals.resize(blocks_.size());
  record->terms.assign(num_terms_, 0.0);
  const double total = EvaluateInto(record->residuals.data(), record->terms.data());
  // Accepted: the evaluated state is the one Ceres reports. Rejected: Ceres's cost is the
  // candidate's, while parameters/residuals/terms are those of the state that was kept.
  record->cost = record->accepted ? total : summary.cost;
  SnapshotInto(&record->parameters);
}

SolveSummary InstrumentedProblem::Solve(ceres::Solver::Options options, const std::string& stage,
                                        const std::string& source,
                                        const std::vector<SolverObserver*>& observers,
                                        ceres::Solver::Summary* ceres_summary) {
  const Clock::time_point start = Clock::now();
  header_.stage = stage;
  header_.source = source;
  ceres::Solver::Summary local_summary;
  ceres::Solver::Summary& ceres_out = ceres_summary != nullptr ? *ceres_summary : local_summary;

  std::optional<Callback> callback;
  if (!observers.empty()) {
    assert(!header_given_ && "an InstrumentedProblem is solved with observers once");
    header_given_ = true;
    NotifyStart(observers, std::move(header_));  // the last observer keeps it
    callback.emplace(this, &observers, start);
    options.update_state_every_iteration = true;
    options.callbacks.push_back(&*callback);
  }

  ceres::Solve(options, &problem_, &ceres_out);

  SolveSummary summary;
  summary.termination = TerminationOf(ceres_out.termination_type);
  summary.message = ceres_out.message;
  summary.iterations = ceres_out.num_successful_steps + ceres_out.num_unsuccessful_steps;
  summary.initial_cost = ceres_out.initial_cost;
  summary.final_cost = ceres_out.final_cost;

  if (callback.has_value()) {
    // One more record of the final state: on convergence Ceres returns before reporting it.
    IterationRecord& record = *callback->record();
    const ceres::IterationSummary* last =
        ceres_out.iterations.empty() ? nullptr : &ceres_out.iterations.back();
    if (last != nullptr && last->iteration > callback->last_iteration()) {
      MakeRecord(*last, &record);
    } else {
      ceres::IterationSummary repeat;
      repeat.iteration = callback->last_iteration() + 1;
      repeat.step_is_successful = true;
      if (last != nullptr) {
        repeat.gradient_norm = last->gradient_norm;
        repeat.trust_region_radius = last->trust_region_radius;
      }
      MakeRecord(repeat, &record);
    }
    record.accepted = true;
    double total = 0.0;
    for (double term : record.terms) total += term;
    record.cost = total;
    record.time_s = SecondsSince(start);
    NotifyIteration(observers, record);  // the solve is over: a stop request changes nothing
    if (callback->stopped()) summary.termination = Termination::kUserStop;
  }
  summary.time_s = SecondsSince(start);
  if (!observers.empty()) NotifyFinish(observers, summary);
  return summary;
}

}  // namespace viewaware::internal
