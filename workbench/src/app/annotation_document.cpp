#include "app/annotation_document.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace fs = std::filesystem;

namespace {

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool SameShape(const LabelMeShape& a, const LabelMeShape& b) {
  return a.label == b.label && a.shape_type == b.shape_type && a.group_id == b.group_id &&
         a.points == b.points && a.extra == b.extra;
}

void SetShape(LabelMeDocument* document, const std::string& label, const std::string& type,
              std::vector<Eigen::Vector2d> points) {
  const int at = FindShape(*document, label);
  if (at >= 0) {
    document->shapes[at].shape_type = type;
    document->shapes[at].points = std::move(points);
    return;
  }
  LabelMeShape shape;
  shape.label = label;
  shape.shape_type = type;
  shape.points = std::move(points);
  document->shapes.push_back(std::move(shape));
}

fs::file_time_type WriteTime(const std::string& path, bool* exists) {
  std::error_code error;
  const fs::file_time_type time = fs::last_write_time(path, error);
  *exists = !error;
  return time;
}

}  // namespace

bool AnnotationDocument::modified() const {
  return untitled ? !labelme.shapes.empty() : !SameShapes(labelme.shapes, saved_shapes);
}

bool IsImagePath(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

namespace {

// PHOTO_STEM.json for k = 1, PHOTO_STEM_k.json after.
std::string AnnotationCandidate(const std::string& image_path, int k) {
  const std::string stem = fs::path(image_path).stem().string();
  return (fs::path(image_path).parent_path() / (k == 1 ? stem + ".json" : stem + "_" + std::to_string(k) + ".json"))
      .string();
}

bool IsFile(const std::string& path) {
  std::error_code error;
  return fs::exists(path, error);
}

}  // namespace

std::string AnnotationOfImage(const std::string& image_path) {
  for (int k = 1;; ++k) {
    const std::string candidate = AnnotationCandidate(image_path, k);
    if (!IsFile(candidate)) return "";
    try {
      std::error_code error;
      if (fs::equivalent(ReadLabelMe(candidate).ResolvedImagePath(), image_path, error)) return candidate;
    } catch (const InputError&) {
    }
  }
}

std::string AnnotationPathForImage(const std::string& image_path) {
  for (int k = 1;; ++k) {
    const std::string candidate = AnnotationCandidate(image_path, k);
    if (!IsFile(candidate)) return candidate;
  }
}

AnnotationDocument OpenAnnotationDocument(const std::string& labelme_path) {
  AnnotationDocument document;
  document.labelme = ReadLabelMe(labelme_path);
  document.image = std::make_shared<const Image>(LoadLabelMeImage(document.labelme));
  document.saved_shapes = document.labelme.shapes;
  return document;
}

AnnotationDocument NewAnnotationDocument(const std::string& image_path) {
  AnnotationDocument document;
  document.image = std::make_shared<const Image>(ReadImage(image_path));
  document.labelme.path = AnnotationPathForImage(image_path);
  document.labelme.image_path = fs::path(image_path).filename().string();
  document.labelme.image_width = document.image->width;
  document.labelme.image_height = document.image->height;
  document.untitled = true;
  return document;
}

bool SameShapes(const std::vector<LabelMeShape>& a, const std::vector<LabelMeShape>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), SameShape);
}

bool IsPolygonShape(const LabelMeShape& shape) {
  return shape.shape_type == "polygon" || shape.shape_type == "rectangle";
}

bool SamePolygons(const std::vector<LabelMeShape>& a, const std::vector<LabelMeShape>& b) {
  std::vector<const LabelMeShape*> pa, pb;
  for (const LabelMeShape& shape : a) {
    if (IsPolygonShape(shape)) pa.push_back(&shape);
  }
  for (const LabelMeShape& shape : b) {
    if (IsPolygonShape(shape)) pb.push_back(&shape);
  }
  return pa.size() == pb.size() &&
         std::equal(pa.begin(), pa.end(), pb.begin(),
                    [](const LabelMeShape* x, const LabelMeShape* y) { return SameShape(*x, *y); });
}

void SetFrameShapes(const CoordinateFrame& frame, LabelMeDocument* document) {
  SetShape(document, "origin", "point", {frame.origin});
  for (int i = 0; i < 3; ++i) {
    SetShape(document, std::string("axis_") + "xyz"[i], "line",
             {frame.axes[i].from, frame.axes[i].to});
  }
  SetShape(document, "up", "point", {frame.up});
}

int FindShape(const LabelMeDocument& document, const std::string& label) {
  for (size_t i = 0; i < document.shapes.size(); ++i) {
    if (document.shapes[i].label == label) return static_cast<int>(i);
  }
  return -1;
}

int NextFreeInstance(const LabelMeDocument& document, const std::string& label) {
  std::vector<int> used;
  for (const LabelMeShape& shape : document.shapes) {
    if (shape.label == label && IsPolygonShape(shape)) used.push_back(shape.group_id.value_or(1));
  }
  int instance = 1;
  while (std::find(used.begin(), used.end(), instance) != used.end()) ++instance;
  return instance;
}

std::string AutosavePath(const std::string& labelme_path) { return labelme_path + ".autosave"; }

bool WriteAutosave(const AnnotationDocument& document, std::string* why) {
  try {
    WriteFileAtomically(AutosavePath(document.labelme.path), LabelMeToJson(document.labelme));
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
  return true;
}

std::optional<LabelMeDocument> FindNewerAutosave(const std::string& labelme_path,
                                                 const std::vector<LabelMeShape>& current,
                                                 std::string* why) {
  const std::string autosave = AutosavePath(labelme_path);
  bool autosave_exists = false, file_exists = false;
  const fs::file_time_type autosave_time = WriteTime(autosave, &autosave_exists);
  const fs::file_time_type file_time = WriteTime(labelme_path, &file_exists);
  if (!autosave_exists || (file_exists && autosave_time < file_time)) return std::nullopt;
  try {
    LabelMeDocument document = ParseLabelMe(ReadFileToString(autosave), autosave);
    if (SameShapes(document.shapes, current)) return std::nullopt;
    document.path = labelme_path;
    return document;
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return std::nullopt;
  }
}

void RemoveAutosave(const std::string& labelme_path) {
  std::error_code error;
  fs::remove(AutosavePath(labelme_path), error);
}

}  // namespace viewaware::app
