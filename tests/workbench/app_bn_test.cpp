// The BN stage "em" (issue 11, item 7): a model file opens the BN panel, re-trained on its
// features with one EM trace per candidate; J bars, the posterior heat map, the candidate
// list, the gallery of synthesised objects and its link into the compose stage; Cancel of the
// search and of the gallery; Run on an up-to-date network; bad input.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/script.h"
#include "app/session.h"
#include "app/stage_conjoin.h"
#include "app/stage_em.h"
#include "app_bn_test.h"
#include "app_test_util.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace {

namespace fs = std::filesystem;

// Runs `actions` (a JSON array's text) and draws two more frames.
void Run(Workbench* workbench, const std::string& actions) {
  EnqueueScript(ParseScript("{\"actions\": " + actions + "}", "bn.json", ""), &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(testing::FreshDir("app_bn"), &why) >= 0);
  workbench->Frame();
  workbench->Frame();
}

std::unique_ptr<Workbench> OpenModel() {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  Run(workbench.get(), R"([{"action": "open", "path": ")" + testing::BnModelPath() + R"("}])");
  REQUIRE(workbench->state().errors.empty());
  REQUIRE(EmState(workbench->state()).result);
  return workbench;
}

TEST_CASE("a model file opens the BN panel: one EM curve per candidate, the file's chosen structure") {
  auto workbench = OpenModel();
  const AppState& state = workbench->state();
  const BnResult& result = *EmState(state).result;
  const BnModelFile file = ReadBnModelFile(testing::BnModelPath());
  CHECK(state.active_stage == kEmStage);
  CHECK(state.dataset.size() == testing::kBnDemoImages);  // the training images' folder
  const auto& candidates = result.file.search.candidates;
  REQUIRE(candidates.size() >= 2);
  CHECK(result.traces.size() == candidates.size());
  CHECK(EmState(state).drawn_curves == static_cast<int>(candidates.size()));
  CHECK(EmState(state).drawn_bars == static_cast<int>(candidates.size()));
  // Re-trained with train's seed and restarts: the file's search again.
  CHECK(result.file.search.chosen == file.search.chosen);
  CHECK(result.file.model.structure == file.model.structure);
  for (size_t i = 0; i < candidates.size(); ++i) {
    CAPTURE(i);
    const Trace& trace = result.traces[i];
    CHECK(trace.header.stage == "em");
    CHECK(trace.header.source.find(candidates[i].structure.ToString(result.file.data.types)) != std::string::npos);
    // MAP-EM never decreases its objective.
    const std::vector<double> objective = MapObjective(trace);
    REQUIRE(!objective.empty());
    for (size_t k = 1; k < objective.size(); ++k) CHECK(objective[k] >= objective[k - 1] - 1e-9 * std::abs(objective[k]));
    CHECK(objective.back() == doctest::Approx(candidates[i].log_likelihood + candidates[i].log_prior).epsilon(1e-9));
  }
  // The slot shows the chosen candidate's trace, the cursor at its end.
  const StageSlot& slot = state.slot(kEmStage);
  CHECK(slot.trace.iterations.size() == result.traces[result.file.search.chosen].iterations.size());
  CHECK(slot.iteration == static_cast<int>(slot.trace.iterations.size()) - 1);
  CHECK(state.status.rfind("em: structure search CONVERGENCE, " + std::to_string(candidates.size()) + " candidates", 0) == 0);
}

TEST_CASE("the chosen bar is the argmax of J, and selecting a candidate scrubs its trace") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  const BnResult& result = *EmState(state).result;
  const auto& candidates = result.file.search.candidates;
  const auto best = std::max_element(candidates.begin(), candidates.end(),
                                     [](const auto& a, const auto& b) { return a.bic < b.bic; });
  CHECK(EmState(state).drawn_chosen_bar == static_cast<int>(best - candidates.begin()));
  CHECK(result.file.search.chosen == static_cast<int>(best - candidates.begin()));
  const int other = result.file.search.chosen == 0 ? 1 : 0;
  Run(workbench.get(), R"([{"action": "bn", "candidate": )" + std::to_string(other) +
                           R"(}, {"action": "iteration", "value": "first"}])");
  CHECK(EmState(state).candidate == other);
  CHECK(state.slot(kEmStage).trace.header.source == result.traces[other].header.source);
  CHECK(state.slot(kEmStage).iteration == 0);
  Run(workbench.get(), R"([{"action": "bn", "candidate": 99}])");
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == "bn: no candidate 99: the search has " + std::to_string(candidates.size()));
}

