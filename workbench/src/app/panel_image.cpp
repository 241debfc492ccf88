// The image view: the photo with component polygons, the coordinate frame (with draggable
// handles), the contact graph and the projected cuboids of the current iteration; picking.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/panels.h"
#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/undo.h"
#include "viewaware/viz/overlay.h"

namespace viewaware::app {
namespace {

constexpr float kHandleRadius = 6.0f;

ImVec2 ToImVec(const Eigen::Vector2d& p) {
  return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y()));
}

Eigen::Vector2d* HandlePoint(CoordinateFrame* frame, FrameHandle handle) {
  switch (handle) {
    case FrameHandle::kOrigin: return &frame->origin;
    case FrameHandle::kUp: return &frame->up;
    case FrameHandle::kAxisX: return &frame->axes[0].to;
    case FrameHandle::kAxisY: return &frame->axes[1].to;
    case FrameHandle::kAxisZ: return &frame->axes[2].to;
    case FrameHandle::kNone: break;
  }
  return nullptr;
}

constexpr FrameHandle kHandles[5] = {FrameHandle::kOrigin, FrameHandle::kUp, FrameHandle::kAxisX,
                                     FrameHandle::kAxisY, FrameHandle::kAxisZ};

// The frame handles: drawn, hit-tested, dragged. Returns true while one is hovered or held.
bool FrameHandles(AppState* state, const viz::ImageView& view, ImDrawList* draw, bool canvas_hovered) {
  CalibrationData& panel = CalibrationState(state);
  CoordinateFrame& frame = state->object->frame;
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  FrameHandle hovered = FrameHandle::kNone;
  for (FrameHandle handle : kHandles) {
    const Eigen::Vector2d screen = view.ScreenFromImage(*HandlePoint(&frame, handle));
    if ((screen - mouse).norm() <= kHandleRadius + 2.0f) hovered = handle;
  }
  if (panel.dragging == FrameHandle::kNone && canvas_hovered && hovered != FrameHandle::kNone &&
      ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    PushUndo(state, TakeSnapshot(*state));  // the frame before the drag
    panel.dragging = hovered;
  }
  if (panel.dragging != FrameHandle::kNone) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const Eigen::Vector2d delta = Eigen::Vector2d(io.MouseDelta.x, io.MouseDelta.y) / view.zoom;
      Eigen::Vector2d* point = HandlePoint(&frame, panel.dragging);
      if (panel.dragging == FrameHandle::kOrigin) {
        for (Segment2d& axis : frame.axes) {
          if ((axis.from - *point).norm() < 0.5) axis.from += delta;
        }
      }
      *point += delta;
    } else {
      // Released: re-calibrate (and re-fit after it) with the moved handle.
      panel.dragging = FrameHandle::kNone;
      HandleMoved(state);
    }
  }
  for (FrameHandle handle : kHandles) {
    const ImVec2 at = ToImVec(view.ScreenFromImage(*HandlePoint(&frame, handle)));
    const bool active = handle == panel.dragging || handle == hovered;
    draw->AddCircleFilled(at, kHandleRadius, active ? IM_COL32(255, 230, 80, 255)
                                                     : IM_COL32(255, 255, 255, 200));
    draw->AddCircle(at, kHandleRadius, IM_COL32(20, 20, 20, 255), 0, 1.5f);
  }
  return hovered != FrameHandle::kNone || panel.dragging != FrameHandle::kNone;
}

void DrawLayerToggles(AppState* state) {
  ImGui::Checkbox("polygons", &state->show_polygons);
  ImGui::SameLine();
  ImGui::Checkbox("frame", &state->show_frame);
  ImGui::SameLine();
  ImGui::Checkbox("contacts", &state->show_contacts);
  ImGui::SameLine();
  ImGui::Checkbox("cuboids", &state->show_cuboids);
  ImGui::SameLine();
  ImGui::Checkbox("handles", &CalibrationState(state).edit_handles);
}

