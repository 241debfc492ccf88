// A training folder (annotations -> fitted image objects) and the model file of §4.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <utility>

#include "viewaware/calibration.h"
#include "viewaware/compose.h"
#include "viewaware/errors.h"
#include "viewaware/proxies.h"
#include "viewaware/synthesis.h"

namespace viewaware {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using json = nlohmann::ordered_json;

namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A model file begins {"format": "viewaware-bn", ...} (BnModelToJson's first key).
bool IsModelFile(const std::string& path) {
  std::ifstream in(path);
  char head[64] = {};
  in.read(head, sizeof(head) - 1);
  return std::string(head).find("\"viewaware-bn\"") != std::string::npos;
}

// What SourceCache::Get says of an annotation whose calibration or cuboid fit is unusable, as
// "calibration: MESSAGE" or "proxies: MESSAGE"; "" for any other error (an unreadable file).
std::string UnusableFit(const InputError& e, const std::string& path, const std::string& field) {
  if (e.file() != path || e.field() != field) return "";
  const std::pair<const char*, const char*> kinds[] = {{": calibration failed: ", "calibration: "},
                                                       {": cuboid fit failed: ", "proxies: "}};
  for (const auto& [said, as] : kinds) {
    const std::string prefix = path + said;
    if (e.reason().compare(0, prefix.size(), prefix) == 0) return as + e.reason().substr(prefix.size());
  }
  return "";
}

}  // namespace

std::vector<ImageObject> LoadTrainingObjects(const std::string& dir, const std::string& category,
                                             int min_images, std::vector<std::string>* warnings,
                                             const std::array<double, 5>& distortion,
                                             const std::atomic<bool>* cancel,
                                             const std::string& cache_dir, FitCacheUse* cache_use) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "not a folder");
  std::vector<std::string> paths;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() != ".json" || name == "category.json") continue;
    if (EndsWith(name, ".truth.json") || EndsWith(name, ".spec.json")) continue;  // truth, compose cases
    if (IsModelFile(entry.path().string())) continue;  // a model trained on the folder
    paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  std::vector<ImageObject> objects;
  std::string first_category;
  // Through the compose stage's preparation: the fit cache when `cache_dir` names one (an
  // annotation fitted by an earlier train, compose or synthesize is read, not refitted), the
  // same calibration and cuboid fit otherwise (default options, the lens's distortion).
  ComposeOptions options;
  options.cache_dir = cache_dir;
  options.cancel = cancel;
  options.calibration.distortion = distortion;
  constexpr const char* kField = "annotation";
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string& path = paths[i];
    auto cancelled = [&] {
      return TrainingCancelled(dir + ": cancelled after " + std::to_string(i) + " of " + std::to_string(paths.size()) + " annotations");
    };
    if (cancel != nullptr && cancel->load()) throw cancelled();
    const CategorySpec spec = ResolveCategory(path, category);
    if (first_category.empty()) first_category = spec.name;
    if (spec.name != first_category) {
      throw InputError(path, "category", "'" + spec.name + "', the first annotation's is '" + first_category + "'");
    }
    SourceCache sources;  // one annotation at a time: its textures go with it
    std::shared_ptr<const ComposeSource> source;
    try {
      source = sources.Get(path, spec, options, path, kField);
    } catch (const ComposeCancelled&) {
      throw cancelled();
    } catch (const InputError& e) {
      const std::string unusable = UnusableFit(e, path, kField);
      if (unusable.empty()) throw;
      if (warnings) warnings->push_back(path + ": " + unusable + "; left out");
      continue;
    }
    if (cache_use != nullptr) {
      cache_use->read += sources.disk_hits();
      cache_use->written += sources.disk_writes();
    }
    ImageObject object = source->object;
    for (Component& component : object.components) component.texture = Image();  // compositing's
    objects.push_back(std::move(object));
  }
  if (static_cast<int>(objects.size()) < min_images) {
    throw InputError(dir, "annotations", std::to_string(objects.size()) + " usable, the structure search needs at least " + std::to_string(min_images));
  }
  return objects;
}

namespace {

json Vector(const VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }

json Matrix(const MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) rows.push_back(Vector(m.row(r).transpose()));
  return rows;
}

json StylesSizes(const BnStructure& structure, const std::vector<std::string>& types) {
  json s = json::object();
  for (size_t l = 0; l < types.size(); ++l) s[types[l]] = structure.s[l];
  return s;
}

}  // namespace

json StructureSearchToJson(const StructureSearchSummary& search, const std::vector<std::string>& types) {
  json candidates = json::array();
  for (const StructureCandidate& c : search.candidates) {
    candidates.push_back({{"R", c.structure.r},
                          {"S", StylesSizes(c.structure, types)},
                          {"step", c.step},
                          {"log_likelihood", c.log_likelihood},
                          {"log_prior", c.log_prior},
                          {"parameters", c.parameters},
                          {"bic", c.bic},
                          {"iterations", c.solve.iterations},
                          {"termination", ToString(c.solve.termination)}});
  }
  return {{"chosen", search.chosen}, {"candidates", candidates}};
}

json BnModelToJson(const BnModel& model, const TrainingSet& data, const StructureSearchSummary* search) {
  json out;
  out["format"] = "viewaware-bn";
  out["version"] = kBnModelFileVersion;
  out["category"] = data.category;
  out["types"] = model.types;
  out["viewpoints"] = model.viewpoints;
  out["covariance"] = model.covariance == CovarianceModel::kDiagonal ? "diagonal" : "full";
  out["prior"] = {{"dirichlet_alpha", model.dirichlet_alpha},
                  {"mean_prior_weight", model.mean_prior_weight},
                  {"covariance_prior_weight", model.covariance_prior_weight}};
  out["structure"] = {{"R", model.structure.r}, {"S", StylesSizes(model.structure, model.types)}};
  out["P(R)"] = Vector(model.p_r);
  out["P(V)"] = Vector(model.p_v);
  json components = json::object();
  for (size_t l = 0; l < model.types.size(); ++l) {
    const TypeModel& tm = model.type_models[l];
    json c;
    c["count_values"] = tm.count_values;
    c["P(N|R)"] = Matrix(tm.p_count);
    json style = json::array();
    for (const MatrixXd& p : tm.p_style) style.push_back(Matrix(p));
    c["P(S|R,V)"] = style;
    json styles = json::array();
    for (size_t s = 0; s < tm.mean.size(); ++s) styles.push_back({{"mean", Vector(tm.mean[s])}, {"covariance", Matrix(tm.covariance[s])}});
    c["styles"] = styles;
    c["adjacency_values"] = tm.adjacency_values;
    json adjacency = json::array();
    for (const MatrixXd& p : tm.p_adjacency) adjacency.push_back(Matrix(p));
    c["P(D|S)"] = adjacency;
    c["prior_mean"] = Vector(tm.prior_mean);
    c["prior_variance"] = Vector(tm.prior_variance);
    components[model.types[l]] = c;
  }
  out["components"] = components;
  json training = json::array();
  for (const Observation& o : data.observations) {
    json types = json::object();
    for (size_t l = 0; l < data.types.size(); ++l) {
      const TypeObservation& t = o.types[l];
      types[data.types[l]] = {{"count", t.count}, {"geometry", Vector(t.geometry)}, {"adjacency", t.adjacency}};
    }
    training.push_back({{"source", o.source}, {"viewpoint", o.viewpoint}, {"components", types}});
  }
  out["training"] = training;
  if (search) out["search"] = StructureSearchToJson(*search, model.types);
  return out;
}

}  // namespace viewaware
