// Component set enumeration (§4.2): a depth-first search of the network from R, pruning
// every branch whose probability falls below the threshold (1e-10 in the paper).
//
// Where the paper is silent:
// - C_l "only takes values of existing components": the training observations with type l
//   present. Their densities are renormalised over that finite set, P(j | S_l) ∝
//   p(C_l,j | S_l) P(D_l,j | S_l), so each node's children sum to its probability. The
//   component brings its own D_l (its adjacency is part of it), hence the D factor.
// - The component of type l is taken with all its instances from one image: given N_l = n,
//   the candidates are the observations with exactly n instances of type l.
// - Several latent paths (R, S) may give the same component set: its probability is their
//   sum (the marginal of the set), not the best path's.
// - With V fixed, the probabilities are conditional on it (P(V) left out).
#include <algorithm>
#include <cmath>
#include <map>

#include "synthesis/synthesis_internal.h"

namespace viewaware {

using Eigen::MatrixXd;
using synthesis_internal::LogSumExp;

namespace {

constexpr long long kNodesPerLeaf = 8;  // the node budget: max_leaves x this

struct Choice {
  int observation = -1;
  double probability = 0.0;
};

class Search {
 public:
  Search(const EnumerationOptions& options, const BnModel& model, const TrainingSet& data)
      : options_(options), model_(model), L_(static_cast<int>(model.types.size())) {
    const synthesis_internal::PreparedData prepared = synthesis_internal::Prepare(model, data);
    choices_.resize(L_);
    for (int l = 0; l < L_; ++l) {
      const TypeModel& tm = model.type_models[l];
      const int styles = model.structure.s[l];
      const MatrixXd e = synthesis_internal::ComponentLogLikelihoods(model, data, prepared, l);
      choices_[l].assign(tm.count_values.size(), std::vector<std::vector<Choice>>(styles));
      for (size_t ci = 0; ci < tm.count_values.size(); ++ci) {
        if (tm.count_values[ci] == 0) continue;
        std::vector<int> candidates;
        for (int k : prepared.types[l].present) {
          if (prepared.types[l].count_index[k] == static_cast<int>(ci)) candidates.push_back(k);
        }
        std::vector<double> logs(candidates.size());
        for (int s = 0; s < styles; ++s) {
          for (size_t i = 0; i < candidates.size(); ++i) logs[i] = e(candidates[i], s);
          const double norm = LogSumExp(logs.data(), static_cast<int>(logs.size()));
          if (!std::isfinite(norm)) continue;
          for (size_t i = 0; i < candidates.size(); ++i) {
            const double p = std::exp(logs[i] - norm);
            if (p > 0.0) choices_[l][ci][s].push_back({candidates[i], p});
          }
        }
      }
    }
    sources_.assign(L_, -1);
  }

  void Run() {
    for (int r = 0; r < model_.structure.r; ++r) {
      const double p_r = model_.p_r[r];
      if (p_r < options_.threshold) continue;
      for (int v = 0; v < model_.viewpoints; ++v) {
        if (options_.viewpoint >= 0 && v != options_.viewpoint) continue;
        const double p = p_r * (options_.viewpoint >= 0 ? 1.0 : model_.p_v[v]);
        if (p < options_.threshold || p == 0.0) continue;
        r_ = r, v_ = v;
        Visit(0, p);
      }
    }
  }

  const std::map<std::vector<int>, double>& sets() const { return sets_; }
  long long leaves() const { return leaves_; }
  bool truncated() const { return truncated_; }

 private:
  bool Keep(double p) const { return p > 0.0 && p >= options_.threshold && !truncated_; }

