// What is wrong with an annotation as it grows, and where: the annotate stage's solve. Builds
// the image object exactly as the command line does (BuildImageObject) and checks the frame
// exactly as calibration does (CheckCoordinateFrame), then says each problem at its shape
// instead of failing on the first. No GL, no ImGui.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "viewaware/calibration.h"
#include "viewaware/category.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"
#include "viewaware/scene.h"

namespace viewaware::app {

// One thing wrong with the annotation, where it is.
struct AnnotationProblem {
  enum class Severity { kError, kWarning, kHint };
  Severity severity = Severity::kError;  // an error keeps the annotation from the solvers
  std::string message;                   // one line, without the file name
  int shape = -1;                        // the shape it is about, -1 the whole annotation
  std::optional<Eigen::Vector2d> at;     // where the view marks it (image pixels)
};
const char* ToString(AnnotationProblem::Severity severity);  // "error", "warning", "hint"

struct AnnotationCheck {
  std::optional<ImageObject> object;       // built when no problem is an error
  std::vector<AnnotationProblem> problems;  // errors first, then warnings, then hints
  std::vector<std::string> warnings;       // BuildImageObject's, as it gave them
};

// `spec` null: no category chosen yet (an error). `calibration`: the frame check's options.
AnnotationCheck CheckAnnotation(const LabelMeDocument& document, const Image& image,
                                const CategorySpec* spec, const CalibrationOptions& calibration);

// The shape an InputError field names: "shapes[3].points" -> 3, "axis_x" -> the axis_x
// line, "parallel_y[1]" -> the second parallel_y line; -1 for none.
int ShapeOfField(const LabelMeDocument& document, const std::string& field);
// Where the view marks a problem of shape `shape`: a polygon's centroid, a line's end, a
// point.
std::optional<Eigen::Vector2d> MarkerOf(const LabelMeDocument& document, int shape);

}  // namespace viewaware::app
