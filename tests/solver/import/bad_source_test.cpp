// Bad sources: every one an InputError of one line naming the file and the reason, never a
// crash; a truncated or corrupted .mat included (libmatio alone reads those as zeros).
#include <filesystem>
#include <string>
#include <vector>

#include "solver/import/import_test_util.h"
#include <doctest/doctest.h>

#include "viewaware/category.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/part_import.h"

namespace viewaware {
namespace {

namespace fs = std::filesystem;
using testing::ImportData;
using testing::InputErrorMessage;
using testing::RealImport;
using testing::TestObject;
using testing::TestPart;

// Imports a Pascal-Part file as a toy plane (the built-in map).
void ImportPlane(const std::string& mat) {
  const CategorySpec spec = LoadCategorySpec("toy_plane");
  ImportParts(mat, PartDataset::kPascalPart, spec,
              LoadImportMap("", PartDataset::kPascalPart, spec), PartImportOptions());
}

// `name`.mat in a fresh folder with the aeroplane's photo (500 x 333) beside it.
std::string BesidePlanePhoto(const std::string& folder, const std::string& name) {
  const std::string dir = testing::FreshDir(folder);
  fs::copy_file(RealImport("pascal_part/2010_002065.jpg"), dir + "/" + name + ".jpg");
  return dir + "/" + name + ".mat";
}

TestPart Part(const std::string& name, int width = 500, int height = 333) {
  return TestPart{name, width, height, 2, 2, 8, 6};
}

TEST_CASE("a truncated .mat is refused, wherever it ends") {
  const std::string bytes = ReadFileToString(RealImport("pascal_part/2010_002065.mat"));
  const std::string mat = BesidePlanePhoto("import_truncated", "plane");
  const std::vector<size_t> ends = {
      0, 60, 127, 128, 131, 136, 1000, 6500, bytes.size() - 11, bytes.size() - 1};
  for (size_t end : ends) {
    CAPTURE(end);
    WriteFileAtomically(mat, bytes.substr(0, end));
    const std::string message = InputErrorMessage([&] { ImportPlane(mat); });
    CHECK(message.rfind(mat + ": ", 0) == 0);
    CHECK(message.find('\n') == std::string::npos);
    if (end < 128) {
      CHECK(message == mat + ": not a MATLAB .mat file (no 128-byte 'MATLAB' header)");
    } else if (end == 128) {
      CHECK(message == mat + ": anno: no such variable (not a Pascal-Part annotation)");
    } else if (end < 136) {
      CHECK(message == mat + ": truncated: a partial tag at byte 128");
    } else {
      CHECK(message == mat + ": truncated: the variable at byte 128 needs " +
                           std::to_string(bytes.size() - 128) + " bytes, the file ends " +
                           std::to_string(end - 128) + " bytes after it");
    }
  }
}

TEST_CASE("a .mat whose compressed data is corrupted is refused, not read as zeros") {
  std::string bytes = ReadFileToString(RealImport("pascal_part/2010_002065.mat"));
  const std::string mat = BesidePlanePhoto("import_corrupted", "plane");
  for (size_t at : {size_t{200}, bytes.size() / 2, bytes.size() - 3}) {
    CAPTURE(at);
    std::string corrupted = bytes;
    corrupted[at] = static_cast<char>(corrupted[at] ^ 0x5a);
    WriteFileAtomically(mat, corrupted);
    const std::string message = InputErrorMessage([&] { ImportPlane(mat); });
    CHECK(message.rfind(mat + ": the variable at byte 128", 0) == 0);
  }
  bytes[124] = 0x00;  // the version: 0x0200 is a v7.3 (HDF5) file
  bytes[125] = 0x02;
  WriteFileAtomically(mat, bytes);
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": not a MATLAB v5 .mat file (v7.3 and HDF5 files are not read)");
}

TEST_CASE("a .mat of the wrong shape names the field: a mask's type and size, a class's type") {
  const std::string mat = BesidePlanePhoto("import_wrong_types", "plane");
  TestPart as_double = Part("body");
  as_double.mask_class = MAT_C_DOUBLE;
  testing::WriteTestMat(mat, {TestObject{"aeroplane", {Part("body"), as_double}}});
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": anno.objects(1).parts(2).mask: expected an H x W uint8 mask, got a double array");

  testing::WriteTestMat(mat, {TestObject{"aeroplane", {Part("body", 40, 30)}}});
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": anno.objects(1).parts(1).mask: the mask is 40x30, the photo 500x333");

  TestObject numbered{"aeroplane", {Part("body")}};
  numbered.class_as_number = true;
  testing::WriteTestMat(mat, {numbered});
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": anno.objects(1).class: expected a row of text");

  // What the file holds, and what is missing.
  testing::WriteTestMat(mat, {TestObject{"car", {Part("body")}}, TestObject{"person", {}}});
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": no object of class aeroplane (its objects: car, person)");
  testing::WriteTestMat(mat, {TestObject{"aeroplane", {Part("engine_1")}}});
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": no object of class aeroplane has parts to import");
}

TEST_CASE("an unknown part name, a missing photo, a mask of another size: one line each") {
  const std::string mat = BesidePlanePhoto("import_unknown_part", "plane");
  testing::WriteTestMat(mat, {TestObject{"aeroplane", {Part("body"), Part("cockpit")}}});
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat +
            ": anno.objects(1).parts(2): part 'cockpit' (class 'aeroplane') is not a type of "
            "category 'toy_plane' and built-in map 'pascal-part_toy_plane' neither maps nor "
            "drops it");

  fs::remove(fs::path(mat).replace_extension(".jpg"));
  CHECK(InputErrorMessage([&] { ImportPlane(mat); }) ==
        mat + ": photo: no photo 'plane.jpg' beside it");

  // A folder of masks with one of another size than its photo.
  const std::string folder = testing::FreshDir("import_mask_size");
  for (const char* name : {"photo.jpg", "seat.png", "back.png"}) {
    fs::copy_file(ImportData(std::string("chair_masks/") + name), folder + "/" + name);
  }
  WritePng(folder + "/front_leg_1.png", Image(81, 60, 1, 255));
  const CategorySpec chair = LoadCategorySpec("chair");
  CHECK(InputErrorMessage([&] {
          ImportParts(folder, PartDataset::kMasks, chair,
                      LoadImportMap("", PartDataset::kMasks, chair), PartImportOptions());
        }) == folder + ": front_leg_1.png: the mask is 81x60, the photo 80x60");
}

}  // namespace
}  // namespace viewaware
