// libFuzzer target: the trace reader (ParseTraces, JSON Lines) and its writer (written
// traces read back and write the same text). Bad input must end in InputError.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "viewaware/errors.h"
#include "viewaware/trace.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace viewaware;
  std::vector<Trace> traces;
  try {
    traces = ParseTraces(fuzz::AsText(data, size), "fuzz.jsonl");
  } catch (const InputError&) {
    return 0;
  }
  const std::string written = TracesToJsonLines(traces);
  try {
    fuzz::Require(TracesToJsonLines(ParseTraces(written, "again.jsonl")) == written,
                  "trace: written traces write back the same text");
  } catch (const InputError& e) {
    fuzz::Require(false, e.what());
  }
  return 0;
}
