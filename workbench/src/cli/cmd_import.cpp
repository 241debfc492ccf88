// viewaware import SRC --category NAME|SPEC.json --out DIR [--format pascal-part|ade20k|masks]
//                  [--map MAP.json] [--tolerance PX] [--json]
// Part annotations of a public dataset (a Pascal-Part .mat, an ADE20K image JSON, a folder of
// masks) as frameless LabelMe files in DIR, one per object of the category's class, with the
// photo and category.json (part_import.h says how). --json prints one object: {"source",
// "format", "category", "map", "out", "files": [{"file", "image", "polygons": [{"label",
// "instance", "area", "visible_area", "parts"}], "warnings"}], "written", "warnings"}; the
// areas are pixels. Exit 0 written, 2 bad input (nothing written).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/options.h"
#include <nlohmann/json.hpp>

#include "viewaware/category.h"
#include "viewaware/errors.h"
#include "viewaware/part_import.h"
#include "viewaware/scene.h"

namespace viewaware::cli {

namespace {

using json = nlohmann::ordered_json;

struct ImportArgs {
  std::string source, category, out, format, map;
  double tolerance = PartImportOptions().tolerance_px;
  bool json = false;
};

json FileJson(const std::string& path, const ImportedObject& object) {
  json polygons = json::array();
  for (const ImportedPolygon& polygon : object.polygons) {
    polygons.push_back({{"label", polygon.type},
                        {"instance", polygon.instance},
                        {"area", polygon.area_pixels},
                        {"visible_area", polygon.visible_pixels},
                        {"parts", polygon.parts}});
  }
  return {{"file", path},
          {"image", object.document.image_path},
          {"polygons", polygons},
          {"warnings", object.warnings}};
}

// One line per file on stderr: "DIR/x.json: 4 polygons: fuselage#1 16894 px, ...".
void ReportFile(const std::string& path, const ImportedObject& object) {
  std::string polygons;
  for (const ImportedPolygon& polygon : object.polygons) {
    polygons += (polygons.empty() ? "" : ", ") + polygon.type + "#" +
                std::to_string(polygon.instance) + " " + std::to_string(polygon.area_pixels) +
                " px";
  }
  std::fprintf(stderr, "%s: %zu polygon%s: %s\n", path.c_str(), object.polygons.size(),
               object.polygons.size() == 1 ? "" : "s", polygons.c_str());
}

int RunImport(const ImportArgs& args) {
  const CategorySpec spec = LoadCategorySpec(args.category);
  PartDataset dataset = PartDataset::kMasks;
  if (args.format.empty()) {
    dataset = PartDatasetOfSource(args.source);
  } else {
    PartDatasetFromString(args.format, &dataset);  // CLI11 checked the name
  }
  const ImportMap map = LoadImportMap(args.map, dataset, spec);
  PartImportOptions options;
  options.tolerance_px = args.tolerance;
  options.min_mask_pixels = SceneOptions().min_polygon_pixels;
  const PartImport import = ImportParts(args.source, dataset, spec, map, options);
  const std::vector<std::string> written = WritePartImport(import, args.category, spec, args.out);

  std::fprintf(
      stderr, "map: %s\n",
      map.origin.empty() ? "none (part names are the category's types)" : map.origin.c_str());
  json files = json::array(), warnings = import.warnings;
  for (const std::string& warning : import.warnings) {
    std::fprintf(stderr, "warning: %s\n", warning.c_str());
  }
  for (const ImportedObject& object : import.objects) {
    const std::string path = args.out + "/" + object.file_name;
    for (const std::string& warning : object.warnings) {
      std::fprintf(stderr, "warning: %s\n", warning.c_str());
    }
    ReportFile(path, object);
    files.push_back(FileJson(path, object));
  }
  std::fprintf(stderr,
               "wrote %zu files into %s; next: open each in the workbench and add its "
               "coordinate frame (origin, axes, up)\n",
               written.size(), args.out.c_str());
  if (args.json) {
    const json result = {
        {"source", args.source}, {"format", ToString(dataset)},
        {"category", spec.name}, {"map", map.origin.empty() ? json(nullptr) : json(map.origin)},
        {"out", args.out},       {"files", files},
        {"written", written},    {"warnings", warnings}};
    std::printf("%s\n", result.dump(2).c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterImport(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ImportArgs>();
  CLI::App* command = app.add_subcommand(
      "import", "part annotations of a public dataset as frameless LabelMe files");
  command
      ->add_option("source", args->source,
                   "a Pascal-Part .mat, an ADE20K image .json or a folder of masks")
      ->required();
  command->add_option("--category", args->category, "category name or spec file")->required();
  command->add_option("--out", args->out, "the folder to write into")->required();
  command
      ->add_option("--format", args->format,
                   "pascal-part, ade20k or masks (default: from the source: .mat, .json, folder)")
      ->check(CLI::IsMember({ToString(PartDataset::kPascalPart), ToString(PartDataset::kAde20k),
                             ToString(PartDataset::kMasks)}));
  command->add_option("--map", args->map,
                      "import map: a built-in name or a JSON file (default: the built-in "
                      "<format>_<category> when there is one)");
  command
      ->add_option("--tolerance", args->tolerance,
                   "Douglas-Peucker tolerance of the outlines, pixels (default 1)")
      ->check(FiniteNumberCheck([](double value) { return value >= 0.0 && value <= 50.0; },
                                "a tolerance in [0, 50] pixels", "PX"));
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback(
      [args, exit_code] { *exit_code = RunGuarded([&] { return RunImport(*args); }); });
}

}  // namespace viewaware::cli
