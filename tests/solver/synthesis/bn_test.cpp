// The Bayesian network of §4.1 and its MAP-EM (App. A.2).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/synthesis/synthesis_test_data.h"
#include "viewaware/synthesis.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd Rows(std::initializer_list<std::initializer_list<double>> rows) {
  MatrixXd m(rows.size(), rows.begin()->size());
  int r = 0;
  for (const auto& row : rows) {
    int c = 0;
    for (double value : row) m(r, c++) = value;
    ++r;
  }
  return m;
}

VectorXd Vec(std::initializer_list<double> values) {
  VectorXd v(values.size());
  int i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

// Two types a (always one instance, two styles) and b (0 or 1 instance, one style), |R| = 2,
// one viewpoint, C_l one-dimensional, D_l[b] of a in {0, 1}.
BnModel ToyModel() {
  BnModel m;
  m.types = {"a", "b"};
  m.viewpoints = 1;
  m.structure = {2, {2, 1}};
  m.p_r = Vec({0.6, 0.4});
  m.p_v = Vec({1.0});
  TypeModel a;
  a.count_values = {1};
  a.p_count = Rows({{1.0}, {1.0}});
  a.p_style = {Rows({{0.7, 0.3}, {0.2, 0.8}})};
  a.mean = {Vec({0.0}), Vec({2.0})};
  a.covariance = {Rows({{1.0}}), Rows({{1.0}})};
  a.adjacency_values = {{0}, {0, 1}};
  a.p_adjacency = {Rows({{1.0}, {1.0}}), Rows({{0.5, 0.5}, {0.9, 0.1}})};
  TypeModel b;
  b.count_values = {0, 1};
  b.p_count = Rows({{0.5, 0.5}, {0.9, 0.1}});
  b.p_style = {Rows({{1.0}, {1.0}})};
  b.mean = {Vec({5.0})};
  b.covariance = {Rows({{4.0}})};
  b.adjacency_values = {{1}, {0}};
  b.p_adjacency = {Rows({{1.0}}), Rows({{1.0}})};
  m.type_models = {a, b};
  return m;
}

TypeObservation Present(double c, std::vector<int> adjacency) {
  TypeObservation t;
  t.count = 1;
  t.geometry = Vec({c});
  t.adjacency = std::move(adjacency);
  return t;
}

TrainingSet ToyData() {
  TrainingSet data;
  data.types = {"a", "b"};
  data.viewpoints = 1;
  Observation o1{"one", 0, {Present(0.5, {0, 1}), Present(4.0, {1, 0})}};
  TypeObservation absent;
  absent.adjacency = {0, 0};
  Observation o2{"two", 0, {Present(1.8, {0, 0}), absent}};
  data.observations = {o1, o2};
  return data;
}

double Normal(double x, double mean, double variance) {
  return std::exp(-0.5 * (x - mean) * (x - mean) / variance) / std::sqrt(2.0 * M_PI * variance);
}

TEST_CASE("the E-step is the exact posterior of App. A.2 on a two-image toy") {
  const BnModel model = ToyModel();
  const TrainingSet data = ToyData();
  std::string why;
  REQUIRE_MESSAGE(data.IsValid(&why), why);
  // By hand: P(R, S_a, O_k) summed over nothing else (S_b has one style when present).
  const double p_r[2] = {0.6, 0.4};
  const double p_sa[2][2] = {{0.7, 0.3}, {0.2, 0.8}};
  const double mean_a[2] = {0.0, 2.0};
  const double p_db_given_sa[2][2] = {{0.5, 0.5}, {0.9, 0.1}};  // [style][D_a[b] value]
  const double p_nb[2][2] = {{0.5, 0.5}, {0.9, 0.1}};           // [R][N_b]
  // Image one: a at 0.5 with D_a[b] = 1; b present at 4 (P(C_b) = N(4; 5, 4)).
  double joint1[2][2], joint2[2][2];
  for (int r = 0; r < 2; ++r) {
    for (int s = 0; s < 2; ++s) {
      joint1[r][s] = p_r[r] * p_sa[r][s] * Normal(0.5, mean_a[s], 1.0) * p_db_given_sa[s][1] *
                     p_nb[r][1] * Normal(4.0, 5.0, 4.0);
      joint2[r][s] = p_r[r] * p_sa[r][s] * Normal(1.8, mean_a[s], 1.0) * p_db_given_sa[s][0] *
                     p_nb[r][0];
    }
  }
  const double evidence1 = joint1[0][0] + joint1[0][1] + joint1[1][0] + joint1[1][1];
  const double evidence2 = joint2[0][0] + joint2[0][1] + joint2[1][0] + joint2[1][1];

  const BnPosterior posterior = ComputePosterior(model, data);
  CHECK(posterior.log_evidence[0] == doctest::Approx(std::log(evidence1)).epsilon(1e-12));
  CHECK(posterior.log_evidence[1] == doctest::Approx(std::log(evidence2)).epsilon(1e-12));
  CHECK(LogLikelihood(model, data) == doctest::Approx(std::log(evidence1 * evidence2)).epsilon(1e-12));
  for (int r = 0; r < 2; ++r) {
    CHECK(posterior.r(0, r) == doctest::Approx((joint1[r][0] + joint1[r][1]) / evidence1).epsilon(1e-12));
    CHECK(posterior.r(1, r) == doctest::Approx((joint2[r][0] + joint2[r][1]) / evidence2).epsilon(1e-12));
  }
  for (int s = 0; s < 2; ++s) {
    CHECK(posterior.s[0](0, s + 1) == doctest::Approx((joint1[0][s] + joint1[1][s]) / evidence1).epsilon(1e-12));
    CHECK(posterior.s[0](1, s + 1) == doctest::Approx((joint2[0][s] + joint2[1][s]) / evidence2).epsilon(1e-12));
  }
  CHECK(posterior.s[0](0, 0) == 0.0);
  // b: present in image one (style 1 for sure), absent in image two (S_b = 0 for sure).
  CHECK(posterior.s[1](0, 1) == doctest::Approx(1.0));
  CHECK(posterior.s[1](1, 0) == doctest::Approx(1.0));
  CHECK(posterior.s[1](1, 1) == 0.0);
  // A value no CPT has seen has probability 0.
  TrainingSet unseen = data;
  unseen.observations[1].types[0].count = 2;
  CHECK(std::isinf(ComputePosterior(model, unseen).log_evidence[1]));
}

TEST_CASE("missing geometry entries (NaN) are marginalised out of the diagonal Gaussian") {
  BnModel model = ToyModel();
  TrainingSet data = ToyData();
  const double one_dimensional = LogLikelihood(model, data);
  // A second dimension of a, N(7, 4) in both styles: observed in image one (at 9), missing in
  // image two. The likelihood gains image one's N(9; 7, 4) and nothing else.
  for (VectorXd& mean : model.type_models[0].mean) mean = Vec({mean[0], 7.0});
  for (MatrixXd& covariance : model.type_models[0].covariance) covariance = Rows({{1.0, 0.0}, {0.0, 4.0}});
  data.observations[0].types[0].geometry = Vec({0.5, 9.0});
  data.observations[1].types[0].geometry = Vec({1.8, std::nan("")});
  CHECK(LogLikelihood(model, data) ==
        doctest::Approx(one_dimensional + std::log(Normal(9.0, 7.0, 4.0))).epsilon(1e-12));
  // The full covariance model needs complete vectors.
  EmOptions options;
  options.covariance = CovarianceModel::kFull;
  BnModel fitted;
  EmSummary summary;
  CHECK_FALSE(FitBn(options, data, BnStructure{1, {1, 1}}, &fitted, &summary));
  CHECK(summary.solve.message == "two: a.geometry: missing (NaN) entries need the diagonal covariance model");
  options.covariance = CovarianceModel::kDiagonal;
  CHECK(FitBn(options, data, BnStructure{1, {1, 1}}, &fitted, &summary));
}

TEST_CASE("the default EM options are valid, bad ones say which") {
  std::string why;
  CHECK(EmOptions().IsValid(&why));
  EmOptions options;
  options.dirichlet_ess = 0.0;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "EmOptions: dirichlet_ess must be finite and at least 1e-6 (a MAP inside the simplex)");
  options = EmOptions();
  options.style_pooling = -1.0;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "EmOptions: style_pooling must be finite and >= 0");
}

