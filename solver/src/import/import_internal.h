// Private to the import stage: what a dataset reader hands over (its objects' part masks
// checked against the photo's size), and the steps from masks to polygons.
#pragma once

#include <string>
#include <vector>

#include "core/mask_patch.h"
#include <opencv2/core.hpp>

#include "viewaware/geometry.h"

namespace viewaware::internal {

// One part of a source object, as the dataset names it.
struct SourcePart {
  std::string name;   // the dataset's part name, e.g. "wheel_2"
  std::string field;  // where it was read, for messages: "anno.objects(2).parts(5)"
  Patch mask;         // 255 inside, image coordinates; may be empty
};

struct SourceObject {
  std::string class_name;  // the dataset's class, e.g. "car"
  std::string field;       // "anno.objects(2)"
  bool wanted = false;     // of a class the map imports: only then are `parts` read
  std::vector<SourcePart> parts;
};

// What a reader gives: the photo and every object of the source, in the source's order.
struct PartSource {
  std::string origin;         // the file or folder named in messages
  std::string stem;           // the output files' names start with it
  std::string photo_path;     // checked to exist and to be a readable image
  int width = 0, height = 0;  // the photo's
  std::vector<SourceObject> objects;
  std::vector<std::string> warnings;
};

// One entry of an ADE20K image JSON's `annotation.object`, as far as the import needs it.
struct AdeEntry {
  std::string field;  // "annotation.object[4]"
  int id = -1;
  std::string name;     // the first of the WordNet synonyms
  int class_index = 0;  // name_ndx, the class in the masks
  int level = 0;        // parts.part_level: 0 an object, 1 its part, 2 a part's part
  int parent_id = -1;   // parts.ispartof
  Polygon2d polygon;
};
struct AdeAnnotation {
  std::string filename;  // the photo's, beside the JSON
  std::vector<AdeEntry> entries;
};
// The JSON text of an ADE20K image; `origin` names it in InputErrors.
AdeAnnotation ParseAdeAnnotation(const std::string& json_text, const std::string& origin);

// The readers (pascal_part.cpp, ade20k.cpp, mask_folder.cpp). Only the objects whose class is
// in `classes` get their parts read. Each throws InputError naming the file and the field.
PartSource ReadPascalPart(const std::string& mat_path, const std::vector<std::string>& classes);
PartSource ReadAde20k(const std::string& json_path, const std::vector<std::string>& classes);
PartSource ReadMaskFolder(const std::string& folder, const std::string& class_name);

// The photo's size (its header); InputError(origin, "photo", ...) naming the photo when it is
// missing or unreadable.
void ReadPhotoSize(const std::string& origin, const std::string& photo_path, PartSource* source);
// InputError(origin, field, ...) unless the mask has the photo's size.
void CheckMaskSize(const std::string& origin, const std::string& field, int mask_width,
                   int mask_height, const PartSource& source);
// A patch of the non-zero pixels of an image-sized 8-bit mask (255 inside).
Patch PatchOfMask(const cv::Mat& mask);

// The outline of one 8-connected piece without holes (a CV_8UC1 mask, non-zero inside, with
// at least one zero row and column on every side): the 0.5 iso-line over the pixel centres
// (marching squares), in image coordinates (`offset`: the image position of mask pixel
// (0, 0)), simplified by Douglas-Peucker to `tolerance_px`.
Polygon2d PieceOutline(const cv::Mat& padded_piece, cv::Point offset, double tolerance_px);

// The largest 8-connected piece of `mask`, holes filled, padded by one zero pixel all round
// (`offset` the image position of its pixel (0, 0)). `dropped_pixels`: the other pieces'.
cv::Mat LargestPieceFilled(const Patch& mask, cv::Point* offset, int* pieces, int* dropped_pixels);

// "name_K" -> ("name", K) when the name ends in `_` and digits; else (name, 0).
std::pair<std::string, int> SplitInstanceSuffix(const std::string& name);

}  // namespace viewaware::internal
