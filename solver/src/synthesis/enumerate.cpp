// Component set enumeration (§4.2): a depth-first search of the network from R, pruning
// every branch whose probability falls below the threshold (1e-10 in the paper).
//
// The search: given R and V the types are independent, and a training component fixes
// N_l, so S_l is summed out per type before the search (each type a list of choices with
// their factors, most probable first), and a branch stops as soon as its probability times
// the best the remaining types can contribute falls below the threshold. What is pruned is
// the set's share given (R, V), not one (R, S) path's: a set of several likely style paths
// is kept though each path alone is below the threshold. Only max_sets sets are returned,
// so the threshold rises as good sets are found (Search::Threshold says why none is lost);
// each set is summed over R exactly when its best R reaches it. On the 42 demo chairs at 1e-10 the
// DFS over (R, V, N, S, C) reached 15 million leaves in 30-70 s.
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
// - With V fixed, the probabilities are conditional on it (P(V) left out). With V
//   enumerated, a set's probability is summed over V as over R and S: the set is the
//   synthesised object (§4.2: "the assignments to variables C_l determine the set of
//   components"), and it is composited with its base component's own camera whatever V, so
//   one set per V would put the same picture into a batch once per viewpoint cluster. Its
//   `viewpoint` is the V of its most probable path.
#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

#include "synthesis/synthesis_internal.h"

