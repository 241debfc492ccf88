// The `viewaware` binary end to end: exit codes, one-line errors, --json on stdout only.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "test_util.h"
#include "workbench/cli_run.h"
#include "viewaware/calibration.h"
#include "viewaware/category.h"
#include "viewaware/file_io.h"
#include "viewaware/proxies.h"
#include "viewaware/trace.h"

namespace viewaware {
namespace {

using testing::ProcessDir;
using testing::Run;
using testing::RunCli;

// The demo data is made once per test binary run.
const std::string& DemoDir() {
  static const std::string dir = [] {
    const std::string out = ProcessDir("cli_demo");
    const Run run = RunCli("demo --out " + out + " --category chair --count 2 --seed 3");
    REQUIRE_MESSAGE(run.exit_code == 0, run.err);
    return out;
  }();
  return dir;
}

TEST_CASE("demo writes images, annotations and truth, and prints a summary table") {
  const std::string out = ProcessDir("cli_demo_table");
  const Run run = RunCli("demo --out " + out + " --category cup --count 3");
  CHECK(run.exit_code == 0);
  CHECK(run.out.find("category") != std::string::npos);
  CHECK(run.out.find("cup") != std::string::npos);
  for (const char* suffix : {".png", ".json", ".truth.json"}) {
    CHECK(std::filesystem::exists(out + "/cup/cup_01" + suffix));
  }
  CHECK(std::filesystem::exists(out + "/cup/category.json"));
}

TEST_CASE("inspect --json prints exactly one JSON object on stdout") {
  const Run run = RunCli("inspect " + DemoDir() + "/chair/chair_01.json --json");
  CHECK(run.exit_code == 0);
  const nlohmann::json report = nlohmann::json::parse(run.out);  // throws on anything extra
  CHECK(report["category"] == "chair");
  CHECK(report["components"].size() >= 3);
  CHECK(report["edges"].size() >= 2);
  CHECK(report["frame"]["parallel"]["x"].size() >= 2);
}

TEST_CASE("inspect prints components, edges and the frame as text") {
  const Run run = RunCli("inspect " + DemoDir() + "/chair/chair_01.json");
  CHECK(run.exit_code == 0);
  CHECK(run.out.find("seat#1") != std::string::npos);
  CHECK(run.out.find("edges (") != std::string::npos);
  CHECK(run.out.find("frame: origin") != std::string::npos);
}

std::vector<std::string> Keys(const nlohmann::ordered_json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

const std::vector<std::string> kCameraKeys = {"focal", "euler_zyx", "translation", "width",
                                              "height"};
const std::vector<std::string> kSummaryKeys = {"termination", "message",    "iterations",
                                               "initial_cost", "final_cost", "time_s"};

TEST_CASE("calibrate --json gives f with its interval, --distortion undistorts, bad values are named") {
  const std::string chair = DemoDir() + "/chair/chair_01.json";
  const Run plain = RunCli("calibrate " + chair + " --json");
  REQUIRE(plain.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(plain.out);
  const double f = out["camera"]["focal"].get<double>();
  CHECK(out["focal_interval_68"][0].get<double>() < f);
  CHECK(out["focal_interval_68"][1].get<double>() > f);
  CHECK(out["focal_sigma"].get<double>() > 0.0);
  CHECK(out["distortion_corrected"] == false);
  CHECK(plain.err.find("annotation noise only") != std::string::npos);
  const Run lens = RunCli("calibrate " + chair + " --json --distortion=-0.05,0,0,0,0");
  REQUIRE(lens.exit_code == 0);
  const auto corrected = nlohmann::ordered_json::parse(lens.out);
  CHECK(corrected["distortion_corrected"] == true);
  CHECK(corrected["camera"]["distortion"][0].get<double>() == -0.05);
  CHECK(corrected["camera"]["focal"].get<double>() != doctest::Approx(f).epsilon(1e-6));
  const std::pair<const char*, const char*> bad[] = {
      {"1,2", "--distortion: expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got 2: 1,2"},
      {"0,x,0,0,0", "--distortion: coefficient 2 (k2) is not a finite number: 'x'"},
      {"0,0,0,0,inf", "--distortion: coefficient 5 (k3) is not a finite number: 'inf'"},
      {"0,0,0,0,0,0",
       "--distortion: expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got more: "
       "0,0,0,0,0,0"}};
  // Every command that calibrates, with the same message (compose calibrates its sources;
  // the spec is not read before the options are checked).
  for (const auto& [value, message] : bad) {
    for (const std::string& command :
         {"calibrate " + chair, "fit " + chair, "evaluate " + DemoDir(),
          "compose " + DemoDir() + "/no_such.spec.json --out " + DemoDir() + "/c.png"}) {
      const Run run = RunCli(command + " --distortion=" + value);
      INFO(command << value << ": " << run.err);
      CHECK(run.exit_code == 2);
      CHECK(run.err == std::string("viewaware: ") + message + "\n");
      CHECK(run.out.empty());
    }
  }
}

TEST_CASE("calibrate --json prints the documented keys in order, enums spelled as in traces") {
  const std::string trace = ProcessDir("cli_calibrate") + "/calibration.jsonl";
  const Run run =
      RunCli("calibrate " + DemoDir() + "/chair/chair_01.json --json --trace " + trace);
  CHECK(run.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(run.out);  // throws on anything extra
  CHECK(Keys(out) == std::vector<std::string>{"camera", "focal_source", "focal_determined",
                                              "focal_sigma", "focal_interval_68",
                                              "distortion_corrected", "min_singular_value",
                                              "min_singular_value_no_prior", "residuals",
                                              "summary", "warnings"});
  CHECK(Keys(out["camera"]) == kCameraKeys);
  CHECK(Keys(out["summary"]) == kSummaryKeys);
  CHECK(Keys(out["residuals"]) ==
        std::vector<std::string>{"a1_equations", "a1_relative", "origin_px", "up_px", "axis_px",
                                 "line_rms_px", "circle_rms_px", "rms_px"});
  CHECK(out["summary"]["termination"] == "CONVERGENCE");
  FocalSource source = FocalSource::kFixed;
  CHECK(FocalSourceFromString(out["focal_source"].get<std::string>(), &source));
  CHECK(HasCue(source, FocalSource::kVanishingPoints));
  // The trace's last line is the same summary, in the same spelling.
  const std::vector<Trace> traces = ReadTraces(trace);
  REQUIRE(traces.size() == 1);
  CHECK(traces[0].summary.termination == Termination::kConvergence);
  CHECK(traces[0].summary.iterations == out["summary"]["iterations"].get<int>());
}

TEST_CASE("fit --json prints the camera, cuboids and summary with their documented keys") {
  const Run run = RunCli("fit " + DemoDir() + "/chair/chair_01.json --json");
  CHECK(run.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(run.out);
  CHECK(Keys(out) == std::vector<std::string>{"camera", "category", "cuboids", "energies",
                                              "file", "focal_interval_68", "focal_sigma",
                                              "focal_source", "summary"});
  CHECK(Keys(out["camera"]) ==
        std::vector<std::string>{"euler_zyx", "focal", "height", "translation", "width"});
  CHECK(Keys(out["summary"]) ==
        std::vector<std::string>{"final_cost", "initial_cost", "iterations", "message",
                                 "residual_blocks", "termination", "time_s", "usable"});
  CHECK(out["summary"]["usable"] == true);
  REQUIRE(out["cuboids"].size() >= 3);
  for (const auto& cuboid : out["cuboids"]) {
    InitMethod method = InitMethod::kGiven;
    CHECK(InitMethodFromString(cuboid["init_method"].get<std::string>(), &method));
    CHECK(method != InitMethod::kGiven);
  }
}

TEST_CASE("fit --json says which solid each cuboid is the bounding box of") {
  // The lamp spec lets a shade and a base be upright cylinders; the pole is thin: a box.
  const std::string dir = ProcessDir("cli_fit_lamp");
  const Run demo = RunCli("demo --out " + dir + " --category lamp --count 1 --seed 3");
  REQUIRE_MESSAGE(demo.exit_code == 0, demo.err);
  const Run run = RunCli("fit " + dir + "/lamp/lamp_01.json --json");
  REQUIRE(run.exit_code == 0);
  const auto out = nlohmann::ordered_json::parse(run.out);
  std::map<std::string, std::string> shapes;
  for (const auto& cuboid : out["cuboids"]) {
    ProxyShape shape = ProxyShape::kBox;
    CHECK(ProxyShapeFromString(cuboid["shape"].get<std::string>(), &shape));
    CHECK(cuboid["taper"].get<double>() > 0.0);
    shapes[cuboid["component"].get<std::string>()] = cuboid["shape"].get<std::string>();
  }
  CHECK(shapes["shade#1"] == "cylinder_z");
  CHECK(shapes["pole#1"] == "box");
  const Run text = RunCli("fit " + dir + "/lamp/lamp_01.json");
  const size_t row = text.out.find("\nshade#1 ");
  REQUIRE(row != std::string::npos);
  const std::string line = text.out.substr(row + 1, text.out.find('\n', row + 1) - row - 1);
  CHECK(line.find(" cylinder_z ") != std::string::npos);
}

TEST_CASE("bad input exits with code 2 and a one-line message naming file and field") {
  const std::string dir = ProcessDir("cli_bad");
  WriteFileAtomically(dir + "/broken.json", "{\"shapes\": [");
  Run run = RunCli("inspect " + dir + "/broken.json");
  CHECK(run.exit_code == 2);
  CHECK(run.err.rfind("error: " + dir + "/broken.json: malformed JSON: parse error", 0) == 0);
  CHECK(run.err.find('\n') == run.err.size() - 1);
  CHECK(run.out.empty());

  run = RunCli("inspect " + dir + "/absent.json");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/absent.json: no such file\n");

  WriteFileAtomically(dir + "/no_image.json",
                      R"({"shapes": [], "imagePath": "gone.png", "imageWidth": 10,
                          "imageHeight": 10})");
  run = RunCli("inspect " + dir + "/no_image.json --category chair");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: " + dir + "/no_image.json: imagePath: image 'gone.png': no such file\n");

  run = RunCli("inspect " + DemoDir() + "/chair/chair_01.json --category sofa");
  CHECK(run.exit_code == 2);
  CHECK(run.err.rfind("error: sofa: category: neither a built-in category", 0) == 0);
}

// A copy of the demo's first chair in a fresh folder, edited by `edit` (its JSON), its image
// beside it; with the demo's category.json too when `with_category`.
std::string EditedChair(const std::string& name, bool with_category,
                        const std::function<void(nlohmann::ordered_json*)>& edit) {
  const std::string dir = ProcessDir(name);
  const std::string chair = DemoDir() + "/chair/chair_01";
  std::filesystem::copy_file(chair + ".png", dir + "/chair_01.png");
  if (with_category) {
    std::filesystem::copy_file(DemoDir() + "/chair/category.json", dir + "/category.json");
  }
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(ReadFileToString(chair + ".json"));
  edit(&doc);
  WriteFileAtomically(dir + "/chair.json", doc.dump());
  return dir + "/chair.json";
}

// The first polygon of the document: its index and label.
std::pair<int, std::string> FirstPolygon(const nlohmann::ordered_json& doc) {
  for (size_t i = 0; i < doc["shapes"].size(); ++i) {
    if (doc["shapes"][i]["shape_type"] == "polygon") {
      return {static_cast<int>(i), doc["shapes"][i]["label"].get<std::string>()};
    }
  }
  return {-1, ""};
}

// Every command that reads an annotation, with and without a category.json beside it.
void CheckEveryCommandSays(const std::string& name,
                           const std::function<void(nlohmann::ordered_json*)>& edit,
                           const std::function<std::string(const std::string& file,
                                                           const nlohmann::ordered_json& doc)>&
                               message) {
  for (const bool with_category : {true, false}) {
    nlohmann::ordered_json edited;
    const std::string file = EditedChair(name + (with_category ? "_cat" : ""), with_category,
                                         [&](nlohmann::ordered_json* doc) {
                                           edit(doc);
                                           edited = *doc;
                                         });
    const std::string expected = "error: " + message(file, edited) + "\n";
    for (const char* command : {"inspect", "calibrate", "fit"}) {
      const std::string category = with_category ? "" : " --category chair";
      for (const std::string& extra : {category, category + " --json"}) {
        CAPTURE(command);
        CAPTURE(extra);
        const Run run = RunCli(std::string(command) + " " + file + extra);
        CHECK(run.exit_code == 2);
        CHECK(run.err == expected);
        CHECK(run.out.empty());
      }
    }
  }
}

TEST_CASE("every command rejects an image whose size the annotation misstates, in one message") {
  CheckEveryCommandSays(
      "cli_size",
      [](nlohmann::ordered_json* doc) {
        (*doc)["imageWidth"] = 9999;
        (*doc)["imageHeight"] = 7;
      },
      [](const std::string& file, const nlohmann::ordered_json&) {
        const Run original = RunCli("inspect " + DemoDir() + "/chair/chair_01.json --json");
        const nlohmann::json report = nlohmann::json::parse(original.out);
        return file + ": imageWidth: the annotation says 9999x7 but the image is " +
               std::to_string(report["image"]["width"].get<int>()) + "x" +
               std::to_string(report["image"]["height"].get<int>());
      });
}

TEST_CASE("every command rejects absurd and non-finite coordinates at load, naming the point") {
  CheckEveryCommandSays(
      "cli_absurd",
      [](nlohmann::ordered_json* doc) {
        const int shape = FirstPolygon(*doc).first;
        (*doc)["shapes"][shape]["points"][1] = {1e308, 20};
      },
      [](const std::string& file, const nlohmann::ordered_json& doc) {
        const auto [shape, label] = FirstPolygon(doc);
        return file + ": shapes[" + std::to_string(shape) + "].points[1]: '" + label +
               "': (1e+308, 20) lies beyond 100 image widths of the " +
               std::to_string(doc["imageWidth"].get<int>()) + "x" +
               std::to_string(doc["imageHeight"].get<int>()) + " image";
      });
}

TEST_CASE("every command rejects a polygon of two points in the same words") {
  CheckEveryCommandSays(
      "cli_two_points",
      [](nlohmann::ordered_json* doc) {
        const int shape = FirstPolygon(*doc).first;
        auto& points = (*doc)["shapes"][shape]["points"];
        points = {points[0], points[1]};
      },
      [](const std::string& file, const nlohmann::ordered_json& doc) {
        const auto [shape, label] = FirstPolygon(doc);
        return file + ": shapes[" + std::to_string(shape) + "].points: polygon '" + label +
               "' needs at least 3 points, got 2";
      });
}

TEST_CASE("every command says a file without any frame shape has none, and what to do") {
  const auto is_frame = [](const nlohmann::ordered_json& shape) {
    const std::string label = shape["label"].get<std::string>();
    return label == "origin" || label == "up" || label.rfind("axis_", 0) == 0;
  };
  CheckEveryCommandSays(
      "cli_frameless",
      [&](nlohmann::ordered_json* doc) {
        auto& shapes = (*doc)["shapes"];
        shapes.erase(std::remove_if(shapes.begin(), shapes.end(), is_frame), shapes.end());
      },
      [](const std::string& file, const nlohmann::ordered_json&) {
        return file + ": no coordinate frame: add one in the workbench (origin, axes, up)";
      });
  // A frame with its up point alone missing still names it.
  CheckEveryCommandSays(
      "cli_no_up",
      [](nlohmann::ordered_json* doc) {
        auto& shapes = (*doc)["shapes"];
        shapes.erase(std::remove_if(shapes.begin(), shapes.end(),
                                    [](const auto& shape) { return shape["label"] == "up"; }),
                     shapes.end());
      },
      [](const std::string& file, const nlohmann::ordered_json&) {
        return file + ": shapes: no 'up' point: the coordinate frame is missing (DESIGN.md: "
                      "'origin' and 'up' points, 'axis_x|y|z' lines)";
      });
}

TEST_CASE("every command refuses a left-handed frame, saying which axis to flip") {
  CheckEveryCommandSays(
      "cli_left_handed",
      [](nlohmann::ordered_json* doc) {
        for (auto& shape : (*doc)["shapes"]) {
          if (shape["label"] != "axis_x") continue;
          auto& p = shape["points"];  // the end mirrored through the start
          p[1] = {2.0 * p[0][0].get<double>() - p[1][0].get<double>(),
                  2.0 * p[0][1].get<double>() - p[1][1].get<double>()};
        }
      },
      [](const std::string& file, const nlohmann::ordered_json&) {
        return file + ": axis_x: the coordinate frame is left-handed (seen from above, +y must be "
                      "counter-clockwise from +x, z up): flip axis_x (swap its two points; or flip "
                      "axis_y if it is +y that points the wrong way)";
      });
}

TEST_CASE("every command says that shapes is missing, and escapes a binary file's bytes") {
  CheckEveryCommandSays(
      "cli_no_shapes", [](nlohmann::ordered_json* doc) { doc->erase("shapes"); },
      [](const std::string& file, const nlohmann::ordered_json&) {
        return file + ": shapes: missing: a LabelMe annotation lists its polygons, points and "
                      "lines there";
      });
  const std::string png = DemoDir() + "/chair/chair_01.png";
  for (const char* command : {"inspect", "calibrate", "fit"}) {
    const Run run = RunCli(std::string(command) + " " + png);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "error: " + png +
                         ": not a LabelMe JSON file: binary data at byte 0 (the file starts "
                         "with '\\x89PNG  \\x1a ')\n");
  }
}

TEST_CASE("every command names a coordinate that no double holds, at load") {
  for (const char* number : {"1e400", "-1e999"}) {
    CAPTURE(number);
    int shape = -1;
    std::string label;
    const std::string file = EditedChair("cli_overflow", false, [&](nlohmann::ordered_json* doc) {
      std::tie(shape, label) = FirstPolygon(*doc);
      (*doc)["shapes"][shape]["points"][1][0] = "OVERFLOW";
    });
    std::string text = ReadFileToString(file);
    text.replace(text.find("\"OVERFLOW\""), 10, number);
    WriteFileAtomically(file, text);
    const std::string expected = "error: " + file + ": shapes[" + std::to_string(shape) +
                                 "].points[1]: '" + label +
                                 "': a coordinate is not a finite number (number overflow "
                                 "parsing '" + number + "')\n";
    for (const char* command : {"inspect", "calibrate", "fit"}) {
      CAPTURE(command);
      const Run run = RunCli(std::string(command) + " " + file + " --category chair --json");
      CHECK(run.exit_code == 2);
      CHECK(run.err == expected);
      CHECK(run.out.empty());
    }
  }
}

TEST_CASE("evaluate prints f's interval coverage only when the annotations carry noise") {
  // The demo without noise: the intervals have no width; the line says so instead.
  Run run = RunCli("evaluate " + DemoDir());
  REQUIRE(run.exit_code == 0);
  const std::string caveat = "focal interval coverage: not meaningful here: the annotations carry "
                             "no noise (median sigma_f ";
  const size_t at = run.out.find(caveat);
  REQUIRE(at != std::string::npos);
  const std::string line = run.out.substr(at, run.out.find('\n', at) - at);
  CHECK(line.size() > caveat.size());
  CHECK(line.substr(line.size() - 52) == "% of f); see it on noisy data, e.g. demo --noise 1.5");
  CHECK(run.out.find("68 % interval") == std::string::npos);
  CHECK(run.out.find("nan") == std::string::npos);
  run = RunCli("evaluate " + DemoDir() + " --json");
  REQUIRE(run.exit_code == 0);
  CHECK(nlohmann::json::parse(run.out)["overall"].contains("focal_coverage_68"));
  // With noise on the clicks: the coverage.
  const std::string noisy = ProcessDir("cli_noisy");
  REQUIRE(RunCli("demo --out " + noisy + " --category chair --count 2 --seed 3 --noise 1.5")
              .exit_code == 0);
  run = RunCli("evaluate " + noisy);
  REQUIRE(run.exit_code == 0);
  CHECK(run.out.find("focal interval coverage (true f inside): 68 % interval ") !=
        std::string::npos);
  CHECK(run.out.find("not meaningful") == std::string::npos);
}

TEST_CASE("--focal is a prior and --hold-focal holds it, in calibrate, fit and evaluate") {
  const std::string chair = DemoDir() + "/chair/chair_01.json";
  for (const char* command : {"calibrate", "fit"}) {
    CAPTURE(command);
    Run run = RunCli(std::string(command) + " " + chair + " --json --focal 700 --hold-focal");
    CHECK(run.exit_code == 0);
    nlohmann::json out = nlohmann::json::parse(run.out);
    CHECK(out["camera"]["focal"].get<double>() == 700.0);
    CHECK(out["focal_source"] == "fixed");
    // A prior: the annotation's parallel lines move f away from it.
    run = RunCli(std::string(command) + " " + chair + " --json --focal 700");
    CHECK(run.exit_code == 0);
    out = nlohmann::json::parse(run.out);
    CHECK(out["camera"]["focal"].get<double>() != doctest::Approx(700.0).epsilon(0.01));
    CHECK(out["focal_source"] != "fixed");
  }
  for (const std::string& command :
       {"calibrate " + chair, "fit " + chair, "evaluate " + DemoDir()}) {
    CAPTURE(command);
    for (const char* bad : {" --hold-focal", " --focal inf", " --focal nan", " --focal -3"}) {
      CAPTURE(bad);
      const Run run = RunCli(command + bad);
      CHECK(run.exit_code == 2);
      CHECK(run.err.find("focal") != std::string::npos);
      CHECK(run.err.find('\n') == run.err.size() - 1);
    }
  }
}

TEST_CASE("bad options and usage exit with code 2") {
  Run run = RunCli("demo --out " + ProcessDir("cli_bad_opts") + " --category sofa");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("category") != std::string::npos);
  run = RunCli("demo --out " + ProcessDir("cli_bad_opts") + " --noise -1");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("noise") != std::string::npos);
  run = RunCli("frobnicate");
  CHECK(run.exit_code == 2);
}

// ---- compose: bad specs (issue 10, "Bad input") ------------------------------------------
// Four chairs with compose cases and a cup, generated once; a broken chair whose up point
// lies on its origin (calibration fails) and a chair category without the back's slot.
const std::string& ComposeDir() {
  static const std::string dir = [] {
    const std::string out = ProcessDir("cli_compose");
    Run run = RunCli("demo --out " + out + " --category chair --count 4 --compose-cases");
    REQUIRE_MESSAGE(run.exit_code == 0, run.err);
    run = RunCli("demo --out " + out + " --category cup --count 1");
    REQUIRE_MESSAGE(run.exit_code == 0, run.err);
    WriteFileAtomically(out + "/chair/broken.json",
                        testing::WithUpOnOrigin(ReadFileToString(out + "/chair/chair_02.json"),
                                                "chair_02.png"));
    nlohmann::json chair = nlohmann::json::parse(CategorySpecToJson(LoadCategorySpec("chair")));
    nlohmann::json slots = nlohmann::json::array();
    for (const auto& slot : chair["slots"]) {
      if (slot.dump().find("\"back\"") == std::string::npos) slots.push_back(slot);
    }
    chair["slots"] = slots;
    WriteFileAtomically(out + "/chair/no_back_slot.category.json", chair.dump());
    return out;
  }();
  return dir;
}

TEST_CASE("compose: a bad spec exits 2 with one line naming the spec, the field and the reason, "
          "and writes nothing") {
  const std::string chair = ComposeDir() + "/chair/";
  struct Case {
    const char* name;
    std::string category, part, expected;  // expected: the whole line after "error: SPEC: "
    bool prefix_only;
  };
  const std::vector<Case> cases = {
      {"lacks", "chair", R"({"component": "back#2", "from": "chair_02.json"})",
       "parts[0].component: chair_02.json has no component \"back#2\" (it has: ", true},
      {"category", "chair", R"({"component": "back", "from": "../cup/cup_01.json"})",
       "parts[0].from: " + ComposeDir() + "/cup/cup_01.json is a cup, not a chair", false},
      {"missing", "chair", R"({"component": "back", "from": "nowhere.json"})",
       "parts[0].from: no such file: " + chair + "nowhere.json", false},
      {"noslot", "no_back_slot.category.json",
       R"({"component": "back", "from": "chair_02.json"})",
       "parts[0].component: back#1 from chair_02.json has no slot to connect to in the "
       "composite",
       false},
      {"calibrate", "chair", R"({"component": "back", "from": "broken.json"})",
       "parts[0].from: " + chair + "broken.json: ", true},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string spec = chair + c.name + ".spec.json";
    WriteFileAtomically(spec, R"({"category": ")" + c.category +
                                  R"(", "base": "chair_01.json", "parts": [)" + c.part + "]}");
    const std::string out = ProcessDir(std::string("cli_compose_out_") + c.name);
    const Run run = RunCli("compose " + spec + " --out " + out + "/c.png --json --trace " + out +
                           "/t.jsonl");
    CHECK(run.exit_code == 2);
    const std::string head = "error: " + spec + ": " + c.expected;
    if (c.prefix_only) {
      CHECK(run.err.rfind(head, 0) == 0);
    } else {
      CHECK(run.err == head + "\n");
    }
    CHECK(run.err.find('\n') == run.err.size() - 1);  // one line
    CHECK(run.out.empty());
    CHECK(std::filesystem::is_empty(out));  // no composite, labels, JSON, trace or temporary
  }
}

