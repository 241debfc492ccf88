// Agreement between two partitions of the same items: the adjusted Rand index of Hubert and
// Arabie (1985), the measure the synthesis checks use to compare the learnt latent styles
// (R, S_l; §4.1) with the demo generator's truth (families, part styles). Not in the paper.
#pragma once

#include <string>
#include <vector>

namespace viewaware {

// ARI = (sum_ij C(n_ij, 2) - E) / (½ (sum_i C(a_i, 2) + sum_j C(b_j, 2)) - E), with
// E = sum_i C(a_i, 2) sum_j C(b_j, 2) / C(n, 2), n_ij the contingency table of the two
// labellings, a_i and b_j its row and column sums. 1 for identical partitions (whatever the
// label values), about 0 for independent ones, negative below chance. When the denominator
// is 0 (fewer than two items, or both partitions a single cluster or all singletons) it is
// 1 if the partitions are the same and 0 otherwise. The labellings must have equal sizes.
double AdjustedRandIndex(const std::vector<int>& labels_a, const std::vector<int>& labels_b);
double AdjustedRandIndex(const std::vector<std::string>& labels_a,
                         const std::vector<std::string>& labels_b);
// A learnt labelling (cluster numbers) against a named one (e.g. the truth's families).
double AdjustedRandIndex(const std::vector<int>& labels_a,
                         const std::vector<std::string>& labels_b);

}  // namespace viewaware
