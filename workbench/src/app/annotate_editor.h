// The annotate stage's editing tools as a state machine over a LabelMe document: the image
// view feeds it the mouse and keys in image pixels, a script feeds it the same events (so a
// scripted session and a mouse session make the same file). No GL, no ImGui.
//
// Tools (DESIGN.md's annotation conventions):
//   select   press a vertex or a frame point and drag it; press an edge of the selected
//            polygon to insert a vertex there (and drag it); press inside a polygon to select
//            it and drag to move it whole; Delete removes the selected vertex (refused on a
//            triangle: a polygon keeps three) or, with no vertex selected, the shape. Keys
//            other than Escape wait while a drag is in progress; Escape undoes the drag.
//   polygon  each press adds a vertex; Enter, a double click or a press on the first vertex
//            closes it (at least 3 vertices); Escape cancels; Backspace drops the last vertex.
//            Label and group id from the editor (a type of the category, or kOccluderLabel).
//   grabcut  drag a box over a part; the caller turns the box into a polygon (assist.h) and
//            adds it with AddPolygon. Then Shift+drag strokes over what is surely the part and
//            Ctrl+drag over what is surely not: the caller re-runs GrabCut with them and
//            replaces that polygon.
//   frame    five presses: the origin, the ends of +x, +y and +z, then `up` (the image of
//            (0, 0, 1)); with snapping, an axis end slides onto the line from the origin to the
//            detected vanishing point whose direction is nearest the press (within
//            kFrameSnapDegrees; which axis it is the user says by where they click), and `up`
//            onto the +z line.
//   line     two presses: a parallel_<axis> segment; a press on an offered (detected) line
//            adds that segment at once.
//   circle   five presses or more along the image of a circle perpendicular to <axis>
//            (circle_<axis>); Enter or a double click ends it.
// An edit that ends (a closed polygon, a finished drag, a deletion) is `committed`, with the
// shapes before it for the undo stack.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "viewaware/labelme.h"
#include "viewaware/scene.h"

namespace viewaware::app {

enum class AnnotateTool { kSelect, kPolygon, kGrabCut, kFrame, kLine, kCircle };
const char* ToString(AnnotateTool tool);  // "select", "polygon", "grabcut", "frame", "line", "circle"
bool AnnotateToolFromString(const std::string& name, AnnotateTool* tool);
std::string AnnotateToolNames();  // "select, polygon, ..." for messages

// A line segment the photo offers (detected, grouped by vanishing point), for the line tool.
struct OfferedLine {
  Segment2d segment;
  int axis = -1;  // the axis of its vanishing point, -1 unassigned
  int group = -1;  // its vanishing point: an index into AnnotateEditor::vanishing, -1 none
};

// An axis end within this many degrees of a vanishing point's direction snaps onto it.
constexpr double kFrameSnapDegrees = 10.0;

struct AnnotateEditor {
  AnnotateTool tool = AnnotateTool::kSelect;
  std::string label;          // the polygon tools' label ("" until chosen)
  int instance = 1;           // its group id
  int axis = 0;               // the line and circle tools' axis: 0 x, 1 y, 2 z
  bool snap = true;           // the frame tool snaps to vanishing points and the +z line
  // The detected vanishing points (homogeneous, image pixels): the frame tool's snap.
  std::vector<Eigen::Vector3d> vanishing;
  std::vector<OfferedLine> offered;  // the line tool's detected segments
  std::vector<Eigen::Vector2d> pending;  // the shape being placed, in press order
  int selected_shape = -1, selected_vertex = -1;
  std::optional<Eigen::Vector2d> hover;  // the cursor on the image: ghosts follow it

