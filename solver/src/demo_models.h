// Private: the procedural part models of the demo's five categories. Each builder draws a
// style per component type, sizes and materials from the random stream, and returns parts
// whose true boxes (DemoPart::Bounds) satisfy the category spec's constraints exactly:
// OnGround (min z = 0), GlobReflection (centre x = 0), Symmetry in yz (instance 2 is
// instance 1 mirrored, #1 at -x), On (a's min z = b's max z, footprints overlapping) and
// Side (a's side face in the plane of b's side face).
#pragma once

#include <string>
#include <vector>

#include "demo_mesh.h"
#include "demo_random.h"

namespace viewaware::internal {

// The categories the generator knows, in the order of Table 2.
const std::vector<std::string>& DemoCategoryNames();

// Builds one object of `category` (one of DemoCategoryNames()).
DemoObject BuildDemoObject(const std::string& category, DemoRandom* random);

}  // namespace viewaware::internal