  void Visit(int l, double p) {
    // A deep tree pruned only near its leaves would visit many nodes and reach no leaf.
    if (++nodes_ >= options_.max_leaves * kNodesPerLeaf) truncated_ = true;
    if (l == L_) {
      std::vector<int> key(1, v_);
      key.insert(key.end(), sources_.begin(), sources_.end());
      sets_[key] += p;
      if (++leaves_ >= options_.max_leaves) truncated_ = true;
      return;
    }
    const TypeModel& tm = model_.type_models[l];
    for (size_t ci = 0; ci < tm.count_values.size(); ++ci) {
      const double p_n = p * tm.p_count(r_, ci);
      if (!Keep(p_n)) continue;
      if (tm.count_values[ci] == 0) {  // N_l = 0: S_l = 0, no component
        sources_[l] = -1;
        Visit(l + 1, p_n);
        continue;
      }
      for (int s = 0; s < model_.structure.s[l]; ++s) {
        const double p_s = p_n * tm.p_style[v_](r_, s);
        if (!Keep(p_s)) continue;
        for (const Choice& choice : choices_[l][ci][s]) {
          const double p_c = p_s * choice.probability;
          if (!Keep(p_c)) continue;
          sources_[l] = choice.observation;
          Visit(l + 1, p_c);
        }
      }
    }
  }

  const EnumerationOptions& options_;
  const BnModel& model_;
  const int L_;
  // Per type, per count index, per style: the training components and P(j | S_l, N_l).
  std::vector<std::vector<std::vector<std::vector<Choice>>>> choices_;
  std::vector<int> sources_;
  int r_ = 0, v_ = 0;
  std::map<std::vector<int>, double> sets_;  // (V, sources) -> probability
  long long leaves_ = 0, nodes_ = 0;
  bool truncated_ = false;
};

}  // namespace

bool EnumerationOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = std::string("EnumerationOptions: ") + text;
    return false;
  };
  if (!(threshold >= 0.0 && threshold < 1.0)) return fail("threshold must be in [0, 1)");
  if (viewpoint < -1) return fail("viewpoint must be -1 (enumerate) or a cluster index");
  if (max_sets < 1) return fail("max_sets must be at least 1");
  if (max_leaves < 1 || max_leaves > 1000000000000000LL) return fail("max_leaves must be in 1..1e15");
  return true;
}

int ComponentSet::components() const {
  return static_cast<int>(std::count_if(sources.begin(), sources.end(), [](int k) { return k >= 0; }));
}

int ComponentSet::source_images() const {
  std::vector<int> distinct;
  for (int k : sources) {
    if (k >= 0 && std::find(distinct.begin(), distinct.end(), k) == distinct.end()) distinct.push_back(k);
  }
  return static_cast<int>(distinct.size());
}

std::vector<ComponentSet> EnumerateComponentSets(const EnumerationOptions& options,
                                                 const BnModel& model, const TrainingSet& data,
                                                 EnumerationSummary* summary) {
  *summary = EnumerationSummary();
  std::string why;
  if (!options.IsValid(&why) || !data.IsValid(&why)) {
    summary->message = why;
    return {};
  }
  if (model.types != data.types || model.viewpoints != data.viewpoints) {
    summary->message = "EnumerateComponentSets: the model was trained on other types or viewpoints than the data";
    return {};
  }
  if (options.viewpoint >= model.viewpoints) {
    summary->message = "EnumerationOptions: viewpoint " + std::to_string(options.viewpoint) +
                       " is outside 0.." + std::to_string(model.viewpoints - 1);
    return {};
  }
  Search search(options, model, data);
  search.Run();
  summary->leaves = search.leaves();
  summary->truncated = search.truncated();

  // The training images' own sets: a set is new when it is none of them.
  std::vector<std::vector<int>> training;
  for (size_t k = 0; k < data.observations.size(); ++k) {
    std::vector<int> own;
    for (const TypeObservation& t : data.observations[k].types) own.push_back(t.count > 0 ? static_cast<int>(k) : -1);
    training.push_back(own);
  }
  std::vector<ComponentSet> sets;
  for (const auto& [key, probability] : search.sets()) {
    ComponentSet set;
    set.probability = probability;
    set.viewpoint = key[0];
    set.sources.assign(key.begin() + 1, key.end());
    set.is_new = std::find(training.begin(), training.end(), set.sources) == training.end();
    sets.push_back(std::move(set));
  }
  std::stable_sort(sets.begin(), sets.end(), [](const ComponentSet& a, const ComponentSet& b) {
    return a.probability > b.probability;  // the map's order (viewpoint, sources) breaks ties
  });
  if (static_cast<int>(sets.size()) > options.max_sets) sets.resize(options.max_sets);
  return sets;
}

}  // namespace viewaware
