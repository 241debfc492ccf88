// MAP-EM for one structure of the Bayesian network (§4.1, App. A.2): seeded k-means++
// initialisations, exact E-steps, closed-form MAP M-steps, the best restart reported to the
// observers as one run of stage "em".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "synthesis/bn_internal.h"
#include "synthesis/synthesis_internal.h"

namespace viewaware {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

using bn_internal::Stats;
using synthesis_internal::PreparedData;

constexpr int kSeedings = 8;  // k-means++ seedings per initial clustering

double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

int UniformIndex(std::mt19937_64* rng, int n) {
  return std::min(n - 1, static_cast<int>(Uniform01(rng) * n));
}

// k-means++ seeding then at most 10 Lloyd iterations; deterministic for a given generator
// state. `sse`, if given, receives the sum of squared distances to the final centres.
// Linear in the points: each seeding round only measures the newest centre (the nearest of
// all is their running minimum), and Lloyd stops once no label changes (the centres, means
// of the same members, are then the same to the bit, and so would every later pass be).
std::vector<int> KMeans(const std::vector<VectorXd>& points, int k, std::mt19937_64* rng,
                        double* sse = nullptr) {
  const int n = static_cast<int>(points.size());
  std::vector<VectorXd> centres;
  centres.push_back(points[UniformIndex(rng, n)]);
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  while (static_cast<int>(centres.size()) < k) {
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], (points[i] - centres.back()).squaredNorm());
      total += d2[i];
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
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      int nearest = 0;
      for (int c = 0; c < k; ++c) {
        const double d = (points[i] - centres[c]).squaredNorm();
        if (d < best) best = d, nearest = c;
      }
      changed = changed || nearest != labels[i];
      labels[i] = nearest;
    }
    if (iteration > 0 && !changed) break;
    std::vector<VectorXd> sums(k, VectorXd::Zero(points[0].size()));
    std::vector<int> sizes(k, 0);
    for (int i = 0; i < n; ++i) sums[labels[i]] += points[i], ++sizes[labels[i]];
    for (int c = 0; c < k; ++c) {
      if (sizes[c] > 0) centres[c] = sums[c] / sizes[c];
    }
  }
  if (sse) {
    *sse = 0.0;
    for (int i = 0; i < n; ++i) *sse += (points[i] - centres[labels[i]]).squaredNorm();
  }
  return labels;
}

// The best (least squared error) of several k-means++ seedings: a single seeding often puts
// two centres in one of a few well-separated groups.
std::vector<int> BestKMeans(const std::vector<VectorXd>& points, int k, int seedings, std::mt19937_64* rng) {
  std::vector<int> best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int i = 0; i < seedings; ++i) {
    double sse = 0.0;
    std::vector<int> labels = KMeans(points, k, rng, &sse);
    if (sse < best_sse) best_sse = sse, best = std::move(labels);
  }
  return best;
}

// One type's C_l standardised by its prior (NaN entries at the mean, 0), optionally only the
// proxy size (the first three entries).
VectorXd StandardisedGeometry(const TypeModel& tm, const VectorXd& geometry, bool sizes_only) {
  VectorXd x = (geometry - tm.prior_mean).cwiseQuotient(tm.prior_variance.cwiseSqrt());
  for (int i = 0; i < x.size(); ++i) x[i] = std::isnan(x[i]) ? 0.0 : x[i];
  return sizes_only ? VectorXd(x.head(std::min<Eigen::Index>(3, x.size()))) : x;
}

// Each observation's (count, style) one-hot signature, the points R is clustered on.
std::vector<VectorXd> Signatures(const BnModel& model, const PreparedData& prepared,
                                 const std::vector<std::vector<int>>& styles) {
  const int K = prepared.observations;
  const int types = static_cast<int>(model.type_models.size());
  int size = 0;
  for (int l = 0; l < types; ++l) size += static_cast<int>(model.type_models[l].count_values.size()) + model.structure.s[l];
  std::vector<VectorXd> signatures(K, VectorXd::Zero(size));
  for (int k = 0; k < K; ++k) {
    int offset = 0;
    for (int l = 0; l < types; ++l) {
      signatures[k][offset + prepared.types[l].count_index[k]] = 1.0;
      offset += static_cast<int>(model.type_models[l].count_values.size());
      if (styles[l][k] >= 0) signatures[k][offset + styles[l][k]] = 1.0;
      offset += model.structure.s[l];
    }
  }
  return signatures;
}

