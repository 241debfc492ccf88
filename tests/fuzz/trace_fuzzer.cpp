// libFuzzer target: the trace reader (ParseTraces, JSON Lines) and its writer (written
// traces read back and write the same text). Bad input must end in InputError.
#include <cstdint>

#include "fuzz_util.h"
#include "viewaware/trace.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  viewaware::fuzz::ReadAndRoundTrip(data, size, "trace: written traces write back the same text",
                                    viewaware::ParseTraces, viewaware::TracesToJsonLines);
  return 0;
}