namespace viewaware {

using Eigen::MatrixXd;
using synthesis_internal::LogSumExp;

namespace {

constexpr long long kNodesPerLeaf = 8;  // the node budget: max_leaves x this

struct Choice {
  int observation = -1;  // -1: the type is absent (N_l = 0)
  double probability = 0.0;
};

class Search {
 public:
  Search(const EnumerationOptions& options, const BnModel& model, const TrainingSet& data)
      : options_(options), model_(model), L_(static_cast<int>(model.types.size())) {
    const synthesis_internal::PreparedData prepared = synthesis_internal::Prepare(model, data);
    // Per type, per count index, per style: the training components and P(j | S_l, N_l).
    std::vector<std::vector<std::vector<std::vector<Choice>>>> given_style(L_);
    for (int l = 0; l < L_; ++l) {
      const TypeModel& tm = model.type_models[l];
      const int styles = model.structure.s[l];
      const MatrixXd e = synthesis_internal::ComponentLogLikelihoods(model, data, prepared, l);
      given_style[l].assign(tm.count_values.size(), std::vector<std::vector<Choice>>(styles));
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
            if (p > 0.0) given_style[l][ci][s].push_back({candidates[i], p});
          }
        }
      }
    }
    // Given (R, V), the types are independent and a component fixes N_l: its factor is
    // P(N_l = n_j | R) sum over S_l of P(S_l | R, V) P(j | S_l, N_l). Sorted, most probable
    // first, so a branch's loop stops at the first choice that cannot reach the threshold.
    const int R = model.structure.r, V = model.viewpoints;
    factors_.assign(R * V, std::vector<std::vector<Choice>>(L_));
    bound_.assign(R * V, std::vector<double>(L_ + 1, 1.0));
    for (int r = 0; r < R; ++r) {
      for (int v = 0; v < V; ++v) {
        std::vector<std::vector<Choice>>& lists = factors_[r * V + v];
        for (int l = 0; l < L_; ++l) {
          const TypeModel& tm = model.type_models[l];
          std::map<int, double> by_observation;
          for (size_t ci = 0; ci < tm.count_values.size(); ++ci) {
            const double p_n = tm.p_count(r, ci);
            if (!(p_n > 0.0)) continue;
            if (tm.count_values[ci] == 0) {
              lists[l].push_back({-1, p_n});
              continue;
            }
            for (int s = 0; s < model.structure.s[l]; ++s) {
              const double p_s = p_n * tm.p_style[v](r, s);
              for (const Choice& c : given_style[l][ci][s]) by_observation[c.observation] += p_s * c.probability;
            }
          }
          for (const auto& [observation, p] : by_observation) {
            if (p > 0.0) lists[l].push_back({observation, p});
          }
          std::stable_sort(lists[l].begin(), lists[l].end(),
                           [](const Choice& a, const Choice& b) { return a.probability > b.probability; });
        }
        // bound[l]: the largest product the types l.. can still contribute.
        std::vector<double>& bound = bound_[r * V + v];
        for (int l = L_ - 1; l >= 0; --l) {
          bound[l] = bound[l + 1] * (lists[l].empty() ? 0.0 : lists[l].front().probability);
        }
      }
    }
    sources_.assign(L_, -1);
    // Dense lookups for the marginals: factor of observation k (index k + 1; 0: absent).
    const int K = static_cast<int>(data.observations.size());
    dense_.assign(R * V, std::vector<std::vector<double>>(L_, std::vector<double>(K + 1, 0.0)));
    for (int rv = 0; rv < R * V; ++rv) {
      for (int l = 0; l < L_; ++l) {
        for (const Choice& c : factors_[rv][l]) dense_[rv][l][c.observation + 1] = c.probability;
      }
    }
  }

  void Run() {
    const int V = model_.viewpoints;
    for (int r = 0; r < model_.structure.r; ++r) {
      for (int v = 0; v < V; ++v) {
        const double p = Prior(r, v);
        if (p < options_.threshold || p == 0.0) continue;
        r_ = r, v_ = v;
        lists_ = &factors_[r * V + v];
        bound_rv_ = &bound_[r * V + v];
        Visit(0, p);
      }
    }
  }

  // P(R = r) P(V = v), or P(R = r) alone with V fixed; 0 for a viewpoint not enumerated.
  double Prior(int r, int v) const {
    if (options_.viewpoint >= 0 && v != options_.viewpoint) return 0.0;
    return model_.p_r[r] * (options_.viewpoint >= 0 ? 1.0 : model_.p_v[v]);
  }

  // The max_sets most probable sets met, as (probability, V then sources), least first.
  std::vector<std::pair<double, std::vector<int>>> TakeBest() {
    std::vector<std::pair<double, std::vector<int>>> best;
    while (!best_.empty()) best.emplace_back(best_.top().first, std::move(keys_[best_.top().second])), best_.pop();
    return best;
  }
  long long leaves() const { return leaves_; }
  bool truncated() const { return truncated_; }

 private:
  using Kept = std::pair<double, int>;  // probability, index into keys_
  struct LeastFirst {
    bool operator()(const Kept& a, const Kept& b) const { return a.first > b.first; }
  };

  // Only the options.max_sets most probable sets are kept, each reached once: from the R
  // that gives it its largest share (the first such R on a tie). A kept set's probability is
  // at least the max_sets-th best met so far (a lower bound of the final one), and its
  // largest share at least that over |R|: branches below it are pruned, and no set that
  // belongs among the kept is lost.
  double Threshold() const {
    if (static_cast<int>(best_.size()) < options_.max_sets) return options_.threshold;
    const int paths = model_.structure.r * (options_.viewpoint >= 0 ? 1 : model_.viewpoints);
    return std::max(options_.threshold, best_.top().first / paths);
  }

  // A set's probability sums the shares of every (R, V) path (V fixed: of every R); the set
  // is kept from the path of the largest share (the first such on a tie), so once.
  void Leaf(double share) {
    ++leaves_;
    if (leaves_ >= options_.max_leaves) truncated_ = true;
    if (share < Threshold()) return;
    const int V = model_.viewpoints;
    double total = 0.0;
    for (int rv = 0; rv < model_.structure.r * V; ++rv) {
      const int here = r_ * V + v_;
      double p = 0.0;
      if (rv == here) {
        p = share;
      } else {
        p = Prior(rv / V, rv % V);
        for (int l = 0; l < L_ && p > 0.0; ++l) p *= dense_[rv][l][sources_[l] + 1];
        if (p > share || (p == share && rv < here)) return;  // reached from that path instead
      }
      total += p;
    }
    if (total < options_.threshold) return;
    int slot = static_cast<int>(keys_.size());
    if (static_cast<int>(best_.size()) == options_.max_sets) {
      if (total <= best_.top().first) return;
      slot = best_.top().second;  // the least kept set's key is overwritten
      best_.pop();
    } else {
      keys_.emplace_back(L_ + 1);
    }
    std::vector<int>& key = keys_[slot];
    key[0] = v_;
    std::copy(sources_.begin(), sources_.end(), key.begin() + 1);
    best_.emplace(total, slot);
  }

  void Visit(int l, double p) {
    // A deep tree pruned only near its leaves would visit many nodes and reach no leaf.
    if (++nodes_ >= options_.max_leaves * kNodesPerLeaf) truncated_ = true;
    if (l == L_) return Leaf(p);
    const double rest = (*bound_rv_)[l + 1];
    for (const Choice& choice : (*lists_)[l]) {
      const double q = p * choice.probability;
      // Sorted: no later choice, and no completion of this one, reaches the threshold.
      if (!(q > 0.0) || q * rest < Threshold() || truncated_) break;
      sources_[l] = choice.observation;
      Visit(l + 1, q);
    }
  }

  const EnumerationOptions& options_;
  const BnModel& model_;
  const int L_;
  // Per (R, V) (index r * |V| + v), per type: the factor of each choice, sorted.
  std::vector<std::vector<std::vector<Choice>>> factors_;
  std::vector<std::vector<double>> bound_;  // per (R, V): suffix products of the maxima
  std::vector<std::vector<std::vector<double>>> dense_;  // per (R, V), type, observation + 1
  const std::vector<std::vector<Choice>>* lists_ = nullptr;
  const std::vector<double>* bound_rv_ = nullptr;
  std::vector<int> sources_;
  int r_ = 0, v_ = 0;
  std::priority_queue<Kept, std::vector<Kept>, LeastFirst> best_;
  std::vector<std::vector<int>> keys_;  // (V, sources) of the kept sets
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
  std::set<std::vector<int>> training;
  for (size_t k = 0; k < data.observations.size(); ++k) {
    std::vector<int> own;
    for (const TypeObservation& t : data.observations[k].types) own.push_back(t.count > 0 ? static_cast<int>(k) : -1);
    training.insert(own);
  }
  std::vector<ComponentSet> sets;
  for (auto& [probability, key] : search.TakeBest()) {
    ComponentSet set;
    set.probability = probability;
    set.viewpoint = key[0];
    set.sources.assign(key.begin() + 1, key.end());
    set.is_new = training.count(set.sources) == 0;
    sets.push_back(std::move(set));
  }
  std::sort(sets.begin(), sets.end(), [](const ComponentSet& a, const ComponentSet& b) {
    if (a.probability != b.probability) return a.probability > b.probability;
    if (a.viewpoint != b.viewpoint) return a.viewpoint < b.viewpoint;  // ties: (viewpoint, sources)
    return a.sources < b.sources;
  });
  if (static_cast<int>(sets.size()) > options.max_sets) sets.resize(options.max_sets);
  return sets;
}

}  // namespace viewaware
