#include "app/stage_conjoin.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>

#include "app/app_state.h"
#include "app/script.h"
#include "app/session.h"
#include "app/ui_util.h"
#include "app/undo.h"
#include <imgui.h>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"

namespace viewaware::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- The solve.

struct ConjoinInput : StageInput {
  ComposeSpec spec;
  ComposeOptions options;
  std::shared_ptr<SourceCache> cache;
  std::shared_ptr<const ConjoinOutput> previous;  // the composite shown: kept if this one fails
};

std::string Median(std::vector<double> values) {
  if (values.empty()) return "-";
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f px", values[values.size() / 2]);
  return text;
}

// An error about the session's own picks (no spec file: PickedSpec names one beside the base
// that does not exist), told by the part it concerns ("back#1 picked from chair_07.json: ..."),
// not by that file.
std::string PicksError(const ComposeSpec& spec, const InputError& e) {
  std::error_code error;
  if (fs::exists(spec.path, error)) return e.what();  // a spec file: its errors name it
  if (e.file() != spec.path) {
    // About a source itself (its frame, its fit): the picks that brought it in, then the error.
    std::string picks;
    for (const ComposePart& part : spec.parts) {
      if (part.from_path == e.file()) picks += (picks.empty() ? "" : " and ") + part.component;
    }
    if (picks.empty()) return e.what();
    return picks + " picked from " + fs::path(e.file()).filename().string() + ": " + e.what();
  }
  const std::string& field = e.field();
  size_t k = 0;
  int read = 0;
  if (std::sscanf(field.c_str(), "parts[%zu]%n", &k, &read) == 1 && read > 0 && k < spec.parts.size()) {
    const std::string rest = field.substr(static_cast<size_t>(read));
    return spec.parts[k].component + " picked from " + fs::path(spec.parts[k].from_path).filename().string() +
           (rest.empty() ? "" : " (" + rest.substr(rest[0] == '.' ? 1 : 0) + ")") + ": " + e.reason();
  }
  return "the picks" + (field.empty() ? std::string() : " (" + field + ")") + ": " + e.reason();
}

class Conjoin : public Stage {
 public:
  std::unique_ptr<StageOutput> Run(const StageInput& stage_input,
                                   const std::vector<SolverObserver*>& observers) const override {
    const ConjoinInput& input = As<ConjoinInput>(stage_input);
    auto out = std::make_unique<ConjoinOutput>();
    ComposeOptions options = input.options;
    options.observers = observers;
    options.cancel = input.cancel;  // Cancel also stops a source's calibration and fit
    auto composition = std::make_shared<Composition>();
    try {
      out->usable = Compose(input.spec, options, input.cache.get(), composition.get());
    } catch (const ComposeCancelled&) {
      // Not an error (no popup): nothing of the interrupted source was kept.
      out->brief_report = std::string(kConjoinStage) + ": cancelled while preparing the sources";
      return out;
    } catch (const InputError& e) {
      out->error = PicksError(input.spec, e);
    } catch (const std::exception& e) {
      out->error = FormatInputError(input.spec.path, "", e.what());
    }
    if (!out->error.empty()) {
      out->brief_report = std::string(kConjoinStage) + ": " + out->error;
      if (input.previous && input.previous->composition) {
        // A failed compose leaves the composite shown and its picks as they were (issue 30
        // item 1): Apply puts the picks back.
        out->composition = input.previous->composition;
        out->composite_before_color = input.previous->composite_before_color;
        out->parts = input.previous->parts;
        out->kept_previous = true;
        out->brief_report += "; the previous composite and its picks are kept";
      }
      return out;
    }
    if (composition->color.applied) {
      // The same layering without the transfer: the colour panel's "before".
      Composition plain = *composition;
      for (ComposedComponent& part : plain.components) part.recolored_texture = Image();
      Layer(options, &plain);
      out->composite_before_color = std::move(plain.composite);
    }
    char energies[160];
    std::snprintf(energies, sizeof(energies), "; E %.4g -> %.4g; contact gap median %s",
                  composition->before.total(), composition->after.total(),
                  Median(ContactGapsPx(*composition)).c_str());
    out->brief_report =
        (options.direct ? std::string(kConjoinStage) + ": direct (no 3D conjoin)"
                        : ClockFreeReport(kConjoinStage, composition->solve)) +
        energies;
    if (options.direct) out->usable = true;
    out->composition = std::move(composition);
    out->parts = input.spec.parts;
    return out;
  }
};

// The base's folder: the dataset a pick may come from.
std::string Folder(const std::string& path) {
  const std::string folder = fs::path(path).parent_path().string();
  return folder.empty() ? "." : folder;
}

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code error;
  return a == b || fs::equivalent(a, b, error);
}

