// The annotate stage's image view: the photo with the document's shapes (polygons in their
// type's colour, the frame, parallel lines and arcs), the cuboids of the last fit, each
// problem marked at its shape, the shape being placed with a ghost to the cursor, the
// detected lines on offer, and a magnifier beside the cursor; the mouse and keys drive the
// editor (annotate_editor.h). Zoom about the cursor with the wheel, pan with the right or
// middle button, F or a double click on nothing fits the view.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/panels.h"
#include "app/session.h"
#include "app/stage_annotate.h"
#include "viewaware/viz/overlay.h"

namespace viewaware::app {

namespace {

constexpr float kPickRadiusPx = 6.0f;  // screen pixels
constexpr float kMagnifierSize = 132.0f;
constexpr double kMagnifierZoom = 6.0;  // screen pixels per image pixel, at least

ImVec2 Screen(const viz::ImageView& view, const Eigen::Vector2d& p) {
  const Eigen::Vector2d s = view.ScreenFromImage(p);
  return ImVec2(static_cast<float>(s.x()), static_cast<float>(s.y()));
}

int AxisOfLabel(const std::string& label) {
  const size_t underscore = label.rfind('_');
  if (underscore == std::string::npos || underscore + 2 != label.size()) return -1;
  const char c = label.back();
  return c >= 'x' && c <= 'z' ? c - 'x' : -1;
}

ImU32 ShapeColor(const LabelMeShape& shape, int alpha = 255) {
  if (shape.label == kOccluderLabel) return IM_COL32(200, 200, 200, alpha);
  const int axis = AxisOfLabel(shape.label);
  if (axis >= 0 && !IsPolygonShape(shape)) return viz::AxisColor(axis, viz::AxisTone::kCue);
  return viz::ColorForName(shape.label, alpha);
}

void DrawVertices(ImDrawList* draw, const viz::ImageView& view, const LabelMeShape& shape,
                  int selected_vertex, ImU32 color) {
  for (size_t v = 0; v < shape.points.size(); ++v) {
    const bool lit = static_cast<int>(v) == selected_vertex;
    draw->AddCircleFilled(Screen(view, shape.points[v]), lit ? 5.0f : 3.5f,
                          lit ? IM_COL32(255, 230, 80, 255) : color);
    draw->AddCircle(Screen(view, shape.points[v]), lit ? 5.0f : 3.5f, IM_COL32(20, 20, 20, 220));
  }
}

// Every shape of the document: polygons filled in their type's colour (as the app's view
// draws components), the frame, lines and arcs; the selected shape thick with its vertices.
void DrawShapes(ImDrawList* draw, const viz::ImageView& view, const LabelMeDocument& document,
                const AnnotateEditor& editor) {
  std::vector<viz::OverlayPolygon> polygons;
  int highlighted = -1;
  for (size_t s = 0; s < document.shapes.size(); ++s) {
    const LabelMeShape& shape = document.shapes[s];
    if (!IsPolygonShape(shape)) continue;
    if (static_cast<int>(s) == editor.selected_shape) highlighted = static_cast<int>(polygons.size());
    const std::string name = shape.group_id ? shape.label + "#" + std::to_string(*shape.group_id) : shape.label;
    polygons.push_back({shape.points, shape.label == kOccluderLabel ? "" : shape.label, name});
  }
  viz::OverlayStyle style;
  style.show_labels = false;
  style.exact_fill = true;  // GrabCut's and hand-drawn outlines are seldom star-shaped
  style.line_thickness = 1.6f;
  viz::DrawComponentPolygons(draw, view, polygons, style, highlighted);
  for (size_t s = 0; s < document.shapes.size(); ++s) {
    const LabelMeShape& shape = document.shapes[s];
    const bool selected = static_cast<int>(s) == editor.selected_shape;
    if (shape.points.empty()) continue;
    if (IsPolygonShape(shape)) {
      if (selected) DrawVertices(draw, view, shape, editor.selected_vertex, ShapeColor(shape));
      continue;
    }
    const ImU32 color = ShapeColor(shape);
    if (shape.shape_type == "point") {
      const ImVec2 at = Screen(view, shape.points[0]);
      draw->AddCircleFilled(at, 5.0f, color);
      draw->AddCircle(at, 5.0f, IM_COL32(20, 20, 20, 255), 0, 1.5f);
      viz::DrawLabel(draw, view, shape.points[0] + Eigen::Vector2d(6, -6) / view.zoom, shape.label,
                     IM_COL32(255, 255, 255, 230));
      continue;
    }
    std::vector<ImVec2> points;
    for (const Eigen::Vector2d& p : shape.points) points.push_back(Screen(view, p));
    const bool axis = shape.label.rfind("axis_", 0) == 0;
    const ImU32 line_color = axis ? viz::AxisColor(AxisOfLabel(shape.label)) : color;
    draw->AddPolyline(points.data(), static_cast<int>(points.size()), line_color, 0,
                      axis || selected ? 2.5f : 1.5f);
    if (axis || selected || shape.shape_type == "linestrip") {
      DrawVertices(draw, view, shape, selected ? editor.selected_vertex : -1, line_color);
    }
  }
}

// The shape being placed, and the ghost of the next press at the cursor.
void DrawPending(ImDrawList* draw, const viz::ImageView& view, const AnnotateEditor& editor) {
  const ImU32 color = IM_COL32(255, 230, 80, 255);
  std::vector<ImVec2> points;
  for (const Eigen::Vector2d& p : editor.pending) points.push_back(Screen(view, p));
  const bool frame = editor.tool == AnnotateTool::kFrame;
  if (frame) {
    for (size_t i = 1; i < points.size() && i < 4; ++i) {
      draw->AddLine(points[0], points[i], viz::AxisColor(static_cast<int>(i) - 1), 2.5f);
    }
  } else if (points.size() >= 2) {
    draw->AddPolyline(points.data(), static_cast<int>(points.size()), color, 0, 2.0f);
  }
  for (const ImVec2& p : points) draw->AddCircleFilled(p, 3.5f, color);
  if (!editor.hover) return;
  const Eigen::Vector2d next = frame ? FramePlacement(editor, *editor.hover) : *editor.hover;
  const ImVec2 ghost = Screen(view, next);
  const int step = FrameStep(editor);
  if (frame && step >= 1 && step <= 3) {
    viz::DrawDashedLine(draw, points[0], ghost, viz::AxisColor(step - 1), 2.0f, 6.0f, 4.0f);
  } else if (frame && step == 4) {
    draw->AddCircle(ghost, 6.0f, IM_COL32(255, 255, 0, 255), 0, 2.0f);
  } else if (!points.empty()) {
    viz::DrawDashedLine(draw, points.back(), ghost, color, 1.5f, 5.0f, 4.0f);
    if (editor.tool == AnnotateTool::kPolygon && points.size() >= 2) {
      viz::DrawDashedLine(draw, ghost, points.front(), IM_COL32(255, 230, 80, 120), 1.0f, 5.0f, 4.0f);
    }
  }
  draw->AddCircle(ghost, 4.0f, color, 0, 1.5f);
}

void DrawOffered(ImDrawList* draw, const viz::ImageView& view, const AnnotateEditor& editor) {
  for (const OfferedLine& line : editor.offered) {
    const ImU32 color = line.axis >= 0 ? viz::AxisColor(line.axis, viz::AxisTone::kCalibrated)
                                       : IM_COL32(200, 200, 200, 150);
    draw->AddLine(Screen(view, line.segment.from), Screen(view, line.segment.to), color, 1.0f);
  }
}

void DrawProblems(ImDrawList* draw, const viz::ImageView& view, const std::vector<AnnotationProblem>& problems,
                  const Eigen::Vector2d& mouse, bool hovered) {
  for (const AnnotationProblem& problem : problems) {
    if (!problem.at || problem.severity == AnnotationProblem::Severity::kHint) continue;
    const ImVec2 at = Screen(view, *problem.at);
    const bool error = problem.severity == AnnotationProblem::Severity::kError;
    const ImU32 color = error ? IM_COL32(240, 60, 60, 255) : IM_COL32(255, 170, 40, 255);
    draw->AddCircleFilled(at, 8.0f, color);
    draw->AddText(ImVec2(at.x - 2.5f, at.y - 7.0f), IM_COL32(255, 255, 255, 255), "!");
    if (hovered && std::hypot(mouse.x() - at.x, mouse.y() - at.y) <= 9.0) {
      ImGui::SetTooltip("%s", problem.message.c_str());
    }
  }
}

void DrawStroke(ImDrawList* draw, const viz::ImageView& view, const std::vector<Eigen::Vector2d>& points,
                bool foreground) {
  std::vector<ImVec2> screen;
  for (const Eigen::Vector2d& p : points) screen.push_back(Screen(view, p));
  const ImU32 color = foreground ? IM_COL32(80, 240, 90, 220) : IM_COL32(240, 70, 60, 220);
  if (screen.size() == 1) draw->AddCircleFilled(screen[0], 3.0f, color);
  draw->AddPolyline(screen.data(), static_cast<int>(screen.size()), color, 0, 4.0f);
}

// The GrabCut tool's box being dragged, its strokes, the last GrabCut's box and strokes.
void DrawBox(ImDrawList* draw, const viz::ImageView& view, const AnnotateData& data) {
  const AnnotateEditor& editor = data.editor;
  if (editor.tool == AnnotateTool::kGrabCut && data.grabcut) {
    draw->AddRect(Screen(view, data.grabcut->box[0]), Screen(view, data.grabcut->box[1]),
                  IM_COL32(255, 230, 80, 110), 0.0f, 0, 1.0f);
    for (const EditResult::Stroke& stroke : data.grabcut->strokes) {
      DrawStroke(draw, view, stroke.points, stroke.foreground);
    }
  }
  if (editor.drag == AnnotateEditor::Drag::kStroke) DrawStroke(draw, view, editor.stroke, editor.stroke_foreground);
  if (editor.drag != AnnotateEditor::Drag::kBox) return;
  draw->AddRect(Screen(view, editor.press_at), Screen(view, editor.last_at),
                IM_COL32(255, 230, 80, 255), 0.0f, 0, 2.0f);
}

void DrawOverlays(AppState* state, ImDrawList* draw, const viz::ImageView& view) {
  const AnnotateData& data = AnnotateState(*state);
  if (state->show_cuboids && state->object) {
    if (const std::optional<Camera> camera = DisplayCamera(*state)) {
      viz::OverlayStyle style;
      style.line_thickness = 1.2f;
      const std::vector<Cuboid> cuboids = DisplayCuboids(*state);
      for (size_t i = 0; i < cuboids.size() && i < state->object->components.size(); ++i) {
        viz::DrawProjectedCuboid(draw, view, *camera, cuboids[i],
                                 viz::ColorForName(state->object->components[i].type, 200), style);
      }
    }
  }
  DrawOffered(draw, view, data.editor);
  if (state->show_polygons) DrawShapes(draw, view, state->annotation->labelme, data.editor);
  DrawPending(draw, view, data.editor);
  DrawBox(draw, view, data);
}

// The zoomed inset beside the cursor: the pixels and overlays around it, a cross at it.
void DrawMagnifier(AppState* state, GpuResources* gpu, ImDrawList* draw, const viz::ImageView& view,
                   const ImVec2& canvas_min, const ImVec2& canvas_max) {
  const AnnotateEditor& editor = AnnotateState(*state).editor;
  if (!editor.hover) return;
  const ImVec2 cursor = Screen(view, *editor.hover);
  ImVec2 min(cursor.x + 24.0f, cursor.y + 24.0f);
  if (min.x + kMagnifierSize > canvas_max.x) min.x = cursor.x - 24.0f - kMagnifierSize;
  if (min.y + kMagnifierSize > canvas_max.y) min.y = cursor.y - 24.0f - kMagnifierSize;
  min.x = std::max(min.x, canvas_min.x), min.y = std::max(min.y, canvas_min.y);
  const ImVec2 max(min.x + kMagnifierSize, min.y + kMagnifierSize);
  viz::ImageView inset;
  inset.zoom = std::max(kMagnifierZoom, 2.0 * view.zoom);
  const Eigen::Vector2d centre(min.x + 0.5 * kMagnifierSize, min.y + 0.5 * kMagnifierSize);
  inset.offset = centre - inset.zoom * *editor.hover;
  draw->PushClipRect(min, max, true);
  draw->AddRectFilled(min, max, IM_COL32(20, 20, 24, 255));
  viz::DrawImage(draw, inset, gpu->image);
  DrawOverlays(state, draw, inset);
  const ImVec2 c(static_cast<float>(centre.x()), static_cast<float>(centre.y()));
  draw->AddLine(ImVec2(c.x - 10, c.y), ImVec2(c.x + 10, c.y), IM_COL32(255, 255, 255, 220), 1.0f);
  draw->AddLine(ImVec2(c.x, c.y - 10), ImVec2(c.x, c.y + 10), IM_COL32(255, 255, 255, 220), 1.0f);
  draw->PopClipRect();
  draw->AddRect(min, max, IM_COL32(255, 255, 255, 200), 0.0f, 0, 1.5f);
}

// The canvas button; zoom and pan as the app's image view does (panel_image.cpp), and the
// middle button pans too. Returns whether it is hovered.
bool Canvas(AppState* state, const ImVec2& min, const ImVec2& size) {
  ImGui::InvisibleButton("annotate_canvas", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  const Image& image = *state->annotation->image;
  state->image_view.Follow(image.width, image.height, Eigen::Vector2d(min.x, min.y),
                           Eigen::Vector2d(size.x, size.y));
  const ImGuiIO& io = ImGui::GetIO();
  if (hovered && io.MouseWheel != 0.0f) {
    state->image_view.ZoomAt(Eigen::Vector2d(io.MousePos.x, io.MousePos.y), std::pow(1.15, io.MouseWheel));
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                                ImGui::IsMouseDragging(ImGuiMouseButton_Middle))) {
    state->image_view.Pan(Eigen::Vector2d(io.MouseDelta.x, io.MouseDelta.y));
  }
  return hovered;
}

// The keys the editor takes, while no text field and no popup has them.
void HandleKeys(AppState* state, bool hovered) {
  const ImGuiIO& io = ImGui::GetIO();
  AnnotateData& data = AnnotateState(state);
  if (io.WantTextInput || ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return;
  if (state->file_dialog.open) return;  // its Enter and Escape are the dialog's
  // Keys edit the image's shapes while the pointer is over it, or while the image window has
  // the focus and something is being placed or is selected (Delete over the inspector's
  // buttons must not delete the selected polygon).
  const bool focused = ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows);
  if (!hovered && !(focused && (!data.editor.pending.empty() || data.editor.selected_shape >= 0))) return;
  const std::pair<ImGuiKey_, EditKey> keys[] = {{ImGuiKey_Enter, EditKey::kEnter},
                                               {ImGuiKey_KeyPadEnter, EditKey::kEnter},
                                               {ImGuiKey_Escape, EditKey::kEscape},
                                               {ImGuiKey_Delete, EditKey::kDelete},
                                               {ImGuiKey_Backspace, EditKey::kBackspace}};
  for (const auto& [key, edit] : keys) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), false)) {
      HandleEdit(state, Key(&data.editor, &state->annotation->labelme, edit));
    }
  }
}

