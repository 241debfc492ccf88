// The model file of §4 read back (the writer is BnModelToJson, training_io.cpp). Every field
// is checked before it is used: its JSON type, its size against the types, |R|, |S_l|, |V|
// and the geometry's dimension, probabilities in [0, 1] summing to one per CPT row,
// covariances symmetric positive definite, value lists ascending; unknown fields are
// refused (a typo is not silently dropped). A failure throws InputError(path, FIELD,
// REASON) with FIELD the JSON path, e.g. "components.seat.P(S|R,V)[0][1]".
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>

#include <Eigen/Cholesky>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_text.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using json = nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
// A CPT row may sum to one up to this (the writer's shortest round-trip decimals are exact;
// a hand edit to 6 decimals is accepted).
constexpr double kSumTolerance = 1e-6;
// Counts (instances, adjacencies) at most this: a model of more is nonsense.
constexpr int kMaxCount = 1000000;

std::string Shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

std::string Index(const std::string& field, size_t i) { return field + "[" + std::to_string(i) + "]"; }

std::string Member(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const {
    throw InputError(path_, field, reason);
  }

  // `node` is an object with exactly the keys `required` (and maybe `optional`).
  void Object(const json& node, const std::string& field, std::initializer_list<const char*> required,
              std::initializer_list<const char*> optional = {}) const {
    if (!node.is_object()) Fail(field.empty() ? "" : field, "expected an object, got " + Shown(node));
    for (const char* key : required) {
      if (!node.contains(key)) Fail(Member(field, key), "missing");
    }
    for (const auto& item : node.items()) {
      const auto known = [&](std::initializer_list<const char*> keys) {
        return std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
      };
      if (!known(required) && !known(optional)) Fail(Member(field, item.key()), "unknown field");
    }
  }

  const json& Array(const json& node, const std::string& field, long long size = -1,
                    const char* what = nullptr) const {
    if (!node.is_array()) Fail(field, "expected an array, got " + Shown(node));
    if (size >= 0 && static_cast<long long>(node.size()) != size) {
      Fail(field, "expected " + std::to_string(size) + " entries" + (what ? std::string(" (") + what + ")" : "") +
                      ", got " + std::to_string(node.size()));
    }
    return node;
  }

  std::string String(const json& node, const std::string& field) const {
    if (!node.is_string()) Fail(field, "expected a string, got " + Shown(node));
    std::string text = node.get<std::string>();
    if (text.empty()) Fail(field, "empty");
    return text;
  }

  int Int(const json& node, const std::string& field, int lo, int hi) const {
    if (!node.is_number_integer()) Fail(field, "expected an integer, got " + Shown(node));
    // Non-negative integers parse as unsigned, possibly beyond int64.
    const bool huge = node.is_number_unsigned() && node.get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
    const std::int64_t value = huge ? std::int64_t(hi) + 1 : node.get<std::int64_t>();
    if (value < lo || value > hi) {
      Fail(field, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + Shown(node));
    }
    return static_cast<int>(value);
  }

  // A finite number in [lo, hi] (lo_open: > lo); `null` reads as NaN when allowed.
  double Number(const json& node, const std::string& field, double lo = -kInf, double hi = kInf,
                bool lo_open = false, bool allow_null = false) const {
    if (allow_null && node.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!node.is_number()) Fail(field, "expected a number, got " + Shown(node));
    const double x = node.get<double>();
    if (!std::isfinite(x)) Fail(field, "not finite");
    if (x < lo || (lo_open && x == lo) || x > hi) {
      std::string range = lo_open ? "> " + Shown(json(lo)) : ">= " + Shown(json(lo));
      if (lo == -kInf) range = "<= " + Shown(json(hi));
      else if (hi != kInf) range = std::string(lo_open ? "in (" : "in [") + Shown(json(lo)) + ", " + Shown(json(hi)) + "]";
      Fail(field, "must be " + range + ", got " + Shown(node));
    }
    return x;
  }

  VectorXd Vector(const json& node, const std::string& field, long long size, const char* what,
                  double lo = -kInf, bool lo_open = false, bool allow_null = false) const {
    Array(node, field, size, what);
    VectorXd v(node.size());
    for (size_t i = 0; i < node.size(); ++i) v[i] = Number(node[i], Index(field, i), lo, kInf, lo_open, allow_null);
    return v;
  }

  // A probability distribution over `size` values (no check of the sum when size is 0).
  VectorXd Distribution(const json& node, const std::string& field, long long size, const char* what) const {
    Array(node, field, size, what);
    VectorXd p(node.size());
    for (size_t i = 0; i < node.size(); ++i) p[i] = Number(node[i], Index(field, i), 0.0, 1.0);
    if (p.size() > 0 && std::abs(p.sum() - 1.0) > kSumTolerance) {
      Fail(field, "sums to " + Shown(json(p.sum())) + ", not 1");
    }
    return p;
  }

  // rows x cols: each row a distribution (a CPT).
  MatrixXd Cpt(const json& node, const std::string& field, long long rows, const char* rows_what,
               long long cols, const char* cols_what) const {
    Array(node, field, rows, rows_what);
    MatrixXd m(rows, cols);
    for (long long r = 0; r < rows; ++r) m.row(r) = Distribution(node[r], Index(field, r), cols, cols_what).transpose();
    return m;
  }

  MatrixXd Matrix(const json& node, const std::string& field, long long size, const char* what) const {
    Array(node, field, size, what);
    MatrixXd m(size, size);
    for (long long r = 0; r < size; ++r) m.row(r) = Vector(node[r], Index(field, r), size, what).transpose();
    return m;
  }

  // A non-empty list of distinct integers in 0..kMaxCount, ascending.
  std::vector<int> ValueList(const json& node, const std::string& field) const {
    Array(node, field);
    if (node.empty()) Fail(field, "empty");
    std::vector<int> values;
    for (size_t i = 0; i < node.size(); ++i) {
      values.push_back(Int(node[i], Index(field, i), 0, kMaxCount));
      if (i > 0 && values[i] <= values[i - 1]) Fail(Index(field, i), "not ascending");
    }
    return values;
  }

  // `node` is an object keyed by component types, each of `types` (missing ones are found
  // when read).
  void OnlyTypes(const json& node, const std::string& field, const std::vector<std::string>& types) const {
    if (!node.is_object()) Fail(field, "expected an object, got " + Shown(node));
    for (const auto& item : node.items()) {
      if (std::find(types.begin(), types.end(), item.key()) == types.end()) {
        Fail(Member(field, item.key()), "not one of the types");
      }
    }
  }

  // |S_l| per type, an object over exactly the types.
  std::vector<int> StyleSizes(const json& node, const std::string& field,
                              const std::vector<std::string>& types) const {
    OnlyTypes(node, field, types);
    std::vector<int> s;
    for (const std::string& type : types) {
      if (!node.contains(type)) Fail(Member(field, type), "missing");
      s.push_back(Int(node[type], Member(field, type), 0, kMaxCount));
    }
    return s;
  }

 private:
  std::string path_;
};

