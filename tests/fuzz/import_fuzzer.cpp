// libFuzzer target: the readers of `viewaware import` that take text: an import map
// (ParseImportMap, for each dataset, against the toy plane's spec) and an ADE20K image JSON
// (ParseAdeAnnotation: its objects, polygons and part tree). Bad input must end in
// InputError, never in another exception, a crash, a hang, a leak or UB.
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "import/import_internal.h"

#include "viewaware/category.h"
#include "viewaware/errors.h"
#include "viewaware/part_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const viewaware::CategorySpec spec = viewaware::LoadCategorySpec("toy_plane");
  const std::string text = viewaware::fuzz::AsText(data, size);
  for (viewaware::PartDataset dataset :
       {viewaware::PartDataset::kPascalPart, viewaware::PartDataset::kAde20k,
        viewaware::PartDataset::kMasks}) {
    try {
      const viewaware::ImportMap map = viewaware::ParseImportMap(text, "fuzz", dataset, spec);
      viewaware::fuzz::Require(!map.classes.empty(), "import: a map imports some class");
      for (const auto& [name, type] : map.parts) {
        viewaware::fuzz::Require(spec.FindType(type) != nullptr, "import: parts map onto types");
      }
    } catch (const viewaware::InputError&) {
    }
  }
  try {
    const viewaware::internal::AdeAnnotation annotation =
        viewaware::internal::ParseAdeAnnotation(text, "fuzz");
    viewaware::fuzz::Require(!annotation.filename.empty(), "import: ADE20K names its photo");
  } catch (const viewaware::InputError&) {
  }
  return 0;
}
