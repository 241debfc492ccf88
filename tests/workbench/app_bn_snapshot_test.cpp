// Snapshot goldens of the BN stage (captures/workbench/bn_*.png): the EM curves of every
// candidate (candidate 3 lit from its row in the list beside them) above the J bars, the posterior heat map with a hovered image, the gallery of
// synthesised objects. Rendered from eight demo chairs (app_bn_test.h). UPDATE_SNAPSHOTS=1
// regenerates them.
#include <doctest/doctest.h>

#include "app/script.h"
#include "app_bn_test.h"
#include "app_test_util.h"
#include "viewaware/viz/capture.h"

namespace viewaware::app {
namespace {

TEST_CASE("the BN stage's views of a demo chair model") {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  const std::string out = testing::FreshDir("app_snapshot_bn");
  const std::string actions = R"([
      {"action": "open", "path": ")" + testing::BnModelPath() + R"("},
      {"action": "iteration", "value": 1},
      {"action": "bn", "highlight": 3},
      {"action": "capture", "name": "bn_curves.png", "view": "image"},
      {"action": "bn", "hover_image": "chair_03", "highlight": null},
      {"action": "capture", "name": "bn_posterior.png", "view": "scene3d"},
      {"action": "gallery", "count": 6},
      {"action": "show", "panels": ["gallery"]},
      {"action": "capture", "name": "bn_gallery.png", "view": "gallery"}])";
  testing::CheckScriptGoldens(workbench.get(), out, actions, "bn.json", {"bn_curves", "bn_posterior", "bn_gallery"});
}

}  // namespace
}  // namespace viewaware::app
