// The annotate stage's panels: its tools in the solver panel (tool, label and instance, the
// axis of lines and arcs, snapping, GrabCut's vertex budget, the detected lines), and the
// "annotation" inspector tab (category, autosave offer, problems, the shapes in paint order
// with their labels, the conventions).
#include <imgui.h>

#include <algorithm>
#include <string>

#include "app/app_state.h"
#include "app/session.h"
#include "app/stage_annotate.h"
#include "app/ui_util.h"
#include "viewaware/errors.h"

namespace viewaware::app {

namespace {

using Severity = AnnotationProblem::Severity;

constexpr struct {
  AnnotateTool tool;
  const char* label;
  const char* help;
} kTools[] = {
    {AnnotateTool::kSelect, "Select (V)", "Drag a vertex or a frame point; click an edge of the "
                                          "selected polygon to insert a vertex; drag inside a "
                                          "polygon to move it; Delete removes."},
    {AnnotateTool::kPolygon, "Polygon (P)", "Click the vertices; Enter, a double click or a click "
                                            "on the first vertex closes; Esc cancels; Backspace "
                                            "drops the last vertex."},
    {AnnotateTool::kGrabCut, "GrabCut (G)", "Drag a box around one part: its outline (OpenCV's "
                                            "GrabCut) becomes a polygon with the label below. "
                                            "Then Shift+drag over what is surely the part, "
                                            "Ctrl+drag over what is not: it outlines again."},
    {AnnotateTool::kFrame, "Frame (K)", "Five clicks: the origin on the ground, the ends of +x, "
                                        "+y and +z, then up (the image of (0, 0, 1))."},
    {AnnotateTool::kLine, "Line (L)", "Two clicks: a scene line parallel to the axis below (of "
                                      "the object or anything else); a click on a detected line "
                                      "takes it."},
    {AnnotateTool::kCircle, "Circle (C)", "Five clicks or more along a rim (a circle "
                                          "perpendicular to the axis below); Enter ends."},
};

void ToolButtons(AnnotateData* data, LabelMeDocument* document) {
  for (size_t i = 0; i < std::size(kTools); ++i) {
    if (i % 2 == 1) ImGui::SameLine(118.0f);
    if (ImGui::RadioButton(kTools[i].label, data->editor.tool == kTools[i].tool)) {
      SetTool(&data->editor, kTools[i].tool, document);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", kTools[i].help);
  }
}

// The polygon tools' label (the category's types, then the occluder) and instance.
void LabelPicker(AppState* state, AnnotateEditor* editor) {
  std::vector<std::string> labels;
  if (state->spec) {
    for (const ComponentType& type : state->spec->types) labels.push_back(type.name);
  }
  labels.push_back(kOccluderLabel);
  ImGui::PushItemWidth(-60.0f);
  if (ImGui::BeginCombo("label", editor->label.empty() ? "(choose)" : editor->label.c_str())) {
    for (const std::string& label : labels) {
      if (ImGui::Selectable(label.c_str(), label == editor->label)) {
        editor->label = label;
        editor->instance = NextFreeInstance(state->annotation->labelme, label);
      }
    }
    ImGui::EndCombo();
  }
  if (editor->label != kOccluderLabel) {
    ImGui::InputInt("instance", &editor->instance);
    editor->instance = std::clamp(editor->instance, 1, 99);
  }
  ImGui::PopItemWidth();
  HelpMarker("The next free instance of the label is chosen for you; instance 1 of a "
             "symmetric pair is the one at -x (the annotation tab's conventions).");
}

void AxisPicker(AnnotateEditor* editor) {
  ImGui::TextUnformatted("axis");
  for (int axis = 0; axis < 3; ++axis) {
    ImGui::SameLine();
    const char name[2] = {static_cast<char>('x' + axis), '\0'};
    if (ImGui::RadioButton(name, editor->axis == axis)) editor->axis = axis;
  }
}

void LeftHandedFix(AppState* state) {
  for (const AnnotationProblem& problem : AnnotateState(*state).problems) {
    if (problem.message.find("left-handed") == std::string::npos) continue;
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("The frame is left-handed.");
    ImGui::PopStyleColor();
    if (ImGui::Button("Flip axis_x")) HandleEdit(state, FlipAxis(&state->annotation->labelme, 0));
    ImGui::SameLine();
    if (ImGui::Button("Flip axis_y")) HandleEdit(state, FlipAxis(&state->annotation->labelme, 1));
    return;
  }
}

void DetectedLinesControls(AppState* state, AnnotateEditor* editor) {
  if (ImGui::Button(editor->offered.empty() ? "Detect lines" : "Detect again")) DetectLinesForEditor(state);
  HelpMarker("The photo's line segments (OpenCV's line segment detector), grouped by vanishing "
             "point: offered to the line tool, and the frame tool's axes snap to their "
             "vanishing points.");
  if (editor->offered.empty()) return;
  int counts[3] = {0, 0, 0};
  for (const OfferedLine& line : editor->offered) {
    if (line.axis >= 0) ++counts[line.axis];
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (counts[axis] == 0) continue;
    const std::string label = "Add " + std::to_string(counts[axis]) + " " + "xyz"[axis] + "##add";
    if (ImGui::SmallButton((label + std::to_string(axis)).c_str())) AddDetectedLines(state, axis);
    ImGui::SameLine();
  }
  ImGui::NewLine();
}

}  // namespace

void DrawAnnotateOptions(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  AnnotateEditor& editor = data.editor;
  if (!state->annotation) {
    TextDisabledWrapped("Open a photo (File > New annotation from image, Ctrl+N, or drop it on the "
                        "window) or a LabelMe file to annotate it.");
    return;
  }
  ToolButtons(&data, &state->annotation->labelme);
  ImGui::Separator();
  switch (editor.tool) {
    case AnnotateTool::kPolygon:
    case AnnotateTool::kGrabCut:
      LabelPicker(state, &editor);
      if (editor.tool == AnnotateTool::kGrabCut) {
        ImGui::PushItemWidth(-60.0f);
        ImGui::SliderInt("vertices", &data.grabcut_vertices, 6, 80);
        ImGui::PopItemWidth();
      }
      break;
    case AnnotateTool::kLine:
    case AnnotateTool::kCircle:
      AxisPicker(&editor);
      break;
    case AnnotateTool::kFrame:
      ImGui::Checkbox("snap", &editor.snap);
      HelpMarker("Each axis end slides onto the line towards its vanishing point (after Detect "
                 "lines), and up onto the +z line.");
      break;
    case AnnotateTool::kSelect:
      TextDisabledWrapped("Select a shape to edit it; its label in the annotation tab.");
      break;
  }
  ImGui::Separator();
  DetectedLinesControls(state, &editor);
  LeftHandedFix(state);
  ImGui::Separator();
  ImGui::Checkbox("solve after each edit", &state->live_resolve);
  HelpMarker("Calibrate (and fit the cuboids, with the solver's \"fit after calibration\") whenever "
             "the annotation is usable after an edit: live re-solve.");
}

namespace {

void CategoryPicker(AppState* state) {
  const std::string current = state->spec ? state->spec->name : "(none)";
  ImGui::PushItemWidth(-80.0f);
  if (ImGui::BeginCombo("category", current.c_str())) {
    for (const std::string& name : BuiltinCategoryNames()) {
      if (ImGui::Selectable(name.c_str(), name == current)) {
        state->spec = LoadCategorySpec(name);
        AnnotateState(state).editor.label.clear();
        DefaultLabel(state);
        AnnotationChanged(state);
      }
    }
    ImGui::EndCombo();
  }
  ImGui::PopItemWidth();
}

void AutosaveOffer(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  if (!data.offered_autosave) return;
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.85f, 0.4f, 1.0f));
  ImGui::TextWrapped("An autosave newer than the file holds unsaved edits (%d shapes).",
                     static_cast<int>(data.offered_autosave->shapes.size()));
  ImGui::PopStyleColor();
  if (ImGui::Button("Restore")) RestoreAutosave(state, true);
  ImGui::SameLine();
  if (ImGui::Button("Discard")) RestoreAutosave(state, false);
}

void ProblemList(AppState* state) {
  const std::vector<AnnotationProblem> problems = AnnotationProblems(*state);
  if (problems.empty()) {
    ImGui::TextDisabled("No problems: the annotation is usable.");
    return;
  }
  for (size_t i = 0; i < problems.size(); ++i) {
    const AnnotationProblem& p = problems[i];
    const ImVec4 color = p.severity == Severity::kError     ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f)
                         : p.severity == Severity::kWarning ? ImVec4(1.0f, 0.75f, 0.3f, 1.0f)
                                                            : ImVec4(0.7f, 0.8f, 1.0f, 1.0f);
    ImGui::PushStyleColor(ImGuiCol_Text, color);
    ImGui::TextWrapped("%s: %s", ToString(p.severity), p.message.c_str());
    ImGui::PopStyleColor();
    // A click on the problem selects its shape.
    if (ImGui::IsItemClicked() && p.shape >= 0) {
      AnnotateState(state).editor.selected_shape = p.shape;
      AnnotateState(state).editor.selected_vertex = -1;
    }
    if (ImGui::IsItemHovered() && p.shape >= 0) ImGui::SetTooltip("click: select its shape");
  }
}