// Cold labels: styles by k-means++ on each type's standardised C_l, then R by k-means++ on
// the signatures. With `sizes_only`, the styles' k-means sees only the proxy size, observed
// in every image: the PDM block is observed only in the image's own viewpoint cluster, and
// for thin parts (poles, legs) its weights vary more within a style than between styles, so
// on all entries k-means may split on them. EM then uses every entry.
BnAssignment ColdLabels(const BnModel& model, const TrainingSet& data, const PreparedData& prepared,
                  bool sizes_only, std::mt19937_64* rng) {
  const int K = prepared.observations;
  const int types = static_cast<int>(model.type_models.size());
  BnAssignment labels;
  labels.s.assign(types, std::vector<int>(K, -1));
  for (int l = 0; l < types; ++l) {
    const std::vector<int>& present = prepared.types[l].present;
    if (model.structure.s[l] == 0 || present.empty()) continue;
    std::vector<VectorXd> points;
    for (int k : present) {
      points.push_back(StandardisedGeometry(model.type_models[l], data.observations[k].types[l].geometry, sizes_only));
    }
    const std::vector<int> style = BestKMeans(points, model.structure.s[l], kSeedings, rng);
    for (size_t i = 0; i < present.size(); ++i) labels.s[l][present[i]] = style[i];
  }
  labels.r = BestKMeans(Signatures(model, prepared, labels.s), model.structure.r, kSeedings, rng);
  return labels;
}

// Splits value `value` of `labels` (size `values`) in two by 2-means on its members' points:
// the second half becomes value `values`. False when it has fewer than two members.
bool SplitValue(const std::vector<VectorXd>& points, int value, int values, std::vector<int>* labels,
                std::mt19937_64* rng) {
  std::vector<int> members;
  for (size_t i = 0; i < labels->size(); ++i) {
    if ((*labels)[i] == value) members.push_back(static_cast<int>(i));
  }
  if (members.size() < 2) return false;
  std::vector<VectorXd> member_points;
  for (int i : members) member_points.push_back(points[i]);
  const std::vector<int> halves = BestKMeans(member_points, 2, kSeedings, rng);
  for (size_t m = 0; m < members.size(); ++m) {
    if (halves[m] == 1) (*labels)[members[m]] = values;
  }
  return true;
}

// The values of `labels` (0 .. values - 1) by their number of members, most first.
std::vector<int> ValuesBySize(const std::vector<int>& labels, int values) {
  std::vector<int> size(values, 0), order(values);
  for (int label : labels) {
    if (label >= 0) ++size[label];
  }
  for (int v = 0; v < values; ++v) order[v] = v;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  return order;
}

