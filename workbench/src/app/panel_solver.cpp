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

// The stage combo over the registry.
void StageCombo(AppState* state) {
  ImGui::PushItemWidth(-1.0f);
  if (ImGui::BeginCombo("##stage", state->active_stage.c_str())) {
    for (const StageDescriptor& stage : Stages()) {
      if (ImGui::Selectable(stage.name.c_str(), stage.name == state->active_stage)) {
        state->active_stage = stage.name;
        state->forced_hovered_bar = -1;
      }
    }
    ImGui::EndCombo();
  }
  ImGui::PopItemWidth();
}

// Run / Step / Reset / Cancel.
void SolveButtons(AppState* state, StageSlot* slot) {
  const std::string& name = slot->name();
  ImGui::BeginDisabled(!InputAvailable(*state, slot->stage->input));
  if (ImGui::Button("Run")) RunStage(state, name);
  ImGui::SameLine();
  if (ImGui::Button("Step")) StepStage(state, name);
  ImGui::SameLine();
  if (ImGui::Button("Reset")) ResetStage(state, name);
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!slot->runner.running());
  if (ImGui::Button("Cancel")) slot->runner.Cancel();
  ImGui::EndDisabled();
}

// Play / Pause, its rate, the iteration slider and the record under the cursor.
void Scrubber(AppState* state, StageSlot* slot) {
  StageSlot& s = *slot;
  const int count = static_cast<int>(s.trace.iterations.size());
  if (ImGui::Button(s.playing ? "Pause" : "Play")) {
    s.playing = !s.playing;
    if (s.playing && s.iteration >= count - 1) s.iteration = 0;
    s.follow = false;
    s.play_accumulator = 0.0;
  }
  ImGui::SameLine();
  ImGui::PushItemWidth(-1.0f);
  ImGui::SliderFloat("##rate", &s.play_rate, 1.0f, 60.0f, "%.0f it/s");
  ImGui::PopItemWidth();
  ImGui::PushItemWidth(-1.0f);
  int iteration = s.iteration;
  if (ImGui::SliderInt("##iteration", &iteration, 0, std::max(0, count - 1),
                       count == 0 ? "no iterations" : "iteration %d")) {
    SetIteration(state, s.name(), iteration);
  }
  ImGui::PopItemWidth();
  if (const IterationRecord* record = CurrentRecord(s)) {
    ImGui::Text("it %d/%d  cost %.4g  %s", record->iteration, count - 1, record->cost,
                record->accepted ? "accepted" : "rejected");
    ImGui::Text("|g| %.3g  |step| %.3g", record->gradient_norm, record->step_norm);
  } else {
    ImGui::TextDisabled(s.runner.running() ? "solving..." : "not run");
  }
  if (s.from_file) {
    ImGui::TextDisabled("replaying a trace file");
    HelpMarker("Changing a weight re-solves; the file's run stays in the energy plot as "
               "\"recorded\".");
  }
}

}  // namespace

void DrawSolverPanel(AppState* state, GpuResources*) {
  StageCombo(state);
  StageSlot& slot = state->active();
  if (!slot.stage->iterative) {  // annotate: its tools are its options
    if (slot.stage->options_ui) slot.stage->options_ui(state);
    return;
  }
  SolveButtons(state, &slot);
  Scrubber(state, &slot);
  ImGui::Separator();
  ImGui::Checkbox("live re-solve", &state->live_resolve);
  HelpMarker("Re-run the solve as soon as a weight, a toggle or a frame handle changes.");
  ImGui::Checkbox("fit after calibration", &state->run_next_stage);
  HelpMarker("Run proxy fitting whenever calibration finishes.");
  ImGui::Separator();
  if (slot.stage->options_ui) slot.stage->options_ui(state);
}

void DrawEnergyPanel(AppState* state, GpuResources*) {
  StageSlot& slot = state->active();
  const Trace& trace = slot.trace;
  const int n = static_cast<int>(trace.iterations.size());
  if (!slot.stage->iterative) {
    TextDisabledWrapped("%s runs no iterative solve: each edit re-runs calibration and the cuboid "
                        "fit after it (choose either stage above to step through them).",
                        slot.name().c_str());
    return;
  }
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
  std::vector<double> recorded;
  if (slot.recorded) {
    for (const IterationRecord& record : slot.recorded->iterations) recorded.push_back(record.cost);
    series.push_back({"recorded", nullptr, recorded.data(), static_cast<int>(recorded.size()),
                      IM_COL32(150, 150, 150, 255), nullptr});
  }
  viz::LinePlotOptions options;
  options.size = ImVec2(-1.0f, -1.0f);
  options.size.y = std::max(80.0f, ImGui::GetContentRegionAvail().y);
  // EM's cost, -(ln P(O|theta) + ln P(theta)) of densities, may be negative: symlog then.
  const bool positive = std::none_of(total.begin(), total.end(), [](double v) { return v < 0.0; });
  options.y_scale = positive ? viz::AxisScale::kLog10 : viz::AxisScale::kSymlog;
  options.y_label = "cost";
  int cursor = slot.iteration;
  const viz::LinePlotResult result = viz::LinePlot("energy", series, options, &slot.energy_plot, &cursor);
  if (result.cursor_changed) SetIteration(state, slot.name(), cursor);
}

}  // namespace viewaware::app