void DrawBackdrop(ImDrawList* draw, const ImVec2& min, const ImVec2& size) {
  draw->AddRectFilled(min, ImVec2(min.x + size.x, min.y + size.y), IM_COL32(30, 30, 34, 255));
}

void DrawNoImage(const AppState& state, ImDrawList* draw, const ImVec2& min, const ImVec2& size) {
  ImGui::InvisibleButton("canvas", size);
  DrawBackdrop(draw, min, size);
  const char* text = state.trace_path.empty()
                         ? "No annotation open"
                         : "No source image: the trace's source annotation was not found";
  draw->AddText(ImVec2(min.x + 12, min.y + 12), IM_COL32(200, 200, 200, 255), text);
}

// The canvas button: fits the image to the panel every frame until the user zooms (the wheel,
// about the mouse) or pans (the right button); a double click or F fits it again. Returns
// whether it is hovered.
bool ImageCanvas(AppState* state, const ImVec2& min, const ImVec2& size) {
  ImGui::InvisibleButton("canvas", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  viz::ImageViewState& view_state = state->image_view;
  view_state.Follow(state->object->image.width, state->object->image.height,
                    Eigen::Vector2d(min.x, min.y), Eigen::Vector2d(size.x, size.y));
  const ImGuiIO& io = ImGui::GetIO();
  if (hovered && io.MouseWheel != 0.0f) {
    view_state.ZoomAt(Eigen::Vector2d(io.MousePos.x, io.MousePos.y),
                           std::pow(1.1, io.MouseWheel));
  }
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
    view_state.Pan(Eigen::Vector2d(io.MouseDelta.x, io.MouseDelta.y));
  }
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) view_state.FitView();
  return hovered;
}

// The contact graph: a line between touching components' centroids, their contact points.
void DrawContactGraph(ImDrawList* draw, const viz::ImageView& view, const ImageObject& object,
                      const viz::OverlayStyle& style) {
  const auto centroid = [&](int i) -> Eigen::Vector2d {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : object.components[i].silhouette) c += p;
    return c / static_cast<double>(std::max<size_t>(1, object.components[i].silhouette.size()));
  };
  for (const ContactEdge& edge : object.edges) {
    draw->AddLine(ToImVec(view.ScreenFromImage(centroid(edge.a))),
                  ToImVec(view.ScreenFromImage(centroid(edge.b))), IM_COL32(255, 255, 255, 150),
                  1.5f);
    viz::DrawPoints(draw, view, edge.contact_points, IM_COL32(255, 80, 200, 230), style);
  }
}

// The cuboids the views show, projected; highlighted ones thick and white.
void DrawCuboids(const AppState& state, ImDrawList* draw, const viz::ImageView& view,
                 const Camera& camera, const std::vector<int>& highlighted,
                 const viz::OverlayStyle& style) {
  const ImageObject& object = *state.object;
  const std::vector<Cuboid> cuboids = DisplayCuboids(state);
  for (size_t i = 0; i < cuboids.size() && i < object.components.size(); ++i) {
    const bool lit = std::find(highlighted.begin(), highlighted.end(), static_cast<int>(i)) !=
                     highlighted.end();
    viz::OverlayStyle cuboid_style = style;
    cuboid_style.line_thickness = lit ? 3.5f : 1.5f;
    viz::DrawProjectedCuboid(
        draw, view, camera, cuboids[i],
        lit ? IM_COL32(255, 255, 255, 255) : viz::ColorForName(object.components[i].type),
        cuboid_style);
  }
}

// Several highlighted components (a pairwise residual block): white outlines.
void DrawHighlightOutlines(ImDrawList* draw, const viz::ImageView& view,
                           const ImageObject& object, const std::vector<int>& highlighted) {
  if (highlighted.size() <= 1) return;
  for (int i : highlighted) {
    std::vector<ImVec2> points;
    for (const auto& p : object.components[i].silhouette) {
      points.push_back(ToImVec(view.ScreenFromImage(p)));
    }
    draw->AddPolyline(points.data(), static_cast<int>(points.size()), IM_COL32(255, 255, 255, 255),
                      ImDrawFlags_Closed, 3.0f);
  }
}

