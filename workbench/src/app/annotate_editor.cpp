#include "app/annotate_editor.h"

#include <algorithm>
#include <cmath>

#include "app/annotation_document.h"
#include "viewaware/geometry.h"

namespace viewaware::app {
namespace {

constexpr const char* kToolNames[] = {"select", "polygon", "grabcut", "frame", "line", "circle"};
constexpr int kMinCircleArcPoints = 5;  // as the calibration needs (calibration.h)
// A press this close to the last vertex (a fraction of the pick radius) adds none: a second
// click on the same spot.
constexpr double kSamePointOfPick = 0.1;

bool IsPolygon(const LabelMeShape& shape) { return IsPolygonShape(shape); }

// A vertex within `pick` of `at`, the nearest; the selected shape's first, then the top-most
// (last painted). An axis segment's start is the origin's: it is moved with the origin, not
// picked on its own.
std::pair<int, int> VertexAt(const AnnotateEditor& editor, const LabelMeDocument& document,
                             const Eigen::Vector2d& at, double pick) {
  std::pair<int, int> best = {-1, -1};
  double best_distance = pick;
  const bool has_origin = FindShape(document, "origin") >= 0;
  const auto consider = [&](int s) {
    const LabelMeShape& shape = document.shapes[s];
    const bool tied_start = has_origin && shape.label.rfind("axis_", 0) == 0;
    for (size_t v = tied_start ? 1 : 0; v < shape.points.size(); ++v) {
      const double distance = (shape.points[v] - at).norm();
      if (distance <= best_distance) {
        best_distance = distance;
        best = {s, static_cast<int>(v)};
      }
    }
  };
  const int n = static_cast<int>(document.shapes.size());
  if (editor.selected_shape >= 0 && editor.selected_shape < n) consider(editor.selected_shape);
  if (best.first >= 0) return best;
  for (int s = n - 1; s >= 0; --s) consider(s);
  return best;
}

// The edge of polygon `shape` within `pick` of `at`: the index of its first vertex, or -1.
int EdgeAt(const LabelMeShape& shape, const Eigen::Vector2d& at, double pick) {
  const size_t n = shape.points.size();
  int best = -1;
  double best_distance = pick;
  for (size_t i = 0; i < n; ++i) {
    const double distance = DistanceToSegment(at, shape.points[i], shape.points[(i + 1) % n]);
    if (distance <= best_distance) best_distance = distance, best = static_cast<int>(i);
  }
  return best;
}

// The top-most polygon containing `at`, or -1.
int PolygonAt(const LabelMeDocument& document, const Eigen::Vector2d& at) {
  for (int s = static_cast<int>(document.shapes.size()) - 1; s >= 0; --s) {
    if (IsPolygon(document.shapes[s]) && PolygonContains(document.shapes[s].points, at)) return s;
  }
  return -1;
}

EditResult Committed(std::vector<LabelMeShape> before, std::string message) {
  EditResult result;
  result.changed = result.committed = true;
  result.before = std::move(before);
  result.message = std::move(message);
  return result;
}

EditResult Refused(std::string message) {
  EditResult result;
  result.message = std::move(message);
  return result;
}

std::string ShapeName(const LabelMeShape& shape) {
  return shape.group_id ? shape.label + "#" + std::to_string(*shape.group_id) : shape.label;
}

LabelMeShape NewShape(const std::string& label, const std::string& type,
                      std::vector<Eigen::Vector2d> points) {
  LabelMeShape shape;
  shape.label = label;
  shape.shape_type = type;
  shape.points = std::move(points);
  return shape;
}

std::string AxisLabel(const char* prefix, int axis) { return std::string(prefix) + "xyz"[axis]; }

EditResult ClosePolygon(AnnotateEditor* editor, LabelMeDocument* document) {
  if (editor->label.empty()) return Refused("choose the polygon's label first (its vertices are kept)");
  if (editor->pending.size() < 3) return Refused("a polygon needs 3 vertices or more");
  if (std::abs(SignedArea(editor->pending)) < 1.0) return Refused("the polygon has no area");
  const std::vector<Eigen::Vector2d> points = editor->pending;
  editor->pending.clear();
  return AddPolygon(editor, document, points);
}

EditResult CommitFrame(AnnotateEditor* editor, LabelMeDocument* document) {
  std::vector<LabelMeShape> before = document->shapes;
  const std::vector<Eigen::Vector2d>& p = editor->pending;
  CoordinateFrame frame;
  frame.origin = p[0];
  for (int i = 0; i < 3; ++i) frame.axes[i] = {p[0], p[1 + i]};
  frame.up = p[4];
  SetFrameShapes(frame, document);
  editor->pending.clear();
  return Committed(std::move(before), "placed the coordinate frame");
}

EditResult CommitCircle(AnnotateEditor* editor, LabelMeDocument* document) {
  if (editor->pending.size() < static_cast<size_t>(kMinCircleArcPoints)) {
    return Refused("a circle arc needs " + std::to_string(kMinCircleArcPoints) + " points or more");
  }
  std::vector<LabelMeShape> before = document->shapes;
  document->shapes.push_back(NewShape(AxisLabel("circle_", editor->axis), "linestrip", editor->pending));
  editor->pending.clear();
  return Committed(std::move(before), "added " + AxisLabel("circle_", editor->axis));
}

// The offered line within `pick` of `at`, or null.
const OfferedLine* OfferedLineAt(const AnnotateEditor& editor, const Eigen::Vector2d& at, double pick) {
  const OfferedLine* best = nullptr;
  double best_distance = pick;
  for (const OfferedLine& line : editor.offered) {
    const double distance = DistanceToSegment(at, line.segment.from, line.segment.to);
    if (distance <= best_distance) best_distance = distance, best = &line;
  }
  return best;
}

EditResult PressPlacing(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at,
                        double pick) {
  std::vector<Eigen::Vector2d>& pending = editor->pending;
  switch (editor->tool) {
    case AnnotateTool::kPolygon:
      if (pending.size() >= 3 && (at - pending.front()).norm() <= pick) return ClosePolygon(editor, document);
      if (pending.empty() || (at - pending.back()).norm() > kSamePointOfPick * pick) pending.push_back(at);
      return {};
    case AnnotateTool::kFrame:
      pending.push_back(FramePlacement(*editor, at));
      return pending.size() == 5 ? CommitFrame(editor, document) : EditResult();
    case AnnotateTool::kLine:
      if (pending.empty()) {
        if (const OfferedLine* offered = OfferedLineAt(*editor, at, pick);
            offered != nullptr && (offered->axis < 0 || offered->axis == editor->axis)) {
          return AddParallelLine(document, editor->axis, offered->segment);
        }
        pending.push_back(at);
        return {};
      }
      if ((at - pending.front()).norm() <= kSamePointOfPick * pick) return {};
      {
        const Segment2d segment{pending.front(), at};
        pending.clear();
        return AddParallelLine(document, editor->axis, segment);
      }
    case AnnotateTool::kCircle:
      if (pending.empty() || (at - pending.back()).norm() > kSamePointOfPick * pick) pending.push_back(at);
      return {};
    default:
      return {};
  }
}

EditResult PressSelect(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at,
                       double pick) {
  editor->before = document->shapes;
  editor->press_at = editor->last_at = at;
  editor->moved = editor->inserted = false;
  const auto [shape, vertex] = VertexAt(*editor, *document, at, pick);
  if (shape >= 0) {
    editor->selected_shape = shape, editor->selected_vertex = vertex;
    editor->grab_from = document->shapes[shape].points[vertex];
    editor->drag = AnnotateEditor::Drag::kVertex;
    return {};
  }
  const int selected = editor->selected_shape;
  if (selected >= 0 && selected < static_cast<int>(document->shapes.size()) &&
      IsPolygon(document->shapes[selected])) {
    const int edge = EdgeAt(document->shapes[selected], at, pick);
    if (edge >= 0) {
      auto& points = document->shapes[selected].points;
      points.insert(points.begin() + edge + 1, at);
      editor->selected_vertex = edge + 1;
      editor->grab_from = at;
      editor->drag = AnnotateEditor::Drag::kVertex;
      editor->inserted = true;
      EditResult result;
      result.changed = true;
      return result;
    }
  }
  editor->selected_shape = PolygonAt(*document, at);
  editor->selected_vertex = -1;
  editor->drag = editor->selected_shape >= 0 ? AnnotateEditor::Drag::kShape : AnnotateEditor::Drag::kNone;
  return {};
}

// Moves vertex `v` of shape `s` to `to`; the origin takes the axes' starts with it.
void MoveVertex(LabelMeDocument* document, int s, int v, const Eigen::Vector2d& to) {
  LabelMeShape& shape = document->shapes[s];
  if (shape.label == "origin") {
    for (LabelMeShape& axis : document->shapes) {
      if (axis.label.rfind("axis_", 0) == 0 && !axis.points.empty() &&
          (axis.points[0] - shape.points[0]).norm() < 0.5) {
        axis.points[0] = to;
      }
    }
  }
  shape.points[v] = to;
}

EditResult DeleteSelection(AnnotateEditor* editor, LabelMeDocument* document) {
  const int s = editor->selected_shape;
  if (s < 0 || s >= static_cast<int>(document->shapes.size())) return Refused("nothing selected");
  std::vector<LabelMeShape> before = document->shapes;
  LabelMeShape& shape = document->shapes[s];
  const std::string name = ShapeName(shape);
  const int v = editor->selected_vertex;
  if (IsPolygon(shape) && v >= 0 && v < static_cast<int>(shape.points.size())) {
    if (shape.points.size() <= 3) {
      return Refused("a polygon keeps 3 vertices: click inside " + name + " (no vertex) to delete it whole");
    }
    shape.points.erase(shape.points.begin() + v);
    editor->selected_vertex = -1;
    return Committed(std::move(before), "removed a vertex of " + name);
  }
  document->shapes.erase(document->shapes.begin() + s);
  editor->selected_shape = editor->selected_vertex = -1;
  return Committed(std::move(before), "deleted " + name);
}

}  // namespace

const char* ToString(AnnotateTool tool) { return kToolNames[static_cast<int>(tool)]; }

bool AnnotateToolFromString(const std::string& name, AnnotateTool* tool) {
  for (int i = 0; i < 6; ++i) {
    if (name == kToolNames[i]) {
      *tool = static_cast<AnnotateTool>(i);
      return true;
    }
  }
  return false;
}

std::string AnnotateToolNames() {
  std::string names;
  for (const char* name : kToolNames) names += (names.empty() ? "" : ", ") + std::string(name);
  return names;
}

std::string FrameStepName(int step) {
  static const char* const kSteps[] = {"the origin (the image of (0, 0, 0), on the ground)",
                                       "the end of +x", "the end of +y", "the end of +z (up)",
                                       "up (the image of (0, 0, 1): the unit length)"};
  return step >= 0 && step < 5 ? kSteps[step] : "";
}

Eigen::Vector2d FramePlacement(const AnnotateEditor& editor, const Eigen::Vector2d& at) {
  const int step = FrameStep(editor);
  if (!editor.snap || step < 1 || step > 4) return at;
  const Eigen::Vector2d origin = editor.pending.front();
  const Eigen::Vector2d towards = at - origin;
  if (towards.norm() < 1e-9) return at;
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();
  if (step == 4) {
    direction = (editor.pending[3] - origin).normalized();  // up lies on the +z line
  } else {
    // The vanishing point whose line through the origin is nearest the press, in angle.
    double best = std::cos(kFrameSnapDegrees * M_PI / 180.0);
    for (const Eigen::Vector3d& v : editor.vanishing) {
      const Eigen::Vector2d d = v.head<2>() - v.z() * origin;  // towards it (or along it)
      if (d.norm() < 1e-9) continue;
      const double cosine = std::abs(d.normalized().dot(towards.normalized()));
      if (cosine >= best) best = cosine, direction = d.normalized();
    }
  }
  if (direction.norm() < 1e-9) return at;
  return origin + towards.dot(direction) * direction;
}

EditResult Press(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at,
                 double pick, PressModifier modifier) {
  editor->hover = at;
  switch (editor->tool) {
    case AnnotateTool::kSelect:
      return PressSelect(editor, document, at, pick);
    case AnnotateTool::kGrabCut:
      if (modifier != PressModifier::kNone) {
        editor->drag = AnnotateEditor::Drag::kStroke;
        editor->stroke_foreground = modifier == PressModifier::kShift;
        editor->stroke = {at};
        return {};
      }
      editor->drag = AnnotateEditor::Drag::kBox;
      editor->press_at = editor->last_at = at;
      editor->moved = false;
      return {};
    default:
      return PressPlacing(editor, document, at, pick);
  }
}

EditResult MoveTo(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at) {
  editor->hover = at;
  EditResult result;
  const int s = editor->selected_shape;
  const bool on_shape = s >= 0 && s < static_cast<int>(document->shapes.size());
  const bool on_vertex = on_shape && editor->selected_vertex >= 0 &&
                         editor->selected_vertex < static_cast<int>(document->shapes[s].points.size());
  if ((editor->drag == AnnotateEditor::Drag::kVertex && !on_vertex) ||
      (editor->drag == AnnotateEditor::Drag::kShape && !on_shape)) {
    editor->drag = AnnotateEditor::Drag::kNone;  // what it dragged is gone (an undo, an open)
    return result;
  }
  switch (editor->drag) {
    case AnnotateEditor::Drag::kNone:
      return result;
    case AnnotateEditor::Drag::kBox:
      break;
    case AnnotateEditor::Drag::kStroke:
      editor->stroke.push_back(at);
      break;
    case AnnotateEditor::Drag::kVertex:
      MoveVertex(document, s, editor->selected_vertex, editor->grab_from + (at - editor->press_at));
      result.changed = true;
      break;
    case AnnotateEditor::Drag::kShape:
      for (Eigen::Vector2d& p : document->shapes[s].points) p += at - editor->last_at;
      result.changed = true;
      break;
  }
  editor->moved = true;
  editor->last_at = at;
  return result;
}

EditResult Release(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at) {
  const AnnotateEditor::Drag drag = editor->drag;
  if (drag == AnnotateEditor::Drag::kNone) return {};
  EditResult result = MoveTo(editor, document, at);
  editor->drag = AnnotateEditor::Drag::kNone;
  if (drag == AnnotateEditor::Drag::kStroke) {
    result.grabcut_stroke = EditResult::Stroke{std::move(editor->stroke), editor->stroke_foreground};
    editor->stroke.clear();
    return result;
  }
  if (drag == AnnotateEditor::Drag::kBox) {
    const Eigen::Vector2d size = (at - editor->press_at).cwiseAbs();
    if (size.minCoeff() < 3.0) return Refused("drag a box around the part (3 px or more each way)");
    result.grabcut_box = std::array<Eigen::Vector2d, 2>{editor->press_at.cwiseMin(at), editor->press_at.cwiseMax(at)};
    return result;
  }
  // A press that only selected: nothing to undo (MoveTo marked it moved only when it moved).
  const bool moved = (at - editor->press_at).norm() > 0.0 || editor->inserted;
  const int s = editor->selected_shape;
  if (s < 0 || s >= static_cast<int>(document->shapes.size())) return {};  // dropped meanwhile
  if (!moved) {
    document->shapes = editor->before;  // no drift from a zero-length drag
    return {};
  }
  const std::string name = ShapeName(document->shapes[s]);
  return Committed(std::move(editor->before),
                   (editor->inserted ? "inserted a vertex in " : "moved ") + name);
}

EditResult DoubleClick(AnnotateEditor* editor, LabelMeDocument* document, double pick) {
  if (editor->pending.empty()) return {};  // the second click after a close on the first vertex
  // The double click's first press added a vertex where the last one already was: dropped.
  std::vector<Eigen::Vector2d>& pending = editor->pending;
  if (pending.size() >= 2 && (pending.back() - pending[pending.size() - 2]).norm() <= pick) pending.pop_back();
  if (editor->tool == AnnotateTool::kPolygon) return ClosePolygon(editor, document);
  if (editor->tool == AnnotateTool::kCircle) return CommitCircle(editor, document);
  return {};
}

EditResult Key(AnnotateEditor* editor, LabelMeDocument* document, EditKey key) {
  const bool placing = !editor->pending.empty();
  const bool dragging = editor->drag != AnnotateEditor::Drag::kNone;
  if (dragging && key != EditKey::kEscape) return {};  // the gesture first
  switch (key) {
    case EditKey::kEnter:
      if (editor->tool == AnnotateTool::kPolygon) return ClosePolygon(editor, document);
      if (editor->tool == AnnotateTool::kCircle) return CommitCircle(editor, document);
      return {};
    case EditKey::kEscape:
      if (editor->drag == AnnotateEditor::Drag::kVertex || editor->drag == AnnotateEditor::Drag::kShape) {
        document->shapes = editor->before;  // the drag undone
        if (editor->inserted) editor->selected_vertex = -1;  // the inserted vertex is gone
        editor->drag = AnnotateEditor::Drag::kNone;
        EditResult result;
        result.changed = true;
        return result;
      }
      editor->drag = AnnotateEditor::Drag::kNone;
      if (placing) {
        editor->pending.clear();
        return Refused("cancelled");
      }
      editor->selected_shape = editor->selected_vertex = -1;
      return {};
    case EditKey::kBackspace:
      if (placing) {
        editor->pending.pop_back();
        return {};
      }
      return editor->tool == AnnotateTool::kSelect ? DeleteSelection(editor, document) : EditResult();
    case EditKey::kDelete:
      return editor->tool == AnnotateTool::kSelect && !placing ? DeleteSelection(editor, document)
                                                               : EditResult();
  }
  return {};
}

bool CancelGesture(AnnotateEditor* editor, LabelMeDocument* document) {
  const bool live = editor->drag == AnnotateEditor::Drag::kVertex || editor->drag == AnnotateEditor::Drag::kShape;
  if (live && document != nullptr) {
    document->shapes = editor->before;
    if (editor->inserted) editor->selected_vertex = -1;
  }
  editor->pending.clear();
  editor->stroke.clear();
  editor->drag = AnnotateEditor::Drag::kNone;
  return live;
}

void SetTool(AnnotateEditor* editor, AnnotateTool tool, LabelMeDocument* document) {
  CancelGesture(editor, document);
  editor->tool = tool;
}

EditResult DeleteSelected(AnnotateEditor* editor, LabelMeDocument* document) {
  if (editor->drag != AnnotateEditor::Drag::kNone) return {};
  return DeleteSelection(editor, document);
}

EditResult AddPolygon(AnnotateEditor* editor, LabelMeDocument* document,
                      const std::vector<Eigen::Vector2d>& points) {
  if (editor->label.empty()) return Refused("choose the polygon's label first");
  if (points.size() < 3) return Refused("a polygon needs 3 vertices or more");
  std::vector<LabelMeShape> before = document->shapes;
  LabelMeShape shape = NewShape(editor->label, "polygon", points);
  if (editor->label != kOccluderLabel) shape.group_id = editor->instance;
  const std::string name = ShapeName(shape);
  document->shapes.push_back(std::move(shape));
  editor->selected_shape = static_cast<int>(document->shapes.size()) - 1;
  editor->selected_vertex = -1;
  editor->instance = NextFreeInstance(*document, editor->label);
  return Committed(std::move(before),
                   "added " + name + " (" + std::to_string(points.size()) + " vertices)");
}

EditResult AddParallelLine(LabelMeDocument* document, int axis, const Segment2d& segment) {
  std::vector<LabelMeShape> before = document->shapes;
  document->shapes.push_back(NewShape(AxisLabel("parallel_", axis), "line", {segment.from, segment.to}));
  return Committed(std::move(before), "added " + AxisLabel("parallel_", axis));
}

EditResult Relabel(AnnotateEditor* editor, LabelMeDocument* document, const std::string& label,
                   std::optional<int> group_id) {
  const int s = editor->selected_shape;
  if (s < 0 || s >= static_cast<int>(document->shapes.size()) || !IsPolygon(document->shapes[s])) {
    return Refused("select a polygon first");
  }
  std::vector<LabelMeShape> before = document->shapes;
  LabelMeShape& shape = document->shapes[s];
  if (shape.label == label && shape.group_id == group_id) return {};
  shape.label = label;
  shape.group_id = label == kOccluderLabel ? std::nullopt : group_id;
  return Committed(std::move(before), "relabelled " + ShapeName(shape));
}

EditResult Reorder(AnnotateEditor* editor, LabelMeDocument* document, bool to_front) {
  const int s = editor->selected_shape;
  const int n = static_cast<int>(document->shapes.size());
  if (s < 0 || s >= n) return Refused("select a shape first");
  std::vector<LabelMeShape> before = document->shapes;
  LabelMeShape shape = std::move(document->shapes[s]);
  document->shapes.erase(document->shapes.begin() + s);
  document->shapes.insert(to_front ? document->shapes.end() : document->shapes.begin(), std::move(shape));
  editor->selected_shape = to_front ? n - 1 : 0;
  return Committed(std::move(before), std::string(to_front ? "brought " : "sent ") +
                                          ShapeName(document->shapes[editor->selected_shape]) +
                                          (to_front ? " to the front" : " to the back"));
}

EditResult FlipAxis(LabelMeDocument* document, int axis) {
  const int s = FindShape(*document, AxisLabel("axis_", axis));
  if (s < 0 || document->shapes[s].points.size() != 2) return Refused("no " + AxisLabel("axis_", axis) + " line");
  std::vector<LabelMeShape> before = document->shapes;
  auto& points = document->shapes[s].points;
  points[1] = 2.0 * points[0] - points[1];
  return Committed(std::move(before), "flipped " + AxisLabel("axis_", axis));
}

}  // namespace viewaware::app
