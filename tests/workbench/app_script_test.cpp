#include <doctest/doctest.h>

#include "app/script.h"
#include "app/tour.h"
#include "test_util.h"

namespace viewaware::app {
namespace {

std::string ScriptError(const std::string& text) {
  return testing::InputErrorMessage([&] { ParseScript(text, "tour.json", ""); });
}

TEST_CASE("a script with every action kind parses") {
  const Script script = ParseScript(R"({"actions": [
      {"action": "open", "demo": true}, {"action": "select", "image": 0},
      {"action": "select", "component": "seat#1"}, {"action": "run", "stage": "proxy_fit"},
      {"action": "stage", "name": "calibration"}, {"action": "iteration", "value": "last"},
      {"action": "iteration", "value": 3, "stage": "proxy_fit"}, {"action": "play", "rate": 5},
      {"action": "weights", "pair": 10, "constraints": {"On": false}},
      {"action": "calibration", "focal_prior": 800, "hold_focal": true},
      {"action": "handle", "name": "axis_z", "to": [320, 100]},
      {"action": "camera3d", "camera": {"distance": 4, "yaw_deg": 20}},
      {"action": "show", "panels": ["calibration"]}, {"action": "hide", "panels": ["tour"]},
      {"action": "hover", "bar": 2}, {"action": "hover", "constraint": "On"},
      {"action": "hover", "x": 10, "y": 20}, {"action": "hover"},
      {"action": "frames", "count": 3}, {"action": "tour_step", "index": 1},
      {"action": "capture", "name": "sub/ui.png", "view": "residuals"}]})",
                                    "s.json", "");
  CHECK(script.actions.size() == 21);
}

TEST_CASE("a capture name must be relative and stay inside the output folder") {
  CHECK(ScriptError(R"({"actions": [{"action": "frames", "count": 1}, {"action": "frames",
        "count": 1}, {"action": "frames", "count": 1},
        {"action": "capture", "name": "/tmp/x.png"}]})") ==
        "tour.json: actions[3].name: capture name must be relative");
  CHECK(ScriptError(R"({"actions": [{"action": "capture", "name": "../x.png"}]})") ==
        "tour.json: actions[0].name: capture name must stay inside the output folder (no '..')");
  CHECK(ScriptError(R"({"actions": [{"action": "capture", "name": "a/../../x.png"}]})")
            .find("no '..'") != std::string::npos);
  CHECK(ScriptError(R"({"actions": [{"action": "capture", "name": "x.jpg"}]})") ==
        "tour.json: actions[0].name: capture name must end in .png");
}

TEST_CASE("malformed actions name the index, the field and the reason") {
  CHECK(ScriptError(R"({"actions": [{"action": "jump"}]})").rfind(
            "tour.json: actions[0].action: unknown action 'jump': valid actions are open", 0) == 0);
  CHECK(ScriptError(R"({"actions": [{"action": "run", "stage": "lsq"}]})") ==
        "tour.json: actions[0].stage: unknown stage 'lsq': valid stages are annotate, calibration, proxy_fit, "
        "conjoin, em");
  CHECK(ScriptError(R"({"actions": [{"action": "show", "panels": ["image", "plots"]}]})")
            .rfind("tour.json: actions[0].panels[1]: unknown panel \"plots\"", 0) == 0);
  CHECK(ScriptError(R"({"actions": [{"action": "weights", "pair": -1}]})") ==
        "tour.json: actions[0].pair: a weight must be >= 0");
  CHECK(ScriptError(R"({"actions": [{"action": "camera3d", "camera": {"distance": "far"}}]})")
            .rfind("tour.json: actions[0].camera: ", 0) == 0);
  CHECK(ScriptError(R"({"actions": [{"action": "iteration", "value": "middle"}]})") ==
        "tour.json: actions[0].value: expected an integer, \"first\" or \"last\"");
  CHECK(ScriptError(R"({"actions": [{"action": "calibration", "distortion": [19, 0, 0, 0, 0]}]})") ==
        "tour.json: actions[0].distortion: k1 = 19 is outside [-2, 2] (no lens of this model)");
  CHECK(ScriptError(R"({"actions": [{"action": "calibration", "distortion": [0, 0, 0, 0]}]})") ==
        "tour.json: actions[0].distortion: expected [k1, k2, p1, p2, k3], five numbers");
  CHECK(ScriptError(R"({"steps": []})") ==
        "tour.json: actions: missing: expected {\"actions\": [ ... ]}");
  CHECK(ScriptError("{not json").rfind("tour.json: not valid JSON", 0) == 0);
}

TEST_CASE("the shipped tour parses: calibration, initial cuboids, structure-aware fit") {
  const std::vector<TourStep> steps = ParseTour(EmbeddedTourJson(), "tour.json");
  REQUIRE(steps.size() >= 3);
  CHECK(steps[0].reference.find("App. A.1") != std::string::npos);
  CHECK(steps[1].title.find("Initial cuboids") != std::string::npos);
  bool eq1 = false, energy = false;
  for (const TourStep& step : steps) {
    eq1 = eq1 || step.reference.find("eq. (1)") != std::string::npos;
    energy = energy || step.reference.find("wf Efitting + wu Eunary + wp Epair") != std::string::npos;
  }
  CHECK(eq1);
  CHECK(energy);
  const Script script = TourScript();
  int captures = 0;
  for (const auto& action : script.actions) captures += action["action"] == "capture";
  CHECK(captures == static_cast<int>(steps.size()));
}

}  // namespace
}  // namespace viewaware::app
