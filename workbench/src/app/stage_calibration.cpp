#include "app/stage_calibration.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/session.h"
#include "app/stage_annotate.h"
#include "app/ui_util.h"
#include <imgui.h>

#include "viewaware/errors.h"

namespace viewaware::app {
namespace {

// ---- The solve.

struct CalibrationInput : StageInput {
  ImageObject object;  // components, frame, image
  CalibrationOptions options;
};

class Calibration : public Stage {
 public:
  std::unique_ptr<StageOutput> Run(const StageInput& stage_input,
                                   const std::vector<SolverObserver*>& observers) const override {
    const CalibrationInput& input = As<CalibrationInput>(stage_input);
    auto out = std::make_unique<CalibrationOutput>();
    CalibrationOptions options = input.options;
    options.observers = observers;
    // Cancel ends the quiet starts and rounds too, which the observers do not see.
    if (const std::atomic<bool>* cancel = input.cancel) {
      options.stop_requested = [cancel] { return cancel->load(); };
    }
    if (options.source.empty()) options.source = input.object.source_path;
    try {
      // The CLI's entry point (`viewaware calibrate` / `fit`): silhouette edges included, so
      // the workbench steps through the same solve the command line runs.
      out->usable = Calibrate(options, CalibrationInputOf(input.object), &out->summary);
      const CalibrationSummary& s = out->summary;
      out->brief_report = ClockFreeReport(kCalibrationStage, s.solve) + "; f = " +
                          std::to_string(static_cast<int>(std::lround(s.camera.focal))) +
                          " px, 68 % [" +
                          std::to_string(static_cast<int>(std::lround(s.focal_interval_68[0]))) +
                          ", " +
                          std::to_string(static_cast<int>(std::lround(s.focal_interval_68[1]))) +
                          "] (" + ToString(s.focal_source) + ")";
    } catch (const InputError& e) {
      out->error = e.what();
      out->brief_report = std::string(kCalibrationStage) + ": " + out->error;
    }
    return out;
  }
};

std::unique_ptr<StageInput> MakeInput(const AppState& state, std::string* why) {
  if (!state.object || !state.spec) {
    *why = "no annotation is open";
    return nullptr;
  }
  if (state.object->image.width <= 0) {
    *why = "calibration needs an annotation with its image";
    return nullptr;
  }
  auto input = std::make_unique<CalibrationInput>();
  input->object = *state.object;
  // The solve needs silhouettes, masks and the frame, not the inpainted textures.
  for (Component& component : input->object.components) component.texture = Image();
  input->options = CalibrationState(state).options;
  input->options.source = state.annotation_path;
  return input;
}

bool Stopped(const CalibrationOutput& output) {
  return output.summary.solve.termination == Termination::kUserStop;
}

void Apply(AppState* state, const StageOutput& output) {
  const CalibrationOutput& calibration = As<CalibrationOutput>(output);
  CalibrationData& data = CalibrationState(state);
  const bool stopped = Stopped(calibration);
  if (KeepLastFinished(state, kCalibrationStage, stopped,
                       stopped ? nullptr : std::make_shared<CalibrationOutput>(calibration),
                       &data.finished)) {
    return;
  }
  if (calibration.usable) state->camera = calibration.summary.camera;
  data.valley_dirty = true;
}

void Reset(AppState* state) {
  state->camera.reset();
  CalibrationState(state).valley_dirty = true;
  CalibrationState(state).finished = FinishedSolve();
}

DecodedRecord Decode(const AppState& state, const StageSlot& slot, int iteration) {
  DecodedRecord record;
  if (state.object) {
    record.camera =
        CameraAt(slot.trace, iteration, state.object->image.width, state.object->image.height);
  }
  return record;
}

// ---- The solver panel's options.

// k1, k2, p1, p2, k3 in a row of their own under their label: each typed as a number (1e-3
// too: scientific input), clamped to what a lens takes (MaxDistortionCoefficient), solved
// once when committed (Enter or focus lost), not on every keystroke.
bool DistortionFields(AppState* state, std::array<double, 5>* distortion) {
  bool committed = false;
  ImGui::TextUnformatted("distortion k1 k2 p1 p2 k3");
  HelpMarker(
      "The lens's distortion k1, k2, p1, p2, k3 (OpenCV's model and order, principal point at "
      "the image centre; all 0: none; |k| <= 2, |p| <= 0.2). The annotation is undistorted "
      "before App. A.1 and the overlays are drawn through the distortion. Without it, f's "
      "interval covers the annotation's noise only.");
  const float width = (ImGui::GetContentRegionAvail().x - 4 * ImGui::GetStyle().ItemInnerSpacing.x) / 5;
  ImGui::PushID("distortion");
  for (int i = 0; i < 5; ++i) {
    ImGui::PushID(i);
    if (i > 0) ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
    ImGui::SetNextItemWidth(std::max(1.0f, width));
    double value = (*distortion)[i];
    ImGui::InputDouble("##k", &value, 0.0, 0.0, "%.4g", ImGuiInputTextFlags_CharsScientific);
    const double bound = MaxDistortionCoefficient(i);
    (*distortion)[i] = std::isfinite(value) ? std::clamp(value, -bound, bound) : (*distortion)[i];
    committed |= OptionEdited(state, false);
    ImGui::PopID();
  }
  ImGui::PopID();
  return committed;
}

void OptionsUi(AppState* state) {
  CalibrationOptions& o = CalibrationState(state).options;
  bool changed = false;
  float prior = static_cast<float>(o.focal_prior);
  float weight = static_cast<float>(o.focal_prior_weight);
  ImGui::PushItemWidth(-118.0f);
  changed |= OptionEdited(state, ImGui::DragFloat("focal prior", &prior, 5.0f, 0.0f, 10000.0f,
                                                 "%.0f px", ImGuiSliderFlags_AlwaysClamp));
  HelpMarker(
      "The weak focal prior (pixels); 0 = 1.2 x the larger image side. Used when no "
      "parallel lines fix f.");
  changed |= OptionEdited(state, ImGui::SliderFloat("prior weight", &weight, 0.0f, 2.0f, "%.2f",
                                                   ImGuiSliderFlags_AlwaysClamp));
  HelpMarker("Weight of the focal prior residual.");
  ImGui::PopItemWidth();
  changed |= OptionCheckbox(state, "hold focal", &o.hold_focal);
  HelpMarker("Keep f at the prior (needs a prior > 0).");
  changed |= DistortionFields(state, &o.distortion);
  o.focal_prior = prior, o.focal_prior_weight = weight;
  if (o.hold_focal && o.focal_prior <= 0.0 && state->camera) o.focal_prior = state->camera->focal;
  if (changed) CalibrationInputChanged(state);
}

// ---- The calibration tab.

// Focal source and conditioning of the finished solve.
void DrawFocalSource(const CalibrationSummary& summary) {
  // Every line wraps: in a narrow inspector (the 640 x 400 window) nothing is cut off.
  FlowText({Format("f = %.1f px,", summary.camera.focal),
            Format("68 %% interval [%.1f, %.1f] px", summary.focal_interval_68[0],
                   summary.focal_interval_68[1]),
            Format("(sigma %.1f px)", summary.focal_sigma)},
           HelpMarkerWidth());
  HelpMarker(
      "From the Jacobian at the solution: the posterior covariance of the weighted residuals "
      "(the focal prior's row included), scaled by the annotation's noise estimate, in log f. "
      "Shaded on the focal valley below.");
  if (!summary.distortion_corrected) {
    TextDisabledWrapped("the interval covers annotation noise only (no distortion given)");
  }
  std::vector<std::string> source = {"focal source:", ToString(summary.focal_source)};
  if (!summary.focal_determined) {
    source.push_back("(f not determined: prior, degenerate or too wide)");
  }
  FlowText(source, HelpMarkerWidth());
  HelpMarker(
      "App. A.1's seven equations are dependent: origin, up and the three axis lines "
      "leave a one-parameter family (f, R(f)). f comes from parallel lines "
      "(vanishing_points), rim ellipses (circles), box edges (silhouettes), the focal "
      "prior (prior) or is held (fixed). The smallest singular value of the residual "
      "Jacobian without the prior is ~0 when the frame alone leaves f free.");
  TextDisabledWrapped("min singular value %.3g (without the prior %.3g)",
                      summary.min_singular_value, summary.min_singular_value_no_prior);
}

// "-6.3e-4": %.1e without the exponent's sign '+' and leading zeros (7 characters, not 8).
std::string ShortExponent(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1e", value);
  const char* e = std::strchr(text, 'e');
  if (e == nullptr) return text;  // inf, nan
  return std::string(text, static_cast<size_t>(e + 1 - text)) + std::to_string(std::atoi(e + 1));
}

// The seven A.1 equations: at the solution (CalibrationSummary::residuals) and, while
// scrubbing or dragging a handle, for the displayed camera and the current frame. One column
// per equation when the panel is wide enough for every cell, each column as wide as its
// widest text; else transposed (one row per equation), so no cell is ever cut off.
void DrawA1Table(AppState* state, const Camera& camera, const CoordinateFrame& frame,
                 const CalibrationSummary* summary) {
  std::array<double, 7> relative{};
  {
    std::array<double, 7> equations{};
    EvaluateA1Equations(camera, frame, &equations, &relative);
  }
  static constexpr const char* kNames[7] = {"x axis", "y axis", "z axis", "orig u",
                                            "orig v", "up u",   "up v"};
  struct Row {
    const char* name;
    std::array<double, 7> values;
    std::array<std::string, 7> text;
  };
  std::vector<Row> rows;
  if (summary != nullptr) rows.push_back({"solution", summary->residuals.a1_relative, {}});
  rows.push_back({"cursor", relative, {}});
  for (Row& row : rows) {
    for (int i = 0; i < 7; ++i) row.text[i] = ShortExponent(row.values[i]);
  }
  const auto cell = [state](const Row& row, int i) {
    ImGui::TableNextColumn();
    const bool large = std::abs(row.values[i]) > 1e-3;
    TableCellText(state, row.text[i].c_str(),
                  large ? ImVec4(1.0f, 0.5f, 0.4f, 1.0f) : ImVec4(0.6f, 0.9f, 0.6f, 1.0f));
  };
  const auto text_width = [](const std::string& text) {
    return ImGui::CalcTextSize(text.c_str()).x;
  };
  // Narrow cell padding: at 1280 x 800 the eight columns fit the inspector with it.
  ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(3.0f, ImGui::GetStyle().CellPadding.y));
  // Each column's width is its widest text, given to ImGui: a fixed column of a table that is
  // not resizable keeps the width it is given every frame, whatever was measured before (a
  // table first drawn while the solve ran, in a window, kept one-character columns).
  std::array<float, 7> widest{};  // per equation: its name, its values
  float names = 0.0f, values = 0.0f, labels = 0.0f;
  for (int i = 0; i < 7; ++i) {
    widest[i] = text_width(kNames[i]);
    for (const Row& row : rows) widest[i] = std::max(widest[i], text_width(row.text[i]));
    names = std::max(names, text_width(kNames[i]));
    values = std::max(values, widest[i]);
  }
  for (const Row& row : rows) labels = std::max(labels, text_width(row.name));
  // The one-column-per-equation table's width: its columns, their padding and borders.
  const float padding = 2.0f * ImGui::GetStyle().CellPadding.x + 1.0f;
  float across = labels + padding + 1.0f;
  for (float width : widest) across += width + padding;
  const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit;
  const ImGuiTableColumnFlags fixed = ImGuiTableColumnFlags_WidthFixed;
  if (across <= ImGui::GetContentRegionAvail().x) {
    if (ImGui::BeginTable("a1", 8, flags)) {
      ImGui::TableSetupColumn("", fixed, labels);
      for (int i = 0; i < 7; ++i) ImGui::TableSetupColumn(kNames[i], fixed, widest[i]);
      ImGui::TableHeadersRow();
      for (const Row& row : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        TableCellText(state, row.name);
        for (int i = 0; i < 7; ++i) cell(row, i);
      }
      ImGui::EndTable();
    }
  } else if (ImGui::BeginTable("a1_rows", 1 + static_cast<int>(rows.size()), flags)) {
    ImGui::TableSetupColumn("", fixed, names);
    for (const Row& row : rows) {
      ImGui::TableSetupColumn(row.name, fixed, std::max(values, text_width(row.name)));
    }
    ImGui::TableHeadersRow();
    for (int i = 0; i < 7; ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      TableCellText(state, kNames[i]);
      for (const Row& row : rows) cell(row, i);
    }
    ImGui::EndTable();
  }
  ImGui::PopStyleVar();
  TextDisabledWrapped("A.1 equations, each relative to the sum of |its terms|");
}

// Pixel residuals of the finished solve.
void DrawPixelResiduals(const CalibrationSummary& summary) {
  const CalibrationResiduals& r = summary.residuals;
  // Wider than the panel at 1280 x 800: wrapped between its fields.
  FlowText({Format("px: origin %.2f", r.origin_px), Format("up %.2f", r.up_px),
            Format("axes %.2f %.2f %.2f", r.axis_px[0], r.axis_px[1], r.axis_px[2]),
            Format("lines %.2f %.2f %.2f", r.line_rms_px[0], r.line_rms_px[1], r.line_rms_px[2]),
            Format("rms %.2f", r.rms_px)});
  if (r.circle_rms_px[0] > 0.0 || r.circle_rms_px[1] > 0.0 || r.circle_rms_px[2] > 0.0) {
    FlowText({Format("px: circles %.2f %.2f %.2f", r.circle_rms_px[0], r.circle_rms_px[1],
                     r.circle_rms_px[2])});
  }
}

// The finished solve's warnings, below the focal valley; `height` only measures them.
float DrawWarnings(const CalibrationSummary* summary, bool draw = true) {
  if (summary == nullptr) return 0.0f;
  float height = 0.0f;
  // Wrapped: a warning names its numbers and reason in a sentence wider than the panel.
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.75f, 0.3f, 1.0f));
  for (const std::string& warning : summary->warnings) {
    const std::string text = "warning: " + warning;
    height += ImGui::CalcTextSize(text.c_str(), nullptr, false, ImGui::GetContentRegionAvail().x).y +
              ImGui::GetStyle().ItemSpacing.y;
    if (draw) ImGui::TextWrapped("%s", text.c_str());
  }
  ImGui::PopStyleColor();
  return height;
}

