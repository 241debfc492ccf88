// viewaware compose SPEC.json --out OUT.png [--direct] [--warp moments|least-squares] [--no-colour]
//                   [--weights c=1,s=0.5,t=0.1,l=1]
//                   [--color-model M.json] [--distortion K1,K2,P1,P2,K3] [--trace T.jsonl]
//                   [--json] [--no-cache] [--cache-dir DIR]
// Composes the components a spec names (§3.3): writes OUT.png (RGBA, transparent outside the
// object), OUT.labels.png (one grey level per component) and OUT.json (what --json prints:
// per component its source, s_i, t_i, A_i, BFS translation; the energies before and after).
// All three are computed first and then each written to a temporary name and renamed.
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/commands.h"
#include "cli/distortion.h"
#include "cli/options.h"
#include "cli/progress.h"
#include "viewaware/color.h"
#include "viewaware/compose.h"
#include "viewaware/geometry.h"
#include "viewaware/json_writers.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/trace.h"

namespace viewaware::cli {
namespace {

using nlohmann::ordered_json;

ordered_json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
ordered_json Vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
ordered_json Box(const Cuboid& box) { return {{"center", Vec(box.center)}, {"size", Vec(box.size)}}; }

ordered_json EnergiesJson(const ConjoinEnergies& e) {
  return {{"contact", e.contact}, {"scale", e.scale}, {"translation", e.translation},
          {"total", e.total()}};
}

ordered_json ColorSetJson(const ColorSet& set) {
  ordered_json colors = ordered_json::array();
  for (size_t k = 0; k < set.lab.size(); ++k) {
    const Eigen::Vector3d rgb = Rgb255FromLab(set.lab[k]);
    colors.push_back({{"lab", Vec(set.lab[k])},
                      {"rgb", {std::lround(rgb[0]), std::lround(rgb[1]), std::lround(rgb[2])}},
                      {"weight", set.weights[k]}});
  }
  ordered_json out = {{"colors", colors}};
  if (!set.source.empty()) out["source"] = set.source;
  return out;
}

// The colour step's outputs (themes, palette, shifted palette, chosen colours with their
// scores), for the workbench's colour panel.
ordered_json ColorJson(const CompositionColor& color) {
  if (!color.applied) return false;
  ordered_json themes = ordered_json::array();
  for (const ColorSet& theme : color.dataset->themes) themes.push_back(ColorSetJson(theme));
  ordered_json choices = ordered_json::array();
  for (const ColorChoice& choice : color.choices) {
    choices.push_back({{"type", choice.type},
                       {"own", ColorSetJson({"", {choice.own_lab}, {1.0}})["colors"][0]},
                       {"chosen", ColorSetJson({"", {choice.chosen_lab}, {1.0}})["colors"][0]},
                       {"palette_index", choice.palette_index},
                       {"weight", choice.weight},
                       {"gain", choice.gain}});
  }
  return {{"model", color.model},
          {"dataset", color.dataset->folder},
          {"themes", themes},
          {"palette", ColorSetJson(color.dataset->palette)},
          {"base_hue_deg", color.base_hue_deg},
          {"shifted_palette", ColorSetJson(color.shifted)},
          {"choices", choices},
          {"compatibility_before", color.compatibility_before},
          {"compatibility_after", color.compatibility_after},
          {"objective", color.objective},
          {"rounds", color.rounds}};
}

ordered_json CompositionJson(const Composition& c, const ComposeOptions& options, double time_s) {
  const bool direct = options.direct;
  ordered_json components = ordered_json::array();
  for (const ComposedComponent& part : c.components) {
    ordered_json slots = ordered_json::array();
    for (const Slot& slot : part.slots) {
      slots.push_back({{"partner_type", slot.partner_type},
                       {"partner_name", slot.partner_name},
                       {"contact_point", Vec(slot.contact_point)},
                       {"partner_size", Vec(slot.partner_size)},
                       {"contact_points_px", slot.contact_points_px.size()}});
    }
    ordered_json affine = {{part.affine(0, 0), part.affine(0, 1), part.affine(0, 2)},
                           {part.affine(1, 0), part.affine(1, 1), part.affine(1, 2)}};
    components.push_back({{"component", part.name},
                          {"source", c.sources[part.source]->path},
                          {"label", part.label},
                          {"s", Vec(part.scale)},
                          {"t", Vec(part.translation)},
                          {"affine", affine},
                          {"translation_px", Vec(part.translation_px)},
                          {"bfs_order", part.bfs_order},
                          {"depth", part.depth},
                          {"proxy", Box(part.proxy)},
                          {"shape", ToString(part.shape)},
                          {"conjoined", Box(part.conjoined)},
                          {"reference_points", part.reference_points_px.size()},
                          {"slots", slots}});
  }
  const std::vector<double> gaps = ContactGapsPx(c);
  ordered_json pairs = ordered_json::array();
  for (size_t k = 0; k < c.pairs.size(); ++k) {
    pairs.push_back({{"a", c.components[c.pairs[k].a].name},
                     {"b", c.components[c.pairs[k].b].name}});
  }
  ordered_json bfs = ordered_json::array();
  for (const BfsStep& step : c.bfs) {
    bfs.push_back({{"from", c.components[step.from].name},
                   {"to", c.components[step.to].name},
                   {"translation_px", Vec(step.translation_px)},
                   {"iterations", step.iterations}});
  }
  ordered_json paint = ordered_json::array();
  for (int i : c.paint_order) paint.push_back(c.components[i].name);
  return {{"spec", c.spec_path},
          {"category", c.category.name},
          {"mode", direct ? "direct" : "view_aware"},
          {"warp", direct ? "box_similarity" : WarpModelName(options.warp)},
          {"color", ColorJson(c.color)},
          {"components", components},
          {"slot_pairs", pairs},
          {"bfs", bfs},
          {"paint_order", paint},
          {"energies", {{"before", EnergiesJson(c.before)}, {"after", EnergiesJson(c.after)}}},
          {"summary", SolveSummaryToJson(c.solve)},
          {"contact_gap_px_median", Median(gaps)},
          {"warnings", c.warnings},
          {"time_s", time_s}};
}

// OUT.png -> OUT.labels.png / OUT.json (the extension replaced when it is .png).
std::string Sibling(const std::string& out, const std::string& suffix) {
  const std::string stem =
      out.size() > 4 && out.compare(out.size() - 4, 4, ".png") == 0 ? out.substr(0, out.size() - 4)
                                                                     : out;
  return stem + suffix;
}

struct ComposeArgs {
  std::string spec, out, weights, trace, color_model;
  std::array<double, 5> distortion{};  // the sources' lens (all taken with one camera)
  ComposeCacheArgs cache;
  bool direct = false, no_colour = false, json = false;
  WarpModel warp = WarpModel::kMoments;
};

// Compositing allocates some 50 MB of image-sized buffers (masks, textures, warps), each
// touched once; on this kind of virtual machine a 4 KB page fault costs several
// microseconds, which made them half of compose's CPU time. The heap is made to serve every
// allocation (no per-buffer mmap), grown in one step and backed by transparent huge pages
// where the kernel allows it (madvise mode): about a tenth of the page faults.
// Measured (2-core VM, THP "madvise"; `viewaware compose` on the demo's chair case_01, fit
// cache warm, /usr/bin/time -v, medians of 5, two sets): with it wall 0.17 / 0.22 s, 1 300
// minor page faults, max RSS 65 MB; without it 0.54 / 0.50 s, 13 440 faults, 64 MB. Where THP
// is off ("never") or not built, madvise has no effect or fails (ignored): the heap settings
// alone remain, and the 144 MB of address space reserved are not touched (no RSS).
void UseHugePagesForTheHeap() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 128 << 20);
  void* const start = sbrk(0);
  if (start == reinterpret_cast<void*>(-1)) return;  // no brk heap: malloc maps instead
  const auto old_top = reinterpret_cast<uintptr_t>(start);
  void* volatile grow = malloc(16 << 20);  // grows the heap by 144 MB now; kept (the trim
  free(grow);                              // threshold); volatile: not elided
  const auto top = reinterpret_cast<uintptr_t>(sbrk(0));
  const uintptr_t huge = uintptr_t{2} << 20;
  const uintptr_t begin = (old_top + huge - 1) & ~(huge - 1);
  if (top > begin) madvise(reinterpret_cast<void*>(begin), top - begin, MADV_HUGEPAGE);
}

