// Private: the checks the assist stage's entry points on images share.
#pragma once

#include <string>

#include "viewaware/errors.h"
#include "viewaware/image.h"

namespace viewaware::internal {

// Throws InputError(origin, "options", why) for options that are not valid, and
// InputError(origin, "image", reason) for an image without pixels, with pixels that disagree
// with its size, or with other than 1, 3 or 4 channels.
template <typename Options>
void CheckImageAndOptions(const char* origin, const Image& image, const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(origin, "options", why);
  if (image.empty() || image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height * image.channels) {
    throw InputError(origin, "image", "empty or inconsistent image");
  }
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    throw InputError(origin, "image",
                     "expected 1, 3 or 4 channels, got " + std::to_string(image.channels));
  }
}

}  // namespace viewaware::internal
