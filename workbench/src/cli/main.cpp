// viewaware: the command-line face of the solver library (DESIGN.md, "Command line").
#include <malloc.h>

#include <cstdio>

#include "cli/commands.h"
#include <CLI/CLI.hpp>

#include "viewaware/image_threads.h"

int main(int argc, char** argv) {
  // Every annotation allocates and frees image-sized buffers (the image, a mask and a visible
  // mask per component): served from the heap and reused, instead of fresh mmaps whose pages
  // fault in again for each one, `evaluate` of the demo takes half the time.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  // No OpenCV thread pool: a command's images are small, and starting it costs more.
  viewaware::SetImageThreads(0);
  CLI::App app{"viewaware: view-aware image object compositing (Chen et al. 2016)"};
  app.require_subcommand(1);
  int exit_code = viewaware::cli::kExitOk;
  viewaware::cli::RegisterDemo(app, &exit_code);
  viewaware::cli::RegisterImport(app, &exit_code);
  viewaware::cli::RegisterInspect(app, &exit_code);
  viewaware::cli::RegisterCalibrate(app, &exit_code);
  viewaware::cli::RegisterFit(app, &exit_code);
  viewaware::cli::RegisterEvaluate(app, &exit_code);
  viewaware::cli::RegisterCompose(app, &exit_code);
  viewaware::cli::RegisterEvaluateCompose(app, &exit_code);
  viewaware::cli::RegisterTrain(app, &exit_code);
  viewaware::cli::RegisterSynthesize(app, &exit_code);
  viewaware::cli::RegisterLines(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "viewaware: %s\n", e.what());
    return viewaware::cli::kExitBadInput;
  }
  return exit_code;
}
