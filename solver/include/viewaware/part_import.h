// Part annotations of public datasets as LabelMe files of §3.1's component polygons, without
// a coordinate frame (which is added by hand afterwards). Infrastructure, no section of the
// paper: the paper annotated its photos by hand.
//
// What is read (`source`, by PartDataset):
// - pascal-part: a Pascal-Part .mat (MATLAB v5, read with libmatio): `anno.objects(i)` with
//   `class` (text), `mask` (H x W uint8, non-zero inside) and `parts(j)` (may be empty) with
//   `part_name` and `mask`. The photo is the .jpg beside it with the same stem.
// - ade20k: an ADE20K 2021 image JSON (`ADE_train_*.json`): `annotation.object[]`, each with
//   `id`, `name` (the WordNet synonyms: its first one, "car" of "car, auto, ...", is the
//   name matched), `name_ndx`, `polygon` and `parts {part_level, ispartof}`. An object of
//   level 0 is an object; its parts are the objects whose `ispartof` leads to it (levels 1, 2,
//   ...). A part of level N is the region of `<stem>_parts_N.png` (class = (R / 10) * 256 + G
//   = its `name_ndx`, instance = B) whose instance overlaps its polygon most. The photo is
//   the JSON's `filename`, beside it. `_seg.png` (the objects' own masks) is not read.
// - masks: a folder. Its photo is its one `.jpg` / `.jpeg` file, else `photo.png`. Either
//   `labels.png` (8-bit, a label value per pixel, 0 = none) with `labels.json`
//   ({"1": "seat", "2": "front_leg_1", ...}), or every other `.png` a binary part mask
//   (non-zero inside) named `<part>.png`, e.g. `front_leg_2.png`. One object, of the
//   category (the map's classes do not apply).
// Every mask must have the photo's size.
//
// Names: a part name resolves by the ImportMap, exactly or without a `_K` suffix (K digits:
// Pascal's "wheel_2", a folder's "front_leg_2"), else by being a type of the category (again
// exactly or without `_K`). A name that resolves to nothing is an InputError naming the file
// and the name; the map's `drop` list leaves parts out. The instance is K when the name had
// one and it is free, else the lowest free one, in file order; parts of a type that allows one
// instance are united into it (Pascal's `stern` and `tail` both become a toy plane's tail).
//
// A part is dropped with a warning when its mask (before any union) has fewer than
// min_mask_pixels pixels: a smaller polygon is refused by every command (SceneOptions::
// min_polygon_pixels). Disconnected pieces (8-connected): the largest is kept, the others are
// dropped with a warning (a component is one polygon; occlusion splits one wheel into
// pieces, which are not more wheels). Holes are filled: a polygon has none.
//
// Overlaps: a pixel covered by several masks belongs to the smallest. The polygons are the
// masks' whole outlines (amodal) painted largest first, so each smaller one occludes the
// larger under it in LabelMe's paint order: in part datasets the overlaps are small parts on
// big ones (Pascal's windows, doors and plates on a car's faces, an engine or the near wing
// over the body; an ADE20K level-2 part on its level-1 part).
// Outlines: the 0.5 iso-line of the mask over the pixel centres (marching squares: it covers
// the mask's pixels exactly, where cv::findContours's chain of boundary pixel centres lies half
// a pixel inside), simplified by Douglas-Peucker to tolerance_px, a finer one (halved, down to
// none) where that would change the polygon's pixels by more than 1 %.
//
// Objects: one LabelMe file per object of the map's classes that keeps a polygon, named
// `<stem>_<class>_<k>.json` (stem: the source's, a folder's name; class: the dataset's, spaces
// as `_`, a folder's the category's; k: the object's place among the file's objects of that
// class, from 1). Objects without parts are skipped with a warning.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "viewaware/category.h"
#include "viewaware/labelme.h"

namespace viewaware {

enum class PartDataset { kPascalPart, kAde20k, kMasks };
const char* ToString(PartDataset dataset);  // "pascal-part", "ade20k", "masks"
bool PartDatasetFromString(const std::string& name, PartDataset* dataset);
// A folder is masks, a .mat pascal-part, a .json ade20k; else InputError(source, "", ...).
PartDataset PartDatasetOfSource(const std::string& source);

// How a dataset's names become the category's (JSON; solver/data/import_maps/ has the built-in
// ones, named `<dataset>_<category>`):
//   {"format": "pascal-part", "category": "toy_plane", "classes": ["aeroplane"],
//    "parts": {"body": "fuselage", "lwing": "wing", "stern": "tail"}, "drop": ["engine"]}
// format and category (optional) must match the import's; classes (default: the category's
// name) are the object classes imported; parts maps part names onto types; drop lists names
// left out. Any other key, or a type the category lacks, is an InputError.
struct ImportMap {
  std::string origin;                // a file's path or "built-in map 'NAME'"; "" when none
  std::vector<std::string> classes;  // object classes imported
  std::vector<std::pair<std::string, std::string>> parts;  // part name -> type
  std::vector<std::string> drop;
};
ImportMap ParseImportMap(const std::string& json_text, const std::string& origin,
                         PartDataset dataset, const CategorySpec& spec);
// `name_or_path`: a built-in map's name or a file; "" for the built-in `<dataset>_<category>`
// when there is one, else the map that imports the class named as the category.
ImportMap LoadImportMap(const std::string& name_or_path, PartDataset dataset,
                        const CategorySpec& spec);
const std::vector<std::string>& BuiltinImportMapNames();

struct PartImportOptions {
  double tolerance_px = 1.0;  // Douglas-Peucker tolerance of the outlines (at most), px, [0, 50]
  int min_mask_pixels = 4;    // smaller masks are dropped (SceneOptions::min_polygon_pixels)
  bool IsValid(std::string* why) const;
};

struct ImportedPolygon {
  std::string type;
  int instance = 1;
  int area_pixels = 0;             // pixels inside the polygon (camera.h's convention)
  int visible_pixels = 0;          // of those, the ones no later polygon covers
  std::vector<std::string> parts;  // the dataset's part names it was made of
};

struct ImportedObject {
  std::string file_name;     // `<stem>_<class>_<k>.json`
  LabelMeDocument document;  // polygons in paint order; imagePath the photo's file name
  std::vector<ImportedPolygon> polygons;  // as document.shapes
  std::vector<std::string> warnings;
};

struct PartImport {
  std::string photo_path;  // the source's photo
  std::vector<ImportedObject> objects;
  std::vector<std::string> warnings;  // about the source, not one object
};

// Reads `source` and converts its objects of the map's classes. Throws InputError
// ("FILE: FIELD: REASON") for an unreadable or malformed source, a missing photo, a mask of
// another size, an unknown part name, no object of the map's classes, and bad options.
PartImport ImportParts(const std::string& source, PartDataset dataset, const CategorySpec& spec,
                       const ImportMap& map, const PartImportOptions& options);

// Writes into `out_dir` (created when missing) the photo (copied), each object's LabelMe file
// and `category.json` ({"category": NAME} for a built-in category, else the spec file's
// text), each atomically; returns the paths written. Throws InputError, before writing
// anything, when out_dir's category.json names another category.
std::vector<std::string> WritePartImport(const PartImport& import, const std::string& category,
                                         const CategorySpec& spec, const std::string& out_dir);

}  // namespace viewaware
