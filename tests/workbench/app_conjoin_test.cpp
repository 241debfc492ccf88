// The compose stage (workbench/src/app/stage_conjoin.h): a compose spec opens it on its base,
// its trace is the conjoin solve's, its weights re-solve, parts are picked, its script actions
// validate their fields.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "app/script.h"
#include "app/stage_conjoin.h"
#include "app/stage_calibration.h"
#include "app/session.h"
#include "app/undo.h"
#include "app/tour.h"
#include "app_conjoin_test.h"
#include "app_test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"

namespace viewaware::app {
namespace {

namespace fs = std::filesystem;

// A headless state with compose case `k` open and composed.
void OpenCase(AppState* state, int k = 1) {
  state->headless = true;
  REQUIRE(OpenPath(state, testing::ComposeCase(k)));
  FinishStages(state);
  REQUIRE(state->errors.empty());
}

const Composition& Composed(const AppState& state) {
  const ConjoinOutput* out = ConjoinResult(state);
  REQUIRE(out != nullptr);
  REQUIRE(out->composition != nullptr);
  return *out->composition;
}

std::string StemOf(const std::string& path) { return fs::path(path).stem().string(); }

TEST_CASE("a compose spec opens the conjoin stage on its base and composes it") {
  const std::string spec = testing::ComposeCase(1);
  CHECK(IsComposeSpecFile(spec));
  CHECK_FALSE(IsComposeSpecFile(testing::ComposeDemoDir() + "/chair/chair_01.json"));
  AppState state;
  OpenCase(&state);
  CHECK(state.active_stage == kConjoinStage);
  CHECK(StemOf(state.annotation_path) == "chair_01");
  // The dataset is the base's folder; the compose specs are not annotations of it.
  CHECK(state.dataset.size() == 3);
  const StageSlot& slot = state.slot(kConjoinStage);
  CHECK(slot.trace.header.stage == "conjoin");
  REQUIRE(slot.trace.header.terms.size() == 3);
  CHECK(slot.trace.header.terms[0].name == "contact");
  CHECK(slot.trace.header.terms[1].weight == 0.5);
  CHECK(slot.trace.header.terms[2].weight == 0.1);
  REQUIRE(slot.trace.iterations.size() >= 2);
  CHECK(slot.output->usable);
  const Composition& c = Composed(state);
  // The spec's parts: back and back legs from chair_02, front legs from chair_03 (of three
  // chairs, the only one showing them; the others from 62 degrees round).
  int imported = 0;
  for (const ComposedComponent& part : c.components) {
    const std::string from = StemOf(c.sources[part.source]->path);
    if (part.type == "back" || part.type == "back_leg") CHECK(from == "chair_02");
    if (part.type == "front_leg") CHECK(from == "chair_03");
    if (part.type == "seat") CHECK(from == "chair_01");
    imported += part.source != 0;
  }
  CHECK(imported == 5);
  // The last record's terms are the solve's energies (Ceres's cost is E / 2).
  const IterationRecord& last = slot.trace.iterations.back();
  CHECK(2.0 * last.terms[0] == doctest::Approx(c.after.contact).epsilon(1e-6));
  CHECK(2.0 * last.terms[1] == doctest::Approx(c.after.scale).epsilon(1e-6));
  CHECK(2.0 * last.terms[2] == doctest::Approx(c.after.translation).epsilon(1e-6));
  CHECK(c.after.total() < c.before.total());
  CHECK(state.status.rfind("conjoin: CONVERGENCE", 0) == 0);
}

TEST_CASE("scrubbing the conjoin trace gives the conjoined proxies of each iteration") {
  AppState state;
  OpenCase(&state);
  const Composition& c = Composed(state);
  const Trace& trace = state.slot(kConjoinStage).trace;
  // At the last iteration: the solve's own s_i, t_i (mirrored legs included).
  const std::vector<Cuboid> last = ConjoinedAt(c, trace, static_cast<int>(trace.iterations.size()) - 1);
  REQUIRE(last.size() == c.components.size());
  for (size_t i = 0; i < last.size(); ++i) {
    INFO(c.components[i].name);
    CHECK((last[i].center - c.components[i].conjoined.center).norm() < 1e-9);
    CHECK((last[i].size - c.components[i].conjoined.size).norm() < 1e-9);
  }
  // At iteration 0: s = 1, t = 0, the source proxies.
  std::vector<Eigen::Vector3d> scales, translations;
  const std::vector<Cuboid> first = ConjoinedAt(c, trace, 0, &scales, &translations);
  for (size_t i = 0; i < first.size(); ++i) {
    CHECK((first[i].center - c.components[i].proxy.center).norm() < 1e-12);
    CHECK((scales[i] - Eigen::Vector3d::Ones()).norm() < 1e-12);
  }
  // The decoded record the views read is the same.
  const DecodedRecord decoded = DecodeCursor(state, state.slot(kConjoinStage));
  REQUIRE(decoded.cuboids.size() == last.size());
  CHECK(decoded.components.front() == c.components.front().name);
}

TEST_CASE("the slot-pair bars and the priors add up to the iteration's cost") {
  AppState state;
  OpenCase(&state);
  const Composition& c = Composed(state);
  const Trace& trace = state.slot(kConjoinStage).trace;
  for (const IterationRecord& record : trace.iterations) {
    const std::vector<double> pairs = SlotPairCosts(trace, record, static_cast<int>(c.pairs.size()));
    double sum = 0.0;
    for (double v : pairs) sum += v;
    // Ec is the slot pairs' blocks alone.
    CHECK(sum == doctest::Approx(record.terms[0]).epsilon(1e-9));
  }
  CHECK(c.pairs.size() >= 5);  // back and four legs on the seat
}

TEST_CASE("the compose action sets the weights, clamped as the sliders are, and re-solves") {
  AppState state;
  OpenCase(&state);
  const int solves = state.slot(kConjoinStage).solves_started;
  EnqueueScript(ParseScript(R"({"actions": [{"action": "compose", "contact": 2, "scale": 1000,
                                              "translation": 0.0}]})",
                            "w.json", ""),
                &state);
  ScriptInput input;
  ApplyAction(state.pending_actions.front().action, "", &state, &input);
  FinishStages(&state);
  const ConjoinWeights& w = ConjoinState(state).options.weights;
  CHECK(w.contact == 2.0);
  CHECK(w.scale == 100.0);
  CHECK(w.translation == 0.001);
  const StageSlot& slot = state.slot(kConjoinStage);
  CHECK(slot.solves_started == solves + 1);
  CHECK(slot.trace.header.terms[0].weight == 2.0);
  CHECK(slot.trace.header.terms[1].weight == 100.0);
  // A heavy scale prior keeps every s_i near 1.
  for (const ComposedComponent& part : Composed(state).components) {
    CHECK((part.scale - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff() < 0.05);
  }
}

