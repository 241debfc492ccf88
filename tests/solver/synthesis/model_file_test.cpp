// The model file read back (ParseBnModelFile): the round trip, the enumeration on the read
// model, and the one-line messages for a file of another version or hand-edited into nonsense.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "solver/synthesis/synthesis_test_data.h"
#include "viewaware/errors.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

using json = nlohmann::ordered_json;

struct Trained {
  BnModel model;
  TrainingSet data;
  StructureSearchSummary search;
};

// A searched model on random data, with missing (NaN) geometry entries as the PDM blocks of
// other viewpoint clusters leave them.
Trained TrainRandom(CovarianceModel covariance) {
  Trained t;
  t.data = testing::RandomTrainingSet(16, 3, 2, 3, 5);
  t.data.category = "toy";
  if (covariance == CovarianceModel::kDiagonal) {
    for (size_t k = 0; k < t.data.observations.size(); k += 3) {
      TypeObservation& o = t.data.observations[k].types[0];
      if (o.count > 0) o.geometry[2] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  StructureSearchOptions options;
  options.em.covariance = covariance;
  options.em.restarts = 2;
  options.max_r = 3;
  options.max_styles = 3;
  REQUIRE(SearchStructure(options, t.data, &t.model, &t.search));
  return t;
}

std::string Written(const BnModelFile& file) {
  return BnModelToJson(file.model, file.data, file.has_search ? &file.search : nullptr).dump(1);
}

TEST_CASE("a model file reads back to a model that writes the same text and enumerates the same sets") {
  for (CovarianceModel covariance : {CovarianceModel::kDiagonal, CovarianceModel::kFull}) {
    const Trained t = TrainRandom(covariance);
    const std::string text = BnModelToJson(t.model, t.data, &t.search).dump(1);
    const BnModelFile file = ParseBnModelFile(text, "m.json");
    CHECK(file.has_search);
    CHECK(file.model.structure == t.model.structure);
    CHECK(file.model.covariance == covariance);
    CHECK(file.data.category == "toy");
    CHECK(file.search.chosen == t.search.chosen);
    CHECK(file.search.candidates.size() == t.search.candidates.size());
    CHECK(Written(file) == text);
    if (covariance == CovarianceModel::kDiagonal) CHECK(std::isnan(file.data.observations[0].types[0].geometry[2]));
    // The read model is the written one to the last bit: the same likelihood, the same sets.
    CHECK(LogLikelihood(file.model, file.data) == LogLikelihood(t.model, t.data));
    EnumerationOptions options;
    options.threshold = 1e-12;
    EnumerationSummary a, b;
    const std::vector<ComponentSet> expected = EnumerateComponentSets(options, t.model, t.data, &a);
    const std::vector<ComponentSet> got = EnumerateComponentSets(options, file.model, file.data, &b);
    REQUIRE(expected.size() > 10);
    REQUIRE(got.size() == expected.size());
    CHECK(a.leaves == b.leaves);
    for (size_t i = 0; i < got.size(); ++i) {
      CHECK(got[i].probability == expected[i].probability);
      CHECK(got[i].sources == expected[i].sources);
      CHECK(got[i].viewpoint == expected[i].viewpoint);
      CHECK(got[i].is_new == expected[i].is_new);
    }
  }
  // Without the search (BnModelToJson(..., nullptr)).
  const Trained t = TrainRandom(CovarianceModel::kDiagonal);
  const std::string text = BnModelToJson(t.model, t.data, nullptr).dump(1);
  const BnModelFile file = ParseBnModelFile(text, "m.json");
  CHECK_FALSE(file.has_search);
  CHECK(Written(file) == text);
}

// The message ParseBnModelFile gives for the model file edited by `edit`.
template <typename Edit>
std::string ErrorOf(const json& model, Edit edit) {
  json edited = model;
  edit(edited);
  try {
    ParseBnModelFile(edited.dump(), "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST_CASE("a model file of another version or hand-edited into nonsense is refused by field") {
  const Trained t = TrainRandom(CovarianceModel::kDiagonal);
  const json model = BnModelToJson(t.model, t.data, &t.search);
  const std::string t0 = t.data.types[0];  // "t0"
  CHECK(ErrorOf(model, [](json&) {}) == "(accepted)");
  CHECK(ErrorOf(model, [](json& m) { m["version"] = 1; }) ==
        "m.json: version: 1, this build reads version 2 (train the model again)");
  CHECK(ErrorOf(model, [](json& m) { m.erase("format"); }) == "m.json: format: missing (not a viewaware model file)");
  CHECK(ErrorOf(model, [](json& m) { m["format"] = "labelme"; }) ==
        "m.json: format: expected \"viewaware-bn\", got \"labelme\"");
  CHECK(ErrorOf(model, [](json& m) { m["colour"] = 1; }) == "m.json: colour: unknown field");
  CHECK(ErrorOf(model, [](json& m) { m.erase("P(V)"); }) == "m.json: P(V): missing");
  CHECK(ErrorOf(model, [](json& m) { m["types"][1] = m["types"][0]; }) == "m.json: types[1]: \"t0\" twice");
  CHECK(ErrorOf(model, [](json& m) { m["viewpoints"] = 0; }) == "m.json: viewpoints: must be in 1..1000000, got 0");
  CHECK(ErrorOf(model, [](json& m) { m["covariance"] = "spherical"; }) ==
        "m.json: covariance: expected \"diagonal\" or \"full\", got \"spherical\"");
  CHECK(ErrorOf(model, [](json& m) { m["prior"]["dirichlet_ess"] = 0; }) ==
        "m.json: prior.dirichlet_ess: must be >= 1e-06, got 0");
  CHECK(ErrorOf(model, [](json& m) { m["prior"]["style_pooling"] = -0.5; }) ==
        "m.json: prior.style_pooling: must be >= 0.0, got -0.5");
  CHECK(ErrorOf(model, [](json& m) { m["prior"]["dirichlet_alpha"] = 2.0; }) ==
        "m.json: prior.dirichlet_alpha: unknown field");
  CHECK(ErrorOf(model, [](json& m) { m["structure"]["R"] = "two"; }) ==
        "m.json: structure.R: expected an integer, got \"two\"");
  CHECK(ErrorOf(model, [](json& m) { m["structure"]["S"]["chair"] = 1; }) ==
        "m.json: structure.S.chair: not one of the types");
  CHECK(ErrorOf(model, [](json& m) { m["P(R)"].push_back(0.0); }) ==
        "m.json: P(R): expected " + std::to_string(t.model.structure.r) + " entries (|R|), got " +
            std::to_string(t.model.structure.r + 1));
  CHECK(ErrorOf(model, [](json& m) { m["P(V)"] = {0.7, 0.7}; }) == "m.json: P(V): sums to 1.4, not 1");
  CHECK(ErrorOf(model, [](json& m) { m["P(V)"] = {1.5, -0.5}; }) == "m.json: P(V)[0]: must be in [0.0, 1.0], got 1.5");
  CHECK(ErrorOf(model, [&](json& m) { m["components"][t0]["count_values"] = {2, 1}; }) ==
        "m.json: components.t0.count_values[1]: not ascending");
  CHECK(ErrorOf(model, [&](json& m) { m["components"][t0]["styles"][0]["covariance"][0][0] = -1.0; }) ==
        "m.json: components.t0.styles[0].covariance[0][0]: a variance must be > 0, got -1.0");
  CHECK(ErrorOf(model, [&](json& m) { m["components"][t0]["styles"][0]["covariance"][0][1] = 0.1; }) ==
        "m.json: components.t0.styles[0].covariance[0][1]: non-zero in a diagonal covariance");
  CHECK(ErrorOf(model, [&](json& m) { m["components"][t0]["styles"][0]["mean"] = {1.0}; }) ==
        "m.json: components.t0.styles[0].mean: expected 3 entries (prior_mean's), got 1");
  CHECK(ErrorOf(model, [&](json& m) { m["components"][t0]["P(D|S)"][0][0] = {2.0}; }).find(
            "m.json: components.t0.P(D|S)[0][0]") == 0);
  CHECK(ErrorOf(model, [&](json& m) { m["components"].erase(t0); }) == "m.json: components.t0: missing");
  CHECK(ErrorOf(model, [](json& m) { m["training"] = json::array(); }) ==
        "m.json: training: empty (the enumeration picks the components among them)");
  CHECK(ErrorOf(model, [](json& m) { m["training"][3]["viewpoint"] = 7; }) ==
        "m.json: training[3].viewpoint: must be in 0..1, got 7");
  CHECK(ErrorOf(model, [&](json& m) { m["training"][0]["components"][t0]["geometry"] = {1.0, 2.0}; }) ==
        "m.json: training[0].components.t0.geometry: expected 3 entries (prior_mean's), got 2");
  CHECK(ErrorOf(model, [&](json& m) { m["training"][0]["components"][t0]["geometry"][0] = "x"; }) ==
        "m.json: training[0].components.t0.geometry[0]: expected a number, got \"x\"");
  CHECK(ErrorOf(model, [](json& m) { m["search"]["candidates"][0]["termination"] = "DONE"; }) ==
        "m.json: search.candidates[0].termination: unknown termination \"DONE\"");
  CHECK(ErrorOf(model, [](json& m) { m["search"]["chosen"] = 99; }).find("m.json: search.chosen: must be in -1..") == 0);
  // Not JSON, not an object.
  CHECK_THROWS_WITH_AS(ParseBnModelFile("{\"format\": ", "m.json"), doctest::Contains("m.json: malformed JSON"), InputError);
  CHECK_THROWS_WITH_AS(ParseBnModelFile("[1]", "m.json"), "m.json: expected a JSON object at the top level", InputError);
}

TEST_CASE("a full covariance that is not positive definite is refused") {
  const Trained t = TrainRandom(CovarianceModel::kFull);
  json model = BnModelToJson(t.model, t.data, &t.search);
  json& c = model["components"]["t1"]["styles"][0]["covariance"];
  const double big = 10.0 * std::sqrt(c[0][0].get<double>() * c[1][1].get<double>());
  c[0][1] = big;
  c[1][0] = big;
  CHECK_THROWS_WITH_AS(ParseBnModelFile(model.dump(), "m.json"),
                       "m.json: components.t1.styles[0].covariance: not positive definite", InputError);
  c[1][0] = 0.5 * big;
  CHECK_THROWS_WITH_AS(ParseBnModelFile(model.dump(), "m.json"),
                       "m.json: components.t1.styles[0].covariance[0][1]: not symmetric", InputError);
}

}  // namespace
}  // namespace viewaware
