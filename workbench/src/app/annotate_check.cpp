#include "app/annotate_check.h"

#include <algorithm>
#include <cstdlib>

#include "app/annotation_document.h"
#include "viewaware/errors.h"
#include "viewaware/geometry.h"

namespace viewaware::app {
namespace {

using Severity = AnnotationProblem::Severity;

bool HasFrameShape(const LabelMeDocument& document) {
  for (const LabelMeShape& shape : document.shapes) {
    if (shape.label == "origin" || shape.label == "up" || shape.label.rfind("axis_", 0) == 0) return true;
  }
  return false;
}

AnnotationProblem ProblemAt(const LabelMeDocument& document, Severity severity,
                            const std::string& field, const std::string& reason) {
  AnnotationProblem problem;
  problem.severity = severity;
  problem.shape = ShapeOfField(document, field);
  problem.message = field.empty() ? reason : field + ": " + reason;
  problem.at = MarkerOf(document, problem.shape);
  return problem;
}

// A warning line "FILE: FIELD: REASON" or "FIELD: REASON" as a problem at its field's shape.
AnnotationProblem WarningProblem(const LabelMeDocument& document, std::string line) {
  const std::string file_prefix = document.path + ": ";
  if (!document.path.empty() && line.rfind(file_prefix, 0) == 0) line.erase(0, file_prefix.size());
  const size_t colon = line.find(": ");
  const std::string field = colon == std::string::npos ? "" : line.substr(0, colon);
  if (ShapeOfField(document, field) < 0) return ProblemAt(document, Severity::kWarning, "", line);
  return ProblemAt(document, Severity::kWarning, field, line.substr(colon + 2));
}

// A copy whose frame is replaced by a valid placeholder (in place: shape indices stay): the
// polygons are checked and built while the frame is still missing or wrong.
LabelMeDocument WithPlaceholderFrame(const LabelMeDocument& document) {
  LabelMeDocument copy = document;
  CoordinateFrame frame;
  frame.origin = {0, 10};
  frame.up = {0, 0};
  frame.axes = {Segment2d{{0, 10}, {10, 12}}, Segment2d{{0, 10}, {-10, 12}}, Segment2d{{0, 10}, {0, 0}}};
  SetFrameShapes(frame, &copy);
  return copy;
}

void CheckPolygons(const LabelMeDocument& document, std::vector<AnnotationProblem>* problems) {
  for (size_t i = 0; i < document.shapes.size(); ++i) {
    const LabelMeShape& shape = document.shapes[i];
    if (shape.shape_type != "polygon") continue;
    if (const auto crossing = FirstSelfIntersection(shape.points)) {
      AnnotationProblem problem;
      problem.severity = Severity::kWarning;
      problem.shape = static_cast<int>(i);
      problem.message = "shapes[" + std::to_string(i) + "]: polygon '" + shape.label +
                        "' crosses itself here: its fill has a hole the outline did not mean";
      problem.at = *crossing;
      problems->push_back(problem);
    }
  }
}

// The frame as calibration checks it; true when it is usable.
bool CheckFrame(const LabelMeDocument& document, const Image& image,
                const CalibrationOptions& calibration, AnnotationCheck* check) {
  if (!HasFrameShape(document)) {
    check->problems.push_back({Severity::kHint,
                               "no coordinate frame yet: the frame tool, five clicks (the origin "
                               "on the ground, the ends of +x, +y, +z, then up at unit height)",
                               -1, std::nullopt});
    return false;
  }
  try {
    const CoordinateFrame frame = ExtractCoordinateFrame(document);
    CalibrationOptions options = calibration;
    options.source.clear();
    std::vector<std::string> warnings;
    CheckCoordinateFrame(options, frame, image.width, image.height, &warnings);
    for (const std::string& warning : warnings) check->problems.push_back(WarningProblem(document, warning));
    return true;
  } catch (const InputError& e) {
    check->problems.push_back(ProblemAt(document, Severity::kError, e.field(), e.reason()));
    return false;
  }
}

}  // namespace

const char* ToString(AnnotationProblem::Severity severity) {
  switch (severity) {
    case Severity::kError: return "error";
    case Severity::kWarning: return "warning";
    case Severity::kHint: return "hint";
  }
  return "";
}

int ShapeOfField(const LabelMeDocument& document, const std::string& field) {
  const int n = static_cast<int>(document.shapes.size());
  if (field.rfind("shapes[", 0) == 0) {
    const int index = std::atoi(field.c_str() + 7);
    return index >= 0 && index < n ? index : -1;
  }
  const size_t bracket = field.find('[');
  const std::string label = field.substr(0, bracket);
  const int nth = bracket == std::string::npos ? 0 : std::atoi(field.c_str() + bracket + 1);
  if (label.empty()) return -1;
  for (int i = 0, seen = 0; i < n; ++i) {
    if (document.shapes[i].label == label && seen++ == nth) return i;
  }
  return -1;
}

std::optional<Eigen::Vector2d> MarkerOf(const LabelMeDocument& document, int shape) {
  if (shape < 0 || shape >= static_cast<int>(document.shapes.size())) return std::nullopt;
  const LabelMeShape& s = document.shapes[shape];
  if (s.points.empty()) return std::nullopt;
  if (!IsPolygonShape(s)) return s.points.back();  // a point, a line's end, an arc's last click
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : s.points) sum += p;
  return Eigen::Vector2d(sum / static_cast<double>(s.points.size()));
}

AnnotationCheck CheckAnnotation(const LabelMeDocument& document, const Image& image,
                                const CategorySpec* spec, const CalibrationOptions& calibration) {
  AnnotationCheck check;
  CheckPolygons(document, &check.problems);
  const bool frame_ok = CheckFrame(document, image, calibration, &check);
  if (spec == nullptr) {
    check.problems.push_back({Severity::kError,
                              "no category: choose one in the annotation tab (or start with "
                              "--category NAME)",
                              -1, std::nullopt});
  } else {
    std::vector<std::string> warnings;
    try {
      ImageObject object = BuildImageObject(frame_ok ? document : WithPlaceholderFrame(document),
                                            image, *spec, SceneOptions(), &warnings);
      if (frame_ok) check.object = std::move(object);
    } catch (const InputError& e) {
      if (e.reason().rfind("no component polygons", 0) == 0) {
        // Nothing drawn yet is no mistake: what to do next.
        check.problems.push_back({Severity::kHint,
                                  "no polygons of the category's parts yet: the polygon tool or "
                                  "GrabCut, a label from the category's types",
                                  -1, std::nullopt});
      } else {
        check.problems.push_back(ProblemAt(document, Severity::kError, e.field(), e.reason()));
      }
    }
    for (const std::string& warning : warnings) {
      check.problems.push_back(WarningProblem(document, warning));
      check.warnings.push_back(warning);
    }
  }
  const bool error = std::any_of(check.problems.begin(), check.problems.end(),
                                 [](const AnnotationProblem& p) { return p.severity == Severity::kError; });
  if (error) check.object.reset();
  // A frame error the placeholder build met again is said once.
  std::vector<AnnotationProblem> unique;
  for (AnnotationProblem& problem : check.problems) {
    const bool seen = std::any_of(unique.begin(), unique.end(), [&](const AnnotationProblem& p) {
      return p.message == problem.message && p.shape == problem.shape;
    });
    if (!seen) unique.push_back(std::move(problem));
  }
  check.problems = std::move(unique);
  std::stable_sort(check.problems.begin(), check.problems.end(),
                   [](const AnnotationProblem& a, const AnnotationProblem& b) { return a.severity < b.severity; });
  return check;
}

}  // namespace viewaware::app