// The focal valley: the frame plus the cues that fix f, against the frame alone. It fills the
// panel but `below` (at least 100 px high).
void DrawFocalValley(CalibrationData* data, const std::optional<Camera>& camera, float below) {
  if (data->valley_focals.empty()) return;
  const int n = static_cast<int>(data->valley_focals.size());
  double lo = INFINITY, hi = 0.0;
  for (double c : data->valley_costs) {
    if (std::isfinite(c)) lo = std::min(lo, c), hi = std::max(hi, c);
  }
  FlowText({"best residual against f (focal valley):", Format("min %.3g, max %.3g", lo, hi)},
           HelpMarkerWidth());
  HelpMarker(
      "For each f: the closed-form R(f) and t, refined with f held (FocalValley). The "
      "frame alone is flat in f: it does not fix f. The parallel / box-edge lines and "
      "the circle arcs give the valley its minimum.");
  std::vector<double> floored(data->valley_costs), frame_only(data->valley_frame_costs);
  for (double& c : floored) c = std::isfinite(c) ? std::max(c, 1e-12) : NAN;
  for (double& c : frame_only) c = std::isfinite(c) ? std::max(c, 1e-12) : NAN;
  frame_only.resize(n, NAN);
  std::vector<double> interval(data->valley_interval_costs);
  for (double& c : interval) c = std::isfinite(c) ? std::max(c, 1e-12) : NAN;
  interval.resize(n, NAN);
  std::vector<viz::PlotSeries> series = {
      {"frame + lines + circles", data->valley_focals.data(), floored.data(), n,
       IM_COL32(255, 200, 80, 255), nullptr},
      {"frame alone", data->valley_focals.data(), frame_only.data(), n, IM_COL32(90, 190, 255, 255),
       nullptr}};
  if (data->valley_interval[1] > data->valley_interval[0]) {
    series.push_back({"68 % interval of f", data->valley_focals.data(), interval.data(), n,
                      IM_COL32(120, 230, 140, 255), nullptr});
  }
  viz::LinePlotOptions options;
  options.size = ImVec2(-1.0f, std::max(100.0f, ImGui::GetContentRegionAvail().y - below));
  options.y_scale = viz::AxisScale::kLog10;
  options.x_label = "focal length (px)";
  options.markers = false;
  int cursor = camera ? static_cast<int>(std::lround(camera->focal)) : 0;
  viz::LinePlot("valley", series, options, &data->valley_plot, camera ? &cursor : nullptr);
}

