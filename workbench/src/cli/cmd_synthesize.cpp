// viewaware synthesize MODEL.json --out OUT_DIR [--count N] [--viewpoint K] [--threshold 1e-10]
//                      [--shard I/N] [--warp moments|least-squares] [--json]
// Image object synthesis (§4.2, Fig. 13): enumerates the model's component sets (DFS from R,
// pruned below the threshold; V fixed by --viewpoint or enumerated), keeps the N most
// probable (the batch), takes the I-th of N equal parts of it (--shard), makes each set a
// compose spec (SynthesisComposeSpec: base = the source of the base component, seen with
// its camera) and composites it with compose's pipeline on both cores. Writes
// OUT_DIR/<n>.png (n = the set's rank in the batch, so the shards' files never collide),
// OUT_DIR/manifest.json and OUT_DIR/histograms.png, each to a temporary name and renamed.
// Every source is fitted once (one SourceCache, filled before the workers start, read-only
// while they run). Ctrl-C: the workers finish the objects in hand, the manifest lists what
// was written ("cancelled": true), exit 1.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "viewaware/compose.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/synthesis.h"

namespace viewaware::cli {
namespace {

using nlohmann::ordered_json;

constexpr int kWorkers = 2;  // this machine's cores
constexpr int kEnumerated = std::numeric_limits<int>::min();  // no --viewpoint

struct SynthesizeArgs {
  std::string model, out, shard = "1/1";
  int count = 100;
  int viewpoint = kEnumerated;
  double threshold = 1e-10;
  bool json = false;
  WarpModel warp = WarpModel::kMoments;
  ComposeCacheArgs cache;
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// "0001.png": the rank in the batch, 1-based, at least four digits.
std::string FileName(int rank, int batch) {
  const int digits = std::max(4, static_cast<int>(std::to_string(batch).size()));
  std::string number = std::to_string(rank + 1);
  return std::string(digits - number.size(), '0') + number + ".png";
}

// One object of the batch: its set, its spec, and after compositing its manifest entry.
struct Item {
  int rank = 0;
  const ComponentSet* set = nullptr;
  ComposeSpec spec;
  std::optional<ordered_json> entry;  // written
  std::string error;                  // not written: why
};

ordered_json Entry(const Item& item, const Composition& composition, const std::string& file_name, const std::map<std::string, std::string>& names) {
  ordered_json components = ordered_json::array();
  for (const ComposedComponent& part : composition.components) {
    const std::string& path = composition.sources[part.source]->path;
    const auto name = names.find(path);
    components.push_back({{"component", part.name}, {"source", name == names.end() ? path : name->second}});
  }
  return {{"file", file_name},
          {"probability", item.set->probability},
          {"viewpoint", item.set->viewpoint},
          {"new", item.set->is_new},
          {"base", item.spec.base},
          {"components", components},
          {"component_count", item.set->components()},
          {"source_images", item.set->source_images()}};
}

// Value -> how many objects, as {"3": 10, ...}.
ordered_json Tally(const std::vector<int>& values) {
  std::map<int, int> counts;
  for (int v : values) ++counts[v];
  ordered_json out = ordered_json::object();
  for (const auto& [v, n] : counts) out[std::to_string(v)] = n;
  return out;
}

int RunSynthesize(const SynthesizeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  if (args.count < 1) throw InputError("--count", "", "must be at least 1, got " + std::to_string(args.count));
  if (!(args.threshold >= 0.0 && args.threshold < 1.0)) {
    throw InputError("--threshold", "", "must be in [0, 1), got " + std::to_string(args.threshold));
  }
  int shard = 1, shards = 1;
  std::string why;
  if (!ParseShard(args.shard, &shard, &shards, &why)) throw InputError("--shard", "", why);

  const BnModelFile file = ReadBnModelFile(args.model);
  const TrainingSet& data = file.data;
  const bool fixed = args.viewpoint != kEnumerated;
  if (fixed && (args.viewpoint < 0 || args.viewpoint >= data.viewpoints)) {
    throw InputError(args.model, "--viewpoint",
                     std::to_string(args.viewpoint) + " is outside 0.." + std::to_string(data.viewpoints - 1) +
                         " (the model's viewpoint clusters)");
  }
  CategorySpec category;
  try {
    category = LoadCategorySpec(data.category);
  } catch (const InputError& e) {
    throw InputError(args.model, "category", e.reason());
  }

  // The batch: the `count` most probable sets; this process does its shard.
  EnumerationOptions enumeration;
  enumeration.threshold = args.threshold;
  enumeration.viewpoint = fixed ? args.viewpoint : -1;
  EnumerationSummary enumerated;
  std::vector<ComponentSet> all, sets;  // sets: the ones that can be assembled, in rank order
  // The enumeration keeps its max_sets most probable sets, always the head of the whole
  // ranking; the batch needs `count` of them that connect. Keep 4 x count (at least 1 000),
  // four times more while too few connect, until the ranking is exhausted or 100 000 (or
  // 4 x count) are kept. Every shard meets the same head, so the shards stay disjoint.
  const long long most = std::max<long long>(EnumerationOptions().max_sets, 4LL * args.count);
  for (long long keep = std::min(most, std::max<long long>(1000, 4LL * args.count));; keep = std::min(most, 4 * keep)) {
    enumeration.max_sets = static_cast<int>(std::min<long long>(keep, std::numeric_limits<int>::max()));
    all = EnumerateComponentSets(enumeration, file.model, data, &enumerated);
    if (!enumerated.message.empty()) throw InputError(args.model, "enumeration", enumerated.message);
    sets.clear();
    std::copy_if(all.begin(), all.end(), std::back_inserter(sets),
                 [&](const ComponentSet& set) { return ComponentSetConnects(category, data, set); });
    if (static_cast<int>(sets.size()) >= args.count || static_cast<long long>(all.size()) < keep || keep >= most) break;
  }
  const double enumerate_s = Seconds(start);
  const int batch = std::min(args.count, static_cast<int>(sets.size()));
  int begin = 0, end = 0;
  ShardRange(batch, shard, shards, &begin, &end);
  std::fprintf(stderr,
               "%zu component sets above %g, %zu of them connected (%lld leaves%s, %.3f s); batch %d, shard %d/%d: "
               "%d..%d\n",
               all.size(), args.threshold, sets.size(), enumerated.leaves, enumerated.truncated ? ", truncated" : "",
               enumerate_s, batch, shard, shards, begin + 1, end);
  if (sets.empty()) {
    std::fprintf(stderr, "error: %s: enumeration: no connected component set above the threshold %g\n",
                 args.model.c_str(), args.threshold);
    return kExitUnusable;
  }

  std::vector<Item> items;
  for (int rank = begin; rank < end; ++rank) {
    Item item;
    item.rank = rank;
    item.set = &sets[rank];
    item.spec = SynthesisComposeSpec(file, args.model, category.base_type, sets[rank]);
    items.push_back(std::move(item));
  }

  // Fit every source the shard uses, once, before the workers share the cache.
  const auto fit_start = std::chrono::steady_clock::now();
  ComposeOptions options;
  options.warp = args.warp;
  options.cache_dir = ComposeCacheDir(args.cache);
  SourceCache cache;
  std::map<std::string, std::string> names;  // resolved path -> as the model names it
  std::vector<int> needed;
  for (const Item& item : items) {
    for (int k : item.set->sources) {
      if (k >= 0 && std::find(needed.begin(), needed.end(), k) == needed.end()) needed.push_back(k);
    }
  }
  std::sort(needed.begin(), needed.end());
  std::set<std::string> folders;
  {
    ProgressBar bar("fitting sources", static_cast<int>(needed.size()));
    for (size_t i = 0; i < needed.size(); ++i) {
      const std::string& source = data.observations[needed[i]].source;
      const std::string path = ResolveModelSource(args.model, source);
      names[path] = source;
      cache.Get(path, category, options, args.model, "training[" + std::to_string(needed[i]) + "].source");
      if (!bar.Update(static_cast<int>(i + 1), source)) return kExitUnusable;
    }
    for (const Item& item : items) {
      const std::string folder = std::filesystem::path(item.spec.base_path).parent_path().string();
      folders.insert(folder.empty() ? "." : folder);
    }
    for (const std::string& folder : folders) cache.Colors(folder, category, options);
  }
  const double fit_s = Seconds(fit_start);
  ReportComposeCache(options.cache_dir, cache.disk_hits(), cache.disk_writes());

  // Composite on both cores; the main thread draws the bar and watches for Ctrl-C.
  const auto compose_start = std::chrono::steady_clock::now();
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable changed;
  auto work = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= static_cast<int>(items.size()) || stop) break;
      Item& item = items[i];
      const std::string name = FileName(item.rank, batch);
      try {
        Composition composition;
        Compose(item.spec, options, &cache, &composition);
        WriteFileAtomically((std::filesystem::path(args.out) / name).string(), EncodePng(composition.composite));
        item.entry = Entry(item, composition, name, names);
      } catch (const std::exception& e) {
        item.error = e.what();
      }
      done.fetch_add(1);
      changed.notify_one();
    }
  };
  bool cancelled = false;
  {
    ProgressBar bar("synthesizing", static_cast<int>(items.size()));
    std::vector<std::thread> workers;
    for (int w = 0; w < std::min<int>(kWorkers, static_cast<int>(items.size())); ++w) workers.emplace_back(work);
    int shown = -1;
    while (shown < static_cast<int>(items.size())) {
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait_for(lock, std::chrono::milliseconds(100));
      }
      const int now = done.load();
      if (now == shown && !bar.cancelled()) continue;
      shown = now;
      if (!bar.Update(now)) {
        cancelled = true;
        stop = true;
        break;
      }
    }
    for (std::thread& worker : workers) worker.join();
  }
  const double compose_s = Seconds(compose_start);

  ordered_json objects = ordered_json::array(), failed = ordered_json::array();
  std::vector<int> components, sources;
  int fresh = 0;
  for (const Item& item : items) {
    if (item.entry) {
      objects.push_back(*item.entry);
      components.push_back(item.set->components());
      sources.push_back(item.set->source_images());
      fresh += item.set->is_new ? 1 : 0;
    } else if (!item.error.empty()) {
      std::fprintf(stderr, "warning: object %d: %s\n", item.rank + 1, item.error.c_str());
      failed.push_back({{"file", FileName(item.rank, batch)}, {"error", item.error}});
    }
  }
  const ordered_json manifest = {{"model", args.model},
                                 {"category", data.category},
                                 {"viewpoint", fixed ? ordered_json(args.viewpoint) : ordered_json(nullptr)},
                                 {"threshold", args.threshold},
                                 {"enumerated", all.size()},
                                 {"connected", sets.size()},
                                 {"batch", batch},
                                 {"shard", args.shard},
                                 {"range", {begin + 1, end}},
                                 {"cancelled", cancelled},
                                 {"objects", objects},
                                 {"failed", failed}};
  const std::string histograms = EncodePng(DrawSynthesisHistograms(components, sources));
  WriteFileAtomically((std::filesystem::path(args.out) / "histograms.png").string(), histograms);
  WriteFileAtomically((std::filesystem::path(args.out) / "manifest.json").string(), manifest.dump(1) + "\n");
  const double total_s = Seconds(start);
  std::fprintf(stderr,
               "wrote %zu objects (%d new, %zu failed) to %s; enumerate %.3f s, fit %zu sources %.2f s, "
               "compose %.2f s (%.1f ms per object), total %.2f s\n",
               objects.size(), fresh, failed.size(), args.out.c_str(), enumerate_s, needed.size(), fit_s, compose_s,
               objects.empty() ? 0.0 : 1000.0 * compose_s / objects.size(), total_s);
  if (args.json) {
    const ordered_json summary = {
        {"out", args.out},
        {"objects", objects.size()},
        {"new", fresh},
        {"failed", failed.size()},
        {"enumerated", all.size()},
        {"connected", sets.size()},
        {"leaves", enumerated.leaves},
        {"batch", batch},
        {"shard", args.shard},
        {"range", {begin + 1, end}},
        {"cancelled", cancelled},
        {"histograms", {{"components", Tally(components)}, {"source_images", Tally(sources)}}},
        {"time_s", {{"enumerate", enumerate_s}, {"fit", fit_s}, {"compose", compose_s}, {"total", total_s}}}};
    std::printf("%s\n", summary.dump(2).c_str());
  }
  if (cancelled) return kExitUnusable;
  return objects.empty() && !items.empty() ? kExitUnusable : kExitOk;
}

}  // namespace

void RegisterSynthesize(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SynthesizeArgs>();
  CLI::App* command = app.add_subcommand(
      "synthesize", "synthesise new objects from a trained model's component sets (§4.2)");
  command->add_option("model", args->model, "the model file (viewaware train --out)")->required();
  command->add_option("--out", args->out, "the folder to write the objects, manifest.json and histograms.png to")
      ->required();
  command->add_option("--count", args->count, "the batch: the N most probable component sets")->capture_default_str();
  command->add_option("--viewpoint", args->viewpoint, "fix the viewpoint cluster V (default: enumerated)");
  command->add_option("--threshold", args->threshold, "prune enumeration branches below this probability")
      ->capture_default_str();
  command->add_option("--shard", args->shard, "do the I-th of N equal parts of the batch, I/N")
      ->capture_default_str();
  AddWarpOption(command, &args->warp);
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  AddComposeCacheOptions(command, &args->cache);
  command->callback([args, exit_code] { *exit_code = RunGuarded([&] { return RunSynthesize(*args); }); });
}

}  // namespace viewaware::cli
