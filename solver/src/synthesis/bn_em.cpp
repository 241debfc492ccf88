// MAP-EM for one structure of the Bayesian network (§4.1, App. A.2): seeded k-means++
// initialisations, exact E-steps, closed-form MAP M-steps, the best restart reported to the
// observers as one run of stage "em".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "synthesis/bn_internal.h"
#include "synthesis/synthesis_internal.h"

namespace viewaware {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

using bn_internal::Stats;
using synthesis_internal::PreparedData;

double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

int UniformIndex(std::mt19937_64* rng, int n) {
  return std::min(n - 1, static_cast<int>(Uniform01(rng) * n));
}

// k-means++ seeding then a few Lloyd iterations; deterministic for a given generator state.
std::vector<int> KMeans(const std::vector<VectorXd>& points, int k, std::mt19937_64* rng) {
  const int n = static_cast<int>(points.size());
  std::vector<VectorXd> centres;
  centres.push_back(points[UniformIndex(rng, n)]);
  std::vector<double> d2(n);
  while (static_cast<int>(centres.size()) < k) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (const VectorXd& c : centres) best = std::min(best, (points[i] - c).squaredNorm());
      d2[i] = best;
      total += best;
    }
    int pick = UniformIndex(rng, n);
    if (total > 0.0) {
      double u = Uniform01(rng) * total;
      for (int i = 0; i < n; ++i) {
        u -= d2[i];
        if (u <= 0.0 || i == n - 1) {
          pick = i;
          break;
        }
      }
    }
    centres.push_back(points[pick]);
  }
  std::vector<int> labels(n, 0);
  for (int iteration = 0; iteration < 10; ++iteration) {
    for (int i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = (points[i] - centres[c]).squaredNorm();
        if (d < best) best = d, labels[i] = c;
      }
    }
    std::vector<VectorXd> sums(k, VectorXd::Zero(points[0].size()));
    std::vector<int> sizes(k, 0);
    for (int i = 0; i < n; ++i) sums[labels[i]] += points[i], ++sizes[labels[i]];
    for (int c = 0; c < k; ++c) {
      if (sizes[c] > 0) centres[c] = sums[c] / sizes[c];
    }
  }
  return labels;
}

// A hard initial assignment: styles by k-means++ on each type's standardised C_l, then R by
// k-means++ on each observation's (count, style) one-hot signature.
Stats InitialStats(const BnModel& model, const TrainingSet& data, const PreparedData& prepared,
                   std::mt19937_64* rng) {
  const int K = prepared.observations;
  const int types = static_cast<int>(model.type_models.size());
  std::vector<std::vector<int>> style(types, std::vector<int>(K, -1));
  int signature_size = 0;
  for (int l = 0; l < types; ++l) {
    const TypeModel& tm = model.type_models[l];
    signature_size += static_cast<int>(tm.count_values.size()) + model.structure.s[l];
    const std::vector<int>& present = prepared.types[l].present;
    if (model.structure.s[l] == 0 || present.empty()) continue;
    // Standardised; a missing (NaN) entry at the mean.
    const VectorXd inverse_std = tm.prior_variance.cwiseSqrt().cwiseInverse();
    std::vector<VectorXd> points;
    for (int k : present) {
      VectorXd x = (data.observations[k].types[l].geometry - tm.prior_mean).cwiseProduct(inverse_std);
      for (int i = 0; i < x.size(); ++i) x[i] = std::isnan(x[i]) ? 0.0 : x[i];
      points.push_back(x);
    }
    const std::vector<int> labels = KMeans(points, model.structure.s[l], rng);
    for (size_t i = 0; i < present.size(); ++i) style[l][present[i]] = labels[i];
  }
  std::vector<VectorXd> signatures(K, VectorXd::Zero(signature_size));
  for (int k = 0; k < K; ++k) {
    int offset = 0;
    for (int l = 0; l < types; ++l) {
      signatures[k][offset + prepared.types[l].count_index[k]] = 1.0;
      offset += static_cast<int>(model.type_models[l].count_values.size());
      if (style[l][k] >= 0) signatures[k][offset + style[l][k]] = 1.0;
      offset += model.structure.s[l];
    }
  }
  const std::vector<int> r = KMeans(signatures, model.structure.r, rng);
  Stats stats = bn_internal::EmptyStats(model, K);
  for (int k = 0; k < K; ++k) {
    const int v = data.observations[k].viewpoint;
    stats.r[r[k]] += 1.0;
    stats.v[v] += 1.0;
    for (int l = 0; l < types; ++l) {
      stats.count[l](r[k], prepared.types[l].count_index[k]) += 1.0;
      if (style[l][k] < 0) continue;
      stats.style[l][v](r[k], style[l][k]) += 1.0;
      stats.weight[l](k, style[l][k]) = 1.0;
    }
  }
  bn_internal::AccumulateAdjacency(model, prepared, &stats);
  return stats;
}

