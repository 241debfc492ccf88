// libFuzzer target: the LabelMe reader (ParseLabelMe), its writer (a written document reads
// back and writes the same text), base64 imageData, then BuildImageObject on a small
// embedded image with the category the document names (a built-in one; chair otherwise).
// Bad input must end in InputError, never in a crash, a hang, a leak or UB.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_util.h"
#include "viewaware/category.h"
#include "viewaware/errors.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"
#include "viewaware/scene.h"

namespace viewaware::fuzz {
namespace {

// 64 x 80 RGB, the size of the seed annotations: a grey background, a darker seat and back,
// two legs, and a gradient, so the k-means colours and the masks have something to find.
Image EmbeddedImage() {
  Image image(64, 80, 3, 200);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      std::uint8_t* p = image.at(x, y);
      const bool seat = x >= 10 && x < 50 && y >= 10 && y < 30;
      const bool leg = ((x >= 12 && x < 16) || (x >= 44 && x < 48)) && y >= 30 && y < 60;
      p[0] = seat ? 120 : leg ? 60 : static_cast<std::uint8_t>(150 + x);
      p[1] = seat ? 70 : leg ? 40 : static_cast<std::uint8_t>(150 + y / 2);
      p[2] = seat ? 30 : leg ? 20 : 180;
    }
  }
  return image;
}

const CategorySpec& SpecFor(const LabelMeDocument& document) {
  static const std::vector<CategorySpec> specs = [] {
    std::vector<CategorySpec> all;
    for (const std::string& name : BuiltinCategoryNames()) all.push_back(LoadCategorySpec(name));
    return all;
  }();
  const auto it = document.extra.find("category");
  if (it != document.extra.end() && it->is_string()) {
    for (const CategorySpec& spec : specs) {
      if (spec.name == it->get<std::string>()) return spec;
    }
  }
  return specs.front();  // chair
}

}  // namespace
}  // namespace viewaware::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace viewaware;
  static const Image image = fuzz::EmbeddedImage();
  std::optional<LabelMeDocument> document = fuzz::ReadAndRoundTrip(
      data, size, "LabelMe: a written document writes back the same text", ParseLabelMe,
      LabelMeToJson);
  if (!document) return 0;
  try {
    if (!document->image_data.empty()) Base64Decode(document->image_data, "fuzz.json");
  } catch (const InputError&) {
  }
  document->path = "fuzz.json";
  try {
    std::vector<std::string> warnings;
    BuildImageObject(*document, image, fuzz::SpecFor(*document), SceneOptions(), &warnings);
  } catch (const InputError&) {
  }
  return 0;
}