int RunCompose(const ComposeArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  UseHugePagesForTheHeap();
  ComposeOptions options;
  options.direct = args.direct;
  options.warp = args.warp;
  options.color = !args.no_colour;
  options.color_options.model_path = args.color_model;
  options.calibration.distortion = args.distortion;
  options.cache_dir = ComposeCacheDir(args.cache);
  if (!ApplyWeightsArg(args.weights, &options.weights)) return kExitBadInput;
  TraceRecorder recorder;
  if (!args.trace.empty()) options.observers.push_back(&recorder);
  const ComposeSpec spec = ReadComposeSpec(args.spec);
  SourceCache cache;
  Composition composition;
  // Ctrl-C stops a source's calibration or fit (the slow part without a warm fit cache):
  // nothing is written, exit 1.
  const InterruptScope interrupt;
  options.cancel = interrupt.flag();
  bool usable = false;
  try {
    usable = Compose(spec, options, &cache, &composition);
  } catch (const ComposeCancelled& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitUnusable;
  }
  if (composition.color.applied) {
    std::fprintf(stderr, "colour: %s, compatibility %.3f -> %.3f\n",
                 composition.color.model.c_str(), composition.color.compatibility_before,
                 composition.color.compatibility_after);
  }
  if (!args.direct) std::fprintf(stderr, "%s\n", composition.solve.BriefReport("conjoin").c_str());
  ReportComposeCache(options.cache_dir, cache.disk_hits(), cache.disk_writes());
  for (const std::string& warning : composition.warnings) {
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }
  const double time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string json = CompositionJson(composition, options, time_s).dump(2);
  // Encode everything before writing anything.
  const std::string png = EncodeCompositePng(composition.composite);
  const std::string labels = EncodeCompositePng(composition.labels);
  WriteFileAtomically(args.out, png);
  WriteFileAtomically(Sibling(args.out, ".labels.png"), labels);
  WriteFileAtomically(Sibling(args.out, ".json"), json + "\n");
  if (!args.trace.empty() && !args.direct) WriteTraces(args.trace, {recorder.TakeTrace()});
  if (args.json) {
    std::printf("%s\n", json.c_str());
  } else {
    std::fprintf(stderr, "wrote %s, %s, %s\n", args.out.c_str(),
                 Sibling(args.out, ".labels.png").c_str(), Sibling(args.out, ".json").c_str());
  }
  return usable ? kExitOk : kExitUnusable;
}

}  // namespace

