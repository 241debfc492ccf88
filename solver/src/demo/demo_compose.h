// Private: the demo's compose cases (issue 10, item 9). For each category, several specs
// `composites/<case>.spec.json` that swap one or two component types of a base image for
// those of other images of the category (other viewpoints), and their true composites:
// the generator's own 3D parts, assembled onto the base model and rendered with the base
// camera (`<case>.truth.png`, RGBA; `<case>.truth.labels.png`, one grey level per component,
// listed in the spec's "truth" field).
//
// Attachment rule (the generator's): an imported part takes the place of the base part it
// replaces, i.e. its mesh is scaled per axis and translated so that its true box becomes
// that part's true box. Its shape, proportions within the box and texture stay its own.
// Truth images use a fixed light (the base image's sampled light is not reproduced), so a
// pixel error against them measures shading too.
#pragma once

#include <string>
#include <vector>

#include "viewaware/demo.h"

namespace viewaware::internal {

// Compose cases per category (fewer when the category has too few images).
constexpr int kDemoComposeCases = 3;

// Writes folder/composites/ for the images of `category` among `written` (already on disk
// in `folder`). Returns the number of cases written.
int WriteDemoComposeCases(const DemoOptions& options, const std::string& category,
                          const std::string& folder, const std::vector<DemoFileSummary>& written);

}  // namespace viewaware::internal
