// A training folder (annotations -> fitted image objects) and the model file of §4.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <utility>

#include "compose/compose_cache.h"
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

}  // namespace

namespace {

// One annotation of a training folder: read from the fit cache, or loaded, calibrated and
// fitted (then written to the cache). nullopt, with a warning, when its calibration or fit is
// unusable; its InputError when it does not load; TrainingCancelled (from `check`) once
// cancelled.
std::optional<ImageObject> FitFolderAnnotation(const std::string& path, const CategorySpec& spec,
                                               const TrainingFolderOptions& options, const ComposeOptions& keyed,
                                               CancelFlagObserver* stop, const std::function<void()>& check,
                                               std::vector<std::string>* warnings, TrainingFolderUse* use) {
  const std::string& cache_dir = options.cache_dir;
  std::string key;
  if (!cache_dir.empty()) {
    const internal::AnnotationBytes bytes = internal::ReadAnnotationBytes(path);
    key = internal::FitCacheKey(bytes, spec, keyed);
    SceneOptions geometry = keyed.scene;  // the features need no pixels
    geometry.build_colors = false;
    ImageObject object = internal::CachedFitObject(bytes, spec, geometry);
    if (const auto cached = internal::ReadFitCache(cache_dir, key, object)) {
      internal::RestoreFit(*cached, false, keyed.scene, &object);
      object.source_path = path;
      if (use != nullptr) ++use->cache_read;
      return object;
    }
  }
  ImageObject object = LoadImageObject(path, spec, SceneOptions(), nullptr);
  CalibrationOptions calibration;
  calibration.source = path;
  calibration.distortion = options.distortion;
  calibration.observers = stop->With();
  calibration.stop_requested = stop->StopRequested();
  CalibrationSummary calibrated;
  const bool calibrated_ok = Calibrate(calibration, CalibrationInputOf(object), &calibrated);
  check();
  if (!calibrated_ok) {
    if (warnings) warnings->push_back(path + ": calibration: " + calibrated.solve.message + "; skipped");
    return std::nullopt;
  }
  object.camera = calibrated.camera;
  ProxyFitOptions fit;
  fit.spec = &spec;
  fit.source = path;
  fit.observers = stop->With();
  ProxyFitSummary summary;
  const bool fitted = FitProxies(fit, calibrated.camera, &object, &summary);
  check();
  if (!fitted) {
    if (warnings) warnings->push_back(path + ": proxies: " + summary.BriefReport() + "; skipped");
    return std::nullopt;
  }
  if (!cache_dir.empty()) {
    ComposeSource source;
    source.path = path;
    source.object = std::move(object);
    if (internal::WriteFitCache(cache_dir, key, source) && use != nullptr) ++use->cache_written;
    object = std::move(source.object);
  }
  return object;
}

}  // namespace

std::vector<ImageObject> LoadTrainingObjects(const std::string& dir, const TrainingFolderOptions& options,
                                             std::vector<std::string>* warnings, TrainingFolderUse* use) {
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
  TrainingFolderUse counts;
  counts.annotations = static_cast<int>(paths.size());
  std::vector<ImageObject> objects;
  std::string first_category;
  CancelFlagObserver stop(options.cancel);
  const int total = static_cast<int>(paths.size());
  // Read before each annotation, after its calibration and fit (which it stops), and after the
  // last, each time after the progress report.
  size_t done = 0;
  const auto check = [&] {
    if (stop.Cancelled()) {
      throw TrainingCancelled(dir + ": cancelled after " + std::to_string(done) + " of " + std::to_string(paths.size()) + " annotations");
    }
  };
  const auto report = [&] {
    if (options.progress) options.progress(static_cast<int>(done), total);
    check();
  };
  // An annotation that does not load is skipped (named, with its reason) unless strict.
  const auto skip = [&](const InputError& e) {
    if (options.strict) throw e;
    if (warnings) warnings->push_back(std::string(e.what()) + "; skipped");
  };
  // The compose stage's fit cache (compose_cache.h), keyed as compose keys it: an annotation
  // that train, compose or synthesize fitted before is read; one fitted here is written
  // without textures (compositing computes them and rewrites the entry).
  ComposeOptions keyed;
  keyed.calibration.distortion = options.distortion;
  for (; done < paths.size(); ++done) {
    report();
    const std::string& path = paths[done];
    std::optional<CategorySpec> spec;
    try {
      spec = ResolveCategory(path, options.category);
    } catch (const InputError& e) {
      skip(e);
      continue;
    }
    if (first_category.empty()) first_category = spec->name;
    if (spec->name != first_category) {
      throw InputError(path, "category", "'" + spec->name + "', the first annotation's is '" + first_category + "'");
    }
    try {
      if (auto object = FitFolderAnnotation(path, *spec, options, keyed, &stop, check, warnings, &counts)) {
        objects.push_back(std::move(*object));
      }
    } catch (const InputError& e) {
      skip(e);
    }
  }
  report();
  counts.used = static_cast<int>(objects.size());
  counts.skipped = counts.annotations - counts.used;
  if (use != nullptr) *use = counts;
  if (counts.used < options.min_images) {
    throw InputError(dir, "annotations", std::to_string(counts.used) + " usable of " + std::to_string(counts.annotations) +
                                             ", the structure search needs at least " + std::to_string(options.min_images));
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
  out["prior"] = {{"dirichlet_ess", model.dirichlet_ess},
                  {"style_pooling", model.style_pooling},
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
