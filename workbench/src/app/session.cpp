#include "app/session.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "viewaware/demo.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace fs = std::filesystem;

namespace {

constexpr const char* kDemoMarker = ".complete";

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void AddError(AppState* state, const std::string& message) {
  state->errors.push_back(message);
}

// The stage input from the open document.
bool MakeInput(AppState* state, StageInput* input, std::string* why) {
  if (!state->object || !state->spec) {
    *why = "no annotation is open";
    return false;
  }
  input->object = *state->object;
  // The stages need silhouettes, masks and the frame, not the inpainted textures.
  for (Component& component : input->object.components) component.texture = Image();
  input->spec = *state->spec;
  input->camera = state->camera;
  input->calibration = state->calibration_options;
  input->calibration.source = state->annotation_path;
  input->proxy_fit = state->proxy_fit_options;
  input->proxy_fit.source = state->annotation_path;
  return true;
}

void ClearStages(AppState* state) {
  for (StageSlot& slot : state->stages) ResetStage(state, slot.kind);
  state->calibration_panel.valley_dirty = true;
  state->hovered_bar = state->forced_hovered_bar = -1;
}

void CollectOutput(AppState* state, StageSlot* slot, StageOutput output) {
  if (!output.error.empty()) AddError(state, output.error);
  if (slot->kind == StageKind::kCalibration) {
    if (output.camera) state->camera = output.camera;
    state->calibration_panel.valley_dirty = true;
  } else {
    state->initial_cuboids = output.initial;
  }
  const bool chain = slot->kind == StageKind::kCalibration && output.usable &&
                     state->fit_after_calibration && !slot->rerun_pending;
  slot->output = std::move(output);
  if (chain) RunStage(state, StageKind::kProxyFit);
}

}  // namespace

std::string DefaultDemoDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return (fs::path(xdg) / "viewaware" / "demo").string();
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return (fs::path(home) / ".cache" / "viewaware" / "demo").string();
  }
  return "viewaware-demo";
}

namespace {

// ".complete_v2" for the full demo, ".complete_v2_chair_2" for a subset (v: the generator's
// version, so that an older cache is regenerated).
fs::path DemoMarker(const std::string& dir, const DemoOptions& options) {
  const bool full = options.category == "all" && options.count == 0;
  const std::string versioned =
      std::string(kDemoMarker) + "_v" + std::to_string(kDemoGeneratorVersion);
  return fs::path(dir) / (full ? versioned
                               : versioned + "_" + options.category + "_" +
                                     std::to_string(options.count));
}

}  // namespace

DemoOptions AppDemoOptions(const std::string& category, int count) {
  DemoOptions options;
  options.category = category;
  options.count = count;
  options.seed = 1;
  options.noise_px = 1.0;
  return options;
}

bool DemoDatasetReady(const std::string& dir, const DemoOptions& options) {
  std::error_code error;
  return fs::exists(DemoMarker(dir, AppDemoOptions()), error) ||
         fs::exists(DemoMarker(dir, options), error);
}

void EnsureDemoDataset(AppState* state) { EnsureDemoDataset(state, state->demo_options); }

void EnsureDemoDataset(AppState* state, const DemoOptions& options) {
  if (DemoDatasetReady(state->demo_dir, options)) {
    OpenDataset(state, state->demo_dir);
    return;
  }
  const std::string dir = state->demo_dir;
  const fs::path marker = DemoMarker(dir, options);
  if (state->headless) {
    try {
      GenerateDemoDataset(options, dir);
      WriteFileAtomically(marker.string(), "ok\n");
    } catch (const InputError& e) {
      AddError(state, e.what());
      return;
    }
    OpenDataset(state, dir);
    return;
  }
  if (state->demo_progress) return;  // already generating
  state->demo_progress = std::make_unique<AppState::DemoProgressState>();
  AppState::DemoProgressState* progress = state->demo_progress.get();
  progress->running = true;
  progress->thread = std::thread([progress, options, dir, marker] {
    try {
      GenerateDemoDataset(options, dir, [progress](int done, int total) {
        progress->done = done;
        progress->total = total;
        return !progress->cancel;
      });
      if (!progress->cancel) WriteFileAtomically(marker.string(), "ok\n");
    } catch (const InputError& e) {
      progress->error = e.what();
    }
    progress->finished = true;
    progress->running = false;
  });
}