TEST_CASE("compose writes the composite, labels and JSON with the colour step's outputs") {
  const std::string out = ProcessDir("cli_compose_ok");
  const std::string spec = ComposeDir() + "/chair/composites/case_01.spec.json";
  Run run = RunCli("compose " + spec + " --out " + out + "/c.png --json");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  CHECK(doc["mode"] == "view_aware");
  const nlohmann::json& color = doc["color"];
  CHECK(color["model"] == "hue_templates");
  CHECK(color["themes"].size() == 4);               // one per chair of the folder
  CHECK(color["themes"][0]["colors"].size() == 5);  // 5-colour themes
  CHECK(color["palette"]["colors"].size() == 20);   // 4 x 5 theme colours, fewer than 40
  CHECK(color["shifted_palette"]["colors"].size() == 20);
  for (const auto& choice : color["choices"]) {
    // The seat (the base type) keeps its colour; every other type takes a palette colour.
    CHECK((choice["palette_index"].get<int>() < 0) == (choice["type"] == "seat"));
  }
  CHECK(std::filesystem::exists(out + "/c.labels.png"));
  CHECK(std::filesystem::exists(out + "/c.json"));
  // --no-colour: no colour step.
  run = RunCli("compose " + spec + " --out " + out + "/n.png --json --no-colour");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  CHECK(nlohmann::json::parse(run.out)["color"] == false);
}

