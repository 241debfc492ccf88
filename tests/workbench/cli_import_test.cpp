// `viewaware import` end to end: the files it writes, its --json, the frameless files every
// command then refuses in one message, and bad inputs (one line, exit 2, nothing written).
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "test_util.h"
#include "workbench/cli_run.h"
#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"

namespace viewaware {
namespace {

namespace fs = std::filesystem;
using testing::ProcessDir;
using testing::Run;
using testing::RunCli;
using testing::SourcePath;

std::string Real(const std::string& relative) {
  return SourcePath("tests/data/real/import/" + relative);
}
std::string Data(const std::string& relative) {
  return SourcePath("tests/data/import/" + relative);
}

// The files of a folder ("" when it does not exist), sorted.
std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST_CASE(
    "import writes a LabelMe file per object, the photo and category.json, and --json says so") {
  const std::string out = ProcessDir("cli_import_plane") + "/out";
  const std::string mat = Real("pascal_part/2010_002065.mat");
  const Run run = RunCli("import " + mat + " --category toy_plane --out " + out + " --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  CHECK(FilesIn(out) == std::vector<std::string>{"2010_002065.jpg", "2010_002065_aeroplane_1.json",
                                                 "category.json"});
  CHECK(ReadFileToString(out + "/category.json") == "{\"category\":\"toy_plane\"}\n");
  CHECK(ReadFileToString(out + "/2010_002065.jpg") ==
        ReadFileToString(Real("pascal_part/2010_002065.jpg")));

  const nlohmann::json report = nlohmann::json::parse(run.out);  // stdout: the JSON alone
  CHECK(report["format"] == "pascal-part");
  CHECK(report["category"] == "toy_plane");
  CHECK(report["map"] == "built-in map 'pascal-part_toy_plane'");
  CHECK(report["written"].size() == 3);
  REQUIRE(report["files"].size() == 1);
  const nlohmann::json& file = report["files"][0];
  CHECK(file["file"] == out + "/2010_002065_aeroplane_1.json");
  CHECK(file["image"] == "2010_002065.jpg");
  REQUIRE(file["polygons"].size() == 4);
  CHECK(file["polygons"][0]["label"] == "fuselage");
  CHECK(file["polygons"][0]["instance"] == 1);
  CHECK(file["polygons"][0]["area"].get<int>() == doctest::Approx(16894).epsilon(0.02));
  CHECK(file["polygons"][0]["parts"] == nlohmann::json::array({"body"}));
  REQUIRE(file["warnings"].size() == 1);
  CHECK(file["warnings"][0] ==
        mat + ": anno.objects(1).parts(12): part 'tail': 1 pixel (fewer than 4); dropped");
  CHECK(run.err.find("warning: " + mat + ": anno.objects(1).parts(12): part 'tail'") !=
        std::string::npos);
  CHECK(run.err.find("add its coordinate frame (origin, axes, up)") != std::string::npos);

  // The file reads as LabelMe: the polygons, the photo beside it, no frame.
  const LabelMeDocument document = ReadLabelMe(out + "/2010_002065_aeroplane_1.json");
  CHECK(document.image_path == "2010_002065.jpg");
  CHECK(document.image_width == 500);
  CHECK(document.shapes.size() == 4);
  CHECK(document.shapes[3].label == "wing");
  CHECK(document.shapes[3].group_id == 1);
}

TEST_CASE("every command refuses an imported file: it has no coordinate frame yet") {
  const std::string out = ProcessDir("cli_import_fit") + "/out";
  REQUIRE(
      RunCli("import " + Real("pascal_part/2010_002065.mat") + " --category toy_plane --out " + out)
          .exit_code == 0);
  const std::string file = out + "/2010_002065_aeroplane_1.json";
  for (const char* command : {"fit", "inspect", "calibrate"}) {
    CAPTURE(command);
    const Run run = RunCli(std::string(command) + " " + file);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "error: " + file +
                         ": no coordinate frame: add one in the workbench (origin, axes, up)\n");
    CHECK(run.out.empty());
  }
}

