// Private: the procedural part models of the demo's five categories. Each builder draws a
// style per component type, sizes and materials from the random stream, and returns parts
// whose true boxes (DemoPart::Bounds) satisfy the category spec's constraints exactly:
// OnGround (min z = 0), GlobReflection (centre x = 0), Symmetry in yz (instance 2 is
// instance 1 mirrored, #1 at -x), On (a's min z = b's max z, footprints overlapping) and
// Side (a's side face in the plane of b's side face).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "demo/demo_mesh.h"
#include "demo/demo_random.h"

namespace viewaware::internal {

// The categories the generator knows, in the order of Table 2.
const std::vector<std::string>& DemoCategoryNames();

// Which optional components an image gets (legs or a pedestal, arms, a lid, ...) is decided by
// two numbers in [0, 1) per image, stratified over the image index (Weyl sequences with a
// seed-dependent phase), so that any run of images has close to the component counts of
// Table 2 rather than the luck of independent coin flips.
// The family (the structure style R) is read off a third, `family`: the same Weyl sequence
// measured from image 1, which every seed puts at 0.01, so the first images of every
// dataset are of the same families (the first three chairs are dining chairs: the tour and
// the compose cases take their backs and legs).
struct DemoStrata {
  double first = 0.0;
  double second = 0.0;
  double family = 0.0;
};
DemoStrata StrataOfImage(std::uint64_t dataset_seed, const std::string& category,
                         int image_index);

// Builds one object of `category` (one of DemoCategoryNames()).
DemoObject BuildDemoObject(const std::string& category, const DemoStrata& strata,
                           DemoRandom* random);

}  // namespace viewaware::internal
