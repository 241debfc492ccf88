// The solver panel (stage, Run / Step / Reset / Play / Cancel, iteration slider, weights and
// constraint toggles that re-solve live) and the energy plot.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "app/panels.h"
#include "app/session.h"
#include "app/ui_util.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {
namespace {

void ProxyFitOptionsUi(AppState* state) {
  ProxyFitOptions& o = state->proxy_fit_options;
  bool changed = false;
  float wf = static_cast<float>(o.fit_weight), wu = static_cast<float>(o.unary_weight);
  float wp = static_cast<float>(o.pair_weight);
  ImGui::PushItemWidth(-70.0f);
  changed |= ImGui::SliderFloat("wf", &wf, 0.001f, 10.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
  HelpMarker("Weight of Efitting (§3.2): projected corners against the initial cuboids', "
             "per normalised-image unit^2 (pixels / f). Paper: 0.03.");
  changed |= ImGui::SliderFloat("wu", &wu, 0.01f, 100.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  HelpMarker("Weight of Eunary (§3.2): GlobReflection and OnGround, per world unit^2. "
             "Paper: 10.");
  changed |= ImGui::SliderFloat("wp", &wp, 0.01f, 100.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
  HelpMarker("Weight of Epair, eq. (1): Symmetry, On and Side, per world unit^2. Paper: 3.");
  ImGui::PopItemWidth();
  o.fit_weight = wf, o.unary_weight = wu, o.pair_weight = wp;
  ImGui::TextDisabled("constraints");
  changed |= ImGui::Checkbox("GlobReflection", &o.glob_reflection);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("OnGround", &o.on_ground);
  changed |= ImGui::Checkbox("Symmetry", &o.symmetry);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("On", &o.on);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("Side", &o.side);
  HelpMarker("Untick a constraint to drop its residual blocks from the fit.");
  if (changed && state->live_resolve && state->camera) RequestResolve(state, StageKind::kProxyFit);
}

void CalibrationOptionsUi(AppState* state) {
  CalibrationOptions& o = state->calibration_options;
  bool changed = false;
  float prior = static_cast<float>(o.focal_prior);
  float weight = static_cast<float>(o.focal_prior_weight);
  ImGui::PushItemWidth(-118.0f);
  changed |= ImGui::DragFloat("focal prior", &prior, 5.0f, 0.0f, 10000.0f, "%.0f px");
  HelpMarker("The weak focal prior (pixels); 0 = 1.2 x the larger image side. Used when no "
             "parallel lines fix f.");
  changed |= ImGui::SliderFloat("prior weight", &weight, 0.0f, 2.0f, "%.2f");
  HelpMarker("Weight of the focal prior residual.");
  ImGui::PopItemWidth();
  changed |= ImGui::Checkbox("hold focal", &o.hold_focal);
  HelpMarker("Keep f at the prior (needs a prior > 0).");
  o.focal_prior = prior, o.focal_prior_weight = weight;
  if (o.hold_focal && o.focal_prior <= 0.0 && state->camera) o.focal_prior = state->camera->focal;
  if (changed && state->live_resolve && state->object) {
    state->calibration_panel.valley_dirty = true;
    RequestResolve(state, StageKind::kCalibration);
  }
}

}  // namespace

void DrawSolverPanel(AppState* state) {
  StageKind kind = state->active_stage;
  ImGui::PushItemWidth(-1.0f);
  if (EnumCombo<StageKind, kStageCount>("##stage", &kind)) {
    state->active_stage = kind;
    state->forced_hovered_bar = -1;
  }
  ImGui::PopItemWidth();
  StageSlot& slot = state->slot(kind);
  const bool running = slot.runner.running();
  const bool have_input = state->object.has_value();
  ImGui::BeginDisabled(!have_input);
  if (ImGui::Button("Run")) RunStage(state, kind);
  ImGui::SameLine();
  if (ImGui::Button("Step")) StepStage(state, kind);
  ImGui::SameLine();
  if (ImGui::Button("Reset")) ResetStage(state, kind);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!running);
  if (ImGui::Button("Cancel")) slot.runner.Cancel();
  ImGui::EndDisabled();

  const int count = static_cast<int>(slot.trace.iterations.size());
  if (ImGui::Button(slot.playing ? "Pause" : "Play")) {
    slot.playing = !slot.playing;
    if (slot.playing && slot.iteration >= count - 1) slot.iteration = 0;
    slot.follow = false;
    slot.play_accumulator = 0.0;
  }
  ImGui::SameLine();
  ImGui::PushItemWidth(-1.0f);
  ImGui::SliderFloat("##rate", &slot.play_rate, 1.0f, 60.0f, "%.0f it/s");
  ImGui::PopItemWidth();
  ImGui::PushItemWidth(-1.0f);
  int iteration = slot.iteration;
  if (ImGui::SliderInt("##iteration", &iteration, 0, std::max(0, count - 1),
                       count == 0 ? "no iterations" : "iteration %d")) {
    SetIteration(state, kind, iteration);
  }
  ImGui::PopItemWidth();
  if (const IterationRecord* record = CurrentRecord(slot)) {
    ImGui::Text("it %d/%d  cost %.4g  %s", record->iteration, count - 1, record->cost,
                record->accepted ? "accepted" : "rejected");
    ImGui::Text("|g| %.3g  |step| %.3g", record->gradient_norm, record->step_norm);
  } else {
    ImGui::TextDisabled(running ? "solving..." : "not run");
  }
  if (slot.from_file) ImGui::TextDisabled("replaying a trace file");
  ImGui::Separator();
  ImGui::Checkbox("live re-solve", &state->live_resolve);
  HelpMarker("Re-run the solve as soon as a weight, a toggle or a frame handle changes.");
  ImGui::Checkbox("fit after calibration", &state->fit_after_calibration);
  HelpMarker("Run proxy fitting whenever calibration finishes.");
  ImGui::Separator();
  if (kind == StageKind::kProxyFit) {
    ProxyFitOptionsUi(state);
  } else {
    CalibrationOptionsUi(state);
  }
}

void DrawEnergyPanel(AppState* state) {
  StageSlot& slot = state->active();
  const Trace& trace = slot.trace;
  const int n = static_cast<int>(trace.iterations.size());
  if (n == 0) {
    ImGui::TextDisabled("No iterations yet: run a stage or open a trace.");
    return;
  }
  std::vector<double> total(n);
  std::vector<std::vector<double>> terms(trace.header.terms.size(), std::vector<double>(n));
  std::vector<std::uint8_t> accepted(n);
  for (int i = 0; i < n; ++i) {
    const IterationRecord& record = trace.iterations[i];
    total[i] = record.cost;
    accepted[i] = record.accepted ? 1 : 0;
    for (size_t t = 0; t < terms.size(); ++t) {
      terms[t][i] = t < record.terms.size() ? record.terms[t] : NAN;
    }
  }
  // Log y: values far below the largest (an exact 0 at the start, 1e-33 round-off) would
  // stretch the axis over dozens of decades; draw them at a floor 12 decades down.
  double largest = 0.0;
  for (double v : total) largest = std::max(largest, std::isfinite(v) ? v : 0.0);
  const double floor = largest > 0.0 ? largest * 1e-12 : 1e-12;
  for (auto& values : terms) {
    for (double& v : values) {
      if (std::isfinite(v) && v > 0.0) v = std::max(v, floor);
    }
  }
  std::vector<viz::PlotSeries> series;
  series.push_back({"total", nullptr, total.data(), n, IM_COL32(240, 240, 240, 255), accepted.data()});
  for (size_t t = 0; t < terms.size(); ++t) {
    const TermInfo& term = trace.header.terms[t];
    bool any = false;
    for (double v : terms[t]) any = any || v > 0.0;
    if (!any) continue;
    series.push_back({term.name, nullptr, terms[t].data(), n, 0, nullptr});
  }
  viz::LinePlotOptions options;
  options.size = ImVec2(-1.0f, -1.0f);
  options.size.y = std::max(80.0f, ImGui::GetContentRegionAvail().y);
  options.y_scale = viz::AxisScale::kLog10;
  options.y_label = "cost";
  int cursor = slot.iteration;
  const viz::LinePlotResult result = viz::LinePlot("energy", series, options, &slot.energy_plot, &cursor);
  if (result.cursor_changed) SetIteration(state, slot.kind, cursor);
}

}  // namespace viewaware::app
