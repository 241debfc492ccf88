#include "app/stage_proxy_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "app/app_state.h"
#include "app/panels.h"
#include "app/session.h"
#include "app/ui_util.h"
#include <imgui.h>

#include "viewaware/errors.h"

namespace viewaware::app {
namespace {

// ---- The solve.

struct ProxyFitInput : StageInput {
  ImageObject object;  // components, frame, image
  CategorySpec spec;
  Camera camera;
  ProxyFitOptions options;
};

class ProxyFit : public Stage {
 public:
  std::unique_ptr<StageOutput> Run(const StageInput& stage_input,
                                   const std::vector<SolverObserver*>& observers) const override {
    const ProxyFitInput& input = As<ProxyFitInput>(stage_input);
    auto out = std::make_unique<ProxyFitOutput>();
    ProxyFitOptions options = input.options;
    options.observers = observers;
    options.spec = &input.spec;
    options.initial = nullptr;
    ImageObject object = input.object;
    ProxyFitSummary summary;
    try {
      out->usable = FitProxies(options, input.camera, &object, &summary);
    } catch (const InputError& e) {
      summary.message = e.what();
    }
    if (!summary.message.empty()) {
      out->error = summary.message;
      out->brief_report = std::string(kProxyFitStage) + ": " + summary.message;
    } else {
      char energies[128];
      std::snprintf(energies, sizeof(energies), "; E %.4g -> %.4g", summary.before.total(),
                    summary.after.total());
      out->brief_report = ClockFreeReport(kProxyFitStage, summary.solve) + energies;
    }
    out->stopped = summary.solve.termination == Termination::kUserStop;
    for (const ProxyInit& init : summary.init) out->initial.push_back(init.cuboid);
    out->init = summary.init;
    if (out->usable) {
      for (const Component& component : object.components) {
        out->proxies.push_back(component.proxy.value_or(Cuboid()));
      }
    }
    return out;
  }
};

std::unique_ptr<StageInput> MakeInput(const AppState& state, std::string* why) {
  if (!state.object || !state.spec) {
    *why = "no annotation is open";
    return nullptr;
  }
  if (!state.camera) {
    *why = "proxy fitting needs a calibrated camera: run calibration first";
    return nullptr;
  }
  if (state.object->components.empty()) {
    *why = "proxy fitting needs an annotation with components";
    return nullptr;
  }
  auto input = std::make_unique<ProxyFitInput>();
  input->object = *state.object;
  // The fit needs silhouettes, masks and the frame, not the inpainted textures.
  for (Component& component : input->object.components) component.texture = Image();
  input->spec = *state.spec;
  input->camera = *state.camera;
  input->options = ProxyFitState(state).options;
  input->options.source = state.annotation_path;
  return input;
}

void Apply(AppState* state, const StageOutput& output) {
  const ProxyFitOutput& fit = As<ProxyFitOutput>(output);
  ProxyFitData& data = ProxyFitState(state);
  if (KeepLastFinished(state, kProxyFitStage, fit.stopped,
                       fit.stopped ? nullptr : std::make_shared<ProxyFitOutput>(fit),
                       &data.finished)) {
    return;
  }
  data.initial_cuboids = fit.initial;
}

void Reset(AppState* state) {
  ProxyFitState(state).initial_cuboids.clear();
  ProxyFitState(state).finished = FinishedSolve();
}

// The cuboids at the cursor, else the initial cuboids; the parameter blocks' names.
DecodedRecord Decode(const AppState& state, const StageSlot& slot, int iteration) {
  DecodedRecord record;
  record.cuboids = CuboidsAt(slot.trace, iteration);
  if (record.cuboids.empty()) record.cuboids = ProxyFitState(state).initial_cuboids;
  for (const ParameterBlockInfo& block : slot.trace.header.parameter_blocks) {
    record.components.push_back(block.name);
  }
  return record;
}

void ResolveWhenLive(AppState* state) {
  if (state->live_resolve && state->camera) RequestResolve(state, kProxyFitStage);
}

// ---- The solver panel's options: the weights and the constraint toggles.

// Whether the open category has constraints of `type` (every type when none is open).
bool CategoryHas(const AppState& state, ConstraintType type) {
  if (!state.spec) return true;
  for (const UnaryConstraint& c : state.spec->unary) {
    if (c.constraint == type) return true;
  }
  for (const PairwiseConstraint& c : state.spec->pairwise) {
    if (c.constraint == type) return true;
  }
  return false;
}

// A toggle per constraint type the category has; true when one changed.
bool ConstraintToggles(AppState* state) {
  ProxyFitOptions& o = ProxyFitState(state).options;
  const std::pair<ConstraintType, bool*> toggles[] = {
      {ConstraintType::kGlobReflection, &o.glob_reflection}, {ConstraintType::kOnGround, &o.on_ground},
      {ConstraintType::kSymmetry, &o.symmetry}, {ConstraintType::kOn, &o.on},
      {ConstraintType::kSide, &o.side}};
  ImGui::TextDisabled("constraints");
  bool changed = false, first = true;
  for (const auto& [type, value] : toggles) {
    if (!CategoryHas(*state, type)) continue;
    const char* label = ToString(type);
    const float width = ImGui::CalcTextSize(label).x + ImGui::GetFrameHeight() + 16.0f;
    if (!first && ImGui::GetItemRectMax().x + width < ImGui::GetWindowPos().x +
                                                          ImGui::GetWindowContentRegionMax().x) {
      ImGui::SameLine();
    }
    first = false;
    changed |= OptionCheckbox(state, label, value);
  }
  if (first) {
    ImGui::TextDisabled("(none in category %s)", state->spec->name.c_str());
  } else {
    HelpMarker("Untick a constraint to drop its residual blocks from the fit. Only the "
               "constraints the category's spec has are shown.");
  }
  return changed;
}

void OptionsUi(AppState* state) {
  ProxyFitOptions& o = ProxyFitState(state).options;
  bool changed = false;
  float wf = static_cast<float>(o.fit_weight), wu = static_cast<float>(o.unary_weight);
  float wp = static_cast<float>(o.pair_weight);
  constexpr ImGuiSliderFlags kFlags = ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp;
  ImGui::PushItemWidth(-70.0f);
  changed |= OptionEdited(state, ImGui::SliderFloat("wf", &wf, 0.001f, 10.0f, "%.3f", kFlags));
  HelpMarker(
      "Weight of Efitting (§3.2): projected corners against the initial cuboids', "
      "per normalised-image unit^2 (pixels / f). Paper: 0.03.");
  changed |= OptionEdited(state, ImGui::SliderFloat("wu", &wu, 0.01f, 100.0f, "%.2f", kFlags));
  HelpMarker(
      "Weight of Eunary (§3.2): GlobReflection and OnGround, per world unit^2. "
      "Paper: 10.");
  changed |= OptionEdited(state, ImGui::SliderFloat("wp", &wp, 0.01f, 100.0f, "%.2f", kFlags));
  HelpMarker("Weight of Epair, eq. (1): Symmetry, On and Side, per world unit^2. Paper: 3.");
  ImGui::PopItemWidth();
  o.fit_weight = wf, o.unary_weight = wu, o.pair_weight = wp;
  if (ImGui::SmallButton("Reset to the paper's weights")) {
    PushUndo(state, TakeSnapshot(*state));
    ResetToPaperWeights(state);
    changed = true;
  }
  changed |= ConstraintToggles(state);
  if (changed) ResolveWhenLive(state);
}

// ---- The Parameters tab: one row per cuboid.

// How the initial cuboid was lifted, as words that wrap: the method, and the round solid
// whose bounding box it is, if any ("hexagon cylinder z").
std::string InitWords(const ProxyInit& init) {
  std::string words = ToString(init.init_method);
  if (init.shape != ProxyShape::kBox) words += std::string(" ") + ToString(init.shape);
  std::replace(words.begin(), words.end(), '_', ' ');
  return words;
}

// The "init" cell: InitWords, wrapped to the column (the method's name is the tooltip's),
// details in the tooltip.
void InitCell(AppState* state, const ProxyInit* init) {
  ++state->table_cells;
  if (init == nullptr) {
    ImGui::TextDisabled("-");
    return;
  }
  const std::string words = InitWords(*init);
  if (WidestWord(words) > TableCellRoom() + 0.5f) ++state->clipped_cells;
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextUnformatted(words.c_str());
  ImGui::PopTextWrapPos();
  if (ImGui::IsItemHovered()) {
    // hexagon (edges grouped by vanishing point), thin_fallback or edge_on_fallback.
    ImGui::SetTooltip("%s: %d sides, depth gauge %s, support-line RMS %.2f px; the box around "
                      "a %s (taper %.2f), its outline's IoU with the silhouette %.3f",
                      ToString(init->init_method), init->sides, init->gauge.c_str(),
                      init->fit_rms_px, ToString(init->shape), init->taper, init->outline_iou);
  }
}

void CuboidRow(AppState* state, const std::string& name, const ProxyInit* init, const Cuboid& now,
               const Cuboid* before, bool highlighted) {
  const ImVec4 changed_color(1.0f, 0.85f, 0.3f, 1.0f);
  ImGui::TableNextRow();
  if (highlighted) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(80, 80, 140, 255));
  ImGui::TableNextColumn();
  TableCellText(state, name.c_str());
  ImGui::TableNextColumn();
  InitCell(state, init);
  for (int k = 0; k < 6; ++k) {
    ImGui::TableNextColumn();
    const auto value = [k](const Cuboid& c) { return k < 3 ? c.center[k] : c.size[k - 3]; };
    const double v = value(now);
    char text[32];
    std::snprintf(text, sizeof(text), "%.3f", v);
    const bool changed = before != nullptr && std::abs(v - value(*before)) > 1e-6;
    TableCellText(state, text, changed ? changed_color : ImGui::GetStyleColorVec4(ImGuiCol_Text));
  }
}

// The widths of the cuboid table's columns: each as wide as its widest text (the init
// column's widest word: it wraps).
constexpr const char* kCuboidHeaders[8] = {"component", "init", "cx", "cy", "cz", "sx", "sy", "sz"};

std::array<float, 8> CuboidColumnWidths(const std::vector<Cuboid>& now, const std::vector<ParameterBlockInfo>& blocks,
                                        const ProxyFitOutput* output) {
  std::array<float, 8> widths{};
  for (int k = 0; k < 8; ++k) widths[k] = ImGui::CalcTextSize(kCuboidHeaders[k]).x;
  for (size_t i = 0; i < now.size() && i < blocks.size(); ++i) {
    widths[0] = std::max(widths[0], ImGui::CalcTextSize(blocks[i].name.c_str()).x);
    if (output && i < output->init.size()) {
      widths[1] = std::max(widths[1], WidestWord(InitWords(output->init[i])));
    }
    for (int k = 0; k < 6; ++k) {
      char text[32];
      std::snprintf(text, sizeof(text), "%.3f", k < 3 ? now[i].center[k] : now[i].size[k - 3]);
      widths[2 + k] = std::max(widths[2 + k], ImGui::CalcTextSize(text).x);
    }
  }
  return widths;
}

void CuboidTable(AppState* state) {
  const StageSlot& slot = state->slot(kProxyFitStage);
  const std::vector<Cuboid> now = CuboidsAt(slot.trace, slot.iteration);
  const std::vector<Cuboid> before =
      slot.iteration > 0 ? CuboidsAt(slot.trace, slot.iteration - 1) : std::vector<Cuboid>();
  const auto& blocks = slot.trace.header.parameter_blocks;
  // How each initial cuboid was lifted (absent when replaying a trace file).
  const ProxyFitOutput* output = ProxyFitResult(*state);
  const std::vector<int> highlighted = HighlightedComponents(*state);
  // Each column as wide as its widest text, given to ImGui (a fixed column of a table that
  // is not resizable keeps it every frame: in the window's tour the measured widths had
  // collapsed to one character), but the init column, which takes the rest and wraps its
  // words: the table fits the inspector (1280 x 800 and up) with every column in view. Only
  // an inspector narrower than the columns' widest words scrolls sideways.
  const std::array<float, 8> widths = CuboidColumnWidths(now, blocks, output);
  ProxyFitData& data = ProxyFitState(state);
  const float padding = 3.0f;  // narrow cell padding, as the calibration table's
  const ImGuiStyle& style = ImGui::GetStyle();
  const int rows = static_cast<int>(std::min(now.size(), blocks.size()));
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const bool vertical_scrollbar = (rows + 1) * (ImGui::GetTextLineHeight() + 2 * style.CellPadding.y) > avail.y;
  float needed = 9.0f + 16.0f * padding + (vertical_scrollbar ? style.ScrollbarSize : 0.0f);  // borders
  for (float w : widths) needed += w;
  data.cuboid_table_scrolls = needed > avail.x;
  ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY |
                          ImGuiTableFlags_SizingFixedFit;
  if (data.cuboid_table_scrolls) flags |= ImGuiTableFlags_ScrollX;
  ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(padding, style.CellPadding.y));
  const bool drawn = ImGui::BeginTable(data.cuboid_table_scrolls ? "cuboids_scrolled" : "cuboids", 8, flags);
  ImGui::PopStyleVar();
  if (!drawn) return;
  ImGui::TableSetupScrollFreeze(1, 1);
  for (int k = 0; k < 8; ++k) {
    const bool stretch = k == 1 && !data.cuboid_table_scrolls;
    ImGui::TableSetupColumn(kCuboidHeaders[k], stretch ? ImGuiTableColumnFlags_WidthStretch : ImGuiTableColumnFlags_WidthFixed,
                            stretch ? 1.0f : widths[k]);
  }
  ImGui::TableHeadersRow();
  for (int i = 0; i < rows; ++i) {
    const bool lit = std::find(highlighted.begin(), highlighted.end(), i) != highlighted.end();
    const ProxyInit* init = output && i < static_cast<int>(output->init.size()) ? &output->init[i] : nullptr;
    CuboidRow(state, blocks[i].name, init, now[i], i < static_cast<int>(before.size()) ? &before[i] : nullptr, lit);
  }
  ImGui::EndTable();
}