TEST_CASE("a training set with the wrong shape names the observation and the field") {
  TrainingSet data = ToyData();
  std::string why;
  data.observations[1].types[1].geometry = Vec({1.0});
  CHECK_FALSE(data.IsValid(&why));
  CHECK(why == "two: b.geometry: given for an absent type");
  data = ToyData();
  data.observations[0].viewpoint = 3;
  CHECK_FALSE(data.IsValid(&why));
  CHECK(why == "one: viewpoint: 3 is outside 0..0");
  data = ToyData();
  data.observations[1].types[0].geometry = Vec({1.0, 2.0});
  CHECK_FALSE(data.IsValid(&why));
  CHECK(why == "two: a.geometry: dimension 2, others have 1");
}

TEST_CASE("the MAP objective never decreases over EM iterations on random data") {
  for (CovarianceModel covariance : {CovarianceModel::kDiagonal, CovarianceModel::kFull}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const TrainingSet data = testing::RandomTrainingSet(60, 3, 2, 3, seed);
      EmOptions options;
      options.covariance = covariance;
      options.restarts = 1;
      options.seed = seed;
      options.tolerance = 0.0;
      options.max_iterations = 60;
      BnModel model;
      EmSummary summary;
      CHECK(FitBn(options, data, BnStructure{3, {2, 3, 2}}, &model, &summary));
      REQUIRE(summary.objective.size() >= 2);
      for (size_t i = 1; i < summary.objective.size(); ++i) {
        CHECK_MESSAGE(summary.objective[i] >= summary.objective[i - 1] - 1e-9 * (1.0 + std::abs(summary.objective[i])),
                      "seed ", seed, " iteration ", i);
      }
      // The reported objective is the model's: ln P(O | theta) + ln P(theta).
      CHECK(summary.objective.back() == doctest::Approx(LogLikelihood(model, data) + LogPrior(model)).epsilon(1e-10));
    }
  }
}

