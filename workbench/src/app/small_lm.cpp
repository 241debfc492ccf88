#include "app/small_lm.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>

namespace viewaware::app {
namespace {

struct Evaluation {
  std::vector<double> residuals;
  double cost = 0.0;
  std::vector<double> terms, blocks;
};

Evaluation Evaluate(const SmallLmProblem& problem, const std::vector<double>& x) {
  Evaluation e;
  e.residuals.assign(problem.residual_count, 0.0);
  problem.evaluate(x, &e.residuals);
  e.terms.assign(problem.header.terms.size(), 0.0);
  for (const SmallLmBlock& block : problem.blocks) {
    double c = 0.0;
    for (int k = 0; k < block.count; ++k) {
      const double r = e.residuals[block.begin + k];
      c += 0.5 * r * r;
    }
    e.blocks.push_back(c);
    e.terms[block.term] += c;
    e.cost += c;
  }
  return e;
}

}  // namespace

SolveSummary SolveSmallLm(const SmallLmOptions& options, const SmallLmProblem& problem,
                          std::vector<double>* x) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto seconds = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  const int n = static_cast<int>(x->size());
  const int m = problem.residual_count;
  const bool observed = !options.observers.empty();
  if (observed) NotifyStart(options.observers, problem.header);

  SolveSummary summary;
  Evaluation current = Evaluate(problem, *x);
  summary.initial_cost = current.cost;
  double radius = options.initial_radius;
  const auto report = [&](int iteration, bool accepted, const Evaluation& e, double g, double s,
                          const std::vector<double>& params) {
    if (!observed) return ObserverAction::kContinue;
    IterationRecord record;
    record.iteration = iteration;
    record.accepted = accepted;
    record.cost = e.cost;
    record.terms = e.terms;
    record.gradient_norm = g;
    record.step_norm = s;
    record.trust_region_radius = radius;
    record.time_s = seconds();
    record.parameters = params;
    record.residuals = e.blocks;
    return NotifyIteration(options.observers, record);
  };
  const auto finish = [&](const std::string& termination, const std::string& message,
                          int iterations) {
    summary.termination = termination;
    summary.message = message;
    summary.iterations = iterations;
    summary.final_cost = current.cost;
    summary.time_s = seconds();
    if (observed) NotifyFinish(options.observers, summary);
    return summary;
  };
  if (!std::isfinite(current.cost)) return finish("FAILURE", "non-finite initial cost", 0);
  if (report(0, true, current, 0.0, 0.0, *x) == ObserverAction::kStop) {
    return finish("USER_STOP", "stopped by an observer", 0);
  }

  Eigen::MatrixXd jacobian(m, n);
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    // Central differences, parameter by parameter.
    std::vector<double> probe = *x;
    std::vector<double> plus(m), minus(m);
    for (int j = 0; j < n; ++j) {
      if (!problem.constant.empty() && problem.constant[j]) {
        jacobian.col(j).setZero();
        continue;
      }
      const double h = 1e-6 * std::max(1.0, std::abs((*x)[j]));
      probe[j] = (*x)[j] + h;
      problem.evaluate(probe, &plus);
      probe[j] = (*x)[j] - h;
      problem.evaluate(probe, &minus);
      probe[j] = (*x)[j];
      for (int i = 0; i < m; ++i) jacobian(i, j) = (plus[i] - minus[i]) / (2.0 * h);
    }
    const Eigen::Map<const Eigen::VectorXd> r(current.residuals.data(), m);
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    const double gradient_norm = gradient.lpNorm<Eigen::Infinity>();
    if (gradient_norm < options.gradient_tolerance) {
      return finish("CONVERGENCE", "gradient tolerance reached", iteration - 1);
    }
    Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd diagonal = normal.diagonal().cwiseMax(1e-12);
    normal.diagonal() += diagonal / radius;
    const Eigen::VectorXd step = normal.ldlt().solve(-gradient);
    std::vector<double> candidate = *x;
    for (int j = 0; j < n; ++j) candidate[j] += step[j];
    Evaluation next = Evaluate(problem, candidate);
    const double model_decrease = -(gradient.dot(step) + 0.5 * step.dot(jacobian.transpose() *
                                                                        (jacobian * step)));
    const double actual_decrease = current.cost - next.cost;
    const double rho = model_decrease > 0.0 ? actual_decrease / model_decrease : -1.0;
    const double step_norm = step.norm();
    const bool accepted = std::isfinite(next.cost) && rho > 1e-3;
    if (accepted) {
      const double relative = actual_decrease / std::max(current.cost, 1e-300);
      *x = candidate;
      current = next;
      radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
      if (report(iteration, true, current, gradient_norm, step_norm, *x) ==
          ObserverAction::kStop) {
        return finish("USER_STOP", "stopped by an observer", iteration);
      }
      const double x_norm = Eigen::Map<const Eigen::VectorXd>(x->data(), n).norm();
      if (relative < options.function_tolerance) {
        return finish("CONVERGENCE", "function tolerance reached", iteration);
      }
      if (step_norm < options.parameter_tolerance * (x_norm + options.parameter_tolerance)) {
        return finish("CONVERGENCE", "parameter tolerance reached", iteration);
      }
    } else {
      radius *= 0.25;
      if (report(iteration, false, next, gradient_norm, step_norm, *x) ==
          ObserverAction::kStop) {
        return finish("USER_STOP", "stopped by an observer", iteration);
      }
      if (radius < 1e-32) return finish("CONVERGENCE", "trust region collapsed", iteration);
    }
  }
  return finish("NO_CONVERGENCE", "maximum iterations reached", options.max_iterations);
}

}  // namespace viewaware::app
