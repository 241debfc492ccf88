// What `inspect` prints about an image object, and the per-category table `demo` prints.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "viewaware/scene.h"

namespace viewaware::cli {

// The JSON report of one annotation: file, category, image, frame, components, edges,
// warnings.
nlohmann::ordered_json ObjectReportJson(const ImageObject& object,
                                        const std::vector<std::string>& warnings);

// The same, as aligned text for a terminal.
std::string ObjectReportText(const ImageObject& object, const std::vector<std::string>& warnings);

// Per-category totals over many inspected files.
struct CategoryTally {
  std::string category;
  int images = 0;
  int failed = 0;  // files that did not load
  int components = 0;
  int edges = 0;
  int warnings = 0;
  std::vector<std::string> types_seen;
};

void AddToTally(const ImageObject& object, int warning_count, CategoryTally* tally);
std::string TallyTable(const std::vector<CategoryTally>& tallies);
nlohmann::ordered_json TallyJson(const std::vector<CategoryTally>& tallies);

}  // namespace viewaware::cli
