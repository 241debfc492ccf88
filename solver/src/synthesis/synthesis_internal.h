// Private pieces of the synthesis stage shared by the EM, the structure search and the
// enumeration: the training data indexed against a model's value lists, the per-component
// log-likelihoods ln p(C_l | S_l) + ln P(D_l | S_l), log-space helpers.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "viewaware/synthesis.h"

namespace viewaware::synthesis_internal {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// ln sum exp(v), -inf for an empty or all -inf input.
double LogSumExp(const double* values, int count);

// One type's data against a model's value lists.
struct PreparedType {
  int dim = 0;                        // dimension of C_l (0: never present)
  std::vector<int> present;           // observations k with N_l > 0
  std::vector<char> has;              // per k: N_l > 0
  std::vector<char> dim_matches;      // per k: N_l > 0 and C_l has `dim` entries
  std::vector<int> count_index;       // per k: index of N_l in count_values, -1 unseen
  // Per k with N_l > 0, per entry j: index of D_l[j] in adjacency_values[j] (-1 unseen), at
  // adjacency_index[k * entries + j], entries = the number of types.
  std::vector<int> adjacency_index;
  int entries = 0;
  // The observed (non-NaN) entries of C_l per k, compressed row by row: observation k's are
  // observed_index / observed_value[observed_begin[k] .. observed_begin[k + 1]). A feature
  // vector holds one viewpoint cluster's PDM block of |V| (the others are missing), so the
  // densities and the M-step visit these instead of all dim entries of every vector.
  std::vector<int> observed_begin;    // K + 1 offsets
  std::vector<int> observed_index;
  std::vector<double> observed_value;
};

// The E-step and M-step read these, not the Observations (K small structures scattered on
// the heap, which at K = 4200 no longer stay in cache).
struct PreparedData {
  int observations = 0;
  std::vector<int> viewpoint;  // per k: V
  std::vector<PreparedType> types;
};

// Fills the value lists of *model from the data (count_values, adjacency_values, the C_l
// prior's mean and variance with variance_scale applied).
void SetValueLists(const TrainingSet& data, double variance_scale, BnModel* model);

// The dimension of C_l: of the styles' means, else of the prior (0: never present).
inline int GeometryDim(const TypeModel& tm) {
  return static_cast<int>(tm.mean.empty() ? tm.prior_mean.size() : tm.mean.front().size());
}

// Indexes the data against the model's value lists (data assumed valid).
PreparedData Prepare(const BnModel& model, const TrainingSet& data);

// K x |S_l|: ln p(C_l,k | s) + ln P(D_l,k | s) for the observations with type l present
// (other rows are 0 and unused).
Eigen::MatrixXd ComponentLogLikelihoods(const BnModel& model, const TrainingSet& data,
                                        const PreparedData& prepared, int type);

}  // namespace viewaware::synthesis_internal