// ---- Script actions.

void ValidateWeightsAction(const ActionChecker& check) {
  const nlohmann::json& action = check.action();
  check.Number("fit"), check.Number("unary"), check.Number("pair");
  for (const char* w : {"fit", "unary", "pair"}) {
    if (check.Has(w) && action[w].get<double>() < 0.0) check.Fail(w, "a weight must be >= 0");
  }
  if (!check.Has("constraints")) return;
  if (!action["constraints"].is_object()) check.Fail("constraints", "expected an object");
  for (const auto& [name, value] : action["constraints"].items()) {
    ConstraintType type;
    if (!ConstraintTypeFromString(name, &type)) {
      check.Fail("constraints." + name,
                 "unknown constraint: valid are GlobReflection, OnGround, Symmetry, On, Side");
    }
    if (!value.is_boolean()) check.Fail("constraints." + name, "expected true or false");
  }
}

bool* ConstraintToggle(ProxyFitOptions* o, ConstraintType type) {
  switch (type) {
    case ConstraintType::kGlobReflection:
      return &o->glob_reflection;
    case ConstraintType::kOnGround:
      return &o->on_ground;
    case ConstraintType::kSymmetry:
      return &o->symmetry;
    case ConstraintType::kOn:
      return &o->on;
    case ConstraintType::kSide:
      return &o->side;
  }
  return nullptr;
}