// The focal cues under the frame: parallel lines and circle arcs in their axis colours.
void DrawFocalCues(ImDrawList* draw, const viz::ImageView& view, const CoordinateFrame& frame) {
  for (int i = 0; i < 3; ++i) {
    const ImU32 color = viz::AxisColor(i, viz::AxisTone::kCue);
    for (const Segment2d& line : frame.parallel[i]) {
      draw->AddLine(ToImVec(view.ScreenFromImage(line.from)),
                    ToImVec(view.ScreenFromImage(line.to)), color, 1.5f);
    }
    for (const std::vector<Eigen::Vector2d>& arc : frame.circles[i]) {
      std::vector<ImVec2> points;
      for (const Eigen::Vector2d& p : arc) points.push_back(ToImVec(view.ScreenFromImage(p)));
      draw->AddPolyline(points.data(), static_cast<int>(points.size()), color, 0, 1.5f);
      for (const ImVec2& p : points) draw->AddCircleFilled(p, 2.5f, color);
    }
  }
}

// The ellipses the calibration fitted to the arcs (white, dashed): a point off its ellipse is
// a click the camera cannot explain.
void DrawFittedEllipses(const AppState& state, ImDrawList* draw, const viz::ImageView& view,
                        const Camera& camera) {
  const CalibrationOutput* calibration = CalibrationResult(state);
  if (calibration == nullptr) return;
  for (const FittedCircle& circle : calibration->summary.circles) {
    const std::vector<Eigen::Vector2d> ellipse = ImagedCircle(camera, circle);
    for (size_t k = 0; k < ellipse.size(); k += 2) {
      const Eigen::Vector2d& a = ellipse[k];
      const Eigen::Vector2d& b = ellipse[(k + 1) % ellipse.size()];
      draw->AddLine(ToImVec(view.ScreenFromImage(a)), ToImVec(view.ScreenFromImage(b)),
                    IM_COL32(255, 255, 255, 200), 1.0f);
    }
  }
}

// The calibrated camera's frame: projected origin, up and unit axes (dashed, as long as the
// annotated axes), and the projected up point.
void DrawCalibratedFrame(ImDrawList* draw, const viz::ImageView& view,
                         const CoordinateFrame& frame, const Camera& camera) {
  const Eigen::Vector2d o = camera.Project(Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) {
    const double length = (frame.axes[i].to - frame.axes[i].from).norm();
    Eigen::Vector2d tip = camera.Project(0.35 * Eigen::Vector3d::Unit(i));
    if (tip.allFinite() && (tip - o).norm() > 1e-6) tip = o + (tip - o).normalized() * length;
    viz::DrawDashedLine(draw, ToImVec(view.ScreenFromImage(o)), ToImVec(view.ScreenFromImage(tip)),
                        viz::AxisColor(i, viz::AxisTone::kCalibrated), 1.5f, 5.0f, 4.0f);
  }
  draw->AddCircle(ToImVec(view.ScreenFromImage(camera.Project(Eigen::Vector3d::UnitZ()))), 5.0f,
                  IM_COL32(255, 255, 0, 255), 0, 1.5f);
}

// The annotated frame with its cues, the calibrated frame over it, and the handles. Returns
// true while a handle is hovered or dragged.
bool DrawFrameLayer(AppState* state, ImDrawList* draw, const viz::ImageView& view,
                    const std::optional<Camera>& camera, const viz::OverlayStyle& style,
                    bool canvas_hovered) {
  const CoordinateFrame& frame = state->object->frame;
  DrawFocalCues(draw, view, frame);
  if (camera) DrawFittedEllipses(*state, draw, view, *camera);
  viz::DrawCoordinateFrame(draw, view, frame.origin,
                           {frame.axes[0].to, frame.axes[1].to, frame.axes[2].to}, style);
  if (camera) DrawCalibratedFrame(draw, view, frame, *camera);
  if (!CalibrationState(*state).edit_handles) return false;
  return FrameHandles(state, view, draw, canvas_hovered);
}