TEST_CASE("the posterior: one row per training image, each a distribution, and a row shows its image") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  const BnResult& result = *EmState(state).result;
  const BnPosterior& posterior = result.posterior;
  REQUIRE(posterior.r.rows() == testing::kBnDemoImages);
  CHECK(posterior.r.cols() == result.file.model.structure.r);
  for (int k = 0; k < testing::kBnDemoImages; ++k) {
    CHECK(posterior.r.row(k).sum() == doctest::Approx(1.0));
    for (const Eigen::MatrixXd& s : posterior.s) CHECK(s.row(k).sum() == doctest::Approx(1.0));
  }
  CHECK(EmState(state).drawn_rows == testing::kBnDemoImages);
  Run(workbench.get(), R"([{"action": "bn", "hover_image": "chair_03"}])");
  CHECK(EmState(state).forced_image == 2);
  Run(workbench.get(), R"([{"action": "bn", "hover_image": "chair_99"}])");
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == "bn: no training image \"chair_99\" in the network");
}

TEST_CASE("the gallery: the most probable connected sets, and opening one composes its spec") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  Run(workbench.get(), R"([{"action": "gallery", "count": 4}])");
  const EmData& data = EmState(state);
  REQUIRE(data.gallery.size() == 4);
  const CategorySpec chair = LoadCategorySpec("chair");
  for (size_t i = 0; i < data.gallery.size(); ++i) {
    CAPTURE(i);
    const GalleryItem& item = data.gallery[i];
    if (i > 0) CHECK(item.set.probability <= data.gallery[i - 1].set.probability);
    CHECK(ComponentSetConnects(chair, data.result->file.data, item.set));
    CHECK(item.error == "");
    CHECK_FALSE(item.composite.empty());
  }
  Run(workbench.get(), R"([{"action": "gallery", "viewpoint": 0}])");
  REQUIRE_FALSE(data.gallery.empty());
  for (const GalleryItem& item : data.gallery) CHECK(item.set.viewpoint == 0);
  const ComposeSpec spec = data.gallery[1].spec;
  Run(workbench.get(), R"([{"action": "gallery_open", "index": 1}])");
  REQUIRE(state.errors.empty());
  CHECK(state.active_stage == kConjoinStage);
  CHECK(fs::equivalent(state.annotation_path, spec.base_path));
  const ConjoinData& conjoin = ConjoinState(state);
  REQUIRE(conjoin.parts.size() == spec.parts.size());
  for (size_t i = 0; i < spec.parts.size(); ++i) {
    CHECK(conjoin.parts[i].component == spec.parts[i].component);
    CHECK(conjoin.parts[i].from_path == spec.parts[i].from_path);
  }
  CHECK(conjoin.spec_extra.value("without", nlohmann::ordered_json::array()) ==
        spec.extra.value("without", nlohmann::ordered_json::array()));
  REQUIRE(ConjoinResult(state) != nullptr);
  CHECK(ConjoinResult(state)->usable);
  // The network stays: back to the em stage, the curves are there.
  Run(workbench.get(), R"([{"action": "stage", "name": "em"}])");
  CHECK(EmState(state).drawn_curves == static_cast<int>(EmState(state).result->traces.size()));
  CHECK_FALSE(state.slot(kEmStage).trace.iterations.empty());
  Run(workbench.get(), R"([{"action": "gallery", "viewpoint": 99}])");
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == "gallery: viewpoint 99 is outside 0.." +
                               std::to_string(EmState(state).result->file.data.viewpoints - 1) +
                               " (the model's viewpoint clusters)");
}

// The last message posted.
std::string LastMessage(const AppState& state) {
  return state.messages.empty() ? std::string() : state.messages.back().text;
}

// Presses Cancel on the em stage's running worker and collects what it gives back.
const EmOutput& CancelAndCollect(AppState* state) {
  StageSlot& slot = state->slot(kEmStage);
  REQUIRE(slot.runner.busy());
  slot.runner.Cancel();
  slot.runner.Join();
  PollStages(state, 0.0);
  REQUIRE(slot.output);
  return As<EmOutput>(*slot.output);
}

TEST_CASE("Cancel stops the structure search on the worker: USER_STOP, the finished network stays") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  const std::shared_ptr<const BnResult> before = EmState(state).result;
  const size_t full = before->file.search.candidates.size();
  REQUIRE(full >= 3);
  state.headless = false;  // the worker thread
  RerunSearch(&state);
  const StageSlot& slot = state.slot(kEmStage);
  const EmOutput& out = CancelAndCollect(&state);
  CHECK(out.cancelled);
  CHECK_FALSE(out.usable);
  CHECK(out.candidates >= 1);
  CHECK(static_cast<size_t>(out.candidates) < full);  // it stopped early
  CHECK(out.brief_report.rfind("em: structure search USER_STOP, " + std::to_string(out.candidates) + " candidate", 0) == 0);
  // Nothing partial is shown as the search's result: the finished network, its trace, stay.
  CHECK(EmState(state).result == before);
  CHECK(slot.trace.header.source == before->traces[before->file.search.chosen].header.source);
  const std::string note = "the structure search was cancelled after " + std::to_string(out.candidates) +
                           (out.candidates == 1 ? " candidate" : " candidates") +
                           ": the network shown is the one before; Run searches again";
  CHECK(EmState(state).search_note == note);
  CHECK(LastMessage(state) == "em: " + note);
  // The network shown is still a finished search of these inputs: Run does nothing.
  std::string why;
  CHECK(EmUpToDate(state, &why));
}

