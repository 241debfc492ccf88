// Writing an import: the photo, the LabelMe files and category.json, each atomically.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/part_import.h"
#include "viewaware/scene.h"

namespace viewaware {

namespace {

namespace fs = std::filesystem;

// The category.json the folder has: nothing to write when it names `spec`'s category; an
// InputError when it names another. False when there is none.
bool HasCategoryFile(const fs::path& out_dir, const CategorySpec& spec) {
  const fs::path path = out_dir / "category.json";
  std::error_code error;
  if (!fs::exists(path, error)) return false;
  const CategorySpec present = ResolveCategory((out_dir / "import.json").string(), "");
  if (present.name != spec.name) {
    throw InputError(
        path.string(), "category",
        "names '" + present.name + "', not '" + spec.name + "': import into another folder");
  }
  return true;
}

// {"category": NAME} for a built-in category, the spec file's text for a file.
std::string CategoryFileText(const std::string& category, const CategorySpec& spec) {
  std::error_code error;
  if (fs::is_regular_file(category, error)) return ReadFileToString(category);
  return nlohmann::json{{"category", spec.name}}.dump() + "\n";
}

}  // namespace

std::vector<std::string> WritePartImport(const PartImport& import, const std::string& category,
                                         const CategorySpec& spec, const std::string& out_dir) {
  const fs::path out(out_dir);
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error)) {
    throw InputError(out_dir, "", "exists and is not a folder");
  }
  const bool has_category = HasCategoryFile(out, spec);
  std::vector<std::string> written;
  const fs::path photo = out / fs::path(import.photo_path).filename();
  if (!fs::exists(photo, error) || !fs::equivalent(photo, import.photo_path, error)) {
    WriteFileAtomically(photo.string(), ReadFileToString(import.photo_path));
    written.push_back(photo.string());
  }
  for (const ImportedObject& object : import.objects) {
    const std::string path = (out / object.file_name).string();
    WriteLabelMe(path, object.document);
    written.push_back(path);
  }
  if (!has_category) {
    const std::string path = (out / "category.json").string();
    WriteFileAtomically(path, CategoryFileText(category, spec));
    written.push_back(path);
  }
  return written;
}

}  // namespace viewaware