TEST_CASE("EM reports its best restart to the observers as one run of stage em") {
  const TrainingSet data = testing::RandomTrainingSet(40, 2, 1, 2, 7);
  TraceRecorder recorder;
  EmOptions options;
  options.observers = {&recorder};
  options.source = "random";
  BnModel model;
  EmSummary summary;
  REQUIRE(FitBn(options, data, BnStructure{2, {2, 1}}, &model, &summary));
  const Trace& trace = recorder.trace();
  CHECK(trace.header.stage == "em");
  CHECK(trace.header.source == "random [R=2 t0=2 t1=1]");
  REQUIRE(trace.header.terms.size() == 2);
  CHECK(trace.header.terms[0].name == "log_likelihood");
  CHECK(trace.header.terms[0].weight == -1.0);
  REQUIRE(trace.iterations.size() == summary.objective.size());
  CHECK(trace.iterations.back().cost == doctest::Approx(-summary.objective.back()));
  CHECK(trace.iterations.back().terms[0] == doctest::Approx(-summary.log_likelihood));
  CHECK(trace.iterations.back().residuals.size() == 40);
  CHECK(trace.summary.termination == Termination::kConvergence);
  // Deterministic: the same seed gives the same fit.
  BnModel again;
  EmSummary again_summary;
  options.observers.clear();
  FitBn(options, data, BnStructure{2, {2, 1}}, &again, &again_summary);
  CHECK(again_summary.objective == summary.objective);
  CHECK(summary.restart_objectives.size() == 4);
}

// Three families R, each with its own style of a (well separated) and of b (style in entry 0
// only, 3 sd apart; entries 1-6 the same noise for every style), as the demo lamps' base and
// pole.
BnModel FamiliesModel() {
  BnModel m;
  m.types = {"a", "b"};
  m.viewpoints = 1;
  m.structure = {3, {3, 3}};
  m.p_r = Vec({1.0 / 3, 1.0 / 3, 1.0 / 3});
  m.p_v = Vec({1.0});
  const MatrixXd own_style = Rows({{0.96, 0.02, 0.02}, {0.02, 0.96, 0.02}, {0.02, 0.02, 0.96}});
  TypeModel a;
  a.count_values = {1};
  a.p_count = Rows({{1.0}, {1.0}, {1.0}});
  a.p_style = {own_style};
  a.mean = {Vec({0.0, 0.0}), Vec({10.0, 10.0}), Vec({20.0, 20.0})};
  a.covariance.assign(3, MatrixXd::Identity(2, 2));
  a.adjacency_values = {{0}, {0}};
  a.p_adjacency.assign(2, MatrixXd::Ones(3, 1));
  TypeModel b = a;
  b.mean.assign(3, VectorXd::Zero(7));
  for (int s = 0; s < 3; ++s) b.mean[s][0] = 0.9 * s;
  VectorXd variance = VectorXd::Ones(7);
  variance[0] = 0.09;
  b.covariance.assign(3, variance.asDiagonal());
  m.type_models = {a, b};
  return m;
}