void HandleMouse(AppState* state, const viz::ImageView& view, bool hovered) {
  AnnotateData& data = AnnotateState(state);
  AnnotateEditor& editor = data.editor;
  LabelMeDocument& document = state->annotation->labelme;
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d at = view.ImageFromScreen(Eigen::Vector2d(io.MousePos.x, io.MousePos.y));
  const double pick = kPickRadiusPx / view.zoom;
  if (hovered) {
    editor.hover = at;
  } else if (!state->headless && editor.drag == AnnotateEditor::Drag::kNone) {
    editor.hover.reset();
  }
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    if (editor.tool == AnnotateTool::kSelect && editor.selected_shape < 0) {
      state->image_view.FitView();
    } else {
      HandleEdit(state, DoubleClick(&editor, &document, pick));
    }
    return;
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const PressModifier modifier = io.KeyShift  ? PressModifier::kShift
                                   : io.KeyCtrl ? PressModifier::kCtrl
                                                : PressModifier::kNone;
    HandleEdit(state, Press(&editor, &document, at, pick, modifier));
    return;
  }
  if (editor.drag == AnnotateEditor::Drag::kNone) return;
  if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) HandleEdit(state, MoveTo(&editor, &document, at));
    return;
  }
  const bool dragged = editor.moved || editor.drag == AnnotateEditor::Drag::kBox ||
                       editor.drag == AnnotateEditor::Drag::kStroke;
  const EditResult result = Release(&editor, &document, dragged ? at : editor.press_at);
  HandleEdit(state, result);
  RunGrabCutOf(state, result);
}

