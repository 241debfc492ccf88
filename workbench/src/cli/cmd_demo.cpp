// viewaware demo --out DIR [--category NAME|all] [--count N] [--seed S] [--noise PX]
//                [--no-parallel-lines] [--no-circles] [--no-inspect] [--json]
// Generates the built-in demo dataset, then loads every file it wrote as an image object
// (what `inspect` does) and prints a summary table per category.
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/progress.h"
#include "cli/report.h"
#include "viewaware/demo.h"
#include "viewaware/errors.h"
#include "viewaware/scene.h"

namespace viewaware::cli {

namespace {

struct DemoArgs {
  DemoOptions options;
  std::string out;
  bool no_parallel = false;
  bool no_circles = false;
  bool compose_cases = false;
  bool no_inspect = false;
  bool json = false;
};

int RunDemo(const DemoArgs& args) {
  DemoOptions options = args.options;
  options.parallel_lines = !args.no_parallel;
  options.circle_arcs = !args.no_circles;
  options.compose_cases = args.compose_cases;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("viewaware demo", "options", why);

  std::vector<DemoFileSummary> files;
  {
    bool cancelled = false;
    std::unique_ptr<ProgressBar> counted;
    files = GenerateDemoDataset(options, args.out, [&](int done, int total) {
      if (!counted) counted = std::make_unique<ProgressBar>("generating", total);
      cancelled = !counted->Update(done);
      return !cancelled;
    });
    if (cancelled) return kExitUnusable;
  }
  std::fprintf(stderr, "wrote %zu images to %s\n", files.size(), args.out.c_str());

  nlohmann::ordered_json result = {{"out", args.out}, {"images", files.size()}};
  if (!args.no_inspect) {
    std::map<std::string, CategoryTally> tallies;
    std::map<std::string, CategorySpec> specs;
    ProgressBar bar("inspecting", static_cast<int>(files.size()));
    int done = 0;
    for (const DemoFileSummary& file : files) {
      CategoryTally& tally = tallies[file.category];
      tally.category = file.category;
      if (!specs.count(file.category)) specs[file.category] = LoadCategorySpec(file.category);
      const std::string path = args.out + "/" + file.category + "/" + file.stem + ".json";
      std::vector<std::string> warnings;
      try {
        const ImageObject object =
            LoadImageObject(path, specs[file.category], SceneOptions(), &warnings);
        AddToTally(object, static_cast<int>(warnings.size()), &tally);
      } catch (const InputError& e) {
        ++tally.failed;
        std::fprintf(stderr, "error: %s\n", e.what());
      }
      if (!bar.Update(++done, file.stem)) return kExitUnusable;
    }
    std::vector<CategoryTally> table;
    for (auto& [name, tally] : tallies) table.push_back(tally);
    if (args.json) {
      result["categories"] = TallyJson(table);
    } else {
      std::printf("\n%s", TallyTable(table).c_str());
    }
    for (const CategoryTally& t : table) {
      if (t.failed) return kExitUnusable;
    }
  }
  if (args.json) std::printf("%s\n", result.dump(2).c_str());
  return kExitOk;
}

}  // namespace

void RegisterDemo(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* command = app.add_subcommand(
      "demo", "Generate the built-in demo dataset (PNG + LabelMe + truth) and summarise it");
  command->add_option("--out", args->out, "output folder")->required();
  command->add_option("--category", args->options.category,
                      "chair, cup, lamp, robot, toy_plane or all")
      ->capture_default_str();
  command->add_option("--count", args->options.count,
                      "images per category (0 = the sizes of the paper's Table 2)")
      ->capture_default_str();
  command->add_option("--seed", args->options.seed, "random seed")->capture_default_str();
  command->add_option("--noise", args->options.noise_px,
                      "std. dev. of noise on the frame annotations, pixels")
      ->capture_default_str();
  command->add_flag("--no-parallel-lines", args->no_parallel,
                    "write no parallel_x|y|z annotations");
  command->add_flag("--compose-cases", args->compose_cases,
                    "also write compose cases and their true composites (composites/)");
  command->add_flag("--no-circles", args->no_circles,
                    "write no circle_x|y|z annotations (rim arcs)");
  command->add_flag("--no-inspect", args->no_inspect, "skip loading and summarising the files");
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback([args, exit_code] { *exit_code = RunGuarded([&] { return RunDemo(*args); }); });
}

}  // namespace viewaware::cli
