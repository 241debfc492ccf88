// The annotate stage's assistance (assist.h): a part's polygon from a box dragged over it
// (GrabCut, with the pixels other polygons claim as probable background), and the photo's line
// segments grouped by vanishing point, offered to the line tool and to the frame tool's snap.
#include <algorithm>
#include <cmath>
#include <optional>

#include "app/app_state.h"
#include "app/session.h"
#include "app/stage_annotate.h"
#include "viewaware/assist.h"
#include "viewaware/errors.h"

namespace viewaware::app {
namespace {

// The pixels the document's other polygons cover (255), image-sized.
Image ClaimedMask(const LabelMeDocument& document, const Image& image) {
  Image claimed(image.width, image.height, 1, 0);
  for (const LabelMeShape& shape : document.shapes) {
    if (!IsPolygonShape(shape) || shape.points.size() < 3) continue;
    const Image mask = PolygonMask(shape.points, image.width, image.height);
    for (size_t i = 0; i < claimed.pixels.size(); ++i) claimed.pixels[i] |= mask.pixels[i];
  }
  return claimed;
}

// The drawn axes' image directions, when the frame has them: the groups go to the axes they
// align with.
std::array<std::optional<Eigen::Vector2d>, 3> DrawnAxes(const LabelMeDocument& document) {
  std::array<std::optional<Eigen::Vector2d>, 3> directions;
  for (int axis = 0; axis < 3; ++axis) {
    const int s = FindShape(document, std::string("axis_") + "xyz"[axis]);
    if (s >= 0 && document.shapes[s].points.size() == 2) {
      const Eigen::Vector2d d = document.shapes[s].points[1] - document.shapes[s].points[0];
      if (d.norm() > 1.0) directions[axis] = d.normalized();
    }
  }
  return directions;
}

Eigen::Vector2d OriginOf(const LabelMeDocument& document, const Image& image) {
  const int s = FindShape(document, "origin");
  if (s >= 0 && document.shapes[s].points.size() == 1) return document.shapes[s].points[0];
  return {0.5 * image.width, 0.9 * image.height};  // an object's feet are low in the frame
}

}  // namespace

namespace {

// The outline of the GrabCut session's box with its strokes, the other polygons claimed.
OutlineResult OutlineOfSession(const AppState& state, const AnnotateData::GrabCutSession& session) {
  const LabelMeDocument& document = state.annotation->labelme;
  LabelMeDocument others = document;
  if (session.shape >= 0 && session.shape < static_cast<int>(others.shapes.size())) {
    others.shapes.erase(others.shapes.begin() + session.shape);
  }
  const Image& image = *state.annotation->image;
  OutlineOptions options;
  options.max_vertices = AnnotateState(state).grabcut_vertices;
  options.claimed_mask = ClaimedMask(others, image);
  for (const EditResult::Stroke& stroke : session.strokes) {
    Stroke s;
    s.points = stroke.points;
    (stroke.foreground ? options.foreground_strokes : options.background_strokes).push_back(s);
  }
  return OutlinePart(image, Eigen::AlignedBox2d(session.box[0], session.box[1]), options);
}

// OutlineOfSession, or nullopt with its InputError in the status bar.
std::optional<OutlineResult> TryOutline(AppState* state, const AnnotateData::GrabCutSession& session) {
  try {
    return OutlineOfSession(*state, session);
  } catch (const InputError& e) {
    PostMessage(state, std::string("GrabCut: ") + e.reason());
    return std::nullopt;
  }
}

}  // namespace

void RunGrabCut(AppState* state, const std::array<Eigen::Vector2d, 2>& box) {
  if (!state->annotation) return;
  AnnotateData& data = AnnotateState(state);
  AnnotateData::GrabCutSession session;
  session.box = box;
  const std::optional<OutlineResult> outlined = TryOutline(state, session);
  if (!outlined) return;
  const OutlineResult& result = *outlined;
  if (result.polygon.empty()) {
    PostMessage(state, "GrabCut found no part in the box: " + result.message +
                           " (Shift+drag over the part to say where it is)");
    session.shape = -1;
    data.grabcut = session;
    return;
  }
  const EditResult added = AddPolygon(&data.editor, &state->annotation->labelme, result.polygon);
  if (added.committed) session.Remember(state->annotation->labelme);
  HandleEdit(state, added);
  data.grabcut = session;  // after HandleEdit, which ends the sessions of other edits
}

void AddGrabCutStroke(AppState* state, const EditResult::Stroke& stroke) {
  AnnotateData& data = AnnotateState(state);
  if (!state->annotation || !data.grabcut) {
    PostMessage(state, "GrabCut: drag a box around the part first, then stroke over it");
    return;
  }
  AnnotateData::GrabCutSession& session = *data.grabcut;
  session.strokes.push_back(stroke);
  const std::optional<OutlineResult> outlined = TryOutline(state, session);
  if (!outlined || outlined->polygon.empty()) {
    session.strokes.pop_back();  // as if it had not been drawn
    if (outlined) PostMessage(state, "GrabCut found no part with that stroke: " + outlined->message);
    return;
  }
  const OutlineResult& result = *outlined;
  LabelMeDocument& document = state->annotation->labelme;
  // Its polygon, unless it was deleted or the list reordered since.
  const bool ours = session.shape >= 0 && session.shape < static_cast<int>(document.shapes.size()) &&
                    document.shapes[session.shape].label == session.label &&
                    document.shapes[session.shape].group_id == session.group_id;
  if (!ours) {
    const EditResult added = AddPolygon(&data.editor, &document, result.polygon);
    if (added.committed) session.Remember(document);
    const AnnotateData::GrabCutSession kept = session;
    HandleEdit(state, added);
    data.grabcut = kept;
    return;
  }
  EditResult edit;
  edit.changed = edit.committed = true;
  edit.before = document.shapes;
  document.shapes[session.shape].points = result.polygon;
  edit.message = std::string("GrabCut: the outline again with ") + std::to_string(session.strokes.size()) +
                 " stroke" + (session.strokes.size() == 1 ? "" : "s");
  data.editor.selected_shape = session.shape;
  const AnnotateData::GrabCutSession kept = session;
  HandleEdit(state, edit);
  data.grabcut = kept;
}

void RunGrabCutOf(AppState* state, const EditResult& result) {
  if (result.grabcut_box) RunGrabCut(state, *result.grabcut_box);
  if (result.grabcut_stroke) AddGrabCutStroke(state, *result.grabcut_stroke);
}

void DetectLinesForEditor(AppState* state) {
  if (!state->annotation) return;
  AnnotateData& data = AnnotateState(state);
  AnnotateEditor& editor = data.editor;
  const Image& image = *state->annotation->image;
  try {
    const std::vector<LineSegment> segments = DetectLineSegments(image);
    const VanishingPoints points = GroupByVanishingPoint(segments, image.width, image.height);
    data.groups = points.groups;
    editor.offered.clear();
    editor.vanishing.clear();
    for (const VanishingPointGroup& group : points.groups) editor.vanishing.push_back(group.point_h);
    std::vector<int> group_of_segment(segments.size(), -1);
    for (size_t g = 0; g < points.groups.size(); ++g) {
      for (int s : points.groups[g].segments) group_of_segment[s] = static_cast<int>(g);
    }
    for (size_t s = 0; s < segments.size(); ++s) {
      OfferedLine line;
      line.segment = {segments[s].from, segments[s].to};
      line.group = group_of_segment[s];
      editor.offered.push_back(line);
    }
    ReassignOfferedAxes(state);
    PostMessage(state, "lines: " + std::to_string(segments.size()) + " segments; " + points.message);
  } catch (const InputError& e) {
    PostMessage(state, std::string("lines: ") + e.what());
  }
}

void ReassignOfferedAxes(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  if (!state->annotation || data.groups.empty()) return;
  const LabelMeDocument& document = state->annotation->labelme;
  const AxisAssignment axes =
      AssignAxes(data.groups, OriginOf(document, *state->annotation->image), DrawnAxes(document));

  // A group is offered for a drawn axis only when its lines point along it (as the frame
  // tool's snap): lines that disagree with the user's frame would pull f away from it.
  const std::array<std::optional<Eigen::Vector2d>, 3> drawn = DrawnAxes(document);
  const Eigen::Vector2d origin = OriginOf(document, *state->annotation->image);
  std::vector<int> axis_of_group(data.groups.size(), -1);
  for (int axis = 0; axis < 3; ++axis) {
    const int g = axes.group[axis];
    if (g < 0) continue;
    const Eigen::Vector2d along = DirectionTowards(origin, data.groups[g].point_h);
    if (drawn[axis] && std::abs(along.dot(*drawn[axis])) < std::cos(kFrameSnapDegrees * M_PI / 180.0)) continue;
    axis_of_group[g] = axis;
  }
  for (OfferedLine& line : data.editor.offered) line.axis = line.group >= 0 ? axis_of_group[line.group] : -1;
}

void AddDetectedLines(AppState* state, int axis) {
  if (!state->annotation) return;
  AnnotateEditor& editor = AnnotateState(state).editor;
  LabelMeDocument& document = state->annotation->labelme;
  const std::vector<LabelMeShape> before = document.shapes;
  int added = 0;
  for (const OfferedLine& line : editor.offered) {
    if (line.axis != axis) continue;
    AddParallelLine(&document, axis, line.segment);
    ++added;
  }
  if (added == 0) return;
  EditResult result;
  result.changed = result.committed = true;
  result.before = before;
  result.message = "added " + std::to_string(added) + " parallel_" + "xyz"[axis] + " lines";
  HandleEdit(state, result);
}

}  // namespace viewaware::app
