// Helpers of the import tests: the figures the imports are checked against, counted apart from
// the code under test (Pascal-Part masks with libmatio's own API, ADE20K part colours in the
// PNG's pixels), and small Pascal-Part-shaped .mat files written with libmatio (bad inputs).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "test_util.h"
#include <matio.h>

#include "viewaware/image.h"
#include "viewaware/part_import.h"

namespace viewaware::testing {

inline std::string RealImport(const std::string& relative) {
  return SourcePath("tests/data/real/import/" + relative);
}
inline std::string ImportData(const std::string& relative) {
  return SourcePath("tests/data/import/" + relative);
}

// The part masks of anno.objects(object) (1-based, as in MATLAB) as libmatio reads them: each
// part's name and its mask's bytes, column-major. Empty when the file or the field is not there.
struct RawPartMask {
  std::string name;
  std::vector<std::uint8_t> bytes;
  int pixels = 0;  // non-zero bytes
};
inline std::vector<RawPartMask> PascalPartMasks(const std::string& mat_path, int object) {
  std::vector<RawPartMask> masks;
  mat_t* file = Mat_Open(mat_path.c_str(), MAT_ACC_RDONLY);
  if (!file) return masks;
  matvar_t* anno = Mat_VarRead(file, "anno");
  matvar_t* objects = anno ? Mat_VarGetStructFieldByName(anno, "objects", 0) : nullptr;
  matvar_t* parts = objects ? Mat_VarGetStructFieldByName(objects, "parts", object - 1) : nullptr;
  const size_t count = parts && parts->rank == 2 ? parts->dims[0] * parts->dims[1] : 0;
  for (size_t j = 0; j < count; ++j) {
    const matvar_t* name = Mat_VarGetStructFieldByName(parts, "part_name", j);
    const matvar_t* mask = Mat_VarGetStructFieldByName(parts, "mask", j);
    RawPartMask raw;
    raw.name.assign(static_cast<const char*>(name->data), name->nbytes);
    const auto* data = static_cast<const std::uint8_t*>(mask->data);
    raw.bytes.assign(data, data + mask->nbytes);
    for (std::uint8_t value : raw.bytes) raw.pixels += value != 0;
    masks.push_back(std::move(raw));
  }
  Mat_VarFree(anno);
  Mat_Close(file);
  return masks;
}

// The pixels of the part mask named `name`; -1 when there is none.
inline int PascalPartPixels(const std::vector<RawPartMask>& masks, const std::string& name) {
  for (const RawPartMask& mask : masks) {
    if (mask.name == name) return mask.pixels;
  }
  return -1;
}

// Per mask, the pixels it is the smallest mask covering (the overlap rule, computed here on
// the raw masks); by name.
inline std::map<std::string, int> SmallestCovering(const std::vector<RawPartMask>& masks) {
  std::map<std::string, int> visible;
  const size_t size = masks.empty() ? 0 : masks[0].bytes.size();
  for (size_t i = 0; i < size; ++i) {
    const RawPartMask* smallest = nullptr;
    for (const RawPartMask& mask : masks) {
      if (mask.bytes[i] && (!smallest || mask.pixels < smallest->pixels)) smallest = &mask;
    }
    if (smallest) ++visible[smallest->name];
  }
  return visible;
}

// Pixels of exactly this colour in an image file.
inline int ColourPixels(const std::string& path, int r, int g, int b) {
  const Image image = ReadImage(path);
  int count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      count += p[0] == r && p[1] == g && p[2] == b;
    }
  }
  return count;
}

// The polygon of type#instance in an imported object; fails the test when absent.
inline const ImportedPolygon& PolygonOf(const ImportedObject& object, const std::string& type,
                                        int instance) {
  for (const ImportedPolygon& polygon : object.polygons) {
    if (polygon.type == type && polygon.instance == instance) return polygon;
  }
  FAIL("no polygon " << type << "#" << instance << " in " << object.file_name);
  return object.polygons.front();
}