struct Run {
  BnModel model;
  std::vector<IterationRecord> records;  // objective in cost (negated), terms
  std::vector<double> objective;
  bool converged = false;
  double log_likelihood = 0.0, log_prior = 0.0;
};

Run RunEm(const EmOptions& options, const BnModel& base, const TrainingSet& data,
          const PreparedData& prepared, int restart, bool record) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(restart));
  Run run;
  run.model = base;
  bn_internal::MStep(data, prepared, InitialStats(base, data, prepared, &rng), &run.model);
  BnPosterior posterior;
  Stats stats;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const double ll = bn_internal::EStep(run.model, data, prepared, &stats, record ? &posterior : nullptr);
    const double lp = LogPrior(run.model);
    const double objective = ll + lp;
    run.log_likelihood = ll;
    run.log_prior = lp;
    run.objective.push_back(objective);
    if (record) {
      IterationRecord r;
      r.iteration = iteration;
      r.cost = -objective;
      r.terms = {-ll, -lp};
      r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      r.parameters.assign(run.model.p_r.data(), run.model.p_r.data() + run.model.p_r.size());
      for (int k = 0; k < posterior.log_evidence.size(); ++k) r.residuals.push_back(-posterior.log_evidence[k]);
      if (iteration > 0) r.step_norm = std::abs(objective - run.objective[iteration - 1]);
      run.records.push_back(std::move(r));
    }
    if (!std::isfinite(objective)) break;
    if (iteration > 0 &&
        objective - run.objective[iteration - 1] < options.tolerance * (1.0 + std::abs(objective))) {
      run.converged = true;
      break;
    }
    if (iteration + 1 == options.max_iterations) break;
    bn_internal::MStep(data, prepared, stats, &run.model);
  }
  return run;
}

bool Fail(const std::string& message, EmSummary* summary) {
  summary->solve = SolveSummary();
  summary->solve.termination = Termination::kFailure;
  summary->solve.message = message;
  return false;
}

}  // namespace

bool EmOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = std::string("EmOptions: ") + text;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(tolerance >= 0.0)) return fail("tolerance must be >= 0");
  if (restarts < 1) return fail("restarts must be at least 1");
  if (!(dirichlet_alpha >= 1.0)) return fail("dirichlet_alpha must be >= 1 (a MAP inside the simplex)");
  if (!(mean_prior_weight > 0.0)) return fail("mean_prior_weight must be > 0");
  if (!(covariance_prior_weight > 0.0)) return fail("covariance_prior_weight must be > 0");
  if (!(covariance_prior_scale > 0.0)) return fail("covariance_prior_scale must be > 0");
  return true;
}

