// The BIC structure search of §4.1.
#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "solver/synthesis/synthesis_test_data.h"
#include "viewaware/synthesis.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

MatrixXd Row2(double a, double b, double c, double d) {
  MatrixXd m(2, 2);
  m << a, b, c, d;
  return m;
}

TypeModel Type(std::vector<int> counts, MatrixXd p_count, MatrixXd p_style,
               std::vector<VectorXd> means, int types) {
  TypeModel t;
  t.count_values = std::move(counts);
  t.p_count = std::move(p_count);
  t.p_style = {p_style, p_style};  // the same in both viewpoints
  t.mean = std::move(means);
  for (size_t s = 0; s < t.mean.size(); ++s) t.covariance.push_back(MatrixXd::Identity(2, 2));
  t.adjacency_values.assign(types, {0});
  t.p_adjacency.assign(types, MatrixXd::Ones(static_cast<int>(t.mean.size()), 1));
  return t;
}

// A chair-like network: |R| = 2 (four-legged with a back / stool-like), |V| = 2; the seat
// has 2 styles, the back 1 (mostly absent in R = 2), the legs 2 styles and 2 or 4 of them.
BnModel TrueModel() {
  BnModel m;
  m.types = {"seat", "back", "leg"};
  m.viewpoints = 2;
  m.structure = {2, {2, 1, 2}};
  m.p_r = Vector2d(0.55, 0.45);
  m.p_v = Vector2d(0.5, 0.5);
  m.type_models = {
      Type({1}, MatrixXd::Ones(2, 1), Row2(0.85, 0.15, 0.15, 0.85), {Vector2d(0, 0), Vector2d(4, 0)}, 3),
      Type({0, 1}, Row2(0.05, 0.95, 0.9, 0.1), MatrixXd::Ones(2, 1), {Vector2d(0, 3)}, 3),
      Type({2, 4}, Row2(0.9, 0.1, 0.1, 0.9), Row2(0.9, 0.1, 0.1, 0.9), {Vector2d(0, 0), Vector2d(0, 5)}, 3)};
  return m;
}

TEST_CASE("the default structure search options are valid") {
  std::string why;
  CHECK(StructureSearchOptions().IsValid(&why));
  StructureSearchOptions options;
  options.max_r = 0;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "StructureSearchOptions: max_r, max_styles and threads must be at least 1");
}

TEST_CASE("BIC recovers the true domain sizes of a known network in at least 90 % of 20 seeds") {
  const BnModel truth = TrueModel();
  int recovered = 0;
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const TrainingSet data = testing::SampleTrainingSet(truth, 100, seed);
    StructureSearchOptions options;
    options.em.seed = seed;
    BnModel model;
    StructureSearchSummary summary;
    REQUIRE(SearchStructure(options, data, &model, &summary));
    const BnStructure& chosen = summary.candidates[summary.chosen].structure;
    if (chosen == truth.structure) ++recovered;
    else MESSAGE("seed ", seed, ": chose ", chosen.ToString(data.types));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("BIC recovery: %d / 20 seeds (%.2f s)\n", recovered, seconds);
  CHECK(recovered >= 18);
}

TEST_CASE("abandoning candidates that cannot beat the current J keeps the search's choice and costs fewer E-steps") {
  // 400 observations: the larger K, the slower EM crawls on over-parameterised candidates.
  const TrainingSet data = testing::SampleTrainingSet(TrueModel(), 400, 9);
  auto search = [&](double margin, StructureSearchSummary* summary) {
    StructureSearchOptions options;
    options.em.abandon_margin = margin;
    BnModel model;
    REQUIRE(SearchStructure(options, data, &model, summary));
    int iterations = 0;
    for (const StructureCandidate& c : summary->candidates) iterations += c.iterations_all_restarts;
    return iterations;
  };
  StructureSearchSummary full, pruned;
  const int full_iterations = search(std::numeric_limits<double>::infinity(), &full);
  const int pruned_iterations = search(EmOptions().abandon_margin, &pruned);
  const StructureCandidate& chosen = pruned.candidates[pruned.chosen];
  CHECK(chosen.structure == full.candidates[full.chosen].structure);
  CHECK(chosen.structure == TrueModel().structure);
  CHECK(chosen.bic == doctest::Approx(full.candidates[full.chosen].bic).epsilon(1e-9));
  int abandoned = 0;
  for (const StructureCandidate& c : pruned.candidates) {
    if (c.solve.message.rfind("Abandoned", 0) == 0) {
      ++abandoned;
      CHECK(c.bic < chosen.bic);
    }
  }
  CHECK(abandoned > 0);
  std::printf("abandoning: %d -> %d E-steps, %d of %zu candidates abandoned\n", full_iterations, pruned_iterations,
              abandoned, pruned.candidates.size());
  CHECK(pruned_iterations < full_iterations);
}