void DrawCalibrationTab(AppState* state, GpuResources*) {
  if (!state->object) {
    ImGui::TextDisabled("Calibration needs the source annotation.");
    return;
  }
  const std::optional<Camera> camera = DisplayCamera(*state);
  const CalibrationOutput* output = CalibrationResult(*state);
  const CalibrationSummary* summary =
      output && output->summary.solve.termination != Termination::kNotRun ? &output->summary
                                                                     : nullptr;
  if (summary != nullptr) DrawFocalSource(*summary);
  if (camera) {
    FlowText({Format("f %.1f px", camera->focal),
              Format("euler (%.3f, %.3f, %.3f)", camera->euler_zyx[0], camera->euler_zyx[1],
                     camera->euler_zyx[2]),
              Format("t (%.3f, %.3f, %.3f)", camera->translation[0], camera->translation[1],
                     camera->translation[2])});
    DrawA1Table(state, *camera, state->object->frame, summary);
    if (summary != nullptr) DrawPixelResiduals(*summary);
  } else {
    ImGui::TextDisabled("Not calibrated yet.");
  }
  CalibrationData& data = CalibrationState(state);
  if (data.valley_dirty && data.dragging == FrameHandle::kNone) UpdateFocalValley(state);
  DrawFocalValley(&data, camera, DrawWarnings(summary, /*draw=*/false));
  DrawWarnings(summary);
}

