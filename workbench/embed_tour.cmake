# Writes OUT, a C++ file defining viewaware::app::EmbeddedTourJson() with the text of IN.
file(READ "${IN}" text)
set(delimiter "VIEWAWARE_TOUR")
file(WRITE "${OUT}" "// Generated from workbench/tours/tour.json; do not edit.\n"
  "#include <string>\nnamespace viewaware::app {\n"
  "const std::string& EmbeddedTourJson() {\n"
  "  static const std::string text = R\"${delimiter}(${text})${delimiter}\";\n"
  "  return text;\n}\n}  // namespace viewaware::app\n")
