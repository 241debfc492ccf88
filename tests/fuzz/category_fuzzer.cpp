// libFuzzer target: the category-spec reader (ParseCategorySpec) and its writer (a written
// spec reads back and writes the same text). Bad input must end in InputError.
#include <cstdint>

#include "fuzz_util.h"
#include "viewaware/category.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  viewaware::fuzz::ReadAndRoundTrip(data, size, "category: a written spec writes back the same text",
                                    viewaware::ParseCategorySpec, viewaware::CategorySpecToJson);
  return 0;
}