// A style's covariance: symmetric positive definite; diagonal for the diagonal model.
void CheckCovariance(const Reader& in, const MatrixXd& c, CovarianceModel model, const std::string& field) {
  const int d = static_cast<int>(c.rows());
  for (int i = 0; i < d; ++i) {
    for (int j = 0; j < d; ++j) {
      const std::string entry = Index(Index(field, i), j);
      if (i == j && !(c(i, i) > 0.0)) in.Fail(entry, "a variance must be > 0, got " + Shown(json(c(i, i))));
      if (i == j) continue;
      if (model == CovarianceModel::kDiagonal && c(i, j) != 0.0) in.Fail(entry, "non-zero in a diagonal covariance");
      if (std::abs(c(i, j) - c(j, i)) > 1e-9 * std::sqrt(c(i, i) * c(j, j))) in.Fail(entry, "not symmetric");
    }
  }
  if (model == CovarianceModel::kFull && Eigen::LLT<MatrixXd>(c).info() != Eigen::Success) {
    in.Fail(field, "not positive definite");
  }
}

TypeModel ReadTypeModel(const Reader& in, const json& node, const std::string& field, const BnModel& model,
                        int styles) {
  const int R = model.structure.r, V = model.viewpoints;
  const int L = static_cast<int>(model.types.size());
  in.Object(node, field, {"count_values", "P(N|R)", "P(S|R,V)", "styles", "adjacency_values", "P(D|S)",
                          "prior_mean", "prior_variance"});
  TypeModel tm;
  tm.count_values = in.ValueList(node["count_values"], field + ".count_values");
  tm.p_count = in.Cpt(node["P(N|R)"], field + ".P(N|R)", R, "|R|", tm.count_values.size(), "count_values");
  const std::string style_field = field + ".P(S|R,V)";
  in.Array(node["P(S|R,V)"], style_field, V, "|V|");
  for (int v = 0; v < V; ++v) {
    tm.p_style.push_back(in.Cpt(node["P(S|R,V)"][v], Index(style_field, v), R, "|R|", styles, "|S|"));
  }
  tm.prior_mean = in.Vector(node["prior_mean"], field + ".prior_mean", -1, nullptr);
  const int d = static_cast<int>(tm.prior_mean.size());
  tm.prior_variance = in.Vector(node["prior_variance"], field + ".prior_variance", d, "prior_mean's", 0.0, true);
  if (styles > 0 && d == 0) in.Fail(field + ".prior_mean", "empty for a type with styles");
  const std::string styles_field = field + ".styles";
  in.Array(node["styles"], styles_field, styles, "|S|");
  for (int s = 0; s < styles; ++s) {
    const json& style = node["styles"][s];
    const std::string sf = Index(styles_field, s);
    in.Object(style, sf, {"mean", "covariance"});
    tm.mean.push_back(in.Vector(style["mean"], sf + ".mean", d, "prior_mean's"));
    tm.covariance.push_back(in.Matrix(style["covariance"], sf + ".covariance", d, "prior_mean's"));
    CheckCovariance(in, tm.covariance.back(), model.covariance, sf + ".covariance");
  }
  const std::string values_field = field + ".adjacency_values";
  in.Array(node["adjacency_values"], values_field, L, "the types");
  for (int j = 0; j < L; ++j) tm.adjacency_values.push_back(in.ValueList(node["adjacency_values"][j], Index(values_field, j)));
  const std::string adjacency_field = field + ".P(D|S)";
  in.Array(node["P(D|S)"], adjacency_field, L, "the types");
  for (int j = 0; j < L; ++j) {
    tm.p_adjacency.push_back(in.Cpt(node["P(D|S)"][j], Index(adjacency_field, j), styles, "|S|",
                                    tm.adjacency_values[j].size(), "adjacency_values"));
  }
  return tm;
}

