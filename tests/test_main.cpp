// The main of every test executable (doctest's, with one setting first).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  // The fit cache of the CLI runs and the compose stage a test starts: the build tree's, not
  // the user's ~/.cache (unless the caller set one). Entries are keyed by content and build,
  // so a test reads only what this build wrote, and leaves the user's cache alone.
  ::setenv("VIEWAWARE_COMPOSE_CACHE", (std::string(VIEWAWARE_TEST_OUTPUT_DIR) + "/compose_cache").c_str(), 0);
  doctest::Context context;
  context.applyCommandLine(argc, argv);
  return context.run();
}