std::string TypeOf(const std::string& component) { return component.substr(0, component.find('#')); }

std::unique_ptr<StageInput> MakeInput(const AppState& state, std::string* why) {
  if (!state.object || !state.spec || state.annotation_path.empty()) {
    *why = "composing needs a base image: open an image of a dataset (or a compose spec)";
    return nullptr;
  }
  auto input = std::make_unique<ConjoinInput>();
  input->spec = PickedSpec(state);
  input->options = ConjoinState(state).options;
  input->cache = ConjoinState(state).cache;
  input->previous = ConjoinState(state).shown;
  return input;
}

void Apply(AppState* state, const StageOutput& output) {
  ConjoinData& data = ConjoinState(state);
  ++data.output_version;
  const ConjoinOutput& out = As<ConjoinOutput>(output);
  if (out.kept_previous) data.parts = out.parts;  // the picks of the composite still shown
  data.shown = std::make_shared<const ConjoinOutput>(out);
  const int steps = out.composition ? static_cast<int>(out.composition->bfs.size()) : 0;
  if (data.bfs_steps > steps) data.bfs_steps = -1;
  if (out.composition) {
    data.warp_component = std::clamp(data.warp_component, 0,
                                     std::max(0, static_cast<int>(out.composition->components.size()) - 1));
  }
}

void Reset(AppState* state) {
  ++ConjoinState(state).output_version;
  ConjoinState(state).shown.reset();
  ConjoinState(state).frame_next = true;
}

DecodedRecord Decode(const AppState& state, const StageSlot& slot, int iteration) {
  DecodedRecord record;
  const ConjoinOutput* out = ConjoinResult(state);
  if (out == nullptr || !out->composition) return record;
  record.cuboids = ConjoinedAt(*out->composition, slot.trace, iteration);
  for (const ComposedComponent& part : out->composition->components) {
    record.components.push_back(part.name);
  }
  return record;
}

void ResolveWhenLive(AppState* state) {
  if (state->live_resolve && InputAvailable(*state, StageInputKind::kCompositeSpec)) {
    RequestResolve(state, kConjoinStage);
  }
}

// ---- The solver panel's options.

// A mouse drag re-solves on each change; a typed value once, when committed. The weights
// before the drag (or the typing) go on the undo stack when it ends.
bool Committed(AppState* state, bool changed) {
  if (ImGui::IsItemActivated()) state->edit_before = TakeConjoinSnapshot(*state);
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    if (state->edit_before) PushUndo(state, *state->edit_before);
    state->edit_before.reset();
    return true;
  }
  return changed && ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ImGui::GetIO().WantTextInput;
}

void OptionsUi(AppState* state) {
  ComposeOptions& o = ConjoinState(state).options;
  ConjoinWeights& w = o.weights;
  float wc = static_cast<float>(w.contact), ws = static_cast<float>(w.scale);
  float wt = static_cast<float>(w.translation), wl = static_cast<float>(w.size);
  constexpr ImGuiSliderFlags kFlags = ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp;
  bool changed = false;
  ImGui::PushItemWidth(-70.0f);
  changed |= Committed(state, ImGui::SliderFloat("wc", &wc, 0.001f, 100.0f, "%.3f", kFlags));
  HelpMarker("Weight of Ec (§3.3, Eq. 2): matched contact points coincide and connected "
             "proxies have compatible sizes, per world unit^2. Paper: 1.");
  changed |= Committed(state, ImGui::SliderFloat("ws", &ws, 0.001f, 100.0f, "%.3f", kFlags));
  HelpMarker("Weight of Es = sum |s_i - 1|^2: proxies keep their size. Paper: 0.5.");
  changed |= Committed(state, ImGui::SliderFloat("wt", &wt, 0.001f, 100.0f, "%.3f", kFlags));
  HelpMarker("Weight of Et = sum |t_i|^2: proxies stay where their photo put them. Paper: 0.1.");
  changed |= Committed(state, ImGui::SliderFloat("wl", &wl, 0.001f, 100.0f, "%.3f", kFlags));
  HelpMarker("Factor on wc for Ec's size terms alone: connected proxies take the sizes their "
             "partners had in their own photos. Paper: 1 (as the contact points); near 0 each "
             "imported part keeps its own size, as the demo's true composites do.");
  ImGui::PopItemWidth();
  w.contact = wc, w.scale = ws, w.translation = wt, w.size = wl;
  if (ImGui::SmallButton("Reset to the paper's weights")) {
    PushUndo(state, TakeConjoinSnapshot(*state));
    w = ConjoinWeights();
    changed = true;
  }
  changed |= ImGui::Checkbox("colour", &o.color);
  HelpMarker("Colour optimisation (themes, palette, compatibility, transfer) before layering.");
  ImGui::SameLine();
  changed |= ImGui::Checkbox("hold base", &o.hold_base);
  HelpMarker("Hold the base image's own proxies (s = 1, t = 0); off: Eq. 2 moves every proxy.");
  changed |= ImGui::Checkbox("direct", &o.direct);
  HelpMarker("The Fig. 2(b) baseline: bounding boxes, no 3D reasoning.");
  bool least_squares = o.warp == WarpModel::kLeastSquares;
  if (ImGui::Checkbox("least-squares A_i", &least_squares)) {
    PushUndo(state, TakeConjoinSnapshot(*state));
    o.warp = least_squares ? WarpModel::kLeastSquares : WarpModel::kMoments;
    changed = true;
  }
  HelpMarker("The paper's warp: the least-squares affine on the reference points. Off (ours): "
             "the proxy's outline in its photo onto its outline in the base camera, by area "
             "moments; least squares thins a leg or a pole seen from another side.");
  if (changed) ResolveWhenLive(state);
}