inline std::vector<std::string> Labels(const ImportedObject& object) {
  std::vector<std::string> labels;
  for (const ImportedPolygon& p : object.polygons) {
    labels.push_back(p.type + "#" + std::to_string(p.instance));
  }
  return labels;
}

// A Pascal-Part-shaped .mat: anno.objects(i).{class, mask, parts(j).{part_name, mask}}, each
// mask width x height with `inside` set to 1.
struct TestPart {
  std::string name;
  int width = 0, height = 0;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the pixels set, inclusive
  matio_classes mask_class = MAT_C_UINT8;
};
struct TestObject {
  std::string class_name;
  std::vector<TestPart> parts;
  bool class_as_number = false;
};

// (Struct fields are written without names, as MATLAB writes them.)
inline matvar_t* TestText(const std::string& text) {
  size_t dims[2] = {1, text.size()};
  return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(text.data()),
                       0);
}

inline matvar_t* TestMask(const TestPart& part) {
  size_t dims[2] = {static_cast<size_t>(part.height), static_cast<size_t>(part.width)};
  const bool uint8 = part.mask_class == MAT_C_UINT8;
  std::vector<std::uint8_t> bytes(dims[0] * dims[1], 0);
  std::vector<double> doubles(dims[0] * dims[1], 0.0);
  for (int x = part.x0; x <= part.x1; ++x) {
    for (int y = part.y0; y <= part.y1; ++y) {
      bytes[static_cast<size_t>(x) * part.height + y] = 1;  // column-major
      doubles[static_cast<size_t>(x) * part.height + y] = 1.0;
    }
  }
  return uint8 ? Mat_VarCreate(nullptr, MAT_C_UINT8, MAT_T_UINT8, 2, dims, bytes.data(), 0)
               : Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, doubles.data(), 0);
}

inline void WriteTestMat(const std::string& path, const std::vector<TestObject>& objects) {
  mat_t* file = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  REQUIRE(file != nullptr);
  const char* anno_fields[] = {"imname", "objects"};
  const char* object_fields[] = {"class", "mask", "parts"};
  const char* part_fields[] = {"part_name", "mask"};
  size_t one[2] = {1, 1}, count[2] = {1, objects.size()};
  matvar_t* anno = Mat_VarCreateStruct("anno", 2, one, anno_fields, 2);
  matvar_t* list = Mat_VarCreateStruct(nullptr, 2, count, object_fields, 3);
  for (size_t i = 0; i < objects.size(); ++i) {
    const TestObject& object = objects[i];
    size_t part_count[2] = {1, object.parts.size()};
    matvar_t* parts = Mat_VarCreateStruct(nullptr, 2, part_count, part_fields, 2);
    for (size_t j = 0; j < object.parts.size(); ++j) {
      Mat_VarSetStructFieldByName(parts, "part_name", j, TestText(object.parts[j].name));
      Mat_VarSetStructFieldByName(parts, "mask", j, TestMask(object.parts[j]));
    }
    double number = 7.0;
    Mat_VarSetStructFieldByName(
        list, "class", i,
        object.class_as_number
            ? Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &number, 0)
            : TestText(object.class_name));
    TestPart whole = object.parts.empty() ? TestPart{"", 1, 1} : object.parts[0];
    Mat_VarSetStructFieldByName(list, "mask", i, TestMask(whole));
    Mat_VarSetStructFieldByName(list, "parts", i, parts);
  }
  Mat_VarSetStructFieldByName(anno, "imname", 0, TestText("test"));
  Mat_VarSetStructFieldByName(anno, "objects", 0, list);
  // Uncompressed: libmatio 1.5.23 writes a compressed struct inside a struct that it (and
  // MATLAB's layout) cannot read back: the fields after the first come back empty.
  REQUIRE(Mat_VarWrite(file, anno, MAT_COMPRESSION_NONE) == 0);
  Mat_VarFree(anno);
  Mat_Close(file);
}

}  // namespace viewaware::testing
