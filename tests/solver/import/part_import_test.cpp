// ImportParts on real part annotations (tests/data/real/import/, PROVENANCE.md there) and on
// the mask folders of tests/data/import/: the polygons (labels, instances, paint order) and
// their pixels against the masks' own, counted here apart from the importer.
#include "viewaware/part_import.h"

#include <map>
#include <string>
#include <vector>

#include "solver/import/import_test_util.h"
#include <doctest/doctest.h>

#include "viewaware/category.h"

namespace viewaware {
namespace {

using testing::ImportData;
using testing::Labels;
using testing::PolygonOf;
using testing::RealImport;

using Strings = std::vector<std::string>;

// The polygon's pixels within 2 % of the mask's.
void CheckArea(const ImportedObject& object, const std::string& type, int instance,
               int mask_pixels) {
  CAPTURE(object.file_name);
  CAPTURE(type);
  CAPTURE(instance);
  REQUIRE(mask_pixels > 0);
  CHECK(PolygonOf(object, type, instance).area_pixels ==
        doctest::Approx(mask_pixels).epsilon(0.02));
}

// The component a Pascal-Part car or bus part becomes under the test maps, by the maps' rules
// written out here: a numbered name its number, a plate #1, a mirror #1 unless a left mirror
// came first (the bus's).
std::pair<std::string, int> ExpectedComponent(const std::string& name,
                                              const std::vector<testing::RawPartMask>& masks) {
  if (name == "bliplate" || name == "fliplate") return {"plate", 1};
  if (name == "leftmirror") return {"mirror", 1};
  if (name == "rightmirror") {
    return {"mirror", testing::PascalPartPixels(masks, "leftmirror") > 0 ? 2 : 1};
  }
  const size_t underscore = name.rfind('_');
  if (underscore != std::string::npos) {
    return {name.substr(0, underscore), std::stoi(name.substr(underscore + 1))};
  }
  return {name, 1};
}

// Every part mask of anno.objects(index) against its polygon: the pixels, and (`visible`) the
// pixels it keeps against the overlap rule computed on the raw masks (each pixel to the
// smallest mask covering it).
void CheckEveryPart(const std::string& mat, int index, const ImportedObject& object,
                    bool visible = false) {
  const std::vector<testing::RawPartMask> masks = testing::PascalPartMasks(mat, index);
  const std::map<std::string, int> smallest = testing::SmallestCovering(masks);
  REQUIRE(masks.size() == object.polygons.size());
  for (const testing::RawPartMask& mask : masks) {
    CAPTURE(mask.name);
    const auto [type, instance] = ExpectedComponent(mask.name, masks);
    CheckArea(object, type, instance, mask.pixels);
    if (visible) {
      CHECK(PolygonOf(object, type, instance).visible_pixels ==
            doctest::Approx(smallest.at(mask.name)).epsilon(0.02));
    }
  }
}

PartImport ImportPascal(const std::string& stem, const std::string& category,
                        const std::string& map_name) {
  const CategorySpec spec = LoadCategorySpec(category);
  const ImportMap map = LoadImportMap(map_name, PartDataset::kPascalPart, spec);
  return ImportParts(RealImport("pascal_part/" + stem + ".mat"), PartDataset::kPascalPart, spec,
                     map, PartImportOptions());
}

// A folder of chair masks, with the default map (part names are the chair's types).
PartImport ImportChairFolder(const std::string& folder) {
  const CategorySpec spec = LoadCategorySpec("chair");
  return ImportParts(folder, PartDataset::kMasks, spec,
                     LoadImportMap("", PartDataset::kMasks, spec), PartImportOptions());
}

TEST_CASE("the default import options are valid, and the bounds are checked") {
  std::string why;
  CHECK(PartImportOptions().IsValid(&why));
  PartImportOptions options;
  options.tolerance_px = -0.5;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "tolerance_px must be in [0, 50]");
  options = PartImportOptions();
  options.min_mask_pixels = 0;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "min_mask_pixels must be at least 1");
}

