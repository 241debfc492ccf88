// viewaware train DIR --out MODEL.json [--category NAME] [--trace T.jsonl] [--json] [--strict]
//                     [--seed S] [--restarts N] [--dirichlet-ess E] [--style-pooling B] [--no-cache] [--cache-dir DIR]
// Image object synthesis, training (§4.1): fits every annotation of a category folder
// (calibration, cuboids), extracts the features, searches the structure by BIC with MAP-EM
// for each candidate, and writes the model file (viewaware/synthesis.h documents it).
// --trace: one "em" run per candidate structure. Ctrl-C cancels (nothing written, exit 1).
// An annotation that cannot be used is skipped with a warning naming it and why, and stderr
// says "DIR: 59 of 60 annotations used, 1 skipped"; --strict makes it an error (exit 2).
// --json prints
//   {"chosen": {"R": r, "S": {type: size}}, "candidates": [...], "images": K, "viewpoints": V,
//    "warnings": [...], "annotations": {"found", "used", "skipped"}, "time_s": {"fit": .., "search": ..}},
//   and when every annotation has a
//   <stem>.truth.json beside it (generated data): "ari_family" (the adjusted Rand index of
//   the MAP R per image against the truth's "family"), "ari_style" (the median over the
//   component types whose truth has two styles or more of the ARI of the MAP S_l against
//   the parts' "style", over the images with that type) and "ari_style_per_type"
//   {type: {ari, images, styles (true), learnt (distinct MAP values)}}, and "truth_structure"
//   {R, S, log_likelihood, parameters, bic}: the truth's own structure (|R| = its families,
//   |S_l| = its styles per type) fitted with EM started from the truth's assignment. When its
//   J ("bic") is below the chosen structure's, BIC itself prefers the smaller model at this
//   data size, whatever the search does; when above, the search missed it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "viewaware/demo.h"
#include "viewaware/file_io.h"
#include "viewaware/geometry.h"
#include "viewaware/rand_index.h"
#include "viewaware/synthesis.h"
#include "viewaware/trace.h"