void CancelDemo(AppState* state) {
  if (state->demo_progress) state->demo_progress->cancel = true;
}

void PollDemo(AppState* state) {
  if (!state->demo_progress || !state->demo_progress->finished) return;
  state->demo_progress->thread.join();
  const std::string error = state->demo_progress->error;
  const bool cancelled = state->demo_progress->cancel;
  const int done = state->demo_progress->done;
  state->demo_progress.reset();
  if (!error.empty()) {
    AddError(state, error);
  } else if (!cancelled || done > 0) {
    // Cancelled: the images written so far. Done: the first image opens when nothing is.
    if (OpenDataset(state, state->demo_dir) && !cancelled && !state->object) {
      SelectEntry(state, 0);
    }
    if (cancelled) {
      state->status = "demo generation cancelled after " + std::to_string(done) + " images";
    }
  }
}

bool OpenPath(AppState* state, const std::string& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return OpenDataset(state, path);
  if (EndsWith(path, ".jsonl")) return OpenTrace(state, path);
  return OpenAnnotation(state, path);
}

bool OpenDataset(AppState* state, const std::string& dir) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    AddError(state, FormatInputError(dir, "", "not a folder"));
    return false;
  }
  std::vector<DatasetEntry> entries;
  for (auto it = fs::recursive_directory_iterator(dir, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const fs::path p = it->path();
    const std::string name = p.filename().string();
    if (!it->is_regular_file() || p.extension() != ".json" || name == "category.json" ||
        EndsWith(name, ".truth.json")) {
      continue;
    }
    DatasetEntry entry;
    entry.path = p.string();
    entry.stem = p.stem().string();
    try {
      entry.category = ResolveCategory(entry.path, "").name;
    } catch (const InputError&) {
      entry.category = "";
    }
    entries.push_back(entry);
  }
  if (error) {
    AddError(state, FormatInputError(dir, "", error.message()));
    return false;
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.category != b.category ? a.category < b.category : a.stem < b.stem;
  });
  if (entries.empty()) {
    AddError(state, FormatInputError(dir, "", "no LabelMe annotations (*.json) in the folder"));
    return false;
  }
  state->dataset = std::move(entries);
  state->dataset_dir = dir;
  state->selected_entry = -1;
  return true;
}

bool OpenAnnotation(AppState* state, const std::string& path) {
  ClearStages(state);
  try {
    CategorySpec spec = ResolveCategory(path, "");
    std::vector<std::string> warnings;
    ImageObject object = LoadImageObject(path, spec, SceneOptions(), &warnings);
    state->object = std::move(object);
    state->spec = std::move(spec);
    state->warnings = std::move(warnings);
    state->annotation_path = path;
  } catch (const InputError& e) {
    AddError(state, e.what());
    return false;
  } catch (const std::exception& e) {
    AddError(state, FormatInputError(path, "", e.what()));
    return false;
  }
  state->selected_component = state->hovered_component = -1;
  state->image_view.fitted = false;
  state->active_stage = StageKind::kCalibration;
  RunStage(state, StageKind::kCalibration);
  return true;
}

bool SelectEntry(AppState* state, int index) {
  if (index < 0 || index >= static_cast<int>(state->dataset.size())) return false;
  state->selected_entry = index;
  return OpenAnnotation(state, state->dataset[index].path);
}

