// Import maps (their errors, the built-in ones) and how part names become components:
// exact names before `_K` ones, K as the instance when free, one-instance types united.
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

using testing::InputErrorMessage;
using testing::Labels;
using testing::PolygonOf;
using Strings = std::vector<std::string>;

std::string ParseMessage(const std::string& text, PartDataset dataset = PartDataset::kMasks) {
  return InputErrorMessage(
      [&] { ParseImportMap(text, "map.json", dataset, LoadCategorySpec("toy_plane")); });
}

TEST_CASE("an import map's mistakes are one line naming the map and the key") {
  CHECK(ParseMessage("{").rfind("map.json: malformed JSON: ", 0) == 0);
  CHECK(ParseMessage("[]") == "map.json: expected a JSON object (an import map)");
  CHECK(ParseMessage(R"({"part": {}})") ==
        "map.json: part: unknown key (an import map has format, category, description, classes, "
        "parts, drop)");
  CHECK(ParseMessage(R"({"format": "ade20k"})") ==
        "map.json: format: the map is for ade20k, the source is masks");
  CHECK(ParseMessage(R"({"category": "chair"})") ==
        "map.json: category: the map is for category 'chair', the import's is 'toy_plane'");
  CHECK(ParseMessage(R"({"classes": []})") == "map.json: classes: names no class");
  CHECK(ParseMessage(R"({"classes": "aeroplane"})") ==
        "map.json: classes: expected an array of names");
  CHECK(ParseMessage(R"({"parts": {"body": "hull"}})") ==
        "map.json: parts.body: 'hull' is not a type of category 'toy_plane' (fuselage, wing, "
        "tail, propeller)");
  CHECK(ParseMessage(R"({"parts": {"body": 3}})") ==
        "map.json: parts.body: expected a non-empty string");
  CHECK(ParseMessage(R"({"drop": ["body"], "parts": {"body": "fuselage"}})") ==
        "map.json: parts.body: the name is in drop too");
  CHECK(ParseMessage(R"({"drop": [1]})") == "map.json: drop[0]: expected a non-empty string");
}

TEST_CASE("maps load by built-in name or path, and without one the category names the parts") {
  const CategorySpec plane = LoadCategorySpec("toy_plane");
  CHECK(BuiltinImportMapNames() == Strings{"pascal-part_toy_plane"});
  const ImportMap builtin = LoadImportMap("", PartDataset::kPascalPart, plane);
  CHECK(builtin.origin == "built-in map 'pascal-part_toy_plane'");
  CHECK(builtin.classes == Strings{"aeroplane"});
  CHECK(builtin.drop == Strings{"engine", "wheel"});
  CHECK(LoadImportMap("pascal-part_toy_plane", PartDataset::kPascalPart, plane).parts ==
        builtin.parts);
  const ImportMap none = LoadImportMap("", PartDataset::kAde20k, plane);
  CHECK(none.origin.empty());
  CHECK(none.classes == Strings{"toy_plane"});
  CHECK(none.parts.empty());
  CHECK(InputErrorMessage([&] { LoadImportMap("nowhere.json", PartDataset::kAde20k, plane); }) ==
        "nowhere.json: map: neither a built-in import map (pascal-part_toy_plane) nor a file");
  // The built-in map is for Pascal-Part: named for another format, it says so.
  CHECK(InputErrorMessage(
            [&] { LoadImportMap("pascal-part_toy_plane", PartDataset::kAde20k, plane); }) ==
        "built-in map 'pascal-part_toy_plane': format: the map is for pascal-part, the "
        "source is ade20k");
}

// A folder of 3 x 3 squares in a row, one per name, and a 60 x 20 photo.
std::string SquaresFolder(const std::string& name, const Strings& parts) {
  const std::string folder = testing::FreshDir(name);
  WritePng(folder + "/photo.png", Image(60, 20, 3, 90));
  for (size_t i = 0; i < parts.size(); ++i) {
    Image mask(60, 20, 1, 0);
    for (int y = 5; y < 8; ++y) {
      for (int x = 0; x < 3; ++x) *mask.at(static_cast<int>(4 * i) + x, y) = 255;
    }
    WritePng(folder + "/" + parts[i] + ".png", mask);
  }
  return folder;
}

TEST_CASE("part names: the map's exactly, then without _K, and K the instance when free") {
  const CategorySpec plane = LoadCategorySpec("toy_plane");
  // Sorted by file name: a_wing, b_wing_2, c_wing_2, stern, tail, tail_2, wing_1, wingtip.
  const std::string folder = SquaresFolder(
      "import_names",
      {"a_wing", "b_wing_2", "c_wing_2", "stern", "tail", "tail_2", "wing_1", "wingtip"});
  const std::string map_path = folder + ".map.json";
  WriteFileAtomically(map_path, R"({"format": "masks", "parts": {"a_wing": "wing",
      "b_wing": "wing", "c_wing": "wing", "stern": "tail"}, "drop": ["wingtip"]})");
  const ImportMap map = LoadImportMap(map_path, PartDataset::kMasks, plane);
  const PartImport import =
      ImportParts(folder, PartDataset::kMasks, plane, map, PartImportOptions());
  REQUIRE(import.objects.size() == 1);
  const ImportedObject& object = import.objects[0];
  // wing: b_wing_2 takes #2 and wing_1 #1; c_wing_2 finds #2 taken, so it and a_wing get the
  // lowest free ones in file order, #3 and #4. tail allows one: stern, tail, tail_2 united.
  CHECK(PolygonOf(object, "wing", 1).parts == Strings{"wing_1"});
  CHECK(PolygonOf(object, "wing", 2).parts == Strings{"b_wing_2"});
  CHECK(PolygonOf(object, "wing", 3).parts == Strings{"a_wing"});
  CHECK(PolygonOf(object, "wing", 4).parts == Strings{"c_wing_2"});
  CHECK(PolygonOf(object, "tail", 1).parts == Strings{"stern", "tail", "tail_2"});
  CHECK(object.polygons.size() == 5);
  // The three tail squares are apart: the largest piece (the first of equals) is kept.
  CHECK(object.warnings == Strings{folder + ": tail#1 (stern + tail + tail_2): 3 pieces; kept "
                                            "the largest, dropped 18 of 27 pixels"});
  CHECK(PolygonOf(object, "tail", 1).area_pixels == 9);
}

}  // namespace
}  // namespace viewaware