Observation ReadObservation(const Reader& in, const json& node, const std::string& field, const BnModel& model) {
  const int L = static_cast<int>(model.types.size());
  in.Object(node, field, {"source", "viewpoint", "components"});
  Observation o;
  o.source = in.String(node["source"], field + ".source");
  o.viewpoint = in.Int(node["viewpoint"], field + ".viewpoint", 0, model.viewpoints - 1);
  const json& components = node["components"];
  const std::string cf = field + ".components";
  in.OnlyTypes(components, cf, model.types);
  for (int l = 0; l < L; ++l) {
    const std::string& type = model.types[l];
    const std::string tf = Member(cf, type);
    if (!components.contains(type)) in.Fail(tf, "missing");
    const json& t = components[type];
    in.Object(t, tf, {"count", "geometry", "adjacency"});
    TypeObservation obs;
    obs.count = in.Int(t["count"], tf + ".count", 0, kMaxCount);
    const int d = static_cast<int>(model.type_models[l].prior_mean.size());
    if (obs.count > 0 && model.structure.s[l] == 0) {
      in.Fail(tf + ".count", std::to_string(obs.count) + " instances of a type with no styles (structure.S." + type + " is 0)");
    }
    obs.geometry = in.Vector(t["geometry"], tf + ".geometry", obs.count > 0 ? d : 0,
                             obs.count > 0 ? "prior_mean's" : "absent type", -kInf, false, true);
    in.Array(t["adjacency"], tf + ".adjacency", L, "the types");
    for (int j = 0; j < L; ++j) {
      obs.adjacency.push_back(in.Int(t["adjacency"][j], Index(tf + ".adjacency", j), 0, kMaxCount));
      if (obs.count == 0 && obs.adjacency.back() != 0) in.Fail(Index(tf + ".adjacency", j), "non-zero for an absent type");
    }
    o.types.push_back(std::move(obs));
  }
  return o;
}

StructureSearchSummary ReadSearch(const Reader& in, const json& node, const std::vector<std::string>& types) {
  in.Object(node, "search", {"chosen", "candidates"});
  StructureSearchSummary search;
  const json& candidates = in.Array(node["candidates"], "search.candidates");
  for (size_t i = 0; i < candidates.size(); ++i) {
    const std::string f = Index("search.candidates", i);
    const json& c = candidates[i];
    in.Object(c, f, {"R", "S", "step", "log_likelihood", "log_prior", "parameters", "bic", "iterations", "termination"});
    StructureCandidate candidate;
    candidate.structure.r = in.Int(c["R"], f + ".R", 1, kMaxCount);
    candidate.structure.s = in.StyleSizes(c["S"], f + ".S", types);
    candidate.step = in.Int(c["step"], f + ".step", 0, kMaxCount);
    candidate.log_likelihood = in.Number(c["log_likelihood"], f + ".log_likelihood", -kInf, kInf, false, true);
    candidate.log_prior = in.Number(c["log_prior"], f + ".log_prior", -kInf, kInf, false, true);
    candidate.parameters = in.Int(c["parameters"], f + ".parameters", 0, std::numeric_limits<int>::max());
    candidate.bic = in.Number(c["bic"], f + ".bic", -kInf, kInf, false, true);
    candidate.solve.iterations = in.Int(c["iterations"], f + ".iterations", 0, std::numeric_limits<int>::max());
    if (!TerminationFromString(in.String(c["termination"], f + ".termination"), &candidate.solve.termination)) {
      in.Fail(f + ".termination", "unknown termination " + Shown(c["termination"]));
    }
    search.candidates.push_back(candidate);
  }
  search.chosen = in.Int(node["chosen"], "search.chosen", -1, static_cast<int>(candidates.size()) - 1);
  return search;
}

}  // namespace

