// The inspector's tabs: the residual bar chart of the current iteration, the parameter
// table (changed values highlighted) and the calibration panel (focal source, the seven
// A.1 residuals, the focal valley).
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/panels.h"
#include "app/session.h"
#include "app/ui_util.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {

void DrawResidualsTab(AppState* state) {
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
  if (dominant >= 0 && sum > 0.0) {
    std::string who;
    for (const auto& c : blocks[dominant].components) who += (who.empty() ? "" : ", ") + c;
    ImGui::Text("dominant: %s (%s) %.0f%%", blocks[dominant].constraint.c_str(), who.c_str(),
                100.0 * bars[dominant].value / sum);
  }
  viz::BarChartOptions options;
  options.y_scale = state->bars_log_scale ? viz::AxisScale::kLog10 : viz::AxisScale::kLinear;
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  options.size = ImVec2(avail.x, std::max(60.0f, avail.y - 4.0f));
  state->bar_chart_rect = Rect{at.x, at.y, options.size.x, options.size.y};
  state->bar_count = static_cast<int>(bars.size());
  state->hovered_bar = viz::BarChart("residuals", bars, options);
}

void DrawParametersTab(AppState* state) {
  StageSlot& slot = state->active();
  const IterationRecord* record = CurrentRecord(slot);
  if (record == nullptr) {
    ImGui::TextDisabled("No parameters at this iteration.");
    return;
  }
  const IterationRecord* previous =
      slot.iteration > 0 ? &slot.trace.iterations[slot.iteration - 1] : nullptr;
  const ImVec4 changed_color(1.0f, 0.85f, 0.3f, 1.0f);
  const std::vector<int> highlighted = HighlightedComponents(*state);
  if (slot.kind == StageKind::kProxyFit) {
    const std::vector<Cuboid> now = CuboidsAt(slot.trace, slot.iteration);
    const std::vector<Cuboid> before =
        previous ? CuboidsAt(slot.trace, slot.iteration - 1) : std::vector<Cuboid>();
    const auto& blocks = slot.trace.header.parameter_blocks;
    // How each initial cuboid was lifted (absent when replaying a trace file).
    const std::vector<ProxyInit>* init = slot.output ? &slot.output->init : nullptr;
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders |
                                  ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("cuboids", 8, flags)) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("component", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableSetupColumn("init", ImGuiTableColumnFlags_WidthFixed);
      for (const char* h : {"cx", "cy", "cz", "sx", "sy", "sz"}) {
        ImGui::TableSetupColumn(h, ImGuiTableColumnFlags_WidthStretch);
      }
      ImGui::TableHeadersRow();
      for (size_t i = 0; i < now.size() && i < blocks.size(); ++i) {
        ImGui::TableNextRow();
        if (std::find(highlighted.begin(), highlighted.end(), static_cast<int>(i)) != highlighted.end()) {
          ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, IM_COL32(80, 80, 140, 255));
        }
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(blocks[i].name.c_str());
        ImGui::TableNextColumn();
        if (init != nullptr && i < init->size()) {
          ImGui::TextUnformatted(ToString((*init)[i].init_method));
          if (ImGui::IsItemHovered()) {
            // hexagon (edges grouped by vanishing point), thin_fallback or edge_on_fallback.
            ImGui::SetTooltip("%s: %d sides, depth gauge %s, support-line RMS %.2f px",
                              ToString((*init)[i].init_method), (*init)[i].sides,
                              (*init)[i].gauge.c_str(), (*init)[i].fit_rms_px);
          }
        } else {
          ImGui::TextDisabled("-");
        }
        for (int k = 0; k < 6; ++k) {
          ImGui::TableNextColumn();
          const double v = k < 3 ? now[i].center[k] : now[i].size[k - 3];
          const bool changed = i < before.size() &&
                               std::abs(v - (k < 3 ? before[i].center[k] : before[i].size[k - 3])) > 1e-6;
          if (changed) {
            ImGui::TextColored(changed_color, "%.3f", v);
          } else {
            ImGui::Text("%.3f", v);
          }
        }
      }
      ImGui::EndTable();
    }
    return;
  }
  // Any other stage: one row per parameter block, labels as columns.
  size_t offset = 0;
  if (ImGui::BeginTable("parameters", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders)) {
    for (const ParameterBlockInfo& block : slot.trace.header.parameter_blocks) {
      for (size_t k = 0; k < block.labels.size() && offset + k < record->parameters.size(); ++k) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%s.%s", block.name.c_str(), block.labels[k].c_str());
        ImGui::TableNextColumn();
        const double v = record->parameters[offset + k];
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
}

void DrawCalibrationTab(AppState* state) {
  CalibrationPanelState& panel = state->calibration_panel;
  if (!state->object) {
    ImGui::TextDisabled("Calibration needs the source annotation.");
    return;
  }
  const StageSlot& slot = state->slot(StageKind::kCalibration);
  const std::optional<Camera> camera = DisplayCamera(*state);
  const CalibrationSummary* summary = nullptr;
  if (slot.output && slot.output->calibration.solve.termination != Termination::kNotRun) {
    summary = &slot.output->calibration;
    ImGui::Text("focal source: %s%s", ToString(summary->focal_source).c_str(),
                summary->focal_determined ? "" : "  (only the default prior: f is free)");
    HelpMarker("App. A.1's seven equations are dependent: origin, up and the three axis lines "
               "leave a one-parameter family (f, R(f)). f comes from parallel lines "
               "(vanishing_points), rim ellipses (circles), box edges (silhouettes), the focal "
               "prior (prior) or is held (fixed). The smallest singular value of the residual "
               "Jacobian without the prior is ~0 when the frame alone leaves f free.");
    ImGui::TextDisabled("min singular value %.3g (without the prior %.3g)",
                        summary->min_singular_value, summary->min_singular_value_no_prior);
  }
  if (camera) {
    ImGui::Text("f %.1f px  euler (%.3f, %.3f, %.3f)  t (%.3f, %.3f, %.3f)", camera->focal,
                camera->euler_zyx[0], camera->euler_zyx[1], camera->euler_zyx[2],
                camera->translation[0], camera->translation[1], camera->translation[2]);
    // The seven A.1 equations for the displayed camera and the current (maybe dragged) frame.
    // The seven A.1 equations: at the solution (CalibrationSummary::residuals) and, while
    // scrubbing or dragging a handle, for the displayed camera and the current frame.
    std::array<double, 7> equations{}, relative{};
    EvaluateA1Equations(*camera, state->object->frame, &equations, &relative);
    static constexpr const char* kNames[8] = {"", "x axis", "y axis", "z axis", "orig u",
                                              "orig v", "up u", "up v"};
    const auto cell = [](double value) {
      ImGui::TableNextColumn();
      const bool large = std::abs(value) > 1e-3;
      ImGui::TextColored(large ? ImVec4(1.0f, 0.5f, 0.4f, 1.0f) : ImVec4(0.6f, 0.9f, 0.6f, 1.0f),
                         "%.1e", value);
    };
    if (ImGui::BeginTable("a1", 8, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame)) {
      ImGui::TableSetupColumn(kNames[0], ImGuiTableColumnFlags_WidthFixed);
      for (int i = 1; i < 8; ++i) ImGui::TableSetupColumn(kNames[i]);
      ImGui::TableHeadersRow();
      if (summary != nullptr) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted("solution");
        for (double value : summary->residuals.a1_relative) cell(value);
      }
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted("cursor");
      for (double value : relative) cell(value);
      ImGui::EndTable();
    }
    ImGui::TextDisabled("A.1 equations, each relative to the sum of |its terms|");
    if (summary != nullptr) {
      const CalibrationResiduals& r = summary->residuals;
      ImGui::Text("px: origin %.2f  up %.2f  axes %.2f %.2f %.2f  lines %.2f %.2f %.2f  rms %.2f",
                  r.origin_px, r.up_px, r.axis_px[0], r.axis_px[1], r.axis_px[2],
                  r.line_rms_px[0], r.line_rms_px[1], r.line_rms_px[2], r.rms_px);
      if (r.circle_rms_px[0] > 0.0 || r.circle_rms_px[1] > 0.0 || r.circle_rms_px[2] > 0.0) {
        ImGui::Text("px: circles %.2f %.2f %.2f", r.circle_rms_px[0], r.circle_rms_px[1],
                    r.circle_rms_px[2]);
      }
      // Wrapped: a warning names its numbers and reason in a sentence wider than the panel.
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.75f, 0.3f, 1.0f));
      for (const std::string& warning : summary->warnings) {
        ImGui::TextWrapped("warning: %s", warning.c_str());
      }
      ImGui::PopStyleColor();
    }
  } else {
    ImGui::TextDisabled("Not calibrated yet.");
  }
  if (panel.valley_dirty && panel.dragging == FrameHandle::kNone) UpdateFocalValley(state);
  if (panel.valley_focals.empty()) return;
  const int n = static_cast<int>(panel.valley_focals.size());
  double lo = INFINITY, hi = 0.0;
  for (double c : panel.valley_costs) {
    if (std::isfinite(c)) lo = std::min(lo, c), hi = std::max(hi, c);
  }
  ImGui::Text("best residual against f (focal valley): min %.3g, max %.3g", lo, hi);
  HelpMarker("For each f: the closed-form R(f) and t, refined with f held (FocalValley). The "
             "frame alone is flat in f: it does not fix f. The parallel / box-edge lines and "
             "the circle arcs give the valley its minimum.");
  // The frame plus the cues that fix f, against the frame alone (lines and circles dropped).
  std::vector<double> floored(panel.valley_costs), frame_only(panel.valley_frame_costs);
  for (double& c : floored) c = std::isfinite(c) ? std::max(c, 1e-12) : NAN;
  for (double& c : frame_only) c = std::isfinite(c) ? std::max(c, 1e-12) : NAN;
  frame_only.resize(n, NAN);
  const std::vector<viz::PlotSeries> series = {
      {"frame + lines + circles", panel.valley_focals.data(), floored.data(), n,
       IM_COL32(255, 200, 80, 255), nullptr},
      {"frame alone", panel.valley_focals.data(), frame_only.data(), n,
       IM_COL32(90, 190, 255, 255), nullptr}};
  viz::LinePlotOptions options;
  options.size = ImVec2(-1.0f, std::max(60.0f, ImGui::GetContentRegionAvail().y));
  options.y_scale = viz::AxisScale::kLog10;
  options.x_label = "focal length (px)";
  options.markers = false;
  int cursor = camera ? static_cast<int>(std::lround(camera->focal)) : 0;
  viz::LinePlot("valley", series, options, &panel.valley_plot, camera ? &cursor : nullptr);
}

}  // namespace viewaware::app