// ---- Script actions.

void ValidateComposeAction(const ActionChecker& check) {
  for (const char* w : {"contact", "scale", "translation", "size"}) {
    check.Number(w);
    if (check.Has(w) && check.action()[w].get<double>() < 0.0) check.Fail(w, "a weight must be >= 0");
  }
  for (const char* flag : {"colour", "direct", "hold_base", "live"}) check.Boolean(flag);
  check.String("warp");
  WarpModel warp;
  if (check.Has("warp") && !ParseWarpModel(check.action()["warp"].get<std::string>(), &warp)) {
    check.Fail("warp", "unknown warp: valid are moments, least-squares");
  }
}

// The weights clamped as the sliders clamp them.
void ApplyComposeAction(const json& action, ActionContext* context) {
  ComposeOptions& o = ConjoinState(context->state).options;
  const auto weight = [&](const char* name, double current) {
    return std::clamp(action.value(name, current), 0.001, 100.0);
  };
  o.weights.contact = weight("contact", o.weights.contact);
  o.weights.scale = weight("scale", o.weights.scale);
  o.weights.translation = weight("translation", o.weights.translation);
  o.weights.size = weight("size", o.weights.size);
  o.color = action.value("colour", o.color);
  o.direct = action.value("direct", o.direct);
  o.hold_base = action.value("hold_base", o.hold_base);
  if (action.contains("warp")) ParseWarpModel(action["warp"].get<std::string>(), &o.warp);
  ResolveWhenLive(context->state);
}

void ValidatePickAction(const ActionChecker& check) {
  check.String("type", true);
  if (!check.Has("from") || !(check.action()["from"].is_string() || check.action()["from"].is_null())) {
    check.Fail("from", "expected an image of the dataset (stem or path), or null for the base's own");
  }
}

void ApplyPickAction(const json& action, ActionContext* context) {
  const json& from = action["from"];
  std::string path = from.is_null() ? "" : from.get<std::string>();
  if (!path.empty() && FindEntry(*context->state, path) < 0 && fs::path(path).is_relative()) {
    path = (fs::path(context->base_dir) / path).string();
  }
  std::string why;
  if (!PickPart(context->state, action["type"].get<std::string>(), path, &why)) {
    ReportError(context->state, "pick: " + why);
  }
}

void ValidateViewAction(const ActionChecker& check) {
  const json& action = check.action();
  check.String("view");
  ComposeView view;
  if (check.Has("view") && !ComposeViewFromString(action["view"].get<std::string>(), &view)) {
    check.Fail("view", "unknown view: valid are composite, before_colour, warp");
  }
  check.String("component");
  if (check.Has("bfs_steps") && !(action["bfs_steps"].is_number_integer() && action["bfs_steps"] >= 0) &&
      action["bfs_steps"] != "all") {
    check.Fail("bfs_steps", "expected a number of steps (>= 0) or \"all\"");
  }
  for (const char* flag : {"targets", "slot_points", "bfs", "ghosts_beside"}) check.Boolean(flag);
}