BnModelFile ParseBnModelFile(const std::string& text, const std::string& path) {
  const json root = ParseJsonText<json>(text, path);
  const Reader in(path);
  if (!root.is_object()) in.Fail("", "expected a JSON object at the top level");
  // Format and version first: a file of another version is named as such, not by the first
  // field it lacks.
  if (!root.contains("format")) in.Fail("format", "missing (not a viewaware model file)");
  if (root["format"] != "viewaware-bn") in.Fail("format", "expected \"viewaware-bn\", got " + Shown(root["format"]));
  if (!root.contains("version")) in.Fail("version", "missing");
  if (root["version"] != kBnModelFileVersion) {
    in.Fail("version", Shown(root["version"]) + ", this build reads version " + std::to_string(kBnModelFileVersion) +
                           " (train the model again)");
  }
  in.Object(root, "", {"format", "version", "category", "types", "viewpoints", "covariance", "prior", "structure",
                       "P(R)", "P(V)", "components", "training"},
            {"search"});
  BnModelFile file;
  BnModel& model = file.model;
  TrainingSet& data = file.data;
  data.category = in.String(root["category"], "category");
  in.Array(root["types"], "types");
  if (root["types"].empty()) in.Fail("types", "empty");
  for (size_t l = 0; l < root["types"].size(); ++l) {
    model.types.push_back(in.String(root["types"][l], Index("types", l)));
    if (std::count(model.types.begin(), model.types.end(), model.types.back()) > 1) {
      in.Fail(Index("types", l), "\"" + model.types.back() + "\" twice");
    }
  }
  const int L = static_cast<int>(model.types.size());
  model.viewpoints = in.Int(root["viewpoints"], "viewpoints", 1, kMaxCount);
  const json& covariance = root["covariance"];
  if (covariance == "diagonal") {
    model.covariance = CovarianceModel::kDiagonal;
  } else if (covariance == "full") {
    model.covariance = CovarianceModel::kFull;
  } else {
    in.Fail("covariance", "expected \"diagonal\" or \"full\", got " + Shown(covariance));
  }
  const json& prior = root["prior"];
  in.Object(prior, "prior", {"dirichlet_ess", "style_pooling", "mean_prior_weight", "covariance_prior_weight"});
  model.dirichlet_ess = in.Number(prior["dirichlet_ess"], "prior.dirichlet_ess", 1e-6);
  model.style_pooling = in.Number(prior["style_pooling"], "prior.style_pooling", 0.0);
  model.mean_prior_weight = in.Number(prior["mean_prior_weight"], "prior.mean_prior_weight", 0.0, kInf, true);
  model.covariance_prior_weight =
      in.Number(prior["covariance_prior_weight"], "prior.covariance_prior_weight", 0.0, kInf, true);
  const json& structure = root["structure"];
  in.Object(structure, "structure", {"R", "S"});
  model.structure.r = in.Int(structure["R"], "structure.R", 1, kMaxCount);
  model.structure.s = in.StyleSizes(structure["S"], "structure.S", model.types);
  model.p_r = in.Distribution(root["P(R)"], "P(R)", model.structure.r, "|R|");
  model.p_v = in.Distribution(root["P(V)"], "P(V)", model.viewpoints, "viewpoints");
  const json& components = root["components"];
  in.OnlyTypes(components, "components", model.types);
  for (int l = 0; l < L; ++l) {
    const std::string field = Member("components", model.types[l]);
    if (!components.contains(model.types[l])) in.Fail(field, "missing");
    model.type_models.push_back(ReadTypeModel(in, components[model.types[l]], field, model, model.structure.s[l]));
  }
  data.types = model.types;
  data.viewpoints = model.viewpoints;
  const json& training = in.Array(root["training"], "training");
  if (training.empty()) in.Fail("training", "empty (the enumeration picks the components among them)");
  for (size_t k = 0; k < training.size(); ++k) {
    data.observations.push_back(ReadObservation(in, training[k], Index("training", k), model));
  }
  std::string why;
  if (!data.IsValid(&why)) in.Fail("training", why);
  if (root.contains("search")) {
    file.has_search = true;
    file.search = ReadSearch(in, root["search"], model.types);
  }
  return file;
}

BnModelFile ReadBnModelFile(const std::string& path) {
  return ParseBnModelFile(ReadFileToString(path), path);
}

}  // namespace viewaware
