// Training sets for the synthesis tests: sampled from a known network, or random.
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "viewaware/synthesis.h"

namespace viewaware::testing {

inline int SampleIndex(const Eigen::VectorXd& p, std::mt19937_64* rng) {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(*rng);
  double total = 0.0;
  for (int i = 0; i < p.size(); ++i) {
    total += p[i];
    if (u < total) return i;
  }
  return static_cast<int>(p.size()) - 1;
}

// K observations drawn from the network (ancestral sampling: R, V, then per type N_l, S_l,
// C_l ~ N(mean, covariance) with a diagonal covariance, D_l entries).
inline TrainingSet SampleTrainingSet(const BnModel& model, int K, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  TrainingSet data;
  data.types = model.types;
  data.viewpoints = model.viewpoints;
  const int L = static_cast<int>(model.types.size());
  for (int k = 0; k < K; ++k) {
    Observation o;
    o.source = "sample_" + std::to_string(k);
    const int r = SampleIndex(model.p_r, &rng);
    o.viewpoint = SampleIndex(model.p_v, &rng);
    o.types.resize(L);
    for (int l = 0; l < L; ++l) {
      const TypeModel& tm = model.type_models[l];
      TypeObservation& t = o.types[l];
      t.count = tm.count_values[SampleIndex(tm.p_count.row(r).transpose(), &rng)];
      t.adjacency.assign(L, 0);
      if (t.count == 0) continue;
      const int s = SampleIndex(tm.p_style[o.viewpoint].row(r).transpose(), &rng);
      t.geometry = tm.mean[s];
      for (int i = 0; i < t.geometry.size(); ++i) {
        t.geometry[i] += std::sqrt(tm.covariance[s](i, i)) * normal(rng);
      }
      for (int j = 0; j < L; ++j) {
        t.adjacency[j] = tm.adjacency_values[j][SampleIndex(tm.p_adjacency[j].row(s).transpose(), &rng)];
      }
    }
    data.observations.push_back(o);
  }
  return data;
}

// K observations with no structure: counts in 0..2, geometry N(0, 1)^dim, adjacency 0..2.
inline TrainingSet RandomTrainingSet(int K, int types, int viewpoints, int dim, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_int_distribution<int> small(0, 2);
  TrainingSet data;
  for (int l = 0; l < types; ++l) data.types.push_back("t" + std::to_string(l));
  data.viewpoints = viewpoints;
  for (int k = 0; k < K; ++k) {
    Observation o;
    o.source = "random_" + std::to_string(k);
    o.viewpoint = std::uniform_int_distribution<int>(0, viewpoints - 1)(rng);
    o.types.resize(types);
    for (int l = 0; l < types; ++l) {
      TypeObservation& t = o.types[l];
      t.count = k < 3 ? 1 : small(rng);  // every type present somewhere
      t.adjacency.assign(types, 0);
      if (t.count == 0) continue;
      t.geometry = Eigen::VectorXd(dim);
      for (int i = 0; i < dim; ++i) t.geometry[i] = normal(rng) + (l == 0 && o.viewpoint == 1 ? 2.0 : 0.0);
      for (int j = 0; j < types; ++j) t.adjacency[j] = small(rng);
    }
    data.observations.push_back(o);
  }
  return data;
}

}  // namespace viewaware::testing
