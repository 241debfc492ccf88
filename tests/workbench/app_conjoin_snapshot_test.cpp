// Snapshot goldens of the compose stage (captures/workbench/conjoin_*.png): the 3D view of
// the conjoined proxies with their slots, a component's warp points, the BFS order half way,
// the colour panel with the palette. UPDATE_SNAPSHOTS=1 regenerates them.
#include <doctest/doctest.h>

#include "app/script.h"
#include "app_conjoin_test.h"
#include "app_test_util.h"
#include "viewaware/viz/capture.h"

namespace viewaware::app {
namespace {

TEST_CASE("the compose stage's views of a demo compose case") {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  const std::string out = testing::FreshDir("app_snapshot_conjoin");
  const std::string actions = R"([
      {"action": "open", "path": ")" + testing::ComposeCase(1) + R"("},
      {"action": "iteration", "value": "last"},
      {"action": "camera3d", "camera": {"yaw_deg": 70, "pitch_deg": 20}},
      {"action": "command", "name": "fit_view"},
      {"action": "capture", "name": "conjoin_slots3d.png", "view": "scene3d"},
      {"action": "compose_view", "view": "warp", "component": "back#1"},
      {"action": "capture", "name": "conjoin_warp.png", "view": "image"},
      {"action": "compose_view", "view": "composite", "bfs_steps": 3},
      {"action": "capture", "name": "conjoin_bfs.png", "view": "image"},
      {"action": "show", "panels": ["colour"]},
      {"action": "capture", "name": "conjoin_palette.png", "view": "colour"}])";
  testing::CheckScriptGoldens(workbench.get(), out, actions, "conjoin.json", {"conjoin_slots3d", "conjoin_warp", "conjoin_bfs", "conjoin_palette"});
}

}  // namespace
}  // namespace viewaware::app
