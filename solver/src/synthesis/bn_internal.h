// Private: the EM's expected sufficient statistics, its E-step (App. A.2) and M-step (MAP).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "synthesis/synthesis_internal.h"
#include "viewaware/synthesis.h"

namespace viewaware::bn_internal {

// Expected counts under the posterior of the current parameters.
struct Stats {
  Eigen::VectorXd r;                                  // |R|
  Eigen::VectorXd v;                                  // |V|
  std::vector<Eigen::MatrixXd> count;                 // per l: |R| x counts
  std::vector<std::vector<Eigen::MatrixXd>> style;    // per l, per V: |R| x |S_l|
  std::vector<Eigen::MatrixXd> weight;                // per l: K x |S_l|, P(S_l = s | O_k)
  std::vector<std::vector<Eigen::MatrixXd>> adjacency;  // per l, per entry j: |S_l| x values
};

Stats EmptyStats(const BnModel& model, int observations);
// stats->adjacency from stats->weight.
void AccumulateAdjacency(const BnModel& model, const synthesis_internal::PreparedData& prepared,
                         Stats* stats);

// The exact E-step: returns sum_k ln P(O_k | theta); fills *stats and *posterior when given.
double EStep(const BnModel& model, const TrainingSet& data,
             const synthesis_internal::PreparedData& prepared, Stats* stats,
             BnPosterior* posterior);

// The MAP M-step: every CPT and every style's Gaussian from the statistics (closed forms).
void MStep(const TrainingSet& data, const synthesis_internal::PreparedData& prepared,
           const Stats& stats, BnModel* model);

}  // namespace viewaware::bn_internal
