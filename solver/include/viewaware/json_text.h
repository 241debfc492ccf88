// Parsing JSON text with errors in the project's one-line form: "FILE: malformed JSON: parse
// error at line 3, column 7: syntax error while parsing value - unexpected ']'".
// Infrastructure (no section of the paper); the writers are in json_writers.h.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "viewaware/errors.h"

namespace viewaware {

// The part of nlohmann's message after its "[json.exception...]" prefix. Parsing throws
// parse_error for bad syntax and out_of_range for a number too large for a double.
std::string DescribeJsonParseError(const nlohmann::json::exception& error);

// Parses `text`; throws InputError(origin, "", "malformed JSON: ...") when it is not JSON.
// Json is nlohmann::json or nlohmann::ordered_json (to keep key order when rewriting).
template <typename Json = nlohmann::json>
Json ParseJsonText(const std::string& text, const std::string& origin) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(origin, "", "malformed JSON: " + DescribeJsonParseError(error));
  }
}

}  // namespace viewaware
