// Batch synthesis helpers (§4.2): shards, the compose spec of a component set, connectivity.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "viewaware/category.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

TEST_CASE("shards are consecutive, disjoint, cover the batch and differ in size by at most one") {
  for (int total : {0, 1, 7, 100, 1001}) {
    for (int count : {1, 2, 3, 8}) {
      int expected_begin = 0, smallest = total, largest = 0;
      for (int i = 1; i <= count; ++i) {
        int begin = -1, end = -1;
        ShardRange(total, i, count, &begin, &end);
        CHECK(begin == expected_begin);
        smallest = std::min(smallest, end - begin);
        largest = std::max(largest, end - begin);
        expected_begin = end;
      }
      CHECK(expected_begin == total);
      CHECK(largest - smallest <= 1);
    }
  }
  int begin = 0, end = 0;
  ShardRange(10, 2, 3, &begin, &end);
  CHECK(begin == 3);
  CHECK(end == 6);
}

TEST_CASE("a shard is I/N with 1 <= I <= N, anything else says why") {
  int i = 0, n = 0;
  std::string why;
  CHECK(ParseShard("2/4", &i, &n, &why));
  CHECK(i == 2);
  CHECK(n == 4);
  CHECK_FALSE(ParseShard("3/2", &i, &n, &why));
  CHECK(why == "I must be in 1..2, got \"3/2\"");
  CHECK_FALSE(ParseShard("0/2", &i, &n, &why));
  CHECK(why == "I must be in 1..2, got \"0/2\"");
  CHECK_FALSE(ParseShard("1/0", &i, &n, &why));
  CHECK(why == "N must be at least 1, got \"1/0\"");
  for (const char* bad : {"2", "a/b", "-1/2", "1/2/3", "", "1/99999999999"}) {
    CHECK_FALSE(ParseShard(bad, &i, &n, &why));
    CHECK(why == std::string("expected I/N, the I-th of N parts (e.g. 2/4), got \"") + bad + "\"");
  }
}

// Three chairs: 0 has seat, back, front legs and arms; 1 seat, back and front legs; 2 all
// but arms. Adjacency: every present part touches the seat, the seat touches them.
BnModelFile ThreeChairs() {
  BnModelFile file;
  TrainingSet& data = file.data;
  data.category = "chair";
  data.types = {"seat", "back", "front_leg", "arm"};
  const std::vector<std::vector<int>> counts = {{1, 1, 2, 2}, {1, 1, 2, 0}, {1, 1, 2, 0}};
  for (size_t k = 0; k < counts.size(); ++k) {
    Observation o;
    o.source = "chair_0" + std::to_string(k + 1) + ".json";
    for (int l = 0; l < 4; ++l) {
      TypeObservation t;
      t.count = counts[k][l];
      t.adjacency.assign(4, 0);
      if (t.count > 0) {
        t.geometry = Eigen::VectorXd::Zero(1);
        if (l == 0) {
          for (int j = 1; j < 4; ++j) t.adjacency[j] = counts[k][j];
        } else {
          t.adjacency[0] = 1;
        }
      }
      o.types.push_back(t);
    }
    data.observations.push_back(o);
  }
  return file;
}

TEST_CASE("a component set becomes a compose spec on its base component's image") {
  const BnModelFile file = ThreeChairs();
  ComponentSet set;
  set.sources = {1, 2, 2, -1};  // seat of chair 2, back and legs of chair 3, no arms
  ComposeSpec spec = SynthesisComposeSpec(file, "models/chair.json", "seat", set);
  CHECK(spec.path == "models/chair.json");
  CHECK(spec.category == "chair");
  CHECK(spec.base == "chair_02.json");
  CHECK(spec.base_path == "models/chair_02.json");
  REQUIRE(spec.parts.size() == 2);
  CHECK(spec.parts[0].component == "back");
  CHECK(spec.parts[0].from == "chair_03.json");
  CHECK(spec.parts[0].from_path == "models/chair_03.json");
  CHECK(spec.parts[1].component == "front_leg");
  CHECK_FALSE(spec.extra.contains("without"));  // chair 2 has no arms to leave out
  // On chair 1 (with arms) and no arms in the set: the base's arms are left out.
  set.sources = {0, 0, 1, -1};
  spec = SynthesisComposeSpec(file, "chair.json", "seat", set);
  CHECK(spec.base == "chair_01.json");
  REQUIRE(spec.parts.size() == 1);
  CHECK(spec.parts[0].from == "chair_02.json");
  CHECK(spec.extra["without"] == nlohmann::ordered_json::array({"arm"}));
  // Without a seat, the first present type's image is the base.
  set.sources = {-1, 2, 1, -1};
  CHECK(SynthesisComposeSpec(file, "chair.json", "seat", set).base == "chair_03.json");
}

TEST_CASE("a set connects when its types form one graph of slot pairs both of whose sources touch") {
  const BnModelFile file = ThreeChairs();
  const CategorySpec chair = LoadCategorySpec("chair");
  ComponentSet set;
  set.sources = {0, 1, 2, 0};  // chair 1's seat touches arms, chair 1's arms touch a seat
  CHECK(ComponentSetConnects(chair, file.data, set));
  set.sources = {1, 1, 2, 0};  // chair 2's seat has no contact with arms
  CHECK_FALSE(ComponentSetConnects(chair, file.data, set));
  set.sources = {1, -1, -1, -1};  // one component
  CHECK(ComponentSetConnects(chair, file.data, set));
}

}  // namespace
}  // namespace viewaware
