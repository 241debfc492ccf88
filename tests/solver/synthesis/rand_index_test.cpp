// The adjusted Rand index against values computed by hand from the contingency tables.
#include <doctest/doctest.h>

#include "viewaware/rand_index.h"

namespace viewaware {
namespace {

TEST_CASE("the adjusted Rand index of identical and relabelled partitions is 1") {
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 1, 1, 2}, std::vector<int>{0, 0, 1, 1, 2}) ==
        1.0);
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 1, 1, 2}, std::vector<int>{7, 7, 3, 3, -1}) ==
        doctest::Approx(1.0));
  CHECK(AdjustedRandIndex(std::vector<std::string>{"stool", "dining", "stool", "office"},
                          std::vector<std::string>{"2", "0", "2", "1"}) == doctest::Approx(1.0));
  CHECK(AdjustedRandIndex(std::vector<int>{2, 0, 2, 1},
                          std::vector<std::string>{"stool", "dining", "stool", "office"}) ==
        doctest::Approx(1.0));
}

TEST_CASE("the adjusted Rand index matches hand-computed values") {
  // n_ij: (0,0) 2, (1,1) 1, (1,2) 1: index 1; rows 2, 2: 2 pairs; columns 2, 1, 1: 1 pair;
  // E = 2 x 1 / C(4, 2) = 1/3; (1 - 1/3) / (½ (2 + 1) - 1/3) = 4/7.
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 1, 1}, std::vector<int>{0, 0, 1, 2}) ==
        doctest::Approx(4.0 / 7.0));
  // Rows 3, 3 (6 pairs), columns 2, 2, 2 (3 pairs), index 1 + 1 = 2, E = 6 x 3 / 15 = 1.2:
  // (2 - 1.2) / (4.5 - 1.2) = 8/33.
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 0, 1, 1, 1}, std::vector<int>{0, 0, 1, 1, 2, 2}) ==
        doctest::Approx(8.0 / 33.0));
  // Crossed halves: no pair agrees, E = 2 x 2 / 6: (0 - 2/3) / (2 - 2/3) = -1/2.
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 1, 1}, std::vector<int>{0, 1, 0, 1}) ==
        doctest::Approx(-0.5));
  // Symmetric in its arguments.
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 1, 2}, std::vector<int>{0, 0, 1, 1}) ==
        doctest::Approx(4.0 / 7.0));
}

TEST_CASE("the adjusted Rand index of degenerate partitions") {
  // One cluster on both sides, or a single item: the same partition.
  CHECK(AdjustedRandIndex(std::vector<int>{1, 1, 1}, std::vector<int>{4, 4, 4}) == 1.0);
  CHECK(AdjustedRandIndex(std::vector<int>{1}, std::vector<int>{2}) == 1.0);
  CHECK(AdjustedRandIndex(std::vector<int>{}, std::vector<int>{}) == 1.0);
  // One cluster against several: no agreement beyond chance.
  CHECK(AdjustedRandIndex(std::vector<int>{0, 0, 0, 0}, std::vector<int>{0, 0, 1, 1}) == 0.0);
  // Two singletons against one pair: no pair agrees, none is expected to.
  CHECK(AdjustedRandIndex(std::vector<int>{0, 1}, std::vector<int>{0, 0}) == 0.0);
}

}  // namespace
}  // namespace viewaware