  // The gesture in progress (a press not yet released).
  enum class Drag { kNone, kVertex, kShape, kBox, kStroke };
  Drag drag = Drag::kNone;
  Eigen::Vector2d press_at = Eigen::Vector2d::Zero(), last_at = Eigen::Vector2d::Zero();
  Eigen::Vector2d grab_from = Eigen::Vector2d::Zero();  // the dragged vertex where it was
  bool moved = false, inserted = false;
  bool stroke_foreground = true;     // kStroke: surely the part (Shift), else surely not (Ctrl)
  std::vector<Eigen::Vector2d> stroke;  // kStroke: the points so far
  std::vector<LabelMeShape> before;  // the shapes when the gesture began
};

// What one event did.
struct EditResult {
  bool changed = false;    // the shapes changed (a drag changes them live)
  bool committed = false;  // an edit ended: `before` holds the shapes before it
  std::vector<LabelMeShape> before;
  std::string message;     // for the status bar, e.g. "closed seat#1 (12 vertices)"
  std::optional<std::array<Eigen::Vector2d, 2>> grabcut_box;  // grabcut: the dragged box's corners
  struct Stroke {
    std::vector<Eigen::Vector2d> points;
    bool foreground = true;
  };
  std::optional<Stroke> grabcut_stroke;  // grabcut: a stroke over the part (or not the part)
};

// A press's modifier keys: in the GrabCut tool Shift starts a foreground stroke, Ctrl a
// background one.
enum class PressModifier { kNone, kShift, kCtrl };

enum class EditKey { kEnter, kEscape, kDelete, kBackspace };

// Events, in image pixels; `pick` is the pick radius in image pixels (a few screen pixels
// over the zoom).
EditResult Press(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at,
                 double pick, PressModifier modifier = PressModifier::kNone);
EditResult MoveTo(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at);
EditResult Release(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at);
// A double click's second press (the first was a Press). Drops the vertex the first press
// added on top of the last one (within `pick`); nothing while nothing is being placed.
EditResult DoubleClick(AnnotateEditor* editor, LabelMeDocument* document, double pick);
EditResult Key(AnnotateEditor* editor, LabelMeDocument* document, EditKey key);

// Drops what is being placed and any gesture; a drag in progress is undone in `document`
// (may be null when it has none). Returns whether a drag was undone.
bool CancelGesture(AnnotateEditor* editor, LabelMeDocument* document);
// CancelGesture, then the tool.
void SetTool(AnnotateEditor* editor, AnnotateTool tool, LabelMeDocument* document = nullptr);
// Delete of the selected vertex (a polygon keeps three: refused) or shape, whatever the tool;
// nothing during a drag.
EditResult DeleteSelected(AnnotateEditor* editor, LabelMeDocument* document);

// Edits from the panel, each committed.
// A polygon with the editor's label and instance (GrabCut's), selected; refused (message)
// with fewer than 3 points or no label.
EditResult AddPolygon(AnnotateEditor* editor, LabelMeDocument* document,
                      const std::vector<Eigen::Vector2d>& points);
// A parallel_<axis> segment.
EditResult AddParallelLine(LabelMeDocument* document, int axis, const Segment2d& segment);
// The selected polygon's label and group id (null for an occluder).
EditResult Relabel(AnnotateEditor* editor, LabelMeDocument* document, const std::string& label,
                   std::optional<int> group_id);
// The selected shape moved to the end of the paint order (in front) or the start (behind).
EditResult Reorder(AnnotateEditor* editor, LabelMeDocument* document, bool to_front);
// Mirrors axis_<axis> through the origin (swaps the direction it points).
EditResult FlipAxis(LabelMeDocument* document, int axis);

// Where the frame tool's next press lands for the cursor at `at`: snapped when the editor
// snaps (see the header comment).
Eigen::Vector2d FramePlacement(const AnnotateEditor& editor, const Eigen::Vector2d& at);
// The pending frame's step: 0 origin, 1..3 the ends of x, y, z, 4 up.
inline int FrameStep(const AnnotateEditor& editor) { return static_cast<int>(editor.pending.size()); }
// "origin", "the end of +x", ... "up (the image of (0, 0, 1))": the next press's meaning.
std::string FrameStepName(int step);

}  // namespace viewaware::app
