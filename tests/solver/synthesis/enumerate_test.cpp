// The DFS enumeration of component sets (§4.2).
#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <set>

#include "solver/synthesis/synthesis_test_data.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd Scalar(double x) { return VectorXd::Constant(1, x); }

// Three images: a at 0, 1, 3 (one style, N(0, 1)); b at 10 (image 0), absent (image 1), at 12
// (image 2), two styles N(10, 1) and N(12, 1). |R| = 2.
struct Toy {
  BnModel model;
  TrainingSet data;
};

Toy MakeToy() {
  Toy toy;
  TrainingSet& data = toy.data;
  data.types = {"a", "b"};
  data.viewpoints = 1;
  auto present = [](double c) {
    TypeObservation t;
    t.count = 1;
    t.geometry = Scalar(c);
    t.adjacency = {0, 0};
    return t;
  };
  TypeObservation absent;
  absent.adjacency = {0, 0};
  data.observations = {{"img0", 0, {present(0.0), present(10.0)}},
                       {"img1", 0, {present(1.0), absent}},
                       {"img2", 0, {present(3.0), present(12.0)}}};
  BnModel& m = toy.model;
  m.types = data.types;
  m.viewpoints = 1;
  m.structure = {2, {1, 2}};
  m.p_r = Eigen::Vector2d(0.7, 0.3);
  m.p_v = Scalar(1.0);
  TypeModel a;
  a.count_values = {1};
  a.p_count = MatrixXd::Ones(2, 1);
  a.p_style = {MatrixXd::Ones(2, 1)};
  a.mean = {Scalar(0.0)};
  a.covariance = {MatrixXd::Identity(1, 1)};
  a.adjacency_values = {{0}, {0}};
  a.p_adjacency = {MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1)};
  TypeModel b;
  b.count_values = {0, 1};
  b.p_count.resize(2, 2);
  b.p_count << 0.25, 0.75, 0.9, 0.1;
  MatrixXd style(2, 2);
  style << 0.6, 0.4, 0.2, 0.8;
  b.p_style = {style};
  b.mean = {Scalar(10.0), Scalar(12.0)};
  b.covariance = {MatrixXd::Identity(1, 1), MatrixXd::Identity(1, 1)};
  b.adjacency_values = {{0}, {0}};
  b.p_adjacency = {MatrixXd::Ones(2, 1), MatrixXd::Ones(2, 1)};
  m.type_models = {a, b};
  return toy;
}

TEST_CASE("the default enumeration options are valid") {
  std::string why;
  CHECK(EnumerationOptions().IsValid(&why));
  EnumerationOptions options;
  options.threshold = 1.5;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "EnumerationOptions: threshold must be in [0, 1)");
}

TEST_CASE("enumeration ranks the component sets of a toy model as computed by hand") {
  const Toy toy = MakeToy();
  // P(a from j): the densities N(0), N(1), N(3) of N(0, 1), renormalised over the 3 images.
  const double wa[3] = {1.0, std::exp(-0.5), std::exp(-4.5)};
  const double pa[3] = {wa[0] / (wa[0] + wa[1] + wa[2]), wa[1] / (wa[0] + wa[1] + wa[2]),
                        wa[2] / (wa[0] + wa[1] + wa[2])};
  // P(b from image 0 | style): style 1 (mean 10): 1 : e^-2, style 2 (mean 12): e^-2 : 1.
  const double near = 1.0 / (1.0 + std::exp(-2.0)), far = 1.0 - near;
  const double p_r[2] = {0.7, 0.3}, p_b_present[2] = {0.75, 0.1};
  const double p_style[2][2] = {{0.6, 0.4}, {0.2, 0.8}};
  double p_b[3] = {0, 0, 0};  // b from image 0, absent, from image 2 (summed over R and S_b)
  for (int r = 0; r < 2; ++r) {
    p_b[0] += p_r[r] * p_b_present[r] * (p_style[r][0] * near + p_style[r][1] * far);
    p_b[1] += p_r[r] * (1.0 - p_b_present[r]);
    p_b[2] += p_r[r] * p_b_present[r] * (p_style[r][0] * far + p_style[r][1] * near);
  }
  EnumerationOptions options;
  options.threshold = 0.0;
  EnumerationSummary summary;
  const std::vector<ComponentSet> sets = EnumerateComponentSets(options, toy.model, toy.data, &summary);
  CHECK(summary.message.empty());
  REQUIRE(sets.size() == 9);
  double total = 0.0;
  for (size_t i = 0; i < sets.size(); ++i) {
    const int a = sets[i].sources[0], b = sets[i].sources[1];
    const double expected = pa[a] * p_b[b < 0 ? 1 : b];
    CHECK(sets[i].probability == doctest::Approx(expected).epsilon(1e-12));
    if (i > 0) CHECK(sets[i].probability <= sets[i - 1].probability);
    total += sets[i].probability;
  }
  CHECK(total == doctest::Approx(1.0));
  // pa = (0.618, 0.375, 0.007), p_b = (0.311, 0.445, 0.244): the top set is a from image 0
  // without b (0.275, new), then image 0's own set (0.192), then image 1's (0.167), then a
  // from image 0 with b from image 2 (0.151, new).
  CHECK(sets[0].sources == std::vector<int>{0, -1});
  CHECK(sets[0].is_new);
  CHECK(sets[0].components() == 1);
  CHECK(sets[1].sources == std::vector<int>{0, 0});
  CHECK_FALSE(sets[1].is_new);
  CHECK(sets[2].sources == std::vector<int>{1, -1});
  CHECK_FALSE(sets[2].is_new);
  CHECK(sets[3].sources == std::vector<int>{0, 2});
  CHECK(sets[3].is_new);
  CHECK(sets[3].source_images() == 2);
  for (const ComponentSet& set : sets) {
    if (set.sources == std::vector<int>{1, -1} || set.sources == std::vector<int>{2, 2}) CHECK_FALSE(set.is_new);
  }

  // Pruning: a from image 2 has P = 0.0069..; with threshold 0.01 its branches go.
  options.threshold = 0.01;
  const std::vector<ComponentSet> pruned = EnumerateComponentSets(options, toy.model, toy.data, &summary);
  CHECK(pruned.size() == 6);
  for (const ComponentSet& set : pruned) CHECK(set.sources[0] != 2);
  options.max_sets = 2;
  CHECK(EnumerateComponentSets(options, toy.model, toy.data, &summary).size() == 2);
}

