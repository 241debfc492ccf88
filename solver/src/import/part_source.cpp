// What the dataset readers share: the photo's size, the masks' size check, masks as patches,
// instance suffixes of part names.
#include <cctype>
#include <filesystem>
#include <string>

#include "import/import_internal.h"

#include "viewaware/errors.h"
#include "viewaware/image.h"

namespace viewaware::internal {

void ReadPhotoSize(const std::string& origin, const std::string& photo_path, PartSource* source) {
  const std::string photo_name = std::filesystem::path(photo_path).filename().string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(photo_path, error)) {
    throw InputError(origin, "photo", "no photo '" + photo_name + "' beside it");
  }
  Image header;
  try {
    header = ReadImageHeader(photo_path);
  } catch (const InputError& e) {
    throw InputError(origin, "photo", "'" + photo_name + "': " + e.reason());
  }
  source->photo_path = photo_path;
  source->width = header.width;
  source->height = header.height;
}

void CheckMaskSize(const std::string& origin, const std::string& field, int mask_width,
                   int mask_height, const PartSource& source) {
  if (mask_width == source.width && mask_height == source.height) return;
  throw InputError(origin, field,
                   "the mask is " + std::to_string(mask_width) + "x" + std::to_string(mask_height) +
                       ", the photo " + std::to_string(source.width) + "x" +
                       std::to_string(source.height));
}

Patch PatchOfMask(const cv::Mat& mask) {
  Patch patch;
  patch.roi = MaskBounds(mask);
  if (patch.roi.empty()) {
    patch.mask = cv::Mat(0, 0, CV_8UC1);
    return patch;
  }
  patch.mask = mask(patch.roi) != 0;
  return patch;
}

std::pair<std::string, int> SplitInstanceSuffix(const std::string& name) {
  const size_t underscore = name.rfind('_');
  if (underscore == std::string::npos || underscore == 0 || underscore + 1 == name.size() ||
      name.size() - underscore > 7) {
    return {name, 0};
  }
  for (size_t i = underscore + 1; i < name.size(); ++i) {
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return {name, 0};
  }
  const int instance = std::stoi(name.substr(underscore + 1));
  if (instance < 1) return {name, 0};
  return {name.substr(0, underscore), instance};
}

}  // namespace viewaware::internal