TEST_CASE("the compose action switches A_i to the paper's least squares and back") {
  AppState state;
  OpenCase(&state);
  auto run = [&](const char* script) {
    EnqueueScript(ParseScript(script, "w.json", ""), &state);
    ScriptInput input;
    ApplyAction(state.pending_actions.front().action, "", &state, &input);
    state.pending_actions.pop_front();
    FinishStages(&state);
    std::map<std::string, Eigen::Matrix<double, 2, 3>> affines;
    for (const ComposedComponent& part : Composed(state).components) affines[part.name] = part.affine;
    return affines;
  };
  const auto least_squares = run(R"({"actions": [{"action": "compose", "warp": "least-squares"}]})");
  CHECK(ConjoinState(state).options.warp == WarpModel::kLeastSquares);
  const auto moments = run(R"({"actions": [{"action": "compose", "warp": "moments"}]})");
  CHECK(ConjoinState(state).options.warp == WarpModel::kMoments);
  // The base's own seat is not warped either way; the imported legs are warped otherwise.
  CHECK(least_squares.at("seat#1").isApprox(moments.at("seat#1")));
  // (0 when the field is ignored; 0.03 with the upright rule, which brings the two closer.)
  CHECK((least_squares.at("front_leg#1") - moments.at("front_leg#1")).leftCols<2>().norm() > 0.01);
}

TEST_CASE("a conjoin-weight edit is undone and redone: the weights restored, re-composed only") {
  AppState state;
  OpenCase(&state);
  // What the wc slider does when it is grabbed, dragged to 5 and released.
  PushUndo(&state, TakeConjoinSnapshot(state));
  ConjoinState(&state).options.weights.contact = 5.0;
  RequestResolve(&state, kConjoinStage);
  FinishStages(&state);
  CHECK(state.slot(kConjoinStage).trace.header.terms[0].weight == 5.0);
  const int composed = state.slot(kConjoinStage).solves_started;
  const int calibrated = state.slot(kCalibrationStage).solves_started;
  REQUIRE(CanUndo(state));
  Undo(&state);  // Ctrl+Z
  FinishStages(&state);
  CHECK(ConjoinState(state).options.weights.contact == 1.0);
  CHECK(state.slot(kConjoinStage).solves_started == composed + 1);
  CHECK(state.slot(kCalibrationStage).solves_started == calibrated);  // no re-calibration
  CHECK(state.slot(kConjoinStage).trace.header.terms[0].weight == 1.0);
  REQUIRE(CanRedo(state));
  Redo(&state);  // Ctrl+Shift+Z
  FinishStages(&state);
  CHECK(ConjoinState(state).options.weights.contact == 5.0);
  CHECK(state.slot(kConjoinStage).trace.header.terms[0].weight == 5.0);
  CHECK(state.slot(kCalibrationStage).solves_started == calibrated);
}