void ApplyViewAction(const json& action, ActionContext* context) {
  AppState* state = context->state;
  ConjoinData& data = ConjoinState(state);
  if (action.contains("view")) ComposeViewFromString(action["view"].get<std::string>(), &data.view);
  if (action.contains("component")) {
    const ConjoinOutput* out = ConjoinResult(*state);
    const std::string name = action["component"].get<std::string>();
    int found = -1;
    for (size_t i = 0; out && out->composition && i < out->composition->components.size(); ++i) {
      if (out->composition->components[i].name == name) found = static_cast<int>(i);
    }
    if (found < 0) {
      ReportError(state, "compose_view: no component " + name + " in the composite");
    } else {
      data.warp_component = found;
    }
  }
  if (action.contains("bfs_steps")) {
    data.bfs_steps = action["bfs_steps"] == "all" ? -1 : action["bfs_steps"].get<int>();
  }
  data.show_targets = action.value("targets", data.show_targets);
  data.show_slot_points = action.value("slot_points", data.show_slot_points);
  data.show_bfs = action.value("bfs", data.show_bfs);
  data.ghosts_beside = action.value("ghosts_beside", data.ghosts_beside);
  context->effect->frames = 2;
}

bool AcceptsFile(const std::string& path) { return IsComposeSpecFile(path); }

}  // namespace

StageDescriptor ConjoinStage() {
  StageDescriptor d;
  d.name = kConjoinStage;
  d.input = StageInputKind::kCompositeSpec;
  d.make_stage = [] { return std::unique_ptr<Stage>(new Conjoin()); };
  d.make_data = [] { return std::unique_ptr<StageData>(new ConjoinData()); };
  d.make_input = MakeInput;
  d.apply = Apply;
  d.reset = Reset;
  d.decode = Decode;
  d.options_ui = OptionsUi;
  // Hidden until the stage is first shown (ConjoinData::tabs_offered).
  d.tabs = {{"conjoin", "Conjoin", PanelPlace::kInspectorTab, DrawConjoinTab, false},
            {"colour", "Colour", PanelPlace::kInspectorTab, DrawColourTab, false}};
  d.actions = {{"compose", ValidateComposeAction, ApplyComposeAction},
               {"pick", ValidatePickAction, ApplyPickAction},
               {"compose_view", ValidateViewAction, ApplyViewAction}};
  d.accepts_file = AcceptsFile;
  d.open_file = OpenComposeSpec;
  d.image_view = DrawConjoinImageView;
  d.scene_view = DrawConjoinSceneView;
  return d;
}

const char* ToString(ComposeView view) {
  switch (view) {
    case ComposeView::kComposite: return "composite";
    case ComposeView::kBeforeColor: return "before_colour";
    case ComposeView::kWarp: return "warp";
  }
  return "composite";
}

bool ComposeViewFromString(const std::string& name, ComposeView* view) {
  for (ComposeView v : {ComposeView::kComposite, ComposeView::kBeforeColor, ComposeView::kWarp}) {
    if (name == ToString(v)) {
      *view = v;
      return true;
    }
  }
  return false;
}

ConjoinData& ConjoinState(AppState* state) { return state->data<ConjoinData>(kConjoinStage); }

const ConjoinData& ConjoinState(const AppState& state) {
  return state.data<ConjoinData>(kConjoinStage);
}

const ConjoinOutput* ConjoinResult(const AppState& state) {
  return state.output<ConjoinOutput>(kConjoinStage);
}

const ConjoinOutput* DisplayedConjoin(const AppState& state) {
  if (const ConjoinOutput* out = ConjoinResult(state)) return out;
  return state.slot(kConjoinStage).runner.busy() ? ConjoinState(state).shown.get() : nullptr;
}

bool IsComposeSpecFile(const std::string& path) {
  if (fs::path(path).extension() != ".json") return false;
  try {
    const json document = json::parse(ReadFileToString(path));
    return document.is_object() && document.contains("base") && document.contains("parts") &&
           !document.contains("shapes");
  } catch (const std::exception&) {
    return false;
  }
}

bool OpenComposeSpec(AppState* state, const std::string& path) {
  ComposeSpec spec;
  try {
    spec = ReadComposeSpec(path);
  } catch (const InputError& e) {
    ReportError(state, e.what());
    return false;
  }
  return OpenComposeSpec(state, spec);
}

bool OpenComposeSpec(AppState* state, const ComposeSpec& spec) {
  const std::string& path = spec.path;
  if (!OpenDataset(state, Folder(spec.base_path))) return false;
  int entry = -1;
  for (size_t i = 0; i < state->dataset.size() && entry < 0; ++i) {
    if (SamePath(state->dataset[i].path, spec.base_path)) entry = static_cast<int>(i);
  }
  if (entry < 0) {
    ReportError(state, FormatInputError(path, "base", "no such annotation: " + spec.base_path));
    return false;
  }
  if (!SelectEntry(state, entry)) return false;
  ConjoinData& data = ConjoinState(state);
  data.parts = spec.parts;
  data.spec_path = spec.path;
  data.spec_extra = spec.extra;
  data.bfs_steps = -1;
  data.warp_component = 0;
  state->active_stage = kConjoinStage;
  state->fit_scene_view = true;
  RunStage(state, kConjoinStage);
  return true;
}

