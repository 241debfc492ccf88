#include <cstdio>
#include <exception>

#include "cli/commands.h"

#include "viewaware/errors.h"

namespace viewaware::cli {

int RunGuarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace viewaware::cli