void ApplyWeightsAction(const nlohmann::json& action, ActionContext* context) {
  ProxyFitOptions& o = ProxyFitState(context->state).options;
  o.fit_weight = action.value("fit", o.fit_weight);
  o.unary_weight = action.value("unary", o.unary_weight);
  o.pair_weight = action.value("pair", o.pair_weight);
  // Named: items() refers to the json it iterates, and a range-for keeps only the proxy alive
  // (ASan: stack-use-after-scope when the object was a temporary).
  const nlohmann::json constraints = action.value("constraints", nlohmann::json::object());
  for (const auto& [name, value] : constraints.items()) {
    ConstraintType type;
    ConstraintTypeFromString(name, &type);
    *ConstraintToggle(&o, type) = value.get<bool>();
  }
  ResolveWhenLive(context->state);
}

}  // namespace

StageDescriptor ProxyFitStage() {
  StageDescriptor d;
  d.name = kProxyFitStage;
  d.input = StageInputKind::kImageObject;
  d.make_stage = [] { return std::unique_ptr<Stage>(new ProxyFit()); };
  d.make_data = [] { return std::unique_ptr<StageData>(new ProxyFitData()); };
  d.make_input = MakeInput;
  d.apply = Apply;
  d.reset = Reset;
  d.decode = Decode;
  d.options_ui = OptionsUi;
  d.parameters_tab = CuboidTable;
  d.actions = {{"weights", ValidateWeightsAction, ApplyWeightsAction}};
  return d;
}

void ResetToPaperWeights(AppState* state) {
  ProxyFitOptions& o = ProxyFitState(state).options;
  const ProxyFitOptions paper;
  o.fit_weight = paper.fit_weight, o.unary_weight = paper.unary_weight;
  o.pair_weight = paper.pair_weight;
  o.glob_reflection = o.on_ground = o.symmetry = o.on = o.side = true;
}

ProxyFitData& ProxyFitState(AppState* state) { return state->data<ProxyFitData>(kProxyFitStage); }

const ProxyFitData& ProxyFitState(const AppState& state) {
  return state.data<ProxyFitData>(kProxyFitStage);
}

const ProxyFitOutput* ProxyFitResult(const AppState& state) {
  const ProxyFitOutput* output = state.output<ProxyFitOutput>(kProxyFitStage);
  if (output == nullptr || !output->stopped) return output;
  return static_cast<const ProxyFitOutput*>(ProxyFitState(state).finished.output.get());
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

}  // namespace viewaware::app