TEST_CASE("the search evaluates single increments greedily and reports every candidate as one em run") {
  const TrainingSet data = testing::SampleTrainingSet(TrueModel(), 150, 3);
  TraceRecorder recorder;
  struct Counter : SolverObserver {
    int runs = 0;
    std::vector<std::string> sources;
    void OnStart(const TraceHeader& header) override { ++runs, sources.push_back(header.source); }
    ObserverAction OnIteration(const IterationRecord&) override { return ObserverAction::kContinue; }
  } counter;
  StructureSearchOptions options;
  options.em.observers = {&counter};
  options.em.source = "sampled";
  BnModel model;
  StructureSearchSummary summary;
  REQUIRE(SearchStructure(options, data, &model, &summary));
  CHECK(counter.runs == static_cast<int>(summary.candidates.size()));
  CHECK(counter.sources.front() == "sampled [R=1 seat=1 back=1 leg=1]");
  // The start, then 4 increments (R, seat, back, leg) at step 1.
  REQUIRE(summary.candidates.size() >= 5);
  CHECK(summary.candidates[0].step == 0);
  for (int i = 1; i <= 4; ++i) CHECK(summary.candidates[i].step == 1);
  // J = ln P(O | G, theta) - ½ m ln K for every candidate; the chosen one is the largest.
  for (const StructureCandidate& c : summary.candidates) {
    CHECK(c.bic == doctest::Approx(c.log_likelihood - 0.5 * c.parameters * std::log(150.0)));
    CHECK(c.bic <= summary.candidates[summary.chosen].bic);
  }
  CHECK(summary.termination == Termination::kConvergence);
}

// Stops the search at the first iteration of run `run` (1: the first candidate's).
struct StopAtRun : SolverObserver {
  explicit StopAtRun(int run) : run(run) {}
  int run, starts = 0;
  void OnStart(const TraceHeader&) override { ++starts; }
  ObserverAction OnIteration(const IterationRecord&) override {
    return starts >= run ? ObserverAction::kStop : ObserverAction::kContinue;
  }
};

// The search of the sampled set, stopped at run `run`; returns SearchStructure's answer.
bool StoppedSearch(int run, StructureSearchSummary* summary) {
  const TrainingSet data = testing::SampleTrainingSet(TrueModel(), 60, 5);
  StopAtRun stop(run);
  StructureSearchOptions options;
  options.em.observers = {&stop};
  BnModel model;
  return SearchStructure(options, data, &model, summary);
}

TEST_CASE("an observer that stops the search keeps the best structure so far") {
  StructureSearchSummary summary;
  REQUIRE(StoppedSearch(2, &summary));
  CHECK(summary.termination == Termination::kUserStop);
  CHECK(summary.candidates.size() == 2);
  CHECK(summary.chosen == 0);
}

TEST_CASE("a stop at the first candidate is a user stop with no structure, not a failure") {
  StructureSearchSummary summary;
  CHECK_FALSE(StoppedSearch(1, &summary));
  CHECK(summary.termination == Termination::kUserStop);
  CHECK(summary.message == "Stopped by an observer or on request before a candidate was fitted.");
  CHECK(summary.candidates.size() == 1);
  CHECK(summary.chosen == -1);
}

TEST_CASE("stop_requested stops a fit within one E-step and the search after the candidates in hand") {
  const TrainingSet data = testing::SampleTrainingSet(TrueModel(), 60, 5);
  // The full search, for its count of E-steps.
  StructureSearchOptions full;
  BnModel model;
  StructureSearchSummary complete;
  REQUIRE(SearchStructure(full, data, &model, &complete));
  int e_steps = 0;
  for (const StructureCandidate& c : complete.candidates) e_steps += c.iterations_all_restarts;
  // A request that comes a few E-steps after the first candidate's fit: the fit asks before
  // every E-step, so the start structure is done and a later candidate is cut short.
  const int first = complete.candidates[0].iterations_all_restarts;
  std::atomic<int> asked{0};
  StructureSearchOptions options;
  options.threads = 1;
  options.em.stop_requested = [&asked, first] { return ++asked > first + 5; };
  StructureSearchSummary summary;
  REQUIRE(SearchStructure(options, data, &model, &summary));
  CHECK(summary.termination == Termination::kUserStop);
  CHECK(summary.candidates.size() < complete.candidates.size());
  // Then one question per candidate left in the step, against the whole search's E-steps.
  MESSAGE("asked " << asked.load() << " times (first candidate " << first << " E-steps); the whole search: " << e_steps);
  CHECK(asked.load() < first + 5 + 10);
  CHECK(e_steps > 10 * (first + 15));
  CHECK(summary.chosen == 0);  // the start structure: the only one fitted to the end
  CHECK(std::isfinite(summary.candidates[0].bic));
  // FitBn alone: stopped before its first E-step, unusable.
  EmOptions em;
  em.stop_requested = [] { return true; };
  EmSummary fit;
  CHECK_FALSE(FitBn(em, data, complete.candidates[0].structure, &model, &fit));
  CHECK(fit.solve.termination == Termination::kUserStop);
  CHECK(fit.solve.message == "Stopped on request (EmOptions::stop_requested) in restart 0.");
}

}  // namespace
}  // namespace viewaware
