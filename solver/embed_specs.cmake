# cmake -DOUT=file.cpp -P embed_specs.cmake spec1.json spec2.json ...
# Writes a C++ source defining viewaware::internal::BuiltinCategorySources().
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
file(WRITE "${OUT}.tmp" "// Generated from solver/data/categories/*.json by embed_specs.cmake. Do not edit.
#include <string>
#include <utility>
#include <vector>
namespace viewaware::internal {
const std::vector<std::pair<std::string, std::string>>& BuiltinCategorySources() {
  static const std::vector<std::pair<std::string, std::string>> sources = {
${body}  };
  return sources;
}
}  // namespace viewaware::internal
")
file(RENAME "${OUT}.tmp" "${OUT}")