// Families first, then their styles: every type's styles re-derived from the R labels of
// `labels` (the cold ones: k-means per type, R on the signatures of all types at once). Each
// R value's members of type l are one style when there are |S_l| such groups; more groups
// are merged by k-means on their mean C_l, fewer are completed by splitting the largest in
// two (2-means). A family determines most of its part styles, and R, voted on by every type,
// is surer than the styles of a thin part whose k-means splits on noise (the demo lamps'
// pole and shade: within a style their PDM weights vary more than between styles).
void StylesFromFamilies(const BnModel& model, const TrainingSet& data, const PreparedData& prepared,
                        BnAssignment* labels, std::mt19937_64* rng) {
  const int types = static_cast<int>(model.type_models.size());
  for (int l = 0; l < types; ++l) {
    const int styles = model.structure.s[l];
    const std::vector<int>& present = prepared.types[l].present;
    if (styles == 0 || present.empty()) continue;
    std::vector<VectorXd> points(data.observations.size());
    for (int k : present) points[k] = StandardisedGeometry(model.type_models[l], data.observations[k].types[l].geometry, false);
    // The R values among the present observations, numbered 0..groups-1.
    std::vector<int> group_of(model.structure.r, -1);
    int groups = 0;
    for (int k : present) {
      if (group_of[labels->r[k]] < 0) group_of[labels->r[k]] = groups++;
    }
    std::vector<int>& style = labels->s[l];
    for (int k : present) style[k] = group_of[labels->r[k]];
    if (groups > styles) {
      std::vector<VectorXd> means(groups, VectorXd::Zero(points[present.front()].size()));
      std::vector<int> sizes(groups, 0);
      for (int k : present) means[style[k]] += points[k], ++sizes[style[k]];
      for (int g = 0; g < groups; ++g) means[g] /= sizes[g];
      const std::vector<int> merged = BestKMeans(means, styles, kSeedings, rng);
      for (int k : present) style[k] = merged[style[k]];
      continue;
    }
    std::vector<int> present_labels;
    for (int k : present) present_labels.push_back(style[k]);
    std::vector<VectorXd> present_points;
    for (int k : present) present_points.push_back(points[k]);
    for (int values = groups; values < styles; ++values) {
      bool split = false;
      for (int v : ValuesBySize(present_labels, values)) {
        if ((split = SplitValue(present_points, v, values, &present_labels, rng))) break;
      }
      if (!split) break;
    }
    for (size_t i = 0; i < present.size(); ++i) style[present[i]] = present_labels[i];
  }
}

// Warm labels for `model`'s structure from a fitted parent with one value fewer of R or of
// one S_l: the parent's most probable labels, with its `rank`-th largest value of that
// variable split in two (2-means on the R signatures, or on the type's standardised C_l).
// Empty when the structures are not parent and child, or the value cannot be split.
std::optional<BnAssignment> SplitLabels(const BnModel& model, const BnModel& parent, const TrainingSet& data,
                                  const PreparedData& prepared, int rank, bool sizes_only, std::mt19937_64* rng) {
  const BnStructure& child = model.structure;
  const BnStructure& from = parent.structure;
  if (from.s.size() != child.s.size()) return std::nullopt;
  int grown = -2;  // -1: R; l: S_l
  for (size_t l = 0; l < child.s.size(); ++l) {
    if (child.s[l] == from.s[l]) continue;
    if (child.s[l] != from.s[l] + 1 || grown != -2 || from.s[l] == 0) return std::nullopt;
    grown = static_cast<int>(l);
  }
  if (child.r == from.r + 1 && grown == -2) {
    grown = -1;
  } else if (child.r != from.r || grown == -2) {
    return std::nullopt;
  }
  BnAssignment labels = MapAssignment(parent, data);
  std::vector<int>* split = grown < 0 ? &labels.r : &labels.s[grown];
  const int values = grown < 0 ? from.r : from.s[grown];
  std::vector<VectorXd> points;
  if (grown < 0) {
    points = Signatures(parent, prepared, labels.s);
  } else {
    points.resize(data.observations.size());
    for (int k : prepared.types[grown].present) {
      points[k] = StandardisedGeometry(model.type_models[grown], data.observations[k].types[grown].geometry, sizes_only);
    }
  }
  const std::vector<int> order = ValuesBySize(*split, values);
  for (int i = rank; i < values; ++i) {
    if (SplitValue(points, order[i], values, split, rng)) return labels;
  }
  return std::nullopt;
}

// The statistics of a hard assignment (what the first M-step starts from).
Stats LabelStats(const BnModel& model, const TrainingSet& data, const PreparedData& prepared, const BnAssignment& labels) {
  const int K = prepared.observations;
  const int types = static_cast<int>(model.type_models.size());
  Stats stats = bn_internal::EmptyStats(model, K);
  for (int k = 0; k < K; ++k) {
    const int v = data.observations[k].viewpoint;
    const int r = labels.r[k];
    stats.r[r] += 1.0;
    stats.v[v] += 1.0;
    for (int l = 0; l < types; ++l) {
      stats.count[l](r, prepared.types[l].count_index[k]) += 1.0;
      const int style = labels.s[l][k];
      if (style < 0) continue;
      stats.style[l][v](r, style) += 1.0;
      stats.weight[l](k, style) = 1.0;
    }
  }
  bn_internal::AccumulateAdjacency(model, prepared, &stats);
  return stats;
}

