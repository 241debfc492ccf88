#include "viewaware/observer.h"

#include <cmath>
#include <cstdio>

namespace viewaware {

bool SolveSummary::IsSolutionUsable() const {
  return (termination == "CONVERGENCE" || termination == "NO_CONVERGENCE") &&
         std::isfinite(final_cost);
}

std::string SolveSummary::BriefReport(const std::string& stage) const {
  char text[512];
  std::snprintf(text, sizeof(text), "%s: %s after %d iterations, cost %.4g -> %.4g (%.3f s)%s%s",
                stage.c_str(), termination.c_str(), iterations, initial_cost, final_cost, time_s,
                message.empty() ? "" : ": ", message.c_str());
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

void NotifyFinish(const std::vector<SolverObserver*>& observers, const SolveSummary& summary) {
  for (SolverObserver* observer : observers) observer->OnFinish(summary);
}

}  // namespace viewaware
