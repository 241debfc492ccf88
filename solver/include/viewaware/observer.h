// The one observer shape of every iterative solver in the project: coordinate-frame
// calibration (App. A.1), proxy fitting (§3.2), proxy conjoining (§3.3) and the Bayesian
// network's EM (§4.1, App. A.2); and how a solve ended (Termination, SolveSummary).
//
// A solver announces its problem once (OnStart with the trace header: terms, parameter
// blocks, residual blocks), then reports each iteration (OnIteration), then its summary
// (OnFinish). OnIteration may stop the solve (the workbench's Cancel button). Observers are
// held as non-owning pointers in each solver's options; a solve with no observer computes
// none of the per-iteration snapshots.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace viewaware {

struct TermInfo {
  std::string name;  // "fit", "unary", "pair"; "frame", "focal_prior"; "log_likelihood"
  double weight = 1.0;
};

struct ParameterBlockInfo {
  std::string name;                 // e.g. "seat#1" or "camera"
  std::vector<std::string> labels;  // e.g. {"cx","cy","cz","sx","sy","sz"}
};

struct ResidualBlockInfo {
  int id = 0;                           // index into IterationRecord::residuals
  std::string term;                     // one of TermInfo::name
  std::string constraint;               // "On", "Symmetry", ..., "fit", "origin", "axis_x"
  std::vector<std::string> components;  // component names it involves
};

struct TraceHeader {
  std::string stage;   // "calibration", "proxy_fit", "conjoin", "em"
  std::string source;  // the annotation (or dataset) it ran on
  std::vector<TermInfo> terms;
  std::vector<ParameterBlockInfo> parameter_blocks;
  std::vector<ResidualBlockInfo> residual_blocks;
};

struct IterationRecord {
  int iteration = 0;
  bool accepted = true;       // false: a rejected trust-region step (cost = the candidate's)
  double cost = 0.0;          // total objective (Ceres convention: 0.5 * sum of squares)
  std::vector<double> terms;  // per TraceHeader::terms, same convention, weights included
  double gradient_norm = 0.0;
  double step_norm = 0.0;
  double trust_region_radius = 0.0;
  double time_s = 0.0;             // since the solve started
  std::vector<double> parameters;  // all parameter blocks, concatenated in header order
  std::vector<double> residuals;   // per residual block: its cost (0.5 * |r|^2, weighted)
};

// How a solve ended: Ceres's termination types, and kNotRun before (or instead of) a solve.
enum class Termination { kNotRun, kConvergence, kNoConvergence, kUserStop, kFailure };
// "NOT_RUN", "CONVERGENCE", "NO_CONVERGENCE", "USER_STOP", "FAILURE" (traces, --json).
const char* ToString(Termination termination);
bool TerminationFromString(const std::string& name, Termination* termination);

struct SolveSummary {
  Termination termination = Termination::kNotRun;
  std::string message;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double time_s = 0.0;

  // kConvergence or kNoConvergence with a finite cost.
  bool IsSolutionUsable() const;
  // One line, e.g. "proxy_fit: CONVERGENCE after 12 iterations, cost 3.1e+02 -> 4.5e+00
  // (0.012 s): Function tolerance reached. ...". kClockFree: without the wall-clock time and
  // with the message's first sentence only (deterministic, short: the workbench status bar).
  enum class ReportStyle { kFull, kClockFree };
  std::string BriefReport(const std::string& stage, ReportStyle style = ReportStyle::kFull) const;
};

enum class ObserverAction { kContinue, kStop };

class SolverObserver {
 public:
  virtual ~SolverObserver() = default;
  virtual void OnStart(const TraceHeader& /*header*/) {}
  // OnStart with a header this observer may keep (move from): a solver hands its own header
  // to the last of its observers, so that a recorder copies none of it (the header of a
  // problem with many residual blocks was most of what recording a short solve cost:
  // compose_bench's BM_ConjoinTraceRatio). By default the same as OnStart.
  virtual void OnStartOwning(TraceHeader&& header) { OnStart(header); }
  virtual ObserverAction OnIteration(const IterationRecord& record) = 0;
  virtual void OnFinish(const SolveSummary& /*summary*/) {}
};

// Stops every solve it observes once *flag is set (the workbench's Cancel, a CLI's Ctrl-C);
// with a null flag it never stops and With() leaves the observers as they are.
class CancelFlagObserver : public SolverObserver {
 public:
  explicit CancelFlagObserver(const std::atomic<bool>* flag) : flag_(flag) {}
  ObserverAction OnIteration(const IterationRecord&) override {
    return Cancelled() ? ObserverAction::kStop : ObserverAction::kContinue;
  }
  bool Cancelled() const { return flag_ != nullptr && flag_->load(); }
  // `observers` with this one first (the last observer keeps the header), given a flag.
  std::vector<SolverObserver*> With(std::vector<SolverObserver*> observers = {}) {
    if (flag_ != nullptr) observers.insert(observers.begin(), this);
    return observers;
  }
  // For solvers that also run unobserved solves (CalibrationOptions::stop_requested): empty
  // without a flag.
  std::function<bool()> StopRequested() const {
    if (flag_ == nullptr) return {};
    const std::atomic<bool>* flag = flag_;
    return [flag] { return flag->load(); };
  }

 private:
  const std::atomic<bool>* flag_;
};

// Calls several observers in turn; stops when any asks to.
ObserverAction NotifyIteration(const std::vector<SolverObserver*>& observers,
                               const IterationRecord& record);
void NotifyStart(const std::vector<SolverObserver*>& observers, const TraceHeader& header);
// The same, then `header` handed to the last observer to keep (OnStartOwning).
void NotifyStart(const std::vector<SolverObserver*>& observers, TraceHeader&& header);
void NotifyFinish(const std::vector<SolverObserver*>& observers, const SolveSummary& summary);

}  // namespace viewaware
