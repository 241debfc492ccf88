// The annotate stage: draw an annotation on a photo, or correct one (registry and script name
// "annotate"). Its document is AppState::annotation (annotation_document.h), edited with the
// tools of annotate_editor.h in its own image view; every committed edit re-runs the stage,
// which builds the image object from the document (BuildImageObject) and checks it (the
// frame as calibration checks it, polygons that cross themselves), then calibration and the
// cuboid fit run after it (its `next`) when the annotation is usable: the cuboids and f
// follow the annotation as it grows. A problem is drawn at the shape that causes it.
//
// Input: an annotation document (a photo, a LabelMe file, complete or not). Applies:
// AppState::object (reset while the annotation is unusable). Next: calibration. Adds the
// "annotation" inspector tab (the shapes, the problems, the conventions), the script actions
// "annotate" (tools, clicks, drags, keys) and "autosave", and opens photos (PNG, JPEG).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/annotate_check.h"
#include "app/annotate_editor.h"
#include "app/stage.h"
#include "viewaware/assist.h"
#include "viewaware/scene.h"

namespace viewaware::app {

constexpr char kAnnotateStage[] = "annotate";

StageDescriptor AnnotateStage();

struct AnnotateOutput : StageOutput {
  AnnotationCheck check;  // the object (when usable), the problems
  std::vector<LabelMeShape> shapes;  // the shapes it checked
};

struct AnnotateData : StageData {
  AnnotateEditor editor;
  std::vector<AnnotationProblem> problems;  // of the last run
  bool magnifier = true;                    // the zoomed inset beside the cursor
  int grabcut_vertices = 24;                // GrabCut polygons' vertex budget
  std::vector<VanishingPointGroup> groups;  // Detect lines' groups (editor.offered's `group`)
  // The last GrabCut: its box, the strokes drawn since, the polygon it made (strokes re-run
  // it and replace that polygon's points).
  struct GrabCutSession {
    std::array<Eigen::Vector2d, 2> box;
    std::vector<EditResult::Stroke> strokes;
    int shape = -1;  // its polygon's index, label and group id (-1: none yet)
    std::string label;
    std::optional<int> group_id;
    void Remember(const LabelMeDocument& document) {  // the polygon just added, the last
      shape = static_cast<int>(document.shapes.size()) - 1;
      label = document.shapes.back().label;
      group_id = document.shapes.back().group_id;
    }
  };
  std::optional<GrabCutSession> grabcut;
  std::optional<LabelMeDocument> offered_autosave;  // newer than the file: restore it?
};

AnnotateData& AnnotateState(AppState* state);
const AnnotateData& AnnotateState(const AppState& state);

// Opens a photo as an untitled annotation in the annotate stage (or the LabelMe file beside
// it, PHOTO_STEM.json, when that annotates this photo). False with an error on failure,
// leaving the open document as it was.
bool OpenImage(AppState* state, const std::string& image_path);

// Makes annotate the active stage with its tab shown and the editor's selection cleared, and
// offers the document's autosave back when it is newer than the file and differs.
void ShowAnnotateStage(AppState* state);

// The offered autosave: restored into the document (an edit, undoable) or discarded (the
// file removed); either way the solves then run on what is open.
void RestoreAutosave(AppState* state, bool restore);

// GrabCut (assist.h's OutlinePart) in `box`, the other polygons claimed: a polygon with the
// editor's label (an edit); a stroke re-runs the last GrabCut with it and replaces its polygon.
void RunGrabCut(AppState* state, const std::array<Eigen::Vector2d, 2>& box);
void AddGrabCutStroke(AppState* state, const EditResult::Stroke& stroke);
// After an editor event that released a GrabCut box or stroke: runs it.
void RunGrabCutOf(AppState* state, const EditResult& result);
// Detect lines: the photo's segments grouped by vanishing point, offered to the line tool and
// the frame tool's snap; AddDetectedLines adds the group of `axis` as parallel lines (an edit).
void DetectLinesForEditor(AppState* state);
void AddDetectedLines(AppState* state, int axis);

// The detected groups' axes (editor.offered's `axis`) from the drawn frame's axis directions
// (assist.h's AssignAxes), once there is a frame; before, z the most vertical group.
void ReassignOfferedAxes(AppState* state);

// The editor's label when unset, foreign, or of a type whose instances are all drawn: the
// first type of the category that still has one to draw; its instance the next free one.
void DefaultLabel(AppState* state);

// After an editor event: a committed edit goes on the undo stack and re-runs the stage (and
// calibration and the fit after it, when live); its message goes to the status bar.
void HandleEdit(AppState* state, const EditResult& result);
// The document's shapes changed (an edit, an undo): autosave, then re-run the stage.
void AnnotationChanged(AppState* state);
// The calibration's frame handles moved the object's frame (a drag released, the script
// action handle): written into the document, which is checked and calibrated again.
void FrameEditedElsewhere(AppState* state);
// After an undo or redo restored the shapes: the editor's gesture, selection and GrabCut
// session let go, its instance the next free one.
void RestoreEditorAfterUndo(AppState* state);

// Saves the annotation to `path` (LabelMe, unknown fields kept, the camera and cuboids of
// the last solves as `viewaware fit --out` writes them); writes category.json beside it
// when the folder has none and the category is known; removes the autosave. Throws
// InputError.
void SaveAnnotationDocument(AppState* state, const std::string& path);

// The problems of the last run (errors first), then what the solves after it said of the
// annotation: a calibration that failed, an f that the annotation does not determine (only
// the prior fixed it: add parallel lines or arcs), marked at the frame's origin.
std::vector<AnnotationProblem> AnnotationProblems(const AppState& state);

// The conventions of a category for annotators: where +x, +y, +z point, which instance is 1,
// where the origin goes; for the help text and the docs.
std::string AnnotationConventions(const CategorySpec* spec);

}  // namespace viewaware::app
