// A folder of part masks: the photo (its one .jpg / .jpeg, else photo.png) and either
// labels.png with labels.json (a label value per pixel, its part name), or one binary PNG per
// part, `<part>.png`.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "import/import_internal.h"
#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/json_text.h"

namespace viewaware::internal {

namespace {

namespace fs = std::filesystem;

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// The folder's files, sorted by name.
std::vector<fs::path> FilesOf(const std::string& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw InputError(folder, "", "not a folder");
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file(error)) files.push_back(entry.path());
  }
  if (error) throw InputError(folder, "", error.message());
  std::sort(files.begin(), files.end());
  return files;
}

fs::path PhotoOf(const std::string& folder, const std::vector<fs::path>& files) {
  std::vector<fs::path> jpegs;
  for (const fs::path& file : files) {
    const std::string extension = Lower(file.extension().string());
    if (extension == ".jpg" || extension == ".jpeg") jpegs.push_back(file);
  }
  if (jpegs.size() > 1) {
    throw InputError(folder, "photo",
                     "two JPEG files, '" + jpegs[0].filename().string() + "' and '" +
                         jpegs[1].filename().string() + "': keep the photo alone");
  }
  if (!jpegs.empty()) return jpegs[0];
  std::error_code error;
  if (!fs::is_regular_file(fs::path(folder) / "photo.png", error)) {
    throw InputError(folder, "photo", "no photo: neither a .jpg / .jpeg file nor photo.png in it");
  }
  return fs::path(folder) / "photo.png";
}

// labels.json: {"1": "seat", ...}, values 1 to 255.
std::map<int, std::string> ReadLabelNames(const std::string& path) {
  const nlohmann::json root = ParseJsonText(ReadFileToString(path), path);
  if (!root.is_object()) throw InputError(path, "", "expected an object {\"1\": \"seat\", ...}");
  std::map<int, std::string> names;
  for (const auto& [key, value] : root.items()) {
    const bool digits = !key.empty() && key.size() <= 3 &&
                        std::all_of(key.begin(), key.end(), [](char c) { return std::isdigit(c); });
    if (!digits || std::stoi(key) < 1 || std::stoi(key) > 255) {
      throw InputError(path, key, "expected a label value from 1 to 255");
    }
    if (!value.is_string() || value.get<std::string>().empty()) {
      throw InputError(path, key, "expected a part name");
    }
    names[std::stoi(key)] = value.get<std::string>();
  }
  return names;
}

void ReadLabelImage(const fs::path& folder, PartSource* source, SourceObject* object) {
  const std::string labels_path = (folder / "labels.png").string();
  const std::map<int, std::string> names = ReadLabelNames((folder / "labels.json").string());
  const Image image = ReadImage(labels_path);
  CheckMaskSize(source->origin, "labels.png", image.width, image.height, *source);
  cv::Mat labels(image.height, image.width, CV_8U);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      if (p[0] != p[1] || p[0] != p[2]) {
        throw InputError(source->origin, "labels.png", "expected an 8-bit grey label image");
      }
      labels.at<std::uint8_t>(y, x) = p[0];
      if (p[0] && !names.count(p[0])) {
        throw InputError(source->origin, "labels.png",
                         "label " + std::to_string(p[0]) + " is not in labels.json");
      }
    }
  }
  for (const auto& [value, name] : names) {
    object->parts.push_back(
        {name, "labels.png (" + std::to_string(value) + ")", PatchOfMask(labels == value)});
  }
}

void ReadBinaryMasks(const std::vector<fs::path>& files, const fs::path& photo, PartSource* source,
                     SourceObject* object) {
  for (const fs::path& file : files) {
    if (file == photo || Lower(file.extension().string()) != ".png") continue;
    const Image image = ReadImage(file.string());
    const std::string name = file.filename().string();
    CheckMaskSize(source->origin, name, image.width, image.height, *source);
    cv::Mat mask(image.height, image.width, CV_8U);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = image.at(x, y);
        mask.at<std::uint8_t>(y, x) = (p[0] | p[1] | p[2]) ? 255 : 0;
      }
    }
    object->parts.push_back({file.stem().string(), name, PatchOfMask(mask)});
  }
}

}  // namespace

PartSource ReadMaskFolder(const std::string& folder, const std::string& class_name) {
  PartSource source;
  source.origin = folder;
  const fs::path folder_path = fs::path(folder).lexically_normal();
  source.stem =
      (folder_path.has_filename() ? folder_path : folder_path.parent_path()).filename().string();
  const std::vector<fs::path> files = FilesOf(folder);
  const fs::path photo = PhotoOf(folder, files);
  ReadPhotoSize(folder, photo.string(), &source);
  SourceObject object;
  object.class_name = class_name;
  object.field = "";
  object.wanted = true;
  std::error_code error;
  if (fs::is_regular_file(folder_path / "labels.png", error)) {
    ReadLabelImage(folder_path, &source, &object);
  } else {
    ReadBinaryMasks(files, photo, &source, &object);
  }
  if (object.parts.empty()) throw InputError(folder, "", "no part masks (*.png) beside the photo");
  source.objects.push_back(std::move(object));
  return source;
}

}  // namespace viewaware::internal