TEST_CASE("a search stopped after some candidates, with no network shown, is its best so far marked cancelled") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  const size_t full = EmState(state).result->file.search.candidates.size();
  // Stops at the third candidate's EM, as Cancel would (deterministically).
  struct StopAtThird : SolverObserver {
    int starts = 0;
    void OnStart(const TraceHeader&) override { ++starts; }
    ObserverAction OnIteration(const IterationRecord&) override {
      return starts >= 3 ? ObserverAction::kStop : ObserverAction::kContinue;
    }
  } stop;
  const StageDescriptor& em = *FindStage(kEmStage);
  std::string why;
  std::unique_ptr<StageInput> input = em.make_input(state, &why);
  REQUIRE(input);
  const std::unique_ptr<StageOutput> output = em.make_stage()->Run(*input, {&stop});
  const EmOutput& out = As<EmOutput>(*output);
  REQUIRE(out.result);
  CHECK(out.cancelled);
  CHECK_FALSE(out.usable);
  CHECK(out.candidates == 3);
  CHECK(out.result->file.search.termination == Termination::kUserStop);
  EmState(&state).result.reset();  // no network shown
  EmState(&state).gallery.clear();
  em.apply(&state, *output);
  workbench->Frame();
  const EmData& data = EmState(state);
  REQUIRE(data.result == out.result);
  CHECK(data.result->cancelled());
  CHECK(data.result->file.search.candidates.size() < full);
  CHECK(data.search_note ==
        "the structure search was cancelled after 3 candidates: the best structure so far, not the search's choice; "
        "Run searches again");
  CHECK(data.gallery.empty());  // no gallery of a network the search did not choose
  CHECK_FALSE(GalleryBusy(state));
  CHECK_FALSE(EmUpToDate(state, &why));  // Run finishes the search
}

TEST_CASE("Cancel stops the gallery's compositing thread: fewer objects than asked, marked cancelled") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  state.headless = false;  // the compositing thread
  EmData& data = EmState(&state);
  data.gallery_count = 16;
  StartGallery(&state);
  REQUIRE(GalleryBusy(state));
  StopGallery(&state);
  data.job->thread.join();
  PollGallery(&state);
  CHECK_FALSE(data.job);
  REQUIRE(data.gallery_requested == 16);  // 16 connected sets to composite
  CHECK(data.gallery_cancelled);
  CHECK(data.gallery.size() < 16);
  for (const GalleryItem& item : data.gallery) CHECK((!item.composite.empty() || !item.error.empty()));
  CHECK(LastMessage(state) == "gallery: cancelled after " + std::to_string(data.gallery.size()) + " of 16 composites");
  // A new gallery is complete again.
  state.headless = true;
  Run(workbench.get(), R"([{"action": "gallery", "count": 5}])");
  CHECK_FALSE(data.gallery_cancelled);
  CHECK(data.gallery.size() == 5);
}

TEST_CASE("Run on a searched network does nothing unless its inputs changed, and Re-run search searches") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  const StageSlot& slot = state.slot(kEmStage);
  const std::shared_ptr<const BnResult> before = EmState(state).result;
  const int solves = slot.solves_started;
  Run(workbench.get(), R"([{"action": "bn", "candidate": 1}, {"action": "iteration", "value": 2},
                          {"action": "run", "stage": "em"}])");
  CHECK(slot.solves_started == solves);
  CHECK(EmState(state).result == before);
  CHECK(EmState(state).candidate == 1);  // the user's place is kept
  CHECK(slot.iteration == 2);
  CHECK(LastMessage(state) == "em: the network is up to date (model " + testing::BnModelPath() +
                                  ", seed 1, 4 restarts, max |R| 8, max |S| 8): nothing to run; \"Re-run search\" "
                                  "in the solver panel searches again");
  Run(workbench.get(), R"([{"action": "bn", "rerun_search": true}])");
  CHECK(slot.solves_started == solves + 1);
  CHECK(EmState(state).result != before);
  CHECK(EmState(state).result->file.model.structure == before->file.model.structure);
  // A changed input: Run searches.
  EmState(&state).options.em.restarts = 2;
  Run(workbench.get(), R"([{"action": "run", "stage": "em"}])");
  CHECK(slot.solves_started == solves + 2);
  CHECK(EmState(state).result->input_key.find("seed 1, 2 restarts") != std::string::npos);
}