ComposeSpec PickedSpec(const AppState& state) {
  const ConjoinData& data = ConjoinState(state);
  ComposeSpec spec;
  spec.base = spec.base_path = state.annotation_path;
  spec.category = state.spec ? state.spec->name : "";
  spec.extra = data.spec_extra;
  // A spec opened for this base keeps its name (errors and the trace name it); picks made
  // on another base name a spec beside it.
  spec.path = data.spec_path.empty() ? Folder(state.annotation_path) + "/workbench.spec.json"
                                     : data.spec_path;
  for (const ComposePart& part : data.parts) {
    if (!SamePath(part.from_path, state.annotation_path)) spec.parts.push_back(part);
  }
  return spec;
}

bool PickPart(AppState* state, const std::string& type, const std::string& from, std::string* why) {
  if (!state->spec) {
    *why = "no base image is open";
    return false;
  }
  const auto& types = state->spec->types;
  if (std::none_of(types.begin(), types.end(), [&](const ComponentType& t) { return t.name == type; })) {
    *why = "no component type '" + type + "' in category " + state->spec->name;
    return false;
  }
  ConjoinData& data = ConjoinState(state);
  std::vector<ComposePart>& parts = data.parts;
  parts.erase(std::remove_if(parts.begin(), parts.end(),
                             [&](const ComposePart& p) { return TypeOf(p.component) == type; }),
              parts.end());
  if (!from.empty()) {
    const int entry = FindEntry(*state, from);
    const std::string path = entry >= 0 ? state->dataset[entry].path : from;
    std::error_code error;
    if (!fs::is_regular_file(path, error)) {
      *why = from + ": no such image in the dataset";
      return false;
    }
    bool has_type = false;
    try {
      for (const LabelMeShape& shape : ReadLabelMe(path).shapes) {
        has_type |= shape.shape_type == "polygon" && shape.label == type;
      }
    } catch (const InputError& e) {
      *why = e.what();
      return false;
    }
    if (!has_type) {
      *why = fs::path(path).stem().string() + " has no component of type '" + type + "'";
      return false;
    }
    ComposePart part;
    part.component = type;
    part.from = part.from_path = path;
    parts.push_back(part);
  }
  // The picks are this session's own now: errors name a spec beside the base.
  data.spec_path.clear();
  ResolveWhenLive(state);
  return true;
}

std::vector<Cuboid> ConjoinedAt(const Composition& composition, const Trace& trace, int iteration,
                                std::vector<Eigen::Vector3d>* scales,
                                std::vector<Eigen::Vector3d>* translations) {
  std::vector<Cuboid> cuboids;
  if (scales) scales->clear();
  if (translations) translations->clear();
  const IterationRecord* record = nullptr;
  if (!trace.iterations.empty()) {
    record = &trace.iterations[std::clamp(iteration, 0, static_cast<int>(trace.iterations.size()) - 1)];
  }
  for (const ComposedComponent& part : composition.components) {
    Eigen::Vector3d s = part.scale, t = part.translation;
    const size_t offset = static_cast<size_t>(std::max(0, part.block)) * 6;
    if (record != nullptr && part.block >= 0 && offset + 6 <= record->parameters.size()) {
      const double* p = &record->parameters[offset];
      s = Eigen::Vector3d(p[0], p[1], p[2]);
      t = Eigen::Vector3d(part.mirrored ? -p[3] : p[3], p[4], p[5]);
    }
    Cuboid cuboid;
    cuboid.center = part.proxy.center + t;
    cuboid.size = s.cwiseProduct(part.proxy.size);
    cuboids.push_back(cuboid);
    if (scales) scales->push_back(s);
    if (translations) translations->push_back(t);
  }
  return cuboids;
}

std::vector<double> SlotPairCosts(const Trace& trace, const IterationRecord& record, int pairs) {
  std::vector<double> costs(std::max(0, pairs), 0.0);
  for (const ResidualBlockInfo& block : trace.header.residual_blocks) {
    const size_t hash = block.constraint.rfind('#');
    if (hash == std::string::npos || block.id < 0 ||
        block.id >= static_cast<int>(record.residuals.size())) {
      continue;
    }
    const int k = std::atoi(block.constraint.c_str() + hash + 1);
    if (k >= 0 && k < pairs) costs[k] += record.residuals[block.id];
  }
  return costs;
}

}  // namespace viewaware::app
