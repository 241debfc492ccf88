// A small instrumented Levenberg-Marquardt solver (numeric Jacobian, dense normal equations)
// used by the app's stand-in stages (fallback_*.cpp) while the Ceres-based solver stages are
// on other branches. It reports every iteration, rejected steps included, in the project's
// one observer shape (viewaware/observer.h), so the workbench cannot tell the difference.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "viewaware/observer.h"

namespace viewaware::app {

struct SmallLmBlock {
  int begin = 0;  // first residual of this block
  int count = 0;  // its residuals
  int term = 0;   // index into the header's terms
};

struct SmallLmProblem {
  TraceHeader header;               // terms, parameter blocks, residual blocks (one per block)
  std::vector<SmallLmBlock> blocks;  // same order as header.residual_blocks
  int residual_count = 0;
  // Fills the residuals (already multiplied by sqrt(weight)) for parameters `x`.
  std::function<void(const std::vector<double>& x, std::vector<double>* residuals)> evaluate;
  // Parameters held constant (same size as x, or empty).
  std::vector<bool> constant;
};

struct SmallLmOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-10;   // relative cost change
  double gradient_tolerance = 1e-12;   // max |g|
  double parameter_tolerance = 1e-10;  // relative step
  double initial_radius = 1e4;         // trust-region radius (1 / lambda)
  std::vector<SolverObserver*> observers;
};

// Minimises 0.5 |r(x)|^2 from *x; returns the summary. Reports OnStart, one OnIteration per
// iteration (iteration 0 = the start), OnFinish.
SolveSummary SolveSmallLm(const SmallLmOptions& options, const SmallLmProblem& problem,
                          std::vector<double>* x);

}  // namespace viewaware::app