void SelectedShapeControls(AppState* state) {
  AnnotateEditor& editor = AnnotateState(state).editor;
  LabelMeDocument& document = state->annotation->labelme;
  const int s = editor.selected_shape;
  if (s < 0 || s >= static_cast<int>(document.shapes.size())) return;
  const LabelMeShape& shape = document.shapes[s];
  if (IsPolygonShape(shape)) {
    std::vector<std::string> labels;
    if (state->spec) {
      for (const ComponentType& type : state->spec->types) labels.push_back(type.name);
    }
    labels.push_back(kOccluderLabel);
    ImGui::PushItemWidth(140.0f);
    if (ImGui::BeginCombo("##relabel", shape.label.c_str())) {
      for (const std::string& label : labels) {
        if (ImGui::Selectable(label.c_str(), label == shape.label) && label != shape.label) {
          HandleEdit(state, Relabel(&editor, &document, label, NextFreeInstance(document, label)));
        }
      }
      ImGui::EndCombo();
    }
    ImGui::PopItemWidth();
    if (shape.group_id) {
      ImGui::SameLine();
      int group = *shape.group_id;
      ImGui::PushItemWidth(80.0f);
      if (ImGui::InputInt("##group", &group) && group >= 1) {
        HandleEdit(state, Relabel(&editor, &document, shape.label, group));
      }
      ImGui::PopItemWidth();
    }
  }
  if (ImGui::SmallButton("to front")) HandleEdit(state, Reorder(&editor, &document, true));
  ImGui::SameLine();
  if (ImGui::SmallButton("to back")) HandleEdit(state, Reorder(&editor, &document, false));
  ImGui::SameLine();
  if (ImGui::SmallButton("delete")) {
    editor.selected_vertex = -1;  // the shape, not its vertex
    HandleEdit(state, DeleteSelected(&editor, &document));
  }
  HelpMarker("Later shapes occlude earlier ones (LabelMe's paint order): bring a part in front "
             "to the front.");
}

