// viewaware inspect FILE.json [--category NAME] [--json]
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/options.h"
#include "cli/report.h"
#include "viewaware/calibration.h"
#include "viewaware/scene.h"

namespace viewaware::cli {

void RegisterInspect(CLI::App& app, int* exit_code) {
  struct Args {
    std::string file, category;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "inspect", "Validate a LabelMe annotation; list its components, contact graph, warnings");
  command->add_option("file", args->file, "LabelMe JSON file")->required();
  AddCategoryOption(command, &args->category);
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback([args, exit_code] {
    *exit_code = RunGuarded([&] {
      // The file's own errors first, then its category, then its image (as every command).
      // The report gives the major colours (the pixels), not the masks.
      SceneOptions scene;
      scene.build_masks = false;
      const Annotation annotation = ReadAnnotation(args->file, args->category, true, scene);
      const ImageObject& object = *annotation.object;
      // The frame as calibration will check it: a degenerate or left-handed one is refused
      // here too.
      CalibrationOptions frame_check;
      frame_check.source = args->file;
      CheckCoordinateFrame(frame_check, object.frame, object.image.width, object.image.height, nullptr);
      const std::vector<std::string>& warnings = annotation.warnings;
      if (args->json) {
        std::printf("%s\n", ObjectReportJson(object, warnings).dump(2).c_str());
      } else {
        std::printf("%s", ObjectReportText(object, warnings).c_str());
      }
      return kExitOk;
    });
  });
}

}  // namespace viewaware::cli