TEST_CASE("compose and evaluate-compose --weights: a bad weight is one line and exit 2, nothing written") {
  const std::string out = ProcessDir("cli_compose_weights");
  const std::string spec = ComposeDir() + "/chair/composites/case_01.spec.json";
  Run run = RunCli("compose " + spec + " --out " + out + "/w.png --weights l=-1");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: --weights: l: must be >= 0, got -1\n");
  CHECK(!std::filesystem::exists(out + "/w.png"));
  run = RunCli("evaluate-compose " + ComposeDir() + " --weights q=1");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "error: --weights: unknown weight \"q=1\"; expected c=, s=, t=, l=\n");
  CHECK(run.out.empty());
}

TEST_CASE("compose --warp: moments by default, the paper's least squares on request, else exit 2") {
  const std::string out = ProcessDir("cli_compose_warp");
  const std::string spec = ComposeDir() + "/chair/composites/case_01.spec.json";
  auto affines = [](const nlohmann::json& doc) {
    std::map<std::string, nlohmann::json> by_name;
    for (const auto& c : doc["components"]) by_name[c["component"].get<std::string>()] = c["affine"];
    return by_name;
  };
  Run run = RunCli("compose " + spec + " --out " + out + "/m.png --json --no-colour");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json moments = nlohmann::json::parse(run.out);
  CHECK(moments["warp"] == "moments");
  // Each component's proxy says which solid it bounds: the base's seat, as `fit` says.
  const nlohmann::json spec_doc = nlohmann::json::parse(ReadFileToString(spec));
  const Run fit = RunCli("fit " + ComposeDir() + "/chair/composites/" + spec_doc["base"].get<std::string>() + " --json");
  REQUIRE_MESSAGE(fit.exit_code == 0, fit.err);
  std::string fitted_seat;
  const nlohmann::json fit_doc = nlohmann::json::parse(fit.out);
  for (const auto& c : fit_doc["cuboids"]) {
    if (c["component"] == "seat#1") fitted_seat = c["shape"].get<std::string>();
  }
  for (const auto& c : moments["components"]) {
    ProxyShape shape = ProxyShape::kBox;
    CHECK(ProxyShapeFromString(c["shape"].get<std::string>(), &shape));
    if (c["component"] == "seat#1") CHECK(c["shape"] == fitted_seat);
  }
  CHECK(!fitted_seat.empty());
  run = RunCli("compose " + spec + " --out " + out + "/l.png --json --no-colour --warp least-squares");
  REQUIRE_MESSAGE(run.exit_code == 0, run.err);
  const nlohmann::json least_squares = nlohmann::json::parse(run.out);
  CHECK(least_squares["warp"] == "least-squares");
  auto difference = [&](const std::string& name) {
    const nlohmann::json a = affines(moments)[name], b = affines(least_squares)[name];
    double d = 0.0;
    for (int r = 0; r < 2; ++r) {
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(a[r][k].get<double>() - b[r][k].get<double>()));
    }
    return d;
  };
  CHECK(difference("seat#1") < 1e-9);  // the base's own: the identity either way
  CHECK(difference("back#1") > 0.01);  // imported from another image
  run = RunCli("compose " + spec + " --out " + out + "/x.png --warp homography");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "viewaware: --warp: homography not in {moments,least-squares}\n");
  CHECK(!std::filesystem::exists(out + "/x.png"));
}