// ---- Script actions.

constexpr const char* kDistortionNames[5] = {"k1", "k2", "p1", "p2", "k3"};

void ValidateOptionsAction(const ActionChecker& check) {
  check.Number("focal_prior"), check.Number("focal_prior_weight"), check.Boolean("hold_focal");
  if (check.Has("distortion")) {
    const nlohmann::json& d = check.action()["distortion"];
    bool numbers = d.is_array() && d.size() == 5;
    for (size_t i = 0; numbers && i < 5; ++i) numbers = d[i].is_number();
    if (!numbers) check.Fail("distortion", "expected [k1, k2, p1, p2, k3], five numbers");
    for (size_t i = 0; i < 5; ++i) {
      if (std::abs(d[i].get<double>()) > MaxDistortionCoefficient(static_cast<int>(i))) {
        check.Fail("distortion", Format("%s = %g is outside [-%g, %g] (no lens of this model)",
                                        kDistortionNames[i], d[i].get<double>(),
                                        MaxDistortionCoefficient(static_cast<int>(i)),
                                        MaxDistortionCoefficient(static_cast<int>(i))));
      }
    }
  }
}

void ApplyOptionsAction(const nlohmann::json& action, ActionContext* context) {
  CalibrationOptions& o = CalibrationState(context->state).options;
  o.focal_prior = action.value("focal_prior", o.focal_prior);
  o.focal_prior_weight = action.value("focal_prior_weight", o.focal_prior_weight);
  o.hold_focal = action.value("hold_focal", o.hold_focal);
  o.distortion = action.value("distortion", o.distortion);
  CalibrationInputChanged(context->state);
}