void ShapeList(AppState* state) {
  AnnotateEditor& editor = AnnotateState(state).editor;
  const LabelMeDocument& document = state->annotation->labelme;
  if (!ImGui::BeginTable("shapes", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                          ImGuiTableFlags_ScrollY,
                         ImVec2(0, std::max(80.0f, ImGui::GetContentRegionAvail().y * 0.5f)))) {
    return;
  }
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed, 24.0f);
  ImGui::TableSetupColumn("shape");
  ImGui::TableSetupColumn("points", ImGuiTableColumnFlags_WidthFixed, 48.0f);
  ImGui::TableHeadersRow();
  for (size_t s = 0; s < document.shapes.size(); ++s) {
    const LabelMeShape& shape = document.shapes[s];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Text("%d", static_cast<int>(s));
    ImGui::TableNextColumn();
    const std::string name = (shape.group_id ? shape.label + "#" + std::to_string(*shape.group_id)
                                             : shape.label) + "##" + std::to_string(s);
    if (ImGui::Selectable(name.c_str(), editor.selected_shape == static_cast<int>(s),
                          ImGuiSelectableFlags_SpanAllColumns)) {
      editor.selected_shape = static_cast<int>(s);
      editor.selected_vertex = -1;
    }
    ImGui::TableNextColumn();
    ImGui::Text("%d", static_cast<int>(shape.points.size()));
  }
  ImGui::EndTable();
}

}  // namespace

void DrawAnnotationTab(AppState* state, GpuResources*) {
  if (!state->annotation) {
    ImGui::TextDisabled("No annotation open.");
    return;
  }
  const AnnotationDocument& annotation = *state->annotation;
  ImGui::TextWrapped("%s%s", annotation.labelme.path.c_str(),
                     annotation.untitled ? " (not saved yet)" : annotation.modified() ? " (modified)" : "");
  CategoryPicker(state);
  AutosaveOffer(state);
  if (ImGui::CollapsingHeader("Problems", ImGuiTreeNodeFlags_DefaultOpen)) ProblemList(state);
  if (ImGui::CollapsingHeader("Shapes", ImGuiTreeNodeFlags_DefaultOpen)) {
    SelectedShapeControls(state);
    ShapeList(state);
  }
  if (ImGui::CollapsingHeader("Conventions")) {
    ImGui::TextWrapped("%s", AnnotationConventions(state->spec ? &*state->spec : nullptr).c_str());
  }
}

}  // namespace viewaware::app