bool FitBn(const EmOptions& options, const TrainingSet& data, const BnStructure& structure,
           BnModel* model, EmSummary* summary) {
  std::string why;
  if (!options.IsValid(&why) || !data.IsValid(&why)) return Fail(why, summary);
  const int L = static_cast<int>(data.types.size());
  const int K = static_cast<int>(data.observations.size());
  if (structure.r < 1 || static_cast<int>(structure.s.size()) != L) {
    return Fail("BnStructure: needs |R| >= 1 and one |S_l| per type (" + std::to_string(L) + ")", summary);
  }
  for (int l = 0; l < L; ++l) {
    bool present = false;
    for (const Observation& o : data.observations) present = present || o.types[l].count > 0;
    if (structure.s[l] < 0 || (structure.s[l] == 0) == present) {
      return Fail("BnStructure: " + data.types[l] + ": |S_l| must be >= 1 for a type present in the data, 0 for one never present",
                  summary);
    }
  }
  if (options.covariance == CovarianceModel::kFull) {
    for (const Observation& o : data.observations) {
      for (int l = 0; l < L; ++l) {
        if (o.types[l].geometry.array().isNaN().any()) {
          return Fail(o.source + ": " + data.types[l] + ".geometry: missing (NaN) entries need the diagonal covariance model", summary);
        }
      }
    }
  }
  BnModel base;
  base.structure = structure;
  base.covariance = options.covariance;
  base.dirichlet_alpha = options.dirichlet_alpha;
  base.mean_prior_weight = options.mean_prior_weight;
  base.covariance_prior_weight = options.covariance_prior_weight;
  synthesis_internal::SetValueLists(data, options.covariance_prior_scale, &base);
  const PreparedData prepared = synthesis_internal::Prepare(base, data);

  const auto start = std::chrono::steady_clock::now();
  const bool record = !options.observers.empty();
  Run best;
  *summary = EmSummary();
  for (int restart = 0; restart < options.restarts; ++restart) {
    Run run = RunEm(options, base, data, prepared, restart, record);
    summary->restart_objectives.push_back(run.objective.back());
    summary->iterations_all_restarts += static_cast<int>(run.objective.size());
    if (restart == 0 || run.objective.back() > best.objective.back()) {
      best = std::move(run);
      summary->best_restart = restart;
    }
  }
  *model = best.model;
  summary->log_likelihood = best.log_likelihood;
  summary->log_prior = best.log_prior;
  summary->objective = best.objective;
  SolveSummary& solve = summary->solve;
  solve.iterations = static_cast<int>(best.objective.size());
  solve.initial_cost = -best.objective.front();
  solve.final_cost = -best.objective.back();
  solve.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!std::isfinite(best.objective.back())) {
    solve.termination = Termination::kFailure;
    solve.message = "The objective is not finite: an observation has probability 0.";
  } else {
    solve.termination = best.converged ? Termination::kConvergence : Termination::kNoConvergence;
    solve.message = std::string(best.converged ? "Objective gain below tolerance." : "Maximum number of iterations reached.") +
                    " Best of " + std::to_string(options.restarts) + " restarts: " + std::to_string(summary->best_restart) + ".";
  }
  if (record) {
    // The best restart, replayed as one run (the observers may stop it: kUserStop).
    TraceHeader header;
    header.stage = "em";
    header.source = (options.source.empty() ? std::string("dataset") : options.source) + " [" +
                    structure.ToString(data.types) + "]";
    header.terms = {{"log_likelihood", -1.0}, {"log_prior", -1.0}};
    ParameterBlockInfo p_r{"P(R)", {}};
    for (int r = 0; r < structure.r; ++r) p_r.labels.push_back("R=" + std::to_string(r + 1));
    header.parameter_blocks.push_back(p_r);
    for (int k = 0; k < K; ++k) {
      header.residual_blocks.push_back({k, "log_likelihood", "observation", {data.observations[k].source}});
    }
    NotifyStart(options.observers, header);
    for (const IterationRecord& record : best.records) {
      if (NotifyIteration(options.observers, record) == ObserverAction::kStop) {
        solve.termination = Termination::kUserStop;
        solve.message = "Stopped by an observer.";
        break;
      }
    }
    NotifyFinish(options.observers, solve);
  }
  return solve.IsSolutionUsable();
}

}  // namespace viewaware