void RegisterCompose(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ComposeArgs>();
  CLI::App* compose =
      app.add_subcommand("compose", "compose components of several images (§3.3)");
  compose->add_option("spec", args->spec, "compose spec (.json)")->required();
  compose->add_option("--out", args->out, "the composite (RGBA PNG)")->required();
  compose->add_flag("--direct", args->direct, "baseline: paste by bounding boxes, no 3D");
  AddWarpOption(compose, &args->warp);
  compose->add_flag("--no-colour,--no-color", args->no_colour, "skip colour optimisation");
  compose->add_option("--color-model,--colour-model", args->color_model,
                      "compatibility model file (linear; default: hue templates)");
  compose->add_option("--weights", args->weights,
                      "e.g. c=1,s=0.5,t=0.1,l=1 (any subset; l: Ec's size terms, a factor on c)");
  AddDistortionOption(compose, &args->distortion,
                      "every source's annotation is undistorted before it is calibrated");
  compose->add_option("--trace", args->trace, "write the conjoin trace (JSONL)");
  AddComposeCacheOptions(compose, &args->cache);
  compose->add_flag("--json", args->json, "print one JSON object on stdout");
  compose->callback(
      [args, exit_code] { *exit_code = RunGuarded([&] { return RunCompose(*args); }); });
}

}  // namespace viewaware::cli
