// libFuzzer target: the category-spec reader (ParseCategorySpec) and its writer (a written
// spec reads back and writes the same text). Bad input must end in InputError.
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "viewaware/category.h"
#include "viewaware/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace viewaware;
  CategorySpec spec;
  try {
    spec = ParseCategorySpec(fuzz::AsText(data, size), "fuzz.json");
  } catch (const InputError&) {
    return 0;
  }
  const std::string written = CategorySpecToJson(spec);
  try {
    fuzz::Require(CategorySpecToJson(ParseCategorySpec(written, "again.json")) == written,
                  "category: a written spec writes back the same text");
  } catch (const InputError& e) {
    fuzz::Require(false, e.what());
  }
  return 0;
}
