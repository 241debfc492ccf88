# cmake -DOUT=file.cpp [-DFUNCTION=Name] -P embed_specs.cmake a.json b.json ...
# Writes a C++ source defining viewaware::internal::FUNCTION() (default
# BuiltinCategorySources): the files' {stem, text} pairs, in the order given.
if(NOT FUNCTION)
  set(FUNCTION BuiltinCategorySources)
endif()
set(body "")
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE 0 ${last})
  set(arg "${CMAKE_ARGV${i}}")
  if(arg MATCHES "\\.json$")
    file(READ "${arg}" text)
    get_filename_component(stem "${arg}" NAME_WE)
    string(APPEND body "    {\"${stem}\", R\"VIEWAWARE_JSON(${text})VIEWAWARE_JSON\"},\n")
  endif()
endforeach()
file(WRITE "${OUT}.tmp" "// Generated from solver/data/ by embed_specs.cmake. Do not edit.
#include <string>
#include <utility>
#include <vector>
namespace viewaware::internal {
const std::vector<std::pair<std::string, std::string>>& ${FUNCTION}() {
  static const std::vector<std::pair<std::string, std::string>> sources = {
${body}  };
  return sources;
}
}  // namespace viewaware::internal
")
file(RENAME "${OUT}.tmp" "${OUT}")