void ValidateHandleAction(const ActionChecker& check) {
  check.String("name", true);
  const nlohmann::json& action = check.action();
  const std::string name = action["name"].get<std::string>();
  if (name != "origin" && name != "up" && name != "axis_x" && name != "axis_y" &&
      name != "axis_z") {
    check.Fail("name",
               "unknown handle '" + name + "': valid are origin, up, axis_x, axis_y, axis_z");
  }
  if (!check.Has("to") || !action["to"].is_array() || action["to"].size() != 2 ||
      !action["to"][0].is_number() || !action["to"][1].is_number()) {
    check.Fail("to", "expected [x, y] in image pixels");
  }
}

// Moves a frame handle as a drag-and-release would.
void ApplyHandleAction(const nlohmann::json& action, ActionContext* context) {
  AppState* state = context->state;
  if (!state->object) {
    state->errors.push_back("handle: no annotation is open");
    return;
  }
  PushUndo(state, TakeSnapshot(*state));
  CoordinateFrame& frame = state->object->frame;
  const Eigen::Vector2d to(action["to"][0].get<double>(), action["to"][1].get<double>());
  const std::string name = action["name"].get<std::string>();
  if (name == "origin") {
    for (Segment2d& axis : frame.axes) {
      if ((axis.from - frame.origin).norm() < 0.5) axis.from = to;
    }
    frame.origin = to;
  } else if (name == "up") {
    frame.up = to;
  } else {
    frame.axes[name.back() - 'x'].to = to;
  }
  HandleMoved(state);
}

}  // namespace

StageDescriptor CalibrationStage() {
  StageDescriptor d;
  d.name = kCalibrationStage;
  d.input = StageInputKind::kImageObject;
  d.make_stage = [] { return std::unique_ptr<Stage>(new Calibration()); };
  d.make_data = [] { return std::unique_ptr<StageData>(new CalibrationData()); };
  d.make_input = MakeInput;
  d.apply = Apply;
  d.reset = Reset;
  d.decode = Decode;
  d.options_ui = OptionsUi;
  d.tabs = {{"calibration", "Calibration", PanelPlace::kInspectorTab, DrawCalibrationTab}};
  d.actions = {{"calibration", ValidateOptionsAction, ApplyOptionsAction},
               {"handle", ValidateHandleAction, ApplyHandleAction}};
  d.next = "proxy_fit";
  return d;
}

