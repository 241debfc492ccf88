// The annotation being edited in the workbench: a LabelMe document (its shapes are the truth:
// polygons, the coordinate frame, parallel lines, circle arcs) and its photo. The image object
// the solvers see is built from it (the annotate stage, stage_annotate.h) after every edit.
// No GL, no ImGui: tests and scripts call these directly.
//
// Files: the annotation saves to labelme.path; a photo opened on its own becomes an untitled
// annotation that proposes PHOTO_STEM.json beside the photo. After every edit an autosave is
// written beside the annotation (PATH.autosave, JSON that is no *.json, so folders do not list
// it); opening the annotation again offers it back when it is newer and differs. Saving
// removes it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewaware/image.h"
#include "viewaware/labelme.h"
#include "viewaware/scene.h"

namespace viewaware::app {

struct AnnotationDocument {
  LabelMeDocument labelme;              // labelme.path: where it saves (proposed when untitled)
  std::shared_ptr<const Image> image;   // the photo's pixels (RGB), shared with the solves
  std::vector<LabelMeShape> saved_shapes;  // as last opened or saved: what modified() compares
  bool untitled = false;                // made from a photo, never saved

  bool modified() const;
};

// PNG or JPEG by extension (.png, .jpg, .jpeg; any case).
bool IsImagePath(const std::string& path);
// The LabelMe file beside a photo that annotates it (its imagePath is the photo), or "":
// PHOTO_STEM.json, else PHOTO_STEM_2.json, _3, ... (the names AnnotationPathForImage gives).
std::string AnnotationOfImage(const std::string& image_path);
// Where a new annotation of the photo saves: PHOTO_DIR/PHOTO_STEM.json, or the first of
// PHOTO_STEM_2.json, _3, ... that is free when that name is taken (chair.jpg's annotation
// beside chair.png, a file of another tool): a save never lands on another image's file.
std::string AnnotationPathForImage(const std::string& image_path);

// A LabelMe file and its image (decoded). Throws InputError as ReadLabelMe and
// LoadLabelMeImage do.
AnnotationDocument OpenAnnotationDocument(const std::string& labelme_path);
// A new, empty annotation of a photo (imagePath relative to the proposed file). Throws
// InputError naming the photo when it cannot be decoded.
AnnotationDocument NewAnnotationDocument(const std::string& image_path);

// The same shapes: labels, types, points, group ids and kept fields.
bool SameShapes(const std::vector<LabelMeShape>& a, const std::vector<LabelMeShape>& b);
// The same polygons (label, group id, points, order), whatever the other shapes.
bool SamePolygons(const std::vector<LabelMeShape>& a, const std::vector<LabelMeShape>& b);
bool IsPolygonShape(const LabelMeShape& shape);  // polygon or rectangle

// Writes the frame's origin, up and axis_* shapes into the document: replaced where they
// exist (their kept fields stay), appended where not.
void SetFrameShapes(const CoordinateFrame& frame, LabelMeDocument* document);
// The index of the shape labelled `label`, or -1.
int FindShape(const LabelMeDocument& document, const std::string& label);
// The smallest instance >= 1 no polygon labelled `label` has.
int NextFreeInstance(const LabelMeDocument& document, const std::string& label);

// The autosave of an annotation file: PATH.autosave.
std::string AutosavePath(const std::string& labelme_path);
// Writes the document's autosave (atomically). False, with why, when it cannot.
bool WriteAutosave(const AnnotationDocument& document, std::string* why);
// The autosave of `labelme_path` when one exists that is newer than the file (or the file
// does not exist) and holds other shapes; its document (path set to labelme_path), else
// nullopt. An unreadable autosave is nullopt with `why` set.
std::optional<LabelMeDocument> FindNewerAutosave(const std::string& labelme_path,
                                                 const std::vector<LabelMeShape>& current,
                                                 std::string* why);
void RemoveAutosave(const std::string& labelme_path);

}  // namespace viewaware::app