TEST_CASE("cold restarts find the families whose styles one type's C_l barely separates (families first)") {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const TrainingSet data = testing::SampleTrainingSet(FamiliesModel(), 120, seed);
    // The oracle start: R and both styles from a's nearest mean (a separates the families).
    BnAssignment oracle;
    oracle.s.assign(2, {});
    for (const Observation& o : data.observations) {
      const int r = static_cast<int>(std::lround(std::clamp(o.types[0].geometry[0] / 10.0, 0.0, 2.0)));
      oracle.r.push_back(r);
      oracle.s[0].push_back(r);
      oracle.s[1].push_back(r);
    }
    EmOptions options;
    options.seed = seed;
    options.restarts = 1;
    options.start = &oracle;
    BnModel model;
    EmSummary from_oracle, cold;
    REQUIRE(FitBn(options, data, FamiliesModel().structure, &model, &from_oracle));
    options.start = nullptr;
    options.restarts = 4;
    REQUIRE(FitBn(options, data, FamiliesModel().structure, &model, &cold));
    if (cold.log_likelihood > from_oracle.log_likelihood - 0.5) ++found;
    else MESSAGE("seed ", seed, ": cold ", cold.log_likelihood, " < from the oracle ", from_oracle.log_likelihood);
  }
  CHECK(found == 5);
}

TEST_CASE("a restart that cannot reach the J to beat is abandoned after three iterations, with no target none is") {
  const TrainingSet data = testing::RandomTrainingSet(80, 3, 2, 3, 3);
  const BnStructure structure{3, {2, 3, 2}};
  EmOptions options;
  options.tolerance = 0.0;  // else a restart may converge before it is judged
  BnModel model;
  EmSummary full;
  REQUIRE(FitBn(options, data, structure, &model, &full));
  CHECK(full.abandoned_restarts == 0);
  CHECK(full.iterations_all_restarts == 4 * options.max_iterations);
  // A J no fit of this structure reaches: every restart stops at iteration 3 (4 E-steps).
  options.target_bic = BicScore(full.log_likelihood, FreeParameterCount(model), 80) + 1e6;
  EmSummary abandoned;
  REQUIRE(FitBn(options, data, structure, &model, &abandoned));
  CHECK(abandoned.abandoned_restarts == 4);
  CHECK(abandoned.iterations_all_restarts == 4 * 4);
  CHECK(abandoned.solve.termination == Termination::kNoConvergence);
  CHECK(abandoned.solve.message.rfind("Abandoned: ln P(O|theta) cannot reach the J to beat. Best of 4 restarts: ", 0) == 0);
  CHECK(abandoned.solve.message.find("(4 abandoned).") != std::string::npos);
  CHECK(abandoned.log_likelihood < full.log_likelihood);
  // A J already reached: no restart can be written off against it, but a later one that
  // stays far below the best earlier restart can.
  options.target_bic = -1e9;
  EmSummary reachable;
  REQUIRE(FitBn(options, data, structure, &model, &reachable));
  CHECK(reachable.log_likelihood == doctest::Approx(full.log_likelihood).epsilon(1e-12));
  options.abandon_margin = std::numeric_limits<double>::infinity();
  options.target_bic = BicScore(full.log_likelihood, FreeParameterCount(model), 80) + 1e6;
  EmSummary never;
  REQUIRE(FitBn(options, data, structure, &model, &never));
  CHECK(never.abandoned_restarts == 0);
  CHECK(never.objective == full.objective);
  options.abandon_margin = -1.0;
  std::string why;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "EmOptions: abandon_margin must be >= 0 (infinity: never abandon)");
}

