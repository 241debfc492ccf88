// The stage registry (workbench/src/app/stage.h), the panel table and the script's action
// table: stages are found by name, each decodes its own trace, scripts name them or fail.
#include <doctest/doctest.h>

#include <set>

#include "app/panel_registry.h"
#include "app/script.h"
#include "app_test_util.h"

namespace viewaware::app {
namespace {

std::string ScriptError(const std::string& text) {
  return testing::InputErrorMessage([&] { ParseScript(text, "s.json", ""); });
}

TEST_CASE("a stage is found by name in the registry") {
  const StageDescriptor* fit = FindStage("proxy_fit");
  REQUIRE(fit != nullptr);
  CHECK(fit->name == "proxy_fit");
  REQUIRE(FindStage("calibration") != nullptr);
  CHECK(FindStage("calibration")->next == "proxy_fit");
  REQUIRE(FindStage("em") != nullptr);
  CHECK(FindStage("em")->input == StageInputKind::kDataset);
  CHECK(FindStage("lsq") == nullptr);
  CHECK(FindStage("") == nullptr);
  CHECK(StageNames() == "annotate, calibration, proxy_fit, conjoin, em");
  REQUIRE(FindStage("annotate") != nullptr);
  CHECK(FindStage("annotate")->input == StageInputKind::kAnnotation);
  CHECK(FindStage("annotate")->next == "calibration");
  CHECK_FALSE(FindStage("annotate")->iterative);
  for (const StageDescriptor& stage : Stages()) {
    INFO(stage.name);
    CHECK((stage.make_stage != nullptr));
    CHECK((stage.make_data != nullptr));
    CHECK((stage.make_input != nullptr));
    CHECK((stage.apply != nullptr));
    CHECK((stage.decode != nullptr) == stage.iterative);  // no iterations, no records
    CHECK((stage.next.empty() || FindStage(stage.next) != nullptr));
  }
}

TEST_CASE("every registered stage's name is the stage name of the trace it records") {
  AppState state;
  state.headless = true;
  testing::OpenTestDemo(&state);
  REQUIRE(SelectEntry(&state, 0));  // calibrates, then fits (calibration's next)
  FinishStages(&state);
  REQUIRE(state.errors.empty());
  REQUIRE(state.stages.size() == Stages().size());
  for (const auto& slot : state.stages) {
    INFO(slot->name());
    // conjoin composes parts of several images (app_conjoin_test.cpp runs it), em trains on
    // a category folder (app_bn_test.cpp).
    if (slot->stage->input != StageInputKind::kImageObject) continue;
    REQUIRE(!slot->trace.iterations.empty());
    CHECK(slot->trace.header.stage == slot->name());
    CHECK(slot->output->usable);
  }
  // Each stage decodes its own records: calibration the camera it applied, proxy_fit the
  // proxies it returned.
  const StageSlot& calibration = state.slot(kCalibrationStage);
  const DecodedRecord camera = DecodeCursor(state, calibration);
  REQUIRE(camera.camera);
  CHECK(camera.camera->focal == doctest::Approx(state.camera->focal).epsilon(1e-9));
  CHECK(camera.cuboids.empty());
  const StageSlot& fit = state.slot(kProxyFitStage);
  const DecodedRecord cuboids = DecodeCursor(state, fit);
  CHECK_FALSE(cuboids.camera);
  const std::vector<Cuboid>& proxies = ProxyFitResult(state)->proxies;
  REQUIRE(cuboids.cuboids.size() == proxies.size());
  for (size_t i = 0; i < proxies.size(); ++i) {
    CHECK((cuboids.cuboids[i].center - proxies[i].center).norm() < 1e-9);
    CHECK((cuboids.cuboids[i].size - proxies[i].size).norm() < 1e-9);
  }
  // Reset withdraws what the stage applied.
  ResetStage(&state, kCalibrationStage);
  CHECK_FALSE(state.camera);
  ResetStage(&state, kProxyFitStage);
  CHECK(ProxyFitState(state).initial_cuboids.empty());
}

TEST_CASE("a stage that cannot run yet says why, naming itself") {
  AppState state;
  state.headless = true;
  RunStage(&state, kProxyFitStage);
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == "proxy_fit: no annotation is open");
}

TEST_CASE("an unknown stage name in a script gives the one-line error naming it") {
  CHECK(ScriptError(R"({"actions": [{"action": "stage", "name": "lsq"}]})") ==
        "s.json: actions[0].name: unknown stage 'lsq': valid stages are annotate, calibration, proxy_fit, "
        "conjoin, em");
  CHECK(ScriptError(R"({"actions": [{"action": "frames", "count": 1},
        {"action": "iteration", "stage": "lsq", "value": 0}]})") ==
        "s.json: actions[1].stage: unknown stage 'lsq': valid stages are annotate, calibration, proxy_fit, "
        "conjoin, em");
  CHECK(ScriptError(R"({"actions": [{"action": "run"}]})") ==
        "s.json: actions[0].stage: missing: expected a string");
}

TEST_CASE("panels and actions are tables: names unique, stage tabs and actions included") {
  CHECK(PanelNames() ==
        "dataset, image, scene3d, solver, energy, residuals, parameters, annotation, calibration, "
        "conjoin, colour, gallery, cpts, tour");
  REQUIRE(FindPanel("calibration") != nullptr);
  CHECK(FindPanel("calibration")->place == PanelPlace::kInspectorTab);
  CHECK(FindPanel("tour")->shown == false);
  CHECK(FindPanel("plots") == nullptr);
  std::set<std::string> actions;
  std::string names;
  for (const ScriptAction& action : ScriptActions()) {
    CHECK(actions.insert(action.name).second);
    CHECK((action.apply != nullptr));
    names += (names.empty() ? "" : " ") + std::string(action.name);
  }
  CHECK(names ==
        "open select run stage iteration play annotate autosave save calibration handle weights "
        "compose pick "
        "compose_view bn gallery gallery_open camera3d show hide "
        "hover frames tour_step capture command");
}

}  // namespace
}  // namespace viewaware::app
