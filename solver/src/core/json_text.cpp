#include "viewaware/json_text.h"

namespace viewaware {

std::string DescribeJsonParseError(const nlohmann::json::parse_error& error) {
  const std::string what = error.what();
  const size_t start = what.find("parse error");
  return start == std::string::npos ? what : what.substr(start);
}

}  // namespace viewaware
