// --distortion K1,K2,P1,P2,K3, one parser and one option for every command line that
// calibrates: `viewaware calibrate`, `fit`, `evaluate`, `compose` and the `workbench`.
#pragma once

#include <array>
#include <string>

#include <CLI/CLI.hpp>

namespace viewaware::cli {

// The five coefficients of a --distortion value; false with the reason.
bool ParseDistortion(const std::string& text, std::array<double, 5>* coefficients,
                     std::string* why);

// --distortion (OpenCV's model and order k1,k2,p1,p2,k3, principal point at the image centre)
// into `coefficients` (left zero when not given); a value that is not five finite numbers is
// a usage error naming the coefficient. `what` ends the help text: what is undistorted.
void AddDistortionOption(CLI::App* command, std::array<double, 5>* coefficients,
                         const std::string& what);

}  // namespace viewaware::cli