void DrawToolbar(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  ImGui::Checkbox("polygons", &state->show_polygons);
  ImGui::SameLine();
  ImGui::Checkbox("cuboids", &state->show_cuboids);
  ImGui::SameLine();
  ImGui::Checkbox("magnifier", &data.magnifier);
  ImGui::SameLine();
  const AnnotateEditor& editor = data.editor;
  if (editor.tool == AnnotateTool::kFrame) {
    ImGui::TextDisabled("click %s", FrameStepName(FrameStep(editor)).c_str());
  } else if (!editor.pending.empty()) {
    ImGui::TextDisabled("%d points: Enter ends, Esc cancels", static_cast<int>(editor.pending.size()));
  } else {
    ImGui::TextDisabled("tool: %s", ToString(editor.tool));
  }
}

}  // namespace

void DrawAnnotateImageView(AppState* state, GpuResources* gpu) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  DrawToolbar(state);
  const ImVec2 min = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 32.0f), size.y = std::max(size.y, 32.0f);
  const ImVec2 max(min.x + size.x, min.y + size.y);
  if (!state->annotation) {
    ImGui::InvisibleButton("annotate_canvas", size);
    draw->AddRectFilled(min, max, IM_COL32(30, 30, 34, 255));
    draw->AddText(ImVec2(min.x + 12, min.y + 12), IM_COL32(200, 200, 200, 255),
                  "No annotation open: File > New annotation from image (Ctrl+N), open a LabelMe "
                  "file, or drop a photo on the window");
    return;
  }
  if (gpu->image_id != state->object_id) {
    gpu->image.Upload(*state->annotation->image);
    gpu->image_id = state->object_id;
  }
  const bool hovered = Canvas(state, min, size);
  const viz::ImageView view = state->image_view.view;
  HandleMouse(state, view, hovered);
  HandleKeys(state, hovered);
  draw->PushClipRect(min, max, true);
  draw->AddRectFilled(min, max, IM_COL32(30, 30, 34, 255));
  viz::DrawImage(draw, view, gpu->image);
  DrawOverlays(state, draw, view);
  const ImGuiIO& io = ImGui::GetIO();
  DrawProblems(draw, view, AnnotationProblems(*state), Eigen::Vector2d(io.MousePos.x, io.MousePos.y), hovered);
  if (AnnotateState(*state).magnifier && AnnotateState(*state).editor.tool != AnnotateTool::kSelect) {
    DrawMagnifier(state, gpu, draw, view, min, max);
  }
  draw->PopClipRect();
}

}  // namespace viewaware::app