int FindEntry(const AppState& state, const std::string& stem_or_path) {
  for (size_t i = 0; i < state.dataset.size(); ++i) {
    if (state.dataset[i].stem == stem_or_path || state.dataset[i].path == stem_or_path) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

bool OpenTrace(AppState* state, const std::string& path) {
  std::vector<Trace> traces;
  try {
    traces = ReadTraces(path);
  } catch (const InputError& e) {
    AddError(state, e.what());
    return false;
  }
  if (traces.empty()) {
    AddError(state, FormatInputError(path, "", "the file holds no trace"));
    return false;
  }
  // The source annotation, when found beside the trace (or where the header says).
  std::string source;
  for (const Trace& trace : traces) {
    if (trace.header.source.empty()) continue;
    const fs::path s(trace.header.source);
    std::error_code error;
    for (const fs::path& candidate :
         {s, fs::path(path).parent_path() / s, fs::path(path).parent_path() / s.filename()}) {
      if (fs::is_regular_file(candidate, error)) {
        source = candidate.string();
        break;
      }
    }
    if (!source.empty()) break;
  }
  bool fit_after = state->fit_after_calibration;
  state->fit_after_calibration = false;
  bool opened_source = false;
  if (!source.empty()) {
    opened_source = OpenAnnotation(state, source);
    FinishStages(state);  // the calibration gives the camera to project the cuboids with
  } else {
    ClearStages(state);
    state->object.reset();
    state->spec.reset();
    state->annotation_path.clear();
  }
  state->fit_after_calibration = fit_after;
  if (!opened_source) state->selected_entry = -1;
  bool any = false;
  for (Trace& trace : traces) {
    StageKind kind;
    if (!StageKindFromString(trace.header.stage, &kind)) continue;
    StageSlot& slot = state->slot(kind);
    slot.trace = std::move(trace);
    slot.from_file = true;
    slot.follow = false;
    slot.iteration = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
    slot.energy_plot = viz::LinePlotState();
    slot.output.reset();
    state->active_stage = kind;
    any = true;
  }
  if (!any) {
    AddError(state, FormatInputError(path, "stage",
                                     "no calibration or proxy_fit trace in the file"));
    return false;
  }
  state->trace_path = path;
  if (!state->camera) {
    const StageSlot& calibration = state->slot(StageKind::kCalibration);
    if (!calibration.trace.iterations.empty() && state->object) {
      state->camera = CameraAt(calibration.trace, calibration.iteration,
                               state->object->image.width, state->object->image.height);
    }
  }
  state->status = "replaying " + path + (opened_source ? " with " + source : " (no source image)");
  return true;
}

void RunStage(AppState* state, StageKind kind) {
  StageSlot& slot = state->slot(kind);
  StageInput input;
  std::string why;
  std::unique_ptr<Stage> stage = MakeStage(kind);
  if (!MakeInput(state, &input, &why) || !stage->Ready(input, &why)) {
    AddError(state, std::string(ToString(kind)) + ": " + why);
    return;
  }
  slot.rerun_pending = false;
  slot.from_file = false;
  slot.follow = true;
  slot.playing = false;
  slot.iteration = 0;
  slot.output.reset();
  slot.energy_plot.auto_fit = true;
  slot.runner.Start(*stage, std::move(input), state->headless);
  if (state->headless) PollStages(state, 0.0);
}

void RequestResolve(AppState* state, StageKind kind) {
  StageSlot& slot = state->slot(kind);
  if (slot.runner.running()) {
    slot.runner.Cancel();
    slot.rerun_pending = true;
    return;
  }
  RunStage(state, kind);
}

void ResetStage(AppState* state, StageKind kind) {
  StageSlot& slot = state->slot(kind);
  slot.runner.Cancel();
  slot.runner.Join();
  slot.runner.TakeOutput();
  slot.seen_version = slot.runner.version();
  slot.trace = Trace();
  slot.iteration = 0;
  slot.follow = true;
  slot.playing = false;
  slot.output.reset();
  slot.energy_plot = viz::LinePlotState();
  slot.rerun_pending = false;
  slot.from_file = false;
  if (kind == StageKind::kCalibration) state->camera.reset();
  if (kind == StageKind::kProxyFit) state->initial_cuboids.clear();
}

void StepStage(AppState* state, StageKind kind) {
  StageSlot& slot = state->slot(kind);
  if (slot.trace.iterations.empty() && !slot.runner.running()) {
    RunStage(state, kind);
    SetIteration(state, kind, 0);
    return;
  }
  SetIteration(state, kind, slot.iteration + 1);
}

void SetIteration(AppState* state, StageKind kind, int iteration) {
  StageSlot& slot = state->slot(kind);
  const int last = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
  slot.iteration = std::clamp(iteration, 0, last);
  slot.follow = false;
}

void PollStages(AppState* state, double dt_s) {
  for (StageSlot& slot : state->stages) {
    // The live trace: the cursor follows it, or stays inside it.
    const auto copy_trace = [&slot] {
      slot.seen_version = slot.runner.version();
      slot.trace = slot.runner.Snapshot();
      const int last = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
      slot.iteration = slot.follow ? last : std::min(slot.iteration, last);
    };
    if (slot.runner.version() != slot.seen_version) copy_trace();
    if (std::optional<StageOutput> output = slot.runner.TakeOutput()) {
      copy_trace();
      const bool rerun = slot.rerun_pending;
      CollectOutput(state, &slot, std::move(*output));
      if (rerun) RunStage(state, slot.kind);
    }
    if (slot.playing) {
      const int last = static_cast<int>(slot.trace.iterations.size()) - 1;
      slot.play_accumulator += dt_s;
      const double period = 1.0 / std::max(0.1f, slot.play_rate);
      while (slot.play_accumulator >= period) {
        slot.play_accumulator -= period;
        if (slot.iteration < last) ++slot.iteration;
      }
      if (slot.iteration >= last && !slot.runner.running()) slot.playing = false;
    }
  }
  const StageSlot& active = state->slot(state->active_stage);
  if (active.runner.running()) {
    state->status = std::string(ToString(active.kind)) + ": solving, iteration " +
                    std::to_string(active.trace.iterations.size());
  } else if (active.output) {
    state->status = active.output->brief_report;
  } else if (!active.trace.iterations.empty()) {
    const SolveSummary& s = active.trace.summary;
    state->status = active.trace.header.stage + ": " + ToString(s.termination) + " after " +
                    std::to_string(s.iterations) + " iterations" +
                    (s.message.empty() ? "" : ": " + s.message);
  }
}

void FinishStages(AppState* state) {
  for (int round = 0; round < 4; ++round) {
    for (StageSlot& slot : state->stages) slot.runner.Join();
    PollStages(state, 0.0);
  }
}

std::vector<Cuboid> CuboidsAt(const Trace& trace, int iteration) {
  std::vector<Cuboid> cuboids;
  if (trace.iterations.empty()) return cuboids;
  const IterationRecord& record =
      trace.iterations[std::clamp(iteration, 0, static_cast<int>(trace.iterations.size()) - 1)];
  size_t offset = 0;
  for (const ParameterBlockInfo& block : trace.header.parameter_blocks) {
    const size_t n = block.labels.size();
    if (offset + n > record.parameters.size()) break;
    Cuboid cuboid;
    bool is_cuboid = false;
    for (size_t k = 0; k < n; ++k) {
      const std::string& label = block.labels[k];
      const double v = record.parameters[offset + k];
      if (label.size() == 2 && label[0] == 'c' && label[1] >= 'x' && label[1] <= 'z') {
        cuboid.center[label[1] - 'x'] = v;
        is_cuboid = true;
      } else if (label.size() == 6 && label.rfind("log_s", 0) == 0) {
        cuboid.size[label[5] - 'x'] = std::exp(v);
      } else if (label.size() == 2 && label[0] == 's' && label[1] >= 'x' && label[1] <= 'z') {
        cuboid.size[label[1] - 'x'] = v;
      }
    }
    if (is_cuboid) cuboids.push_back(cuboid);
    offset += n;
  }
  return cuboids;
}

std::optional<Camera> CameraAt(const Trace& trace, int iteration, int width, int height) {
  if (trace.iterations.empty()) return std::nullopt;
  const IterationRecord& record =
      trace.iterations[std::clamp(iteration, 0, static_cast<int>(trace.iterations.size()) - 1)];
  Camera camera;
  camera.width = width;
  camera.height = height;
  size_t offset = 0;
  bool any = false;
  for (const ParameterBlockInfo& block : trace.header.parameter_blocks) {
    const size_t n = block.labels.size();
    if (offset + n > record.parameters.size()) break;
    const double* p = &record.parameters[offset];
    if (block.name == "focal" && n == 1) camera.focal = p[0], any = true;
    if (block.name == "rotation" && n == 3) camera.euler_zyx = {p[0], p[1], p[2]};
    if (block.name == "translation" && n == 3) camera.translation = {p[0], p[1], p[2]};
    offset += n;
  }
  if (!any || !camera.IsFinite()) return std::nullopt;
  return camera;
}

const IterationRecord* CurrentRecord(const StageSlot& slot) {
  if (slot.trace.iterations.empty()) return nullptr;
  return &slot.trace.iterations[std::clamp(slot.iteration, 0,
                                           static_cast<int>(slot.trace.iterations.size()) - 1)];
}

std::optional<Camera> DisplayCamera(const AppState& state) {
  const StageSlot& calibration = state.slot(StageKind::kCalibration);
  if (state.active_stage == StageKind::kCalibration && state.object &&
      !calibration.trace.iterations.empty()) {
    if (auto camera = CameraAt(calibration.trace, calibration.iteration,
                               state.object->image.width, state.object->image.height)) {
      return camera;
    }
  }
  return state.camera;
}

std::vector<Cuboid> DisplayCuboids(const AppState& state) {
  const StageSlot& fit = state.slot(StageKind::kProxyFit);
  std::vector<Cuboid> cuboids = CuboidsAt(fit.trace, fit.iteration);
  if (cuboids.empty()) cuboids = state.initial_cuboids;
  return cuboids;
}

std::vector<std::string> ComponentNames(const AppState& state) {
  std::vector<std::string> names;
  const StageSlot& fit = state.slot(StageKind::kProxyFit);
  if (state.object) {
    for (const Component& component : state.object->components) names.push_back(component.name());
  } else {
    for (const ParameterBlockInfo& block : fit.trace.header.parameter_blocks) {
      names.push_back(block.name);
    }
  }
  return names;
}

int FindComponentByName(const AppState& state, const std::string& name) {
  const std::vector<std::string> names = ComponentNames(state);
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

void UpdateFocalValley(AppState* state) {
  CalibrationPanelState& panel = state->calibration_panel;
  panel.valley_dirty = false;
  panel.valley.clear();
  panel.valley_focals.clear();
  panel.valley_costs.clear();
  panel.valley_frame_costs.clear();
  if (!state->object) return;
  const int w = state->object->image.width, h = state->object->image.height;
  const double center = state->camera ? state->camera->focal : 1.2 * std::max(w, h);
  std::vector<double> focals;
  for (int i = 0; i <= 48; ++i) focals.push_back(center * std::pow(10.0, -0.6 + 1.2 * i / 48.0));
  // The frame alone (origin, up, axes: App. A.1) leaves f free; the lines and circles fix it.
  CoordinateFrame frame_only = state->object->frame;
  for (auto& lines : frame_only.parallel) lines.clear();
  for (auto& arcs : frame_only.circles) arcs.clear();
  std::vector<FocalValleyPoint> frame_valley;
  try {
    panel.valley = FocalValley(state->calibration_options, state->object->frame, w, h, focals);
    frame_valley = FocalValley(state->calibration_options, frame_only, w, h, focals);
  } catch (const InputError& e) {
    AddError(state, e.what());
    return;
  }
  for (size_t i = 0; i < panel.valley.size(); ++i) {
    const FocalValleyPoint& point = panel.valley[i];
    panel.valley_focals.push_back(point.focal);
    panel.valley_costs.push_back(point.valid ? point.frame_cost + point.line_cost : NAN);
    const bool alone = i < frame_valley.size() && frame_valley[i].valid;
    panel.valley_frame_costs.push_back(alone ? frame_valley[i].frame_cost : NAN);
  }
  panel.valley_plot.auto_fit = true;
}

}  // namespace viewaware::app