TEST_CASE("evaluate-compose reads the fit cache of a first run: nothing refitted, the same figures") {
  const std::string cache = ProcessDir("cli_evaluate_cache");
  const std::string command = "evaluate-compose " + ComposeDir() + " --json --cache-dir " + cache;
  const Run cold = RunCli(command);
  REQUIRE_MESSAGE(cold.exit_code == 0, cold.err);
  CHECK(cold.err.find("fit cache " + cache + ": 0 read, ") != std::string::npos);
  const Run warm = RunCli(command);
  REQUIRE_MESSAGE(warm.exit_code == 0, warm.err);
  CHECK(warm.err.find(" read, 0 written") != std::string::npos);
  CHECK(warm.err.find("fit cache " + cache + ": 0 read") == std::string::npos);
  const Run none = RunCli("evaluate-compose " + ComposeDir() + " --json --no-cache");
  REQUIRE_MESSAGE(none.exit_code == 0, none.err);
  CHECK(none.err.find("fit cache") == std::string::npos);
  // Every figure but the times.
  const auto figures = [](const std::string& out) {
    nlohmann::json doc = nlohmann::json::parse(out);
    for (const char* mode : {"view_aware", "direct"}) doc[mode].erase("time_s_median");
    for (auto& item : doc["per_case"]) {
      for (const char* mode : {"view_aware", "direct"}) item[mode].erase("time_s");
    }
    return doc;
  };
  CHECK(figures(warm.out) == figures(cold.out));
  CHECK(figures(none.out) == figures(cold.out));
}