TEST_CASE(
    "Pascal-Part's aeroplane is a toy plane: fuselage, wings and tail, the 1-pixel tail dropped") {
  const std::string mat = RealImport("pascal_part/2010_002065.mat");
  const PartImport import = ImportPascal("2010_002065", "toy_plane", "");
  REQUIRE(import.objects.size() == 1);
  const ImportedObject& plane = import.objects[0];
  CHECK(plane.file_name == "2010_002065_aeroplane_1.json");
  CHECK(import.photo_path == RealImport("pascal_part/2010_002065.jpg"));
  CHECK(plane.document.image_path == "2010_002065.jpg");
  CHECK(plane.document.image_width == 500);
  CHECK(plane.document.image_height == 333);
  // Largest first: LabelMe paints the later (smaller) ones over it.
  CHECK(Labels(plane) == Strings{"fuselage#1", "wing#2", "tail#1", "wing#1"});
  const auto masks = testing::PascalPartMasks(mat, 1);
  CheckArea(plane, "fuselage", 1, testing::PascalPartPixels(masks, "body"));
  CheckArea(plane, "wing", 1, testing::PascalPartPixels(masks, "lwing"));
  CheckArea(plane, "wing", 2, testing::PascalPartPixels(masks, "rwing"));
  CheckArea(plane, "tail", 1, testing::PascalPartPixels(masks, "stern"));
  CHECK(PolygonOf(plane, "tail", 1).parts == Strings{"stern"});
  CHECK(testing::PascalPartPixels(masks, "tail") == 1);
  CHECK(plane.warnings ==
        Strings{mat + ": anno.objects(1).parts(12): part 'tail': 1 pixel (fewer than 4); dropped"});
  CHECK(import.warnings.empty());
  REQUIRE(plane.document.shapes.size() == 4);
  CHECK(plane.document.shapes[0].label == "fuselage");
  CHECK(plane.document.shapes[0].shape_type == "polygon");
  CHECK(plane.document.shapes[0].group_id == 1);
  CHECK(plane.document.shapes[0].extra["description"] == "pascal-part: body");
}

TEST_CASE("Pascal-Part's car: faces, door, wheels, windows and plate, and not the person") {
  const std::string mat = RealImport("pascal_part/2008_000939.mat");
  const PartImport import =
      ImportPascal("2008_000939", ImportData("car.json"), ImportData("pascal-part_car.json"));
  REQUIRE(import.objects.size() == 1);  // object 1 is a person
  const ImportedObject& car = import.objects[0];
  CHECK(car.file_name == "2008_000939_car_1.json");
  CHECK(Labels(car) == Strings{"backside#1", "rightside#1", "door#1", "window#1", "window#2",
                               "wheel#2", "wheel#1", "plate#1"});
  CheckEveryPart(mat, 2, car, /*visible=*/true);
  // The backside's window and plate lie on it: painted after it, they hide 5400 of its pixels.
  const ImportedPolygon& backside = PolygonOf(car, "backside", 1);
  CHECK(backside.area_pixels - backside.visible_pixels > 5300);
  CHECK(car.warnings.empty());
}

TEST_CASE("2010_003057: one file per car, the four of them in file order, and the bus alone") {
  const std::string mat = RealImport("pascal_part/2010_003057.mat");
  const PartImport cars =
      ImportPascal("2010_003057", ImportData("car.json"), ImportData("pascal-part_car.json"));
  REQUIRE(cars.objects.size() == 4);
  const std::vector<size_t> polygons = {6, 7, 9, 4};
  for (int k = 0; k < 4; ++k) {
    const ImportedObject& car = cars.objects[k];
    CHECK(car.file_name == "2010_003057_car_" + std::to_string(k + 1) + ".json");
    CHECK(car.polygons.size() == polygons[k]);
    CheckEveryPart(mat, k + 1, car);
  }
  CHECK(Labels(cars.objects[3]) == Strings{"rightside#1", "wheel#1", "window#1", "mirror#1"});

  const PartImport bus =
      ImportPascal("2010_003057", ImportData("bus.json"), ImportData("pascal-part_bus.json"));
  REQUIRE(bus.objects.size() == 1);
  CHECK(bus.objects[0].file_name == "2010_003057_bus_1.json");
  CHECK(Labels(bus.objects[0]) == Strings{"frontside#1", "window#1", "plate#1", "mirror#2",
                                          "mirror#1", "headlight#1", "headlight#2", "wheel#2",
                                          "wheel#1"});
  CheckEveryPart(mat, 5, bus.objects[0]);
}

