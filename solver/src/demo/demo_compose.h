// Private: the demo's compose cases (issue 10, item 9). For each category, several specs
// `composites/<case>.spec.json` that swap one or two component types of a base image for
// those of other images of the category (other viewpoints), and their true composites: the generator's own 3D parts, assembled onto the base model and rendered with
// the base camera (`<case>.truth.png`, RGBA; `<case>.truth.labels.png`, one grey level per
// component, listed in the spec's "truth" field, with the base-source viewing angle per type
// in "truth.view_angle_deg").
//
// Attachment rule: an imported part keeps its own size and shape and takes the place of the
// base part it replaces, centred on it in x and y, and in z its face towards the part it
// attaches to (through the category's slots, on the way to the base type) where the
// replaced part's was, moved with that part when it is imported too. Its texture stays its
// own. Truth images use a fixed light (the base image's sampled light is not reproduced), so
// a pixel error against them measures shading too.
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