TEST_CASE("import: the four cars of a file, a file each, and the ADE20K car and a mask folder") {
  const std::string dir = ProcessDir("cli_import_many");
  Run run =
      RunCli("import " + Real("pascal_part/2010_003057.mat") + " --category " + Data("car.json") +
             " --map " + Data("pascal-part_car.json") + " --out " + dir + "/cars --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  nlohmann::json report = nlohmann::json::parse(run.out);
  REQUIRE(report["files"].size() == 4);
  for (int k = 0; k < 4; ++k) {
    CHECK(report["files"][k]["file"] ==
          dir + "/cars/2010_003057_car_" + std::to_string(k + 1) + ".json");
  }
  // A spec file as the category: category.json is its text.
  CHECK(ReadFileToString(dir + "/cars/category.json") == ReadFileToString(Data("car.json")));

  run = RunCli("import " + Real("ade20k/ADE_train_00016869.json") + " --category " +
               Data("car.json") + " --map " + Data("ade20k_car.json") + " --out " + dir +
               "/ade --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  report = nlohmann::json::parse(run.out);
  CHECK(report["format"] == "ade20k");
  REQUIRE(report["files"].size() == 1);
  CHECK(report["files"][0]["polygons"].size() == 9);
  CHECK(report["warnings"].size() == 1);

  run = RunCli("import " + Data("chair_masks") + " --category chair --out " + dir + "/chair");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  CHECK(FilesIn(dir + "/chair") ==
        std::vector<std::string>{"category.json", "chair_masks_chair_1.json", "photo.jpg"});
  CHECK(run.out.empty());
}

// `import ARGS` fails with exit 2 and exactly "error: MESSAGE\n", writing nothing into OUT.
void CheckRefused(const std::string& arguments, const std::string& out,
                  const std::string& message) {
  CAPTURE(arguments);
  const Run run = RunCli("import " + arguments + " --out " + out);
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + message + "\n");
  CHECK(run.out.empty());
  CHECK(FilesIn(out).empty());
}

TEST_CASE(
    "import: bad inputs are one line naming the file and the reason, exit 2, nothing written") {
  const std::string dir = ProcessDir("cli_import_bad");
  const std::string out = dir + "/out";
  const std::string mat = dir + "/plane.mat";
  fs::copy_file(Real("pascal_part/2010_002065.jpg"), dir + "/plane.jpg");
  const std::string bytes = ReadFileToString(Real("pascal_part/2010_002065.mat"));
  WriteFileAtomically(mat, bytes.substr(0, 5000));
  CheckRefused(mat + " --category toy_plane", out,
               mat + ": truncated: the variable at byte 128 needs " +
                   std::to_string(bytes.size() - 128) +
                   " bytes, the file ends 4872 bytes after it");

  fs::copy_file(Real("pascal_part/2010_002065.mat"), dir + "/lone.mat");
  CheckRefused(dir + "/lone.mat --category toy_plane", out,
               dir + "/lone.mat: photo: no photo 'lone.jpg' beside it");

  CheckRefused(Real("pascal_part/2008_000939.mat") + " --category " + Data("car.json"), out,
               Real("pascal_part/2008_000939.mat") +
                   ": anno.objects(2).parts(1): part 'bliplate' (class 'car') is not a type of "
                   "category 'car' and no --map maps or drops it");

  WriteFileAtomically(dir + "/broken_map.json", "{\"parts\": {\"body\": ");
  const Run broken = RunCli("import " + Real("pascal_part/2010_002065.mat") +
                            " --category toy_plane --map " + dir + "/broken_map.json --out " + out);
  CHECK(broken.exit_code == 2);
  CHECK(broken.err.rfind("error: " + dir + "/broken_map.json: malformed JSON: parse error", 0) ==
        0);
  CHECK(std::count(broken.err.begin(), broken.err.end(), '\n') == 1);
  CHECK(FilesIn(out).empty());

  const std::string masks = dir + "/masks";
  fs::create_directories(masks);
  fs::copy_file(Data("chair_masks/photo.jpg"), masks + "/photo.jpg");
  fs::copy_file(Data("chair_masks/seat.png"), masks + "/seat.png");
  WritePng(masks + "/back.png", Image(80, 61, 1, 255));
  CheckRefused(masks + " --category chair", out,
               masks + ": back.png: the mask is 80x61, the photo 80x60");

  // A folder whose category.json names another category.
  fs::create_directories(out);
  WriteFileAtomically(out + "/category.json", "{\"category\": \"chair\"}");
  const Run other = RunCli("import " + Real("pascal_part/2010_002065.mat") +
                           " --category toy_plane --out " + out);
  CHECK(other.exit_code == 2);
  CHECK(other.err == "error: " + out +
                         "/category.json: category: names 'chair', not 'toy_plane': import into "
                         "another folder\n");
  CHECK(FilesIn(out) == std::vector<std::string>{"category.json"});
}

TEST_CASE("import: --format overrides the guess, and a bad format or tolerance is a usage error") {
  const std::string out = ProcessDir("cli_import_usage") + "/out";
  const std::string mat = Real("pascal_part/2010_002065.mat");
  Run run = RunCli("import " + mat + " --category toy_plane --format ade20k --out " + out);
  CHECK(run.exit_code == 2);
  CHECK(run.err.rfind("error: " + mat + ": ", 0) == 0);
  run = RunCli("import " + mat + " --category toy_plane --format voc --out " + out);
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("--format") != std::string::npos);
  run = RunCli("import " + mat + " --category toy_plane --tolerance -1 --out " + out);
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("expected a tolerance in [0, 50] pixels, got -1") != std::string::npos);
  run = RunCli("import " + mat + " --category toy_plane --tolerance 0 --out " + out + " --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  // No simplification: the outline covers the masks' pixels exactly.
  CHECK(nlohmann::json::parse(run.out)["files"][0]["polygons"][0]["area"] == 16894);
  CHECK(FilesIn(out).size() == 3);
}

}  // namespace
}  // namespace viewaware
