#include "viewaware/json_text.h"

namespace viewaware {

std::string DescribeJsonParseError(const nlohmann::json::exception& error) {
  const std::string what = error.what();
  const size_t start = what.find("] ");
  return start == std::string::npos ? what : what.substr(start + 2);
}

}  // namespace viewaware