namespace viewaware::cli {
namespace {

// Fewer images cannot separate styles: with K < 4 every candidate beyond the start has more
// parameters than observations.
constexpr int kMinTrainingImages = 4;

struct TrainArgs {
  std::string dir, out, category, trace;
  std::uint64_t seed = 1;
  int restarts = 4;
  double dirichlet_ess = EmOptions().dirichlet_ess;
  double style_pooling = EmOptions().style_pooling;
  bool json = false, strict = false;
  std::array<double, 5> distortion{};
  ComposeCacheArgs cache;
};

// The training set with its sources relative to the model file's folder, as the model file
// stores them (synthesize finds them from there, whatever its working folder).
TrainingSet SourcesRelativeTo(const std::string& model_path, TrainingSet data) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::absolute(model_path).parent_path();
  for (Observation& o : data.observations) {
    o.source = fs::absolute(o.source).lexically_normal().lexically_relative(folder).string();
  }
  return data;
}

// The truth file beside an annotation (stem.json -> stem.truth.json), or "" when there is none.
std::string TruthPathOf(const std::string& annotation) {
  namespace fs = std::filesystem;
  fs::path path(annotation);
  path.replace_extension(".truth.json");
  return fs::exists(path) ? path.string() : std::string();
}

// The learnt latent styles (MAP posterior per image) against the generator's truth: the
// JSON fields "ari_family", "ari_style" and "ari_style_per_type", or an empty object when
// an annotation has no truth file (or a truth file names no family).
// Index of `name` in `names`, appended when new.
int IndexOf(const std::string& name, std::vector<std::string>* names) {
  const auto found = std::find(names->begin(), names->end(), name);
  if (found != names->end()) return static_cast<int>(found - names->begin());
  names->push_back(name);
  return static_cast<int>(names->size()) - 1;
}

// The truth's structure fitted from the truth's assignment (see the file comment).
nlohmann::ordered_json TruthStructure(const EmOptions& em, const TrainingSet& data, const std::vector<DemoTruth>& truths) {
  const int K = static_cast<int>(data.observations.size()), L = static_cast<int>(data.types.size());
  BnAssignment truth;
  truth.s.assign(L, std::vector<int>(K, -1));
  std::vector<std::string> families;
  std::vector<std::vector<std::string>> styles(L);
  for (int k = 0; k < K; ++k) {
    truth.r.push_back(IndexOf(truths[k].family, &families));
    for (int l = 0; l < L; ++l) {
      if (data.observations[k].types[l].count == 0) continue;
      for (const DemoPartTruth& part : truths[k].parts) {
        if (part.component == data.types[l]) {
          truth.s[l][k] = IndexOf(part.style, &styles[l]);
          break;
        }
      }
      if (truth.s[l][k] < 0) return nlohmann::ordered_json();  // an annotated part the truth lacks
    }
  }
  BnStructure structure{static_cast<int>(families.size()), {}};
  nlohmann::ordered_json sizes = nlohmann::ordered_json::object();
  for (int l = 0; l < L; ++l) {
    structure.s.push_back(static_cast<int>(styles[l].size()));
    sizes[data.types[l]] = structure.s.back();
  }
  EmOptions options = em;
  options.observers.clear();
  options.stop_requested = nullptr;  // the model is written by now: the report completes
  options.start = &truth;
  BnModel model;
  EmSummary summary;
  if (!FitBn(options, data, structure, &model, &summary)) return nlohmann::ordered_json();
  const int m = FreeParameterCount(model);
  return {{"R", structure.r},
          {"S", sizes},
          {"log_likelihood", summary.log_likelihood},
          {"parameters", m},
          {"bic", BicScore(summary.log_likelihood, m, K)}};
}

nlohmann::ordered_json TruthAgreement(const BnModel& model, const TrainingSet& data, const EmOptions& em) {
  std::vector<DemoTruth> truths;
  for (const Observation& observation : data.observations) {
    const std::string path = TruthPathOf(observation.source);
    if (path.empty()) return nlohmann::ordered_json::object();
    truths.push_back(ReadDemoTruth(path));
    if (truths.back().family.empty()) return nlohmann::ordered_json::object();
  }
  const BnAssignment map = MapAssignment(model, data);
  std::vector<std::string> true_family;
  for (const DemoTruth& truth : truths) true_family.push_back(truth.family);
  nlohmann::ordered_json out;
  out["ari_family"] = AdjustedRandIndex(map.r, true_family);
  nlohmann::ordered_json per_type = nlohmann::ordered_json::object();
  std::vector<double> informative;
  for (size_t l = 0; l < data.types.size(); ++l) {
    std::vector<int> learnt;
    std::vector<std::string> truth;
    for (size_t k = 0; k < truths.size(); ++k) {
      if (data.observations[k].types[l].count == 0) continue;
      for (const DemoPartTruth& part : truths[k].parts) {  // instances share their style
        if (part.component != data.types[l]) continue;
        learnt.push_back(map.s[l][k]);
        truth.push_back(part.style);
        break;
      }
    }
    if (learnt.empty()) continue;
    const double ari = AdjustedRandIndex(learnt, truth);
    const int styles = static_cast<int>(std::set<std::string>(truth.begin(), truth.end()).size());
    per_type[data.types[l]] = {{"ari", ari},
                               {"images", learnt.size()},
                               {"styles", styles},
                               {"learnt", std::set<int>(learnt.begin(), learnt.end()).size()}};
    if (styles >= 2) informative.push_back(ari);
  }
  out["ari_style"] = informative.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(Median(informative));
  out["ari_style_per_type"] = per_type;
  out["truth_structure"] = TruthStructure(em, data, truths);
  return out;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int RunTrain(const TrainArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  // Ctrl-C stops the fit of the folder's annotations at once, or the structure search within
  // one EM iteration: nothing is written, exit 1.
  const InterruptScope interrupt;
  std::vector<std::string> warnings;
  std::vector<ImageObject> objects;
  const std::string cache_dir = ComposeCacheDir(args.cache);
  TrainingFolderUse use;
  try {
    TrainingFolderOptions folder;
    folder.category = args.category;
    folder.min_images = kMinTrainingImages;
    folder.distortion = args.distortion;
    folder.cancel = interrupt.flag();
    folder.cache_dir = cache_dir;
    folder.strict = args.strict;
    // The bar ends its line when the fit ends, cancelled or not (it lives in this block).
    std::unique_ptr<ProgressBar> bar;
    folder.progress = [&](int done, int total) {
      if (!bar) bar = std::make_unique<ProgressBar>("fitting annotations", total, &interrupt);
      bar->Draw(done);
    };
    objects = LoadTrainingObjects(args.dir, folder, &warnings, &use);
  } catch (const TrainingCancelled& e) {
    std::fprintf(stderr, "%s; nothing written\n", e.what());
    return kExitUnusable;
  }
  for (const std::string& warning : warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  ReportComposeCache(cache_dir, use.cache_read, use.cache_written);
  std::fprintf(stderr, "%s: %d of %d annotations used, %d skipped\n", args.dir.c_str(), use.used, use.annotations,
               use.skipped);
  const CategorySpec spec = LoadCategorySpec(objects.front().category);
  const TrainingSet data = ExtractFeatures(FeatureOptions(), spec, objects);
  const double fit_s = Seconds(start);

  const auto search_start = std::chrono::steady_clock::now();
  StructureSearchOptions options;
  options.em.seed = args.seed;
  options.em.restarts = args.restarts;
  options.em.dirichlet_ess = args.dirichlet_ess;
  options.em.style_pooling = args.style_pooling;
  options.em.source = args.dir;
  // Ctrl-C stops the search too, within one EM iteration (the candidates are fitted
  // unobserved, the observers see them only once a step is done).
  if (const std::atomic<bool>* flag = interrupt.flag()) options.em.stop_requested = [flag] { return flag->load(); };
  TraceListRecorder recorder;  // one trace per candidate structure
  if (!args.trace.empty()) options.em.observers.push_back(&recorder);
  BnModel model;
  StructureSearchSummary search;
  const bool ok = SearchStructure(options, data, &model, &search);
  const double search_s = Seconds(search_start);
  if (interrupt.interrupted()) {
    std::fprintf(stderr, "%s: cancelled during the structure search; nothing written\n", args.dir.c_str());
    return kExitUnusable;
  }
  std::fprintf(stderr, "%s\n", search.BriefReport(data.types).c_str());
  if (!args.trace.empty()) WriteTraces(args.trace, recorder.traces());
  if (!ok) {
    std::fprintf(stderr, "error: %s: %s\n", args.dir.c_str(), search.message.c_str());
    return kExitUnusable;
  }
  WriteFileAtomically(args.out, BnModelToJson(model, SourcesRelativeTo(args.out, data), &search).dump(1) + "\n");
  std::fprintf(stderr, "wrote %s (%zu images, %d viewpoint clusters; fit %.2f s, search %.3f s)\n",
               args.out.c_str(), data.observations.size(), data.viewpoints, fit_s, search_s);
  if (args.json) {
    nlohmann::ordered_json out = StructureSearchToJson(search, data.types);
    const nlohmann::ordered_json candidates = out["candidates"];
    nlohmann::ordered_json summary = {
        {"chosen", {{"R", model.structure.r}, {"S", candidates[search.chosen]["S"]}}},
        {"candidates", candidates},
        {"category", data.category},
        {"images", data.observations.size()},
        {"viewpoints", data.viewpoints},
        {"model", args.out},
        {"warnings", warnings},
        {"annotations", {{"found", use.annotations}, {"used", use.used}, {"skipped", use.skipped}}},
        {"time_s", {{"fit", fit_s}, {"search", search_s}}}};
    summary.update(TruthAgreement(model, data, options.em));
    std::printf("%s\n", summary.dump(2).c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterTrain(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand(
      "train", "learn a category's Bayesian network from its annotations (§4.1)");
  train->add_option("dir", args->dir, "folder of one category's annotations (searched recursively)")
      ->required();
  train->add_option("--out", args->out, "the model file to write (JSON)")->required();
  AddCategoryOption(train, &args->category);
  AddDistortionOption(train, &args->distortion, "the annotations are undistorted first");
  train->add_option("--trace", args->trace, "write the EM of every candidate structure (JSON Lines)");
  train->add_option("--seed", args->seed, "EM restarts' seed (deterministic)");
  train->add_option("--restarts", args->restarts, "EM restarts per candidate structure")
      ->check(CLI::PositiveNumber);
  train->add_option("--dirichlet-ess", args->dirichlet_ess,
                    "the CPTs' BDeu prior: pseudo-observations per CPT, spread over its cells (default 2)")
      ->check(FiniteNumberCheck([](double value) { return value >= 1e-6; },
                                "a finite equivalent sample size >= 1e-6", "ESS"));
  train->add_option("--style-pooling", args->style_pooling,
                    "pseudo-observations pulling each viewpoint's P(S_l | R, V) row towards the R value's "
                    "pooled row (default 2; 0: independent rows)")
      ->check(FiniteNumberCheck([](double value) { return value >= 0.0; }, "a finite weight >= 0", "BETA"));
  train->add_flag("--json", args->json, "print one JSON object on stdout");
  train->add_flag("--strict", args->strict,
                  "an annotation that cannot be used (malformed, a degenerate frame) fails the "
                  "whole folder (exit 2) instead of being skipped with a warning");
  AddComposeCacheOptions(train, &args->cache);
  train->callback([args, exit_code] { *exit_code = RunGuarded([&] { return RunTrain(*args); }); });
}

}  // namespace viewaware::cli