struct Run {
  BnModel model;
  std::vector<IterationRecord> records;  // objective in cost (negated), terms
  std::vector<double> objective;
  bool converged = false, abandoned = false, stopped = false;
  double log_likelihood = 0.0, log_prior = 0.0;
};

// EmOptions::target_bic: from this iteration on, a restart may be abandoned, its reach
// judged by its largest gain of the last kGainWindow iterations.
constexpr int kAbandonFrom = 3;
constexpr int kGainWindow = 10;

// What the restart could still reach within its iteration budget: ln P(O | theta) plus its
// largest recent objective gain for every iteration left (see EmOptions::target_bic).
double Reach(const EmOptions& options, const Run& run) {
  const int iteration = static_cast<int>(run.objective.size()) - 1;
  double gain = 0.0;
  for (int j = std::max(1, iteration - kGainWindow + 1); j <= iteration; ++j) {
    gain = std::max(gain, run.objective[j] - run.objective[j - 1]);
  }
  return run.log_likelihood + gain * (options.max_iterations - 1 - iteration);
}

// `floor`: the ln P(O | theta) the restart must be able to reach not to be abandoned (-inf:
// never abandoned).
Run RunEm(const EmOptions& options, const BnModel& base, const TrainingSet& data,
          const PreparedData& prepared, const BnAssignment& initial, bool record, double floor) {
  const auto start = std::chrono::steady_clock::now();
  Run run;
  run.model = base;
  bn_internal::MStep(data, prepared, LabelStats(base, data, prepared, initial), &run.model);
  BnPosterior posterior;
  Stats stats;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (options.stop_requested && options.stop_requested()) {
      run.stopped = true;
      break;
    }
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
    if (iteration >= kAbandonFrom && Reach(options, run) < floor - options.abandon_margin) {
      run.abandoned = true;
      break;
    }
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

BnAssignment MapAssignment(const BnModel& model, const TrainingSet& data) {
  const BnPosterior posterior = ComputePosterior(model, data);
  const int K = static_cast<int>(data.observations.size());
  BnAssignment labels;
  labels.r.resize(K);
  labels.s.assign(posterior.s.size(), std::vector<int>(K, -1));
  for (int k = 0; k < K; ++k) {
    Eigen::Index best = 0;
    posterior.r.row(k).maxCoeff(&best);
    labels.r[k] = static_cast<int>(best);
    for (size_t l = 0; l < posterior.s.size(); ++l) {
      if (data.observations[k].types[l].count == 0) continue;
      posterior.s[l].row(k).tail(posterior.s[l].cols() - 1).maxCoeff(&best);
      labels.s[l][k] = static_cast<int>(best);
    }
  }
  return labels;
}

bool EmOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = std::string("EmOptions: ") + text;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(tolerance >= 0.0)) return fail("tolerance must be >= 0");
  if (restarts < 1) return fail("restarts must be at least 1");
  // At least 1e-6: far below, 1 + ess / (q r) rounds to 1 and a cell's MAP can be exactly 0.
  if (!(dirichlet_ess >= 1e-6) || std::isinf(dirichlet_ess)) return fail("dirichlet_ess must be finite and at least 1e-6 (a MAP inside the simplex)");
  if (!(style_pooling >= 0.0) || std::isinf(style_pooling)) return fail("style_pooling must be finite and >= 0");
  if (!(mean_prior_weight > 0.0)) return fail("mean_prior_weight must be > 0");
  if (!(covariance_prior_weight > 0.0)) return fail("covariance_prior_weight must be > 0");
  if (!(covariance_prior_scale > 0.0)) return fail("covariance_prior_scale must be > 0");
  if (std::isnan(target_bic)) return fail("target_bic must not be NaN (-inf: none)");
  if (!(abandon_margin >= 0.0)) return fail("abandon_margin must be >= 0 (infinity: never abandon)");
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
  if (options.start) {
    const BnAssignment& a = *options.start;
    bool valid = static_cast<int>(a.r.size()) == K && static_cast<int>(a.s.size()) == L;
    for (int k = 0; valid && k < K; ++k) valid = a.r[k] >= 0 && a.r[k] < structure.r;
    for (int l = 0; valid && l < L; ++l) {
      valid = static_cast<int>(a.s[l].size()) == K;
      for (int k = 0; valid && k < K; ++k) {
        const bool absent = data.observations[k].types[l].count == 0;
        valid = absent ? a.s[l][k] == -1 : a.s[l][k] >= 0 && a.s[l][k] < structure.s[l];
      }
    }
    if (!valid) {
      return Fail("EmOptions.start: needs one R value in 0..|R|-1 per observation and, per type, one style in 0..|S_l|-1 per observation with it (-1 without)",
                  summary);
    }
  }
  BnModel base;
  base.structure = structure;
  base.covariance = options.covariance;
  base.dirichlet_ess = options.dirichlet_ess;
  base.style_pooling = options.style_pooling;
  base.mean_prior_weight = options.mean_prior_weight;
  base.covariance_prior_weight = options.covariance_prior_weight;
  synthesis_internal::SetValueLists(data, options.covariance_prior_scale, &base);
  const PreparedData prepared = synthesis_internal::Prepare(base, data);

  const auto start = std::chrono::steady_clock::now();
  const bool record = !options.observers.empty();
  // The ln P(O | theta) that reaches J = target_bic.
  const double target_log_likelihood =
      options.target_bic + 0.5 * FreeParameterCount(base) * std::log(static_cast<double>(K));
  Run best;
  *summary = EmSummary();
  for (int restart = 0; restart < options.restarts; ++restart) {
    // Restart i: generator seed + i. The even ones start cold, from k-means on the proxy
    // sizes (i = 0, 4, ...), or families first (i = 2, 6, ...): R from the cold labels on all
    // of C_l, then every type's styles from R (StylesFromFamilies); the odd ones, given a fitted
    // parent structure, from its labels with its largest (i = 1), second largest (i = 3) ...
    // value of the grown variable split in two, else cold as well. Restart 0 starts from
    // options.start when given.
    std::mt19937_64 rng(options.seed + static_cast<std::uint64_t>(restart));
    const bool sizes_only = restart % 4 < 2;
    std::optional<BnAssignment> initial;
    if (options.start && restart == 0) {
      initial = *options.start;
    } else if (options.warm_start && restart % 2 == 1) {
      initial = SplitLabels(base, *options.warm_start, data, prepared, restart / 2, sizes_only, &rng);
    }
    if (!initial) {
      initial = ColdLabels(base, data, prepared, sizes_only, &rng);
      if (restart % 4 == 2) StylesFromFamilies(base, data, prepared, &*initial, &rng);
    }
    const double floor = restart == 0 ? target_log_likelihood : std::max(target_log_likelihood, best.log_likelihood);
    Run run = RunEm(options, base, data, prepared, *initial, record, floor);
    if (run.stopped) {
      *summary = EmSummary();
      summary->solve.termination = Termination::kUserStop;
      summary->solve.message = "Stopped on request (EmOptions::stop_requested) in restart " +
                               std::to_string(restart) + ".";
      summary->solve.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return false;
    }
    summary->abandoned_restarts += run.abandoned ? 1 : 0;
    summary->restart_objectives.push_back(run.objective.back());
    summary->iterations_all_restarts += static_cast<int>(run.objective.size());
    // EM climbs the MAP objective within a restart; among restarts we keep the highest
    // ln P(O | theta), the term J compares. The prior's density rewards small variances
    // (-(a0 + 1) ln sigma^2 per style and dimension), and by the objective a restart that
    // shrank a few styles onto a handful of images won: on the demo lamps one with 22 nats
    // less likelihood, by 8 nats more prior.
    if (restart == 0 || run.log_likelihood > best.log_likelihood) {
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
    solve.message = best.converged  ? "Objective gain below tolerance."
                    : best.abandoned ? "Abandoned: ln P(O|theta) cannot reach the J to beat."
                                     : "Maximum number of iterations reached.";
    solve.message += " Best of " + std::to_string(options.restarts) + " restarts: " + std::to_string(summary->best_restart) +
                     (summary->abandoned_restarts > 0 ? " (" + std::to_string(summary->abandoned_restarts) + " abandoned)." : ".");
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