TEST_CASE("the free-parameter count of a small structure, counted by hand") {
  BnModel model = ToyModel();
  model.viewpoints = 2;
  // P(R) 1, P(V) 1;
  // a: P(N_a|R) 2 x 0; P(S_a|R,V) 2 x 2 x 1 = 4; C (mean + variance) 2 x 2 = 4; D: (1-1) + (2-1) per style = 2.
  // b: P(N_b|R) 2 x 1 = 2; P(S_b|R,V) 0; C 1 x 2 = 2; D 0.
  CHECK(FreeParameterCount(model) == 1 + 1 + (0 + 4 + 4 + 2) + (2 + 0 + 2 + 0));
  // Full covariance in 3 dimensions: 3 + 6 per style.
  model.covariance = CovarianceModel::kFull;
  model.type_models[0].mean = {Vec({0.0, 0.0, 0.0}), Vec({1.0, 1.0, 1.0})};
  CHECK(FreeParameterCount(model) == 1 + 1 + (0 + 4 + 2 * (3 + 6) + 2) + (2 + 0 + 2 + 0));
}

// Two families, each with its own style of both types and the same component counts, 10
// images of each in each of two viewpoints; geometry 0 (style 0) or 10 (style 1), the same
// offsets in every cell, so that renumbering the families in viewpoint 1 maps the data onto
// itself.
TrainingSet TwoViewFamilies() {
  TrainingSet data;
  data.types = {"a", "b"};
  data.viewpoints = 2;
  for (int v = 0; v < 2; ++v) {
    for (int family = 0; family < 2; ++family) {
      for (int i = 0; i < 10; ++i) {
        Observation o;
        o.source = "v" + std::to_string(v) + "_f" + std::to_string(family) + "_" + std::to_string(i);
        o.viewpoint = v;
        for (int l = 0; l < 2; ++l) {
          TypeObservation t;
          t.count = 1;
          t.geometry = Vec({10.0 * family + 0.2 * (i - 4.5) + 0.1 * l});
          t.adjacency.assign(2, 0);
          o.types.push_back(t);
        }
        data.observations.push_back(o);
      }
    }
  }
  return data;
}

TEST_CASE("style pooling ties an R value to one family across viewpoints, which independent rows cannot tell") {
  const TrainingSet data = TwoViewFamilies();
  BnAssignment consistent, renumbered;
  for (const Observation& o : data.observations) {
    const int family = o.types[0].geometry[0] > 5.0 ? 1 : 0;
    consistent.r.push_back(family);
    renumbered.r.push_back(o.viewpoint == 1 ? 1 - family : family);
  }
  consistent.s.assign(2, consistent.r);
  renumbered.s = consistent.s;  // the styles stay; only R's numbering changes in viewpoint 1
  auto objective = [&](double pooling, const BnAssignment& start) {
    EmOptions options;
    options.restarts = 1;
    options.style_pooling = pooling;
    options.start = &start;
    BnModel model;
    EmSummary summary;
    REQUIRE(FitBn(options, data, BnStructure{2, {2, 2}}, &model, &summary));
    return summary.objective.back();
  };
  // Independent rows (the paper's CPT with a per-row prior): the same optimum either way.
  CHECK(objective(0.0, consistent) == doctest::Approx(objective(0.0, renumbered)).epsilon(1e-9));
  // Pooled: one numbering across viewpoints is worth several nats.
  const double gain = objective(2.0, consistent) - objective(2.0, renumbered);
  MESSAGE("pooling: consistent numbering ahead by ", gain, " nats");
  CHECK(gain > 3.0);
}

TEST_CASE("the BDeu prior spreads dirichlet_ess pseudo-observations over a CPT's cells (by hand)") {
  // P(V) from 30 images in viewpoint 0 and 10 in viewpoint 1: (n_v + ess / |V|) / (K + ess).
  TrainingSet data = TwoViewFamilies();
  for (int k = 0; k < 10; ++k) data.observations[20 + k].viewpoint = 0;
  EmOptions options;
  options.restarts = 1;
  options.dirichlet_ess = 3.0;
  BnModel model;
  EmSummary summary;
  REQUIRE(FitBn(options, data, BnStructure{1, {2, 2}}, &model, &summary));
  CHECK(model.p_v[0] == doctest::Approx((30.0 + 1.5) / (40.0 + 3.0)).epsilon(1e-12));
  // Per-row add-one smoothing (format 1) gave (30 + 1) / (40 + 2).
  CHECK(model.p_v[0] != doctest::Approx(31.0 / 42.0).epsilon(1e-6));
}

}  // namespace
}  // namespace viewaware