TEST_CASE("switching A_i to least squares is undone and redone like a weight edit") {
  AppState state;
  OpenCase(&state);
  // What the "least-squares A_i" checkbox does when ticked.
  PushUndo(&state, TakeConjoinSnapshot(state));
  ConjoinState(&state).options.warp = WarpModel::kLeastSquares;
  RequestResolve(&state, kConjoinStage);
  FinishStages(&state);
  const int calibrated = state.slot(kCalibrationStage).solves_started;
  Undo(&state);
  FinishStages(&state);
  CHECK(ConjoinState(state).options.warp == WarpModel::kMoments);
  CHECK(state.slot(kCalibrationStage).solves_started == calibrated);
  Redo(&state);
  FinishStages(&state);
  CHECK(ConjoinState(state).options.warp == WarpModel::kLeastSquares);
}

TEST_CASE("picking a part swaps it in and re-composites, a type the image lacks is refused") {
  AppState state;
  OpenCase(&state);
  std::string why;
  REQUIRE(PickPart(&state, "back", "chair_03", &why));
  FinishStages(&state);
  for (const ComposedComponent& part : Composed(state).components) {
    if (part.type == "back") CHECK(StemOf(Composed(state).sources[part.source]->path) == "chair_03");
  }
  CHECK(PickedSpec(state).path == testing::ComposeDemoDir() + "/chair/workbench.spec.json");
  // Back to the base's own front legs.
  REQUIRE(PickPart(&state, "front_leg", "", &why));
  FinishStages(&state);
  for (const ComposedComponent& part : Composed(state).components) {
    if (part.type == "front_leg") CHECK(part.source == 0);
  }
  CHECK_FALSE(PickPart(&state, "wing", "chair_02", &why));
  CHECK(why == "no component type 'wing' in category chair");
  // A type the category has but chair_0k lacks (the demo chairs without arms).
  for (const DatasetEntry& entry : state.dataset) {
    const std::string text = ReadFileToString(entry.path);
    if (text.find("\"arm\"") != std::string::npos) continue;
    CHECK_FALSE(PickPart(&state, "arm", entry.stem, &why));
    CHECK(why == entry.stem + " has no component of type 'arm'");
    break;
  }
}

TEST_CASE("the colour step's before and after composites differ, with colour off there is no before") {
  AppState state;
  OpenCase(&state);
  const ConjoinOutput& out = *ConjoinResult(state);
  REQUIRE(out.composition->color.applied);
  REQUIRE(!out.composite_before_color.empty());
  CHECK(out.composite_before_color.width == out.composition->composite.width);
  CHECK(out.composite_before_color.pixels != out.composition->composite.pixels);
  EnqueueScript(ParseScript(R"({"actions": [{"action": "compose", "colour": false}]})", "c.json", ""),
                &state);
  ScriptInput input;
  ApplyAction(state.pending_actions.front().action, "", &state, &input);
  FinishStages(&state);
  CHECK_FALSE(Composed(state).color.applied);
  CHECK(ConjoinResult(state)->composite_before_color.empty());
}

// Issue 30 items 9 and 1: the session's own picks have no spec file, and their errors name
// none; a failed compose leaves the composite and its picks as they were.
TEST_CASE("a picked source that cannot be composed: the error names the part and its source, and the composite stays") {
  AppState state;
  OpenCase(&state, 1);
  const std::shared_ptr<const Composition> before = ConjoinResult(state)->composition;
  REQUIRE(before);
  const std::vector<ComposePart> picks = ConjoinState(state).parts;
  const std::string source = testing::ComposeDemoDir() + "/chair/chair_03.json";
  const std::string text = ReadFileToString(source);
  LabelMeDocument broken = ReadLabelMe(source);
  for (LabelMeShape& shape : broken.shapes) {
    if (shape.label == "axis_z") {  // along axis_y: a degenerate frame
      for (const LabelMeShape& y : broken.shapes) {
        if (y.label == "axis_y") shape.points = {y.points[0], y.points[1] + Eigen::Vector2d(0.01, 0.01)};
      }
    }
  }
  WriteFileAtomically(source, LabelMeToJson(broken));
  // The session fitted chair_03 already (case 1's front legs): a fresh cache fits the broken file.
  ConjoinState(&state).cache = std::make_shared<SourceCache>();
  std::string why;
  const bool picked = PickPart(&state, "back", "chair_03", &why);
  FinishStages(&state);
  WriteFileAtomically(source, text);  // the next case in this process reads it
  REQUIRE_MESSAGE(picked, why);
  REQUIRE(state.errors.size() == 1);
  INFO(state.errors[0]);
  CHECK(state.errors[0].rfind("front_leg and back picked from chair_03.json: " + source + ": axis_z: ", 0) == 0);
  CHECK(state.errors[0].find("the coordinate frame is degenerate") != std::string::npos);
  CHECK(state.errors[0].find("workbench.spec.json") == std::string::npos);
  REQUIRE(ConjoinResult(state) != nullptr);
  CHECK(ConjoinResult(state)->composition == before);  // the composite shown, not wiped
  CHECK_FALSE(ConjoinResult(state)->usable);
  const std::vector<ComposePart>& now = ConjoinState(state).parts;
  REQUIRE(now.size() == picks.size());
  for (size_t i = 0; i < picks.size(); ++i) {
    CHECK(now[i].component == picks[i].component);
    CHECK(now[i].from_path == picks[i].from_path);  // back from chair_02 again
  }
}