// Hover and click pick the top-most component under the mouse.
void PickComponent(AppState* state, const viz::ImageView& view,
                   const std::vector<viz::OverlayPolygon>& polygons) {
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d pixel = view.ImageFromScreen(Eigen::Vector2d(io.MousePos.x, io.MousePos.y));
  state->hovered_component = viz::PickPolygon(polygons, pixel);
  if (state->hovered_component >= 0) {
    ImGui::SetTooltip("%s", polygons[state->hovered_component].label.c_str());
  }
  if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    state->selected_component = state->hovered_component;
  }
}

}  // namespace

int HighlightedBar(const AppState& state) {
  return state.hovered_bar >= 0 ? state.hovered_bar : state.forced_hovered_bar;
}

std::vector<int> HighlightedComponents(const AppState& state) {
  std::vector<int> out;
  const int bar = HighlightedBar(state);
  const StageSlot& slot = state.active();
  if (bar >= 0 && bar < static_cast<int>(slot.trace.header.residual_blocks.size())) {
    for (const std::string& name : slot.trace.header.residual_blocks[bar].components) {
      const int index = FindComponentByName(state, name);
      if (index >= 0) out.push_back(index);
    }
    return out;
  }
  if (state.hovered_component >= 0) return {state.hovered_component};
  if (state.selected_component >= 0) return {state.selected_component};
  return out;
}

void DrawImagePanel(AppState* state, GpuResources* gpu) {
  if (const auto view = state->active().stage->image_view) return view(state, gpu);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  DrawLayerToggles(state);
  const ImVec2 image_min = ImGui::GetCursorScreenPos();
  ImVec2 canvas_size = ImGui::GetContentRegionAvail();
  canvas_size.x = std::max(canvas_size.x, 32.0f);
  canvas_size.y = std::max(canvas_size.y, 32.0f);
  if (!state->object) {
    DrawNoImage(*state, draw, image_min, canvas_size);
    return;
  }
  const ImageObject& object = *state->object;
  if (gpu->image_id != state->object_id) {
    gpu->image.Upload(object.image);
    gpu->image_id = state->object_id;
  }
  const bool hovered = ImageCanvas(state, image_min, canvas_size);
  const viz::ImageView& view = state->image_view.view;

  draw->PushClipRect(image_min, ImVec2(image_min.x + canvas_size.x, image_min.y + canvas_size.y),
                     true);
  DrawBackdrop(draw, image_min, canvas_size);
  viz::DrawImage(draw, view, gpu->image);
  viz::OverlayStyle style;
  style.show_labels = false;
  std::vector<viz::OverlayPolygon> polygons;
  for (const Component& component : object.components) {
    polygons.push_back({component.silhouette, component.type, component.name()});
  }
  const std::vector<int> highlighted = HighlightedComponents(*state);
  if (state->show_polygons) {
    viz::DrawComponentPolygons(draw, view, polygons, style,
                               highlighted.size() == 1 ? highlighted[0] : -1);
  }
  if (state->show_contacts) DrawContactGraph(draw, view, object, style);
  const std::optional<Camera> camera = DisplayCamera(*state);
  if (state->show_cuboids && camera) DrawCuboids(*state, draw, view, *camera, highlighted, style);
  DrawHighlightOutlines(draw, view, object, highlighted);
  const bool on_handle =
      state->show_frame && DrawFrameLayer(state, draw, view, camera, style, hovered);
  draw->PopClipRect();
  if (hovered && !on_handle) PickComponent(state, view, polygons);
}

}  // namespace viewaware::app