TEST_CASE("evaluate-compose --per-case: a row per case whose figures are the JSON's") {
  const std::string cache = ProcessDir("cli_evaluate_per_case");
  const Run text = RunCli("evaluate-compose " + ComposeDir() + " --per-case --cache-dir " + cache);
  REQUIRE_MESSAGE(text.exit_code == 0, text.err);
  const Run json = RunCli("evaluate-compose " + ComposeDir() + " --json --cache-dir " + cache);
  REQUIRE_MESSAGE(json.exit_code == 0, json.err);
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  REQUIRE(doc["per_case"].size() >= 2);
  CHECK(text.out.rfind("case ", 0) == 0);
  int rows = 0;
  for (const auto& item : doc["per_case"]) {
    REQUIRE(!item.contains("error"));
    // .../<category>/composites/<case>.spec.json -> <category>_<case>
    const std::filesystem::path spec(item["spec"].get<std::string>());
    std::string stem = spec.filename().string();
    stem = stem.substr(0, stem.size() - std::string(".spec.json").size());
    const std::string name = spec.parent_path().parent_path().filename().string() + "_" + stem;
    const size_t at = text.out.find("\n" + name + " ");
    REQUIRE_MESSAGE(at != std::string::npos, name);
    double view_aware = 0, direct = 0, diff = 0;
    char worst[64] = {0};
    double worst_iou = 0;
    const std::string row = text.out.substr(at + 1 + name.size());
    REQUIRE(std::sscanf(row.c_str(), "%lf %lf %lf %63s %lf", &view_aware, &direct, &diff, worst,
                        &worst_iou) == 5);
    const double va = item["view_aware"]["iou"], di = item["direct"]["iou"];
    // Printed to 3 decimals: within half a unit of the last.
    CHECK(std::abs(view_aware - va) <= 5.01e-4);
    CHECK(std::abs(direct - di) <= 5.01e-4);
    CHECK(std::abs(diff - (va - di)) <= 5.01e-4);
    // The worst component is the smallest of the JSON's component IoUs.
    double smallest = 2.0;
    std::string smallest_name;
    for (const auto& [component, value] : item["view_aware"]["component_iou"].items()) {
      if (value.get<double>() < smallest) {
        smallest = value;
        smallest_name = component;
      }
    }
    CHECK(std::string(worst) == smallest_name);
    CHECK(std::abs(worst_iou - smallest) <= 5.01e-4);
    ++rows;
  }
  CHECK(rows == static_cast<int>(doc["per_case"].size()));
  CHECK(text.out.find("\nview_aware ") != std::string::npos);  // the medians follow
}

}  // namespace
}  // namespace viewaware