CalibrationData& CalibrationState(AppState* state) {
  return state->data<CalibrationData>(kCalibrationStage);
}

const CalibrationData& CalibrationState(const AppState& state) {
  return state.data<CalibrationData>(kCalibrationStage);
}

const CalibrationOutput* CalibrationResult(const AppState& state) {
  const CalibrationOutput* output = state.output<CalibrationOutput>(kCalibrationStage);
  if (output == nullptr || !Stopped(*output)) return output;
  return static_cast<const CalibrationOutput*>(CalibrationState(state).finished.output.get());
}

bool KeepLastFinished(AppState* state, const char* stage, bool stopped,
                      std::shared_ptr<const StageOutput> output, FinishedSolve* last) {
  StageSlot& slot = state->slot(stage);
  if (!stopped) {
    last->trace = slot.trace;
    last->output = std::move(output);
    return false;
  }
  slot.trace = last->trace;
  slot.iteration = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
  slot.follow = true;
  PostMessage(state, std::string(stage) + ": cancelled; the " +
                         (last->output ? "last finished solve stays on screen" : "view is as before"));
  return true;
}

void CalibrationInputChanged(AppState* state) {
  CalibrationState(state).valley_dirty = true;
  if (state->live_resolve && state->object) RequestResolve(state, kCalibrationStage);
}

void HandleMoved(AppState* state) {
  CalibrationState(state).valley_dirty = true;
  if (state->annotation) {
    FrameEditedElsewhere(state);
  } else {
    CalibrationInputChanged(state);
  }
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

void UpdateFocalValley(AppState* state) {
  CalibrationData& data = CalibrationState(state);
  data.valley_dirty = false;
  data.valley.clear();
  data.valley_focals.clear();
  data.valley_costs.clear();
  data.valley_frame_costs.clear();
  if (!state->object) return;
  const int w = state->object->image.width, h = state->object->image.height;
  const double center = state->camera ? state->camera->focal : 1.2 * std::max(w, h);
  std::vector<double> focals;
  for (int i = 0; i <= 48; ++i) focals.push_back(center * std::pow(10.0, -0.6 + 1.2 * i / 48.0));
  // The calibration's 68 % interval, sampled densely enough to show as a band.
  const CalibrationOutput* result = CalibrationResult(*state);
  data.valley_interval = {};
  data.valley_interval_costs.clear();
  if (result != nullptr && result->usable) {
    data.valley_interval = result->summary.focal_interval_68;
    const auto& [low, high] = data.valley_interval;
    for (int i = 0; i <= 8 && high > low; ++i) focals.push_back(low + (high - low) * i / 8.0);
    std::sort(focals.begin(), focals.end());
  }
  // The valley of the annotation as calibrated: undistorted through the camera's lens.
  CoordinateFrame frame = state->object->frame;
  if (state->camera && state->camera->HasDistortion()) frame = UndistortedFrame(frame, *state->camera);
  // The frame alone (origin, up, axes: App. A.1) leaves f free; the lines and circles fix it.
  CoordinateFrame frame_only = frame;
  for (auto& lines : frame_only.parallel) lines.clear();
  for (auto& arcs : frame_only.circles) arcs.clear();
  std::vector<FocalValleyPoint> frame_valley;
  try {
    data.valley = FocalValley(data.options, frame, w, h, focals);
    frame_valley = FocalValley(data.options, frame_only, w, h, focals);
  } catch (const InputError& e) {
    state->errors.push_back(e.what());
    return;
  }
  for (size_t i = 0; i < data.valley.size(); ++i) {
    const FocalValleyPoint& point = data.valley[i];
    data.valley_focals.push_back(point.focal);
    data.valley_costs.push_back(point.valid ? point.frame_cost + point.line_cost : NAN);
    const bool alone = i < frame_valley.size() && frame_valley[i].valid;
    data.valley_frame_costs.push_back(alone ? frame_valley[i].frame_cost : NAN);
    const bool inside =
        point.focal >= data.valley_interval[0] && point.focal <= data.valley_interval[1];
    data.valley_interval_costs.push_back(inside && point.valid ? data.valley_costs.back() : NAN);
  }
  data.valley_plot.auto_fit = true;
}

}  // namespace viewaware::app