TEST_CASE("an impossible viewpoint is refused with the reason") {
  const Toy toy = MakeToy();
  EnumerationOptions options;
  options.viewpoint = 1;
  EnumerationSummary summary;
  CHECK(EnumerateComponentSets(options, toy.model, toy.data, &summary).empty());
  CHECK(summary.message == "EnumerationOptions: viewpoint 1 is outside 0..0");
}

TEST_CASE("enumeration after training sums to one over the viewpoints without pruning") {
  const TrainingSet data = testing::RandomTrainingSet(12, 2, 2, 2, 3);
  BnModel model;
  EmSummary em;
  REQUIRE(FitBn(EmOptions(), data, BnStructure{2, {2, 1}}, &model, &em));
  EnumerationOptions options;
  options.threshold = 0.0;
  EnumerationSummary summary;
  double total = 0.0;
  for (const ComponentSet& set : EnumerateComponentSets(options, model, data, &summary)) total += set.probability;
  CHECK(total == doctest::Approx(1.0));
  // With V fixed, the sets of that viewpoint sum to one by themselves.
  options.viewpoint = 1;
  total = 0.0;
  for (const ComponentSet& set : EnumerateComponentSets(options, model, data, &summary)) {
    CHECK(set.viewpoint == 1);
    total += set.probability;
  }
  CHECK(total == doctest::Approx(1.0));
}

TEST_CASE("with V enumerated a set is listed once, its probability summed over the viewpoints") {
  // One set per V would composite to the same picture twice (the base component's camera).
  const TrainingSet data = testing::RandomTrainingSet(12, 2, 2, 2, 3);
  BnModel model;
  EmSummary em;
  REQUIRE(FitBn(EmOptions(), data, BnStructure{2, {2, 1}}, &model, &em));
  REQUIRE(model.viewpoints == 2);
  EnumerationOptions options;
  options.threshold = 0.0;
  EnumerationSummary summary;
  std::map<std::vector<int>, double> given_v[2];
  for (int v = 0; v < 2; ++v) {
    options.viewpoint = v;
    for (const ComponentSet& set : EnumerateComponentSets(options, model, data, &summary)) given_v[v][set.sources] = set.probability;
  }
  options.viewpoint = -1;
  const std::vector<ComponentSet> sets = EnumerateComponentSets(options, model, data, &summary);
  std::set<std::vector<int>> seen;
  for (const ComponentSet& set : sets) {
    CHECK(seen.insert(set.sources).second);  // once
    const double expected = model.p_v[0] * given_v[0][set.sources] + model.p_v[1] * given_v[1][set.sources];
    CHECK(set.probability == doctest::Approx(expected).epsilon(1e-12));
    CHECK((set.viewpoint == 0 || set.viewpoint == 1));
  }
  std::set<std::vector<int>> all;
  for (const auto& by_v : given_v) {
    for (const auto& [sources, p] : by_v) all.insert(sources);
  }
  CHECK(seen == all);
}

// The search keeps only max_sets sets and raises its threshold as it finds them; a set
// must not be lost to that, nor reached twice (once per R), nor summed over fewer R.
TEST_CASE("the max_sets most probable sets are the head of the whole ranking") {
  const TrainingSet data = testing::RandomTrainingSet(16, 4, 2, 2, 5);
  BnModel model;
  EmSummary em;
  REQUIRE(FitBn(EmOptions(), data, BnStructure{3, {2, 2, 1, 2}}, &model, &em));
  EnumerationOptions all;
  all.threshold = 0.0;
  all.max_sets = 1000000;
  EnumerationSummary whole, summary;
  const std::vector<ComponentSet> ranking = EnumerateComponentSets(all, model, data, &whole);
  REQUIRE(ranking.size() > 200);
  double total = 0.0;
  for (const ComponentSet& set : ranking) total += set.probability;
  CHECK(total == doctest::Approx(1.0));
  for (int max_sets : {1, 7, 50, 200}) {
    CAPTURE(max_sets);
    EnumerationOptions head = all;
    head.max_sets = max_sets;
    const std::vector<ComponentSet> best = EnumerateComponentSets(head, model, data, &summary);
    REQUIRE(best.size() == static_cast<size_t>(max_sets));
    for (int i = 0; i < max_sets; ++i) {
      CHECK(best[i].sources == ranking[i].sources);
      CHECK(best[i].viewpoint == ranking[i].viewpoint);
      CHECK(best[i].probability == doctest::Approx(ranking[i].probability).epsilon(1e-12));
    }
    // Fewer leaves than the whole tree: the rising threshold prunes.
    CHECK(summary.leaves < whole.leaves);
  }
}

}  // namespace
}  // namespace viewaware
