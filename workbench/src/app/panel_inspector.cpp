// The inspector's tabs of every stage: the residual bar chart of the current iteration and
// the parameter table (changed values highlighted; a stage may draw its own). Stages add
// tabs of their own (stage_calibration.cpp: the calibration tab).
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/panels.h"
#include "app/session.h"
#include "app/ui_util.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {

void DrawResidualsTab(AppState* state, GpuResources*) {
  StageSlot& slot = state->active();
  const IterationRecord* record = CurrentRecord(slot);
  const auto& blocks = slot.trace.header.residual_blocks;
  if (record == nullptr || blocks.empty()) {
    ImGui::TextDisabled("No residual blocks at this iteration.");
    state->bar_count = 0;
    return;
  }
  std::vector<viz::Bar> bars;
  double sum = 0.0;
  int dominant = -1;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const double value = i < record->residuals.size() ? record->residuals[i] : 0.0;
    bars.push_back({value, blocks[i].term, blocks[i].constraint, blocks[i].components});
    sum += value;
    if (dominant < 0 || value > bars[dominant].value) dominant = static_cast<int>(i);
  }
  ImGui::Checkbox("log y", &state->bars_log_scale);
  HelpMarker("Each bar is one residual block's cost (0.5 |r|^2, weight included) at the "
             "current iteration, coloured by term. Hover a bar to highlight its constraint's "
             "components in the image and 3D views.");
  ImGui::SameLine();
  if (std::abs(sum) < kRoundOffCost) {  // EM costs may be negative: densities
    ImGui::Text("converged to round-off: every residual ~0 (sum %.1e)", sum);
  } else if (dominant >= 0 && sum > 0.0) {
    std::string who;
    for (const auto& c : blocks[dominant].components) who += (who.empty() ? "" : ", ") + c;
    ImGui::Text("dominant: %s (%s) %.0f%%", blocks[dominant].constraint.c_str(), who.c_str(),
                100.0 * bars[dominant].value / sum);
  }
  viz::BarChartOptions options;
  options.y_scale = state->bars_log_scale ? viz::AxisScale::kLog10 : viz::AxisScale::kLinear;
  options.highlighted = state->forced_hovered_bar;  // a tour step's bar, in a window too
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  options.size = ImVec2(avail.x, std::max(60.0f, avail.y - 4.0f));
  state->bar_chart_rect = Rect{at.x, at.y, options.size.x, options.size.y};
  state->bar_count = static_cast<int>(bars.size());
  state->hovered_bar = viz::BarChart("residuals", bars, options);
}

namespace {

// One row per labelled parameter: "block.label  value".
void LabelledParameterTable(const StageSlot& slot, const IterationRecord& record,
                            const IterationRecord* previous) {
  const ImVec4 changed_color(1.0f, 0.85f, 0.3f, 1.0f);
  size_t offset = 0;
  if (!ImGui::BeginTable("parameters", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders)) return;
  for (const ParameterBlockInfo& block : slot.trace.header.parameter_blocks) {
    for (size_t k = 0; k < block.labels.size() && offset + k < record.parameters.size(); ++k) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%s.%s", block.name.c_str(), block.labels[k].c_str());
      ImGui::TableNextColumn();
      const double v = record.parameters[offset + k];
      const bool changed = previous && offset + k < previous->parameters.size() &&
                           std::abs(v - previous->parameters[offset + k]) > 1e-9;
      if (changed) {
        ImGui::TextColored(changed_color, "%.6g", v);
      } else {
        ImGui::Text("%.6g", v);
      }
    }
    offset += block.labels.size();
  }
  ImGui::EndTable();
}

}  // namespace

void DrawParametersTab(AppState* state, GpuResources*) {
  StageSlot& slot = state->active();
  const IterationRecord* record = CurrentRecord(slot);
  if (record == nullptr) {
    ImGui::TextDisabled("No parameters at this iteration.");
    return;
  }
  if (slot.stage->parameters_tab) {
    slot.stage->parameters_tab(state);
    return;
  }
  const IterationRecord* previous =
      slot.iteration > 0 ? &slot.trace.iterations[slot.iteration - 1] : nullptr;
  LabelledParameterTable(slot, *record, previous);
}

}  // namespace viewaware::app