TEST_CASE("ADE20K: the car's parts are the _parts_N.png regions their polygons overlap") {
  const std::string json = RealImport("ade20k/ADE_train_00016869.json");
  const std::string level1 = RealImport("ade20k/ADE_train_00016869_parts_1.png");
  const std::string level2 = RealImport("ade20k/ADE_train_00016869_parts_2.png");
  const CategorySpec spec = LoadCategorySpec(ImportData("car.json"));
  const ImportMap map = LoadImportMap(ImportData("ade20k_car.json"), PartDataset::kAde20k, spec);
  const PartImport import = ImportParts(json, PartDataset::kAde20k, spec, map, PartImportOptions());
  REQUIRE(import.objects.size() == 1);  // of 11 cars, object 4 alone has parts
  const ImportedObject& car = import.objects[0];
  CHECK(car.file_name == "ADE_train_00016869_car_1.json");
  CHECK(car.document.image_width == 2048);
  CHECK(car.document.image_height == 1536);
  CHECK(Labels(car) == Strings{"door#1", "wheel#1", "wheel#2", "window#1", "window#2", "bumper#1",
                               "taillight#1", "headlight#1", "mirror#1"});
  // class = R / 10 * 256 + G is the JSON's name_ndx: door 774 = 3 * 256 + 6, wheel 3035,
  // window 3050, bumper 320, taillight 2700, headlight 1213, mirror 1564; B the instance.
  CheckArea(car, "door", 1, testing::ColourPixels(level1, 30, 6, 164));
  CheckArea(car, "wheel", 1, testing::ColourPixels(level1, 110, 219, 128));
  CheckArea(car, "wheel", 2, testing::ColourPixels(level1, 110, 219, 146));
  CheckArea(car, "window", 1, testing::ColourPixels(level2, 110, 234, 153));  // the door's
  CheckArea(car, "window", 2, testing::ColourPixels(level1, 110, 234, 200));
  CheckArea(car, "bumper", 1, testing::ColourPixels(level1, 10, 64, 237));
  CheckArea(car, "taillight", 1, testing::ColourPixels(level1, 100, 140, 182));
  CheckArea(car, "headlight", 1, testing::ColourPixels(level1, 40, 189, 219));
  CheckArea(car, "mirror", 1, testing::ColourPixels(level2, 60, 28, 255));
  // The door's window (level 2) and mirror lie on the door (level 1) and hide it there.
  const ImportedPolygon& door = PolygonOf(car, "door", 1);
  CHECK(door.area_pixels - door.visible_pixels ==
        doctest::Approx(PolygonOf(car, "window", 1).area_pixels +
                        PolygonOf(car, "mirror", 1).area_pixels)
            .epsilon(0.02));
  REQUIRE(import.warnings.size() == 1);
  CHECK(import.warnings[0].rfind(json + ": annotation.object[10], annotation.object[11], ", 0) ==
        0);
  CHECK(import.warnings[0].find(": 10 'car' objects without parts to import; skipped") !=
        std::string::npos);
}

TEST_CASE("a folder of masks: holes filled, the largest piece kept, a 2-pixel mask dropped") {
  const std::string folder = ImportData("chair_masks");
  const PartImport import = ImportChairFolder(folder);
  REQUIRE(import.objects.size() == 1);
  const ImportedObject& chair = import.objects[0];
  CHECK(chair.file_name == "chair_masks_chair_1.json");
  CHECK(chair.document.image_path == "photo.jpg");
  CHECK(Labels(chair) == Strings{"back#1", "seat#1", "front_leg#1", "front_leg#2", "back_leg#1"});
  // back.png: 36 x 25 with a 20 x 10 hole (700 pixels), which its polygon covers.
  CHECK(testing::ColourPixels(folder + "/back.png", 255, 255, 255) == 700);
  CheckArea(chair, "back", 1, 36 * 25);
  CheckArea(chair, "seat", 1, testing::ColourPixels(folder + "/seat.png", 255, 255, 255));
  CheckArea(chair, "front_leg", 1,
            testing::ColourPixels(folder + "/front_leg_1.png", 255, 255, 255));
  CheckArea(chair, "front_leg", 2,
            testing::ColourPixels(folder + "/front_leg_2.png", 255, 255, 255));
  // back_leg_1.png: a 3 x 15 leg and a stray 2 x 2 square apart.
  CHECK(testing::ColourPixels(folder + "/back_leg_1.png", 255, 255, 255) == 49);
  CheckArea(chair, "back_leg", 1, 45);
  // The seat's top two rows overlap the back's bottom two: the smaller seat is on top.
  CHECK(PolygonOf(chair, "back", 1).visible_pixels == 36 * 25 - 36 * 2);
  CHECK(PolygonOf(chair, "seat", 1).visible_pixels == 400);
  CHECK(chair.warnings ==
        Strings{folder + ": arm_1.png: part 'arm_1': 2 pixels (fewer than 4); dropped",
                folder + ": back_leg#1 (back_leg_1): 2 pieces; kept the largest, dropped 4 of 49 "
                         "pixels"});
}

TEST_CASE("a folder with a label image: each label its part, the photo photo.png") {
  const std::string folder = ImportData("chair_labels");
  const PartImport import = ImportChairFolder(folder);
  REQUIRE(import.objects.size() == 1);
  const ImportedObject& chair = import.objects[0];
  CHECK(chair.document.image_path == "photo.png");
  CHECK(Labels(chair) == Strings{"back#1", "seat#1", "front_leg#1", "front_leg#2"});
  const std::string labels = folder + "/labels.png";
  CheckArea(chair, "seat", 1, testing::ColourPixels(labels, 1, 1, 1));
  CheckArea(chair, "back", 1, testing::ColourPixels(labels, 2, 2, 2));
  CheckArea(chair, "front_leg", 1, testing::ColourPixels(labels, 3, 3, 3));
  CheckArea(chair, "front_leg", 2, testing::ColourPixels(labels, 4, 4, 4));
  CHECK(chair.warnings.empty());
}

}  // namespace
}  // namespace viewaware
