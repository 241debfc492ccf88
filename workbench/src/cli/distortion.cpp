#include "cli/distortion.h"

#include <cmath>
#include <cstdio>

#include "viewaware/calibration.h"

namespace viewaware::cli {
namespace {
constexpr const char* kDistortionNames[5] = {"k1", "k2", "p1", "p2", "k3"};
}  // namespace

bool ParseDistortion(const std::string& text, std::array<double, 5>* coefficients,
                     std::string* why) {
  std::array<double, 5> parsed{};
  size_t start = 0;
  int count = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (count == 5) {
      *why = "expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got more: " + text;
      return false;
    }
    double value = 0.0;
    if (item.empty() || !CLI::detail::lexical_cast(item, value) || !std::isfinite(value)) {
      *why = "coefficient " + std::to_string(count + 1) + " (" + kDistortionNames[count] +
             ") is not a finite number: '" + item + "'";
      return false;
    }
    if (std::abs(value) > MaxDistortionCoefficient(count)) {
      char bound[32];
      std::snprintf(bound, sizeof(bound), "%g", MaxDistortionCoefficient(count));
      *why = "coefficient " + std::to_string(count + 1) + " (" + kDistortionNames[count] + ") is " + item +
             ", outside [-" + bound + ", " + bound + "] (no lens of this model)";
      return false;
    }
    parsed[count++] = value;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (count != 5) {
    *why = "expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got " + std::to_string(count) +
           ": " + text;
    return false;
  }
  *coefficients = parsed;
  return true;
}

void AddDistortionOption(CLI::App* command, std::array<double, 5>* coefficients,
                         const std::string& what) {
  command
      ->add_option_function<std::string>(
          "--distortion",
          [coefficients](const std::string& text) {
            std::string why;
            if (!ParseDistortion(text, coefficients, &why)) {
              throw CLI::ValidationError("--distortion", why);
            }
          },
          "the lens's distortion k1,k2,p1,p2,k3 (OpenCV's model and order, principal point at "
          "the image centre): " + what)
      ->type_name("K1,K2,P1,P2,K3");
}

}  // namespace viewaware::cli
