// An observer that stops a solve at its first iteration, as Cancel pressed at once would, and
// counts what still reached it: the calibration and proxy-fit tests of "a stop ends the whole
// job at once".
#pragma once

#include "viewaware/observer.h"

namespace viewaware::testing {

class StopAtFirstIteration : public SolverObserver {
 public:
  void OnStart(const TraceHeader&) override { ++starts; }
  ObserverAction OnIteration(const IterationRecord&) override {
    ++iterations;
    return ObserverAction::kStop;
  }
  void OnFinish(const SolveSummary&) override { ++finishes; }

  int starts = 0;      // solves begun
  int iterations = 0;  // a stopped solve reports two: the one it stopped at, its final state
  int finishes = 0;
};

}  // namespace viewaware::testing
