// libFuzzer target: the compose-spec reader (ParseComposeSpec) and its writer (a written spec
// reads back and writes the same text), then the conjoin-weights reader (ParseConjoinWeights,
// the CLI's --weights) on the same bytes. Bad input must end in InputError (the spec) or in
// false with a reason (the weights), never in a crash, a hang, a leak or UB.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "viewaware/compose.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace viewaware;
  fuzz::ReadAndRoundTrip(data, size, "compose: a written spec writes back the same text",
                         ParseComposeSpec, ComposeSpecToJson);
  ConjoinWeights weights;
  std::string why;
  if (ParseConjoinWeights(fuzz::AsText(data, size), &weights, &why)) {
    fuzz::Require(std::isfinite(weights.contact) && weights.contact >= 0 &&
                      std::isfinite(weights.scale) && weights.scale >= 0 &&
                      std::isfinite(weights.translation) && weights.translation >= 0,
                  "compose: accepted weights are finite and >= 0");
  } else {
    fuzz::Require(!why.empty(), "compose: rejected weights come with a reason");
  }
  return 0;
}
