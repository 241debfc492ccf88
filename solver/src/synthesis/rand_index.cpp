// The adjusted Rand index (viewaware/rand_index.h).
#include "viewaware/rand_index.h"

#include <cassert>
#include <map>

namespace viewaware {

namespace {

double Pairs(double count) { return 0.5 * count * (count - 1.0); }

// Labels renumbered 0, 1, ... in order of first appearance.
template <typename Label>
std::vector<int> Dense(const std::vector<Label>& labels, int* distinct) {
  std::map<Label, int> index;
  std::vector<int> dense;
  dense.reserve(labels.size());
  for (const Label& label : labels) {
    dense.push_back(index.emplace(label, static_cast<int>(index.size())).first->second);
  }
  *distinct = static_cast<int>(index.size());
  return dense;
}

template <typename LabelA, typename LabelB>
double Ari(const std::vector<LabelA>& labels_a, const std::vector<LabelB>& labels_b) {
  assert(labels_a.size() == labels_b.size() &&
         "AdjustedRandIndex: the two labellings must label the same items");
  int rows = 0, columns = 0;
  const std::vector<int> a = Dense(labels_a, &rows), b = Dense(labels_b, &columns);
  std::map<std::pair<int, int>, double> table;
  std::vector<double> row_sum(rows, 0.0), column_sum(columns, 0.0);
  for (size_t k = 0; k < a.size(); ++k) {
    table[{a[k], b[k]}] += 1.0;
    row_sum[a[k]] += 1.0;
    column_sum[b[k]] += 1.0;
  }
  double index = 0.0, pairs_a = 0.0, pairs_b = 0.0;
  for (const auto& cell : table) index += Pairs(cell.second);
  for (double count : row_sum) pairs_a += Pairs(count);
  for (double count : column_sum) pairs_b += Pairs(count);
  const double all_pairs = Pairs(static_cast<double>(a.size()));
  const double expected = all_pairs > 0.0 ? pairs_a * pairs_b / all_pairs : 0.0;
  const double denominator = 0.5 * (pairs_a + pairs_b) - expected;
  if (denominator == 0.0) {
    // Same partition <=> every cell is a whole row and a whole column.
    const bool same = rows == columns && static_cast<int>(table.size()) == rows;
    return same ? 1.0 : 0.0;
  }
  return (index - expected) / denominator;
}

}  // namespace

double AdjustedRandIndex(const std::vector<int>& labels_a, const std::vector<int>& labels_b) {
  return Ari(labels_a, labels_b);
}

double AdjustedRandIndex(const std::vector<std::string>& labels_a,
                         const std::vector<std::string>& labels_b) {
  return Ari(labels_a, labels_b);
}

double AdjustedRandIndex(const std::vector<int>& labels_a,
                         const std::vector<std::string>& labels_b) {
  return Ari(labels_a, labels_b);
}

}  // namespace viewaware