TEST_CASE("a spec naming a component its source lacks: one error naming the spec and the field") {
  const std::string spec = testing::ComposeDemoDir() + "/chair/composites/bad.spec.json";
  WriteFileAtomically(spec, R"({"category": "chair", "base": "../chair_01.json",
      "parts": [{"component": "back#7", "from": "../chair_02.json"}]})");
  AppState state;
  state.headless = true;
  OpenPath(&state, spec);
  FinishStages(&state);
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0].rfind(spec + ": parts[0].component: ", 0) == 0);
  CHECK(ConjoinResult(state) != nullptr);
  CHECK(ConjoinResult(state)->composition == nullptr);
  fs::remove(spec);
}

TEST_CASE("the compose stage's script actions validate their fields") {
  const auto error = [](const std::string& action) {
    return testing::InputErrorMessage(
        [&] { ParseScript(R"({"actions": [)" + action + "]}", "s.json", ""); });
  };
  CHECK(error(R"({"action": "compose_view", "view": "side"})") ==
        "s.json: actions[0].view: unknown view: valid are composite, before_colour, warp");
  CHECK(error(R"({"action": "compose_view", "bfs_steps": -2})") ==
        "s.json: actions[0].bfs_steps: expected a number of steps (>= 0) or \"all\"");
  CHECK(error(R"({"action": "compose", "scale": -1})") ==
        "s.json: actions[0].scale: a weight must be >= 0");
  CHECK(error(R"({"action": "compose", "warp": "homography"})") ==
        "s.json: actions[0].warp: unknown warp: valid are moments, least-squares");
  CHECK(error(R"({"action": "pick", "type": "back"})") ==
        "s.json: actions[0].from: expected an image of the dataset (stem or path), or null for "
        "the base's own");
  CHECK(error(R"({"action": "run", "stage": "lsq"})") ==
        "s.json: actions[0].stage: unknown stage 'lsq': valid stages are annotate, calibration, proxy_fit, "
        "conjoin, em");
}

TEST_CASE("a solve of the compose stage on the worker thread is cancelled and collected") {
  AppState state;
  OpenCase(&state);
  state.headless = false;  // the worker thread
  const Composition* before = &Composed(state);
  RunStage(&state, kConjoinStage);
  // Until the new output is collected the views show the last one.
  CHECK(ConjoinResult(state) == nullptr);
  REQUIRE(DisplayedConjoin(state) != nullptr);
  CHECK(DisplayedConjoin(state)->composition.get() == before);
  state.slot(kConjoinStage).runner.Cancel();
  state.slot(kConjoinStage).runner.Join();
  PollStages(&state, 0.0);
  const ConjoinOutput* out = ConjoinResult(state);
  REQUIRE(out != nullptr);  // finished one way or the other, and collected
  const Termination t = out->composition->solve.termination;
  CHECK((t == Termination::kUserStop || t == Termination::kConvergence));
}

TEST_CASE("the tour's §3.3 steps compose chair_02's back and front legs onto chair_01") {
  AppState state;
  state.headless = true;
  state.demo_dir = testing::AppDemoDir();
  int steps = 0;
  for (const TourStep& step : ParseTour(EmbeddedTourJson(), "tour.json")) {
    if (step.reference.find("§3.3") == std::string::npos) continue;
    ++steps;
    for (const std::string& text : step.actions_json) {
      ScriptInput input;
      ApplyAction(nlohmann::json::parse(text), "", &state, &input);
      FinishStages(&state);
    }
  }
  CHECK(steps == 3);
  REQUIRE(state.errors.empty());
  CHECK(state.active_stage == kConjoinStage);
  CHECK(ConjoinState(state).view == ComposeView::kComposite);
  CHECK(state.shown("colour"));
  const Composition& c = Composed(state);
  for (const ComposedComponent& part : c.components) {
    const std::string from = StemOf(c.sources[part.source]->path);
    CHECK(from == (part.type == "back" || part.type == "front_leg" ? "chair_02" : "chair_01"));
  }
}

}  // namespace
}  // namespace viewaware::app
