#include "viewaware/observer.h"

#include <cmath>
#include <cstdio>

namespace viewaware {

namespace {
constexpr Termination kTerminations[] = {Termination::kNotRun, Termination::kConvergence,
                                         Termination::kNoConvergence, Termination::kUserStop,
                                         Termination::kFailure};
}  // namespace

const char* ToString(Termination termination) {
  switch (termination) {
    case Termination::kNotRun:
      return "NOT_RUN";
    case Termination::kConvergence:
      return "CONVERGENCE";
    case Termination::kNoConvergence:
      return "NO_CONVERGENCE";
    case Termination::kUserStop:
      return "USER_STOP";
    case Termination::kFailure:
      return "FAILURE";
  }
  return "?";
}

bool TerminationFromString(const std::string& name, Termination* termination) {
  for (Termination t : kTerminations) {
    if (name == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

bool SolveSummary::IsSolutionUsable() const {
  return (termination == Termination::kConvergence || termination == Termination::kNoConvergence) &&
         std::isfinite(final_cost);
}

std::string SolveSummary::BriefReport(const std::string& stage, ReportStyle style) const {
  const bool full = style == ReportStyle::kFull;
  // The first sentence ("Function tolerance reached."; Ceres goes on with the numbers).
  const size_t end = full ? std::string::npos : message.find(". ");
  const std::string shown = end == std::string::npos ? message : message.substr(0, end);
  char time[32] = "";
  if (full) std::snprintf(time, sizeof(time), " (%.3f s)", time_s);
  char text[512];
  std::snprintf(text, sizeof(text), "%s: %s after %d iterations, cost %.4g -> %.4g%s%s%s",
                stage.c_str(), ToString(termination), iterations, initial_cost, final_cost, time,
                shown.empty() ? "" : ": ", shown.c_str());
  return text;
}

ObserverAction NotifyIteration(const std::vector<SolverObserver*>& observers,
                               const IterationRecord& record) {
  ObserverAction action = ObserverAction::kContinue;
  for (SolverObserver* observer : observers) {
    if (observer->OnIteration(record) == ObserverAction::kStop) action = ObserverAction::kStop;
  }
  return action;
}

void NotifyStart(const std::vector<SolverObserver*>& observers, const TraceHeader& header) {
  for (SolverObserver* observer : observers) observer->OnStart(header);
}

void NotifyStart(const std::vector<SolverObserver*>& observers, TraceHeader&& header) {
  for (size_t i = 0; i + 1 < observers.size(); ++i) observers[i]->OnStart(header);
  if (!observers.empty()) observers.back()->OnStartOwning(std::move(header));
}

void NotifyFinish(const std::vector<SolverObserver*>& observers, const SolveSummary& summary) {
  for (SolverObserver* observer : observers) observer->OnFinish(summary);
}

}  // namespace viewaware