TEST_CASE("the candidate list names every candidate beside the curves and lights the one highlighted") {
  auto workbench = OpenModel();
  AppState& state = workbench->state();
  const int n = static_cast<int>(EmState(state).result->traces.size());
  CHECK(EmState(state).drawn_list_rows == n);
  CHECK(EmState(state).drawn_highlight == -1);
  Run(workbench.get(), R"([{"action": "bn", "highlight": )" + std::to_string(n - 1) + "}]");
  CHECK(EmState(state).drawn_highlight == n - 1);
  Run(workbench.get(), R"([{"action": "bn", "highlight": null}])");
  CHECK(EmState(state).drawn_highlight == -1);
  Run(workbench.get(), R"([{"action": "bn", "highlight": 99}])");
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == "bn: no candidate 99 to highlight: " + std::to_string(n) + " EM runs");
}

// The demo chairs' folder open at its first image, the em stage active (no model file).
void OpenChairFolderAtEm(AppState* state) {
  state->headless = true;
  REQUIRE(OpenPath(state, testing::BnDemoDir() + "/chair"));
  REQUIRE(SelectEntry(state, 0));
  FinishStages(state);
  state->active_stage = kEmStage;
}

TEST_CASE("em trains on the open image's category folder without a model file") {
  AppState state;
  OpenChairFolderAtEm(&state);
  RunStage(&state, kEmStage);
  FinishStages(&state);
  REQUIRE(state.errors.empty());
  REQUIRE(EmState(state).result);
  CHECK(EmState(state).result->file.data.observations.size() == testing::kBnDemoImages);
  CHECK(EmState(state).result->traces.size() == EmState(state).result->file.search.candidates.size());
  // The same features and search as the model file's.
  const BnModelFile file = ReadBnModelFile(testing::BnModelPath());
  CHECK(EmState(state).result->file.model.structure == file.model.structure);
}

TEST_CASE("Cancel while the folder's annotations are fitted stops the fit: nothing trained, the note says why") {
  AppState state;
  OpenChairFolderAtEm(&state);
  state.headless = false;  // the worker thread
  RunStage(&state, kEmStage);
  const EmOutput& out = CancelAndCollect(&state);  // fitting 8 annotations takes far longer
  CHECK(out.cancelled);
  CHECK_FALSE(out.usable);
  CHECK(out.candidates == 0);
  CHECK(out.fit_cancelled.find("/chair: cancelled after ") != std::string::npos);
  CHECK(out.fit_cancelled.find(" of 8 annotations") != std::string::npos);
  CHECK(out.brief_report == "em: " + out.fit_cancelled);
  CHECK_FALSE(EmState(state).result);
  CHECK(EmState(state).search_note ==
        "the training was cancelled while fitting the folder (" + out.fit_cancelled + "): nothing was fitted; Run searches again");
  CHECK(state.errors.empty());
}

TEST_CASE("bad model files and BN actions: one line naming the file, the field and the reason") {
  const std::string dir = testing::FreshDir("app_bn_bad");
  nlohmann::ordered_json model = nlohmann::ordered_json::parse(ReadFileToString(testing::BnModelPath()));
  model["version"] = 1;
  const std::string path = dir + "/v1.json";
  WriteFileAtomically(path, model.dump());
  AppState state;
  state.headless = true;
  CHECK_FALSE(OpenPath(&state, path));
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == path + ": version: 1, this build reads version 2 (train the model again)");
  CHECK_FALSE(EmState(state).result);
  model["version"] = kBnModelFileVersion;
  model["P(R)"] = {0.5, 0.7};
  WriteFileAtomically(path, model.dump());
  state.errors.clear();
  CHECK_FALSE(OpenPath(&state, path));
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0].rfind(path + ": P(R)", 0) == 0);
  const auto fails = [](const std::string& action) {
    try {
      ParseScript("{\"actions\": [" + action + "]}", "bn.json", "");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(fails(R"({"action": "bn", "candidate": "best"})") ==
        "bn.json: actions[0].candidate: expected a candidate index or \"chosen\"");
  CHECK(fails(R"({"action": "gallery", "count": 0})") == "bn.json: actions[0].count: expected 1..64 objects");
  CHECK(fails(R"({"action": "gallery", "viewpoint": "front"})") ==
        "bn.json: actions[0].viewpoint: expected a viewpoint cluster (0..|V|-1) or \"all\"");
  CHECK(fails(R"({"action": "gallery_open"})") == "bn.json: actions[0].index: missing: expected a number");
  CHECK(fails(R"({"action": "bn", "highlight": "all"})") == "bn.json: actions[0].highlight: expected a candidate index, or null");
  CHECK(fails(R"({"action": "bn", "rerun_search": 1})") == "bn.json: actions[0].rerun_search: expected true or false");
}

}  // namespace
}  // namespace viewaware::app
