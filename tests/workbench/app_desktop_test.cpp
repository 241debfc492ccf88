// The desktop habits of issue 14, headless: recent files, the dataset filter box and its
// arrow keys, the dataset list's height and the selected row's contrast, the energy plot's
// tick labels, the status bar's E = 2 x cost explanation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/script.h"
#include "app/undo.h"
#include "app/unsaved_guard.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"
#include "app_test_util.h"

namespace viewaware::app {
namespace {

namespace fs = std::filesystem;

std::string DemoAnnotation(const std::string& stem) {
  const std::string category = stem.substr(0, stem.rfind('_'));
  return (fs::path(testing::AppDemoDir()) / category / (stem + ".json")).lexically_normal().string();
}

void SetFilter(AppState* state, const std::string& text) {
  REQUIRE(text.size() < sizeof(state->dataset_filter));
  std::copy(text.begin(), text.end(), state->dataset_filter);
  state->dataset_filter[text.size()] = '\0';
}

std::vector<std::string> Stems(const AppState& state, const std::vector<int>& rows) {
  std::vector<std::string> stems;
  for (const int i : rows) stems.push_back(state.dataset.at(i).stem);
  return stems;
}

void Run(AppState* state, const char* command) {
  const Command* found = FindCommand(command);
  REQUIRE(found != nullptr);
  RunCommand(state, *found);
}

// Runs `actions` (a JSON array's text) on `workbench` and renders two more frames.
void RunActions(Workbench* workbench, const std::string& actions) {
  EnqueueScript(ParseScript("{\"actions\": " + actions + "}", "test.json", ""),
                &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(testing::FreshDir("app_desktop_out"), &why) >= 0);
  workbench->Frame();
  workbench->Frame();
}

// A headless 1280 x 800 workbench on the test demo, chair_01 fitted, the proxy fit shown.
std::unique_ptr<Workbench> FittedChairWorkbench() {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  testing::OpenTestDemo(&workbench->state());
  RunActions(workbench.get(), R"([{"action": "select", "image": "chair_01"},
      {"action": "stage", "name": "proxy_fit"}])");
  return workbench;
}

// The dataset rows drawn (visible) in the last frame, by entry index.
std::map<int, Rect> DrawnRows(const AppState& state) {
  std::map<int, Rect> rows;
  const std::string prefix = "dataset_row_";
  for (const auto& [name, rect] : state.item_rects) {
    if (name.rfind(prefix, 0) == 0) rows[std::stoi(name.substr(prefix.size()))] = rect;
  }
  return rows;
}

TEST_CASE("recent files: most recent first, no duplicates, at most 8, a missing one kept") {
  testing::EnsureTestDemo();
  AppState state;
  state.headless = true;
  const std::string chair = DemoAnnotation("chair_01"), cup = DemoAnnotation("cup_01");
  REQUIRE(OpenPath(&state, chair));
  REQUIRE(OpenPath(&state, cup));
  CHECK(state.recent_files == std::vector<std::string>{cup, chair});
  // Opening one again moves it to the front instead of adding it twice.
  REQUIRE(OpenPath(&state, chair));
  CHECK(state.recent_files == std::vector<std::string>{chair, cup});
  // A relative path is remembered as the same absolute one.
  const fs::path relative = fs::relative(cup, fs::current_path());
  REQUIRE(OpenPath(&state, relative.string()));
  CHECK(state.recent_files == std::vector<std::string>{cup, chair});

  // Ten distinct files (the demo's folders count): the last eight, newest first.
  std::vector<std::string> opened;
  for (const char* category : {"chair", "cup", "lamp", "robot", "toy_plane"}) {
    for (const char* n : {"_01", "_02"}) opened.push_back(DemoAnnotation(std::string(category) + n));
  }
  for (const std::string& path : opened) REQUIRE(OpenPath(&state, path));
  REQUIRE(state.recent_files.size() == 8);
  CHECK(state.recent_files.front() == opened.back());
  CHECK(state.recent_files.back() == opened[2]);
  CHECK(std::find(state.recent_files.begin(), state.recent_files.end(), opened[1]) ==
        state.recent_files.end());

  // A recent entry whose file has gone: "PATH: no such file", the open document kept as it
  // was, and the entry kept where it was (the file may come back, e.g. a folder not mounted
  // now).
  const std::string dir = testing::FreshDir("app_desktop_recent");
  const std::string gone = dir + "/gone.json";
  const fs::path lamp = DemoAnnotation("lamp_01");
  fs::copy_file(lamp, gone);
  for (const char* name : {"lamp_01.png", "category.json"}) {
    fs::copy_file(lamp.parent_path() / name, fs::path(dir) / name);
  }
  REQUIRE(OpenPath(&state, gone));
  REQUIRE(OpenPath(&state, cup));
  const std::vector<std::string> before = state.recent_files;
  REQUIRE(before.at(1) == gone);
  fs::remove(gone);
  state.errors.clear();
  CHECK_FALSE(OpenPath(&state, before.at(1)));
  REQUIRE(state.errors.size() == 1);
  CHECK(state.errors[0] == gone + ": no such file");
  CHECK(state.object);
  CHECK(state.annotation_path == cup);
  CHECK(state.recent_files == before);
}

// The up handle dragged 6 px up from `up` and released, as FrameHandles does.
void DragUp(AppState* state, const Eigen::Vector2d& up) {
  PushUndo(state, TakeSnapshot(*state));
  state->object->frame.up = up + Eigen::Vector2d(0, -6);
  HandleMoved(state);
  FinishStages(state);
}

// Issue 30 item 2: unsaved edits are asked about before a quit, another image, another file.
TEST_CASE("unsaved edits: quit, the next image and another file ask first, then Cancel, Discard or Save") {
  const std::string dir = testing::FreshDir("app_desktop_unsaved");
  const fs::path chair = DemoAnnotation("chair_01");
  for (const char* name : {"chair_01.json", "chair_01.png", "chair_02.json", "chair_02.png", "category.json"}) {
    fs::copy_file(chair.parent_path() / name, fs::path(dir) / name);
  }
  AppState state;
  state.headless = true;
  REQUIRE(OpenPath(&state, dir));
  REQUIRE(SelectEntry(&state, 0));
  FinishStages(&state);
  // Nothing unsaved: quit at once.
  RunCommand(&state, *FindCommand("quit"));
  CHECK(state.quit_requested);
  CHECK_FALSE(state.unsaved);
  state.quit_requested = false;
  // A frame handle dragged: the annotation is modified; quit asks, Cancel keeps everything.
  const std::string saved_text = ReadFileToString(dir + "/chair_01.json");
  const Eigen::Vector2d up = state.object->frame.up;
  DragUp(&state, up);
  REQUIRE(HasUnsavedEdits(state));
  RunCommand(&state, *FindCommand("quit"));
  CHECK_FALSE(state.quit_requested);
  REQUIRE(state.unsaved);
  CHECK(state.unsaved->action == "quit");
  AnswerUnsaved(&state, UnsavedAnswer::kCancel);
  CHECK_FALSE(state.unsaved);
  CHECK_FALSE(state.quit_requested);
  CHECK(HasUnsavedEdits(state));
  // Down (the next image) asks too; Discard goes there and drops the edit.
  RunCommand(&state, *FindCommand("next_image"));
  REQUIRE(state.unsaved);
  CHECK(state.unsaved->action == "open another image");
  CHECK(state.selected_entry == 0);
  AnswerUnsaved(&state, UnsavedAnswer::kDiscard);
  CHECK(state.selected_entry == 1);
  CHECK_FALSE(HasUnsavedEdits(state));
  CHECK(ReadFileToString(dir + "/chair_01.json") == saved_text);  // the file as it was
  // Save writes the file, then the action runs.
  RunCommand(&state, *FindCommand("previous_image"));
  FinishStages(&state);
  DragUp(&state, up);
  RunCommand(&state, *FindCommand("quit"));
  AnswerUnsaved(&state, UnsavedAnswer::kSave);
  CHECK(state.quit_requested);
  const LabelMeDocument written = ReadLabelMe(dir + "/chair_01.json");
  CHECK(written.shapes[FindShape(written, "up")].points[0] == up + Eigen::Vector2d(0, -6));
  // A photo's annotation never saved: Save opens the Save dialog, and the quit waits for it.
  state.quit_requested = false;
  fs::copy_file(dir + "/chair_01.png", dir + "/photo.png");
  REQUIRE(OpenPath(&state, dir + "/photo.png"));
  REQUIRE(state.annotation->untitled);
  state.annotation->labelme.shapes.push_back(written.shapes[0]);
  REQUIRE(HasUnsavedEdits(state));
  RunCommand(&state, *FindCommand("quit"));
  AnswerUnsaved(&state, UnsavedAnswer::kSave);
  CHECK_FALSE(state.quit_requested);
  CHECK(state.file_dialog.open);
  CHECK(state.file_dialog.kind == "save_annotation");
  CHECK(state.messages.back().text == "choose where to save, then quit again");
}

TEST_CASE("the dataset filter: a case-insensitive part of the name or the category") {
  AppState state;
  state.dataset = {{"a.json", "mug_01", "cup"}, {"b.json", "chair_07", "chair"},
                   {"c.json", "Teacup_2", ""}, {"d.json", "lamp_01", "lamp"}};
  CHECK(FilteredEntries(state) == std::vector<int>{0, 1, 2, 3});
  SetFilter(&state, "CUP");  // the category of mug_01, the name of Teacup_2
  CHECK(FilteredEntries(state) == std::vector<int>{0, 2});
  SetFilter(&state, "07");
  CHECK(FilteredEntries(state) == std::vector<int>{1});
  SetFilter(&state, "sofa");
  CHECK(FilteredEntries(state).empty());
  SetFilter(&state, "");
  CHECK(FilteredEntries(state).size() == 4);
}

TEST_CASE("the dataset filter narrows the drawn rows, and Up / Down walk only those") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemo(&state);
  REQUIRE(state.dataset.size() == 10);
  const int chair = FindEntry(state, "chair_01"), cup1 = FindEntry(state, "cup_01"),
            cup2 = FindEntry(state, "cup_02"), lamp = FindEntry(state, "lamp_01");
  REQUIRE(chair >= 0);
  REQUIRE(cup1 >= 0);
  REQUIRE(cup2 >= 0);
  REQUIRE(lamp >= 0);

  SetFilter(&state, "Cup");
  CHECK(Stems(state, FilteredEntries(state)) == std::vector<std::string>{"cup_01", "cup_02"});
  workbench->Frame();
  std::map<int, Rect> rows = DrawnRows(state);
  REQUIRE(rows.size() == 2);  // the "2 of 10 annotations" the panel prints
  CHECK(rows.count(cup1) == 1);
  CHECK(rows.count(cup2) == 1);

  // From a hidden entry Down goes to the first shown one after it, then only among those.
  REQUIRE(SelectEntry(&state, chair));
  Run(&state, "next_image");
  CHECK(state.selected_entry == cup1);
  Run(&state, "next_image");
  CHECK(state.selected_entry == cup2);
  Run(&state, "next_image");  // the last shown row: stays
  CHECK(state.selected_entry == cup2);
  Run(&state, "previous_image");
  CHECK(state.selected_entry == cup1);
  Run(&state, "previous_image");  // the first shown row: stays (not chair_02 above it)
  CHECK(state.selected_entry == cup1);
  // From a hidden entry below the shown ones, Up goes to the last shown one.
  REQUIRE(SelectEntry(&state, lamp));
  Run(&state, "previous_image");
  CHECK(state.selected_entry == cup2);

  // Cleared: every entry again, drawn from the top, and Down walks the whole list.
  SetFilter(&state, "");
  CHECK(FilteredEntries(state).size() == 10);
  REQUIRE(SelectEntry(&state, 0));
  state.scroll_to_selected = true;
  workbench->Frame();
  workbench->Frame();
  rows = DrawnRows(state);
  CHECK(rows.size() >= 6);
  CHECK(rows.count(0) == 1);
  Run(&state, "next_image");
  CHECK(state.selected_entry == 1);
}

// WCAG 2 relative luminance of an sRGB pixel, and the contrast ratio of two.
double Luminance(const std::uint8_t* p) {
  double l = 0.0;
  const double weights[3] = {0.2126, 0.7152, 0.0722};
  for (int k = 0; k < 3; ++k) {
    const double c = p[k] / 255.0;
    l += weights[k] * (c <= 0.03928 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  }
  return l;
}

double Contrast(const std::uint8_t* a, const std::uint8_t* b) {
  const double la = Luminance(a), lb = Luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

TEST_CASE("the dataset list shows six rows at 1280 x 800, the selected row's text readable") {
  auto workbench = testing::HeadlessWorkbench(1280, 800);
  REQUIRE(workbench);
  AppState& state = workbench->state();
  testing::OpenTestDemo(&state);
  RunActions(workbench.get(), R"([{"action": "select", "image": "chair_02"}])");
  workbench->Frame(true);
  const Image& frame = workbench->last_capture();
  REQUIRE(frame.width == 1280);
  REQUIRE(frame.height == 800);

  REQUIRE(state.item_rects.count("dataset_list") == 1);
  const Rect list = state.item_rects.at("dataset_list");
  const std::map<int, Rect> rows = DrawnRows(state);
  REQUIRE(!rows.empty());
  const float row_h = rows.begin()->second.h;
  int whole = 0;  // rows entirely inside the list
  for (const auto& [index, row] : rows) {
    whole += row.y >= list.y && row.y + row.h <= list.y + list.h + 0.5f;
  }
  CAPTURE(list.h);
  CAPTURE(row_h);
  CHECK(whole >= 6);
  CHECK(list.h / row_h >= 6.0f);

  // The selected row: its background is the commonest pixel right of the thumbnail; each of
  // its two lines (name, category) has text pixels of contrast >= 4.5 (WCAG AA) against it.
  REQUIRE(state.selected_entry == FindEntry(state, "chair_02"));
  REQUIRE(state.item_rects.count("dataset_selected_text") == 1);
  const Rect text = state.item_rects.at("dataset_selected_text");
  const int x0 = static_cast<int>(std::ceil(text.x)), x1 = static_cast<int>(text.x + text.w);
  const int y0 = static_cast<int>(std::ceil(text.y)), y1 = static_cast<int>(text.y + text.h);
  REQUIRE(x1 - x0 > 40);
  std::map<std::uint32_t, int> counts;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = frame.at(x, y);
      ++counts[(p[0] << 16) | (p[1] << 8) | p[2]];
    }
  }
  const std::uint32_t mode =
      std::max_element(counts.begin(), counts.end(), [](const auto& a, const auto& b) {
        return a.second < b.second;
      })->first;
  const std::uint8_t background[3] = {static_cast<std::uint8_t>(mode >> 16),
                                      static_cast<std::uint8_t>(mode >> 8),
                                      static_cast<std::uint8_t>(mode)};
  // Not the panel's dark grey: the selection's blue.
  CHECK(background[2] > background[0] + 30);
  const int middle = y0 + (y1 - y0) / 2;  // the name above, the category below
  for (const auto& [from, to] : {std::pair{y0, middle}, std::pair{middle, y1}}) {
    CAPTURE(from);
    double best = 1.0;
    for (int y = from; y < to; ++y) {
      for (int x = x0; x < x1; ++x) best = std::max(best, Contrast(frame.at(x, y), background));
    }
    CHECK(best >= 4.5);
  }
}

TEST_CASE("the energy plot labels two ticks on each axis, a log axis within a decade too") {
  auto workbench = FittedChairWorkbench();
  AppState& state = workbench->state();
  viz::LinePlotState& plot = state.active().energy_plot;
  REQUIRE(state.active().trace.iterations.size() >= 2);
  CHECK(plot.x_tick_labels.size() >= 2);
  CHECK(plot.y_tick_labels.size() >= 2);
  // Zoomed to less than a decade of energy (the axis is log10): the ends get labels.
  for (const auto& [lo, hi] : {std::pair{2.0, 5.0}, std::pair{1.5, 1.6}, std::pair{0.5, 3.0},
                               std::pair{1e-30, 9e-30}}) {
    CAPTURE(lo);
    CAPTURE(hi);
    plot.auto_fit = false;
    plot.y_min = std::log10(lo);
    plot.y_max = std::log10(hi);
    plot.x_min = 0.0;
    plot.x_max = 3.0;
    workbench->Frame();
    CHECK(plot.y_tick_labels.size() >= 2);
    CHECK(plot.x_tick_labels.size() >= 2);
    const std::vector<std::string> labels = plot.y_tick_labels;
    CHECK(std::set<std::string>(labels.begin(), labels.end()).size() == labels.size());
  }
}

TEST_CASE("the status bar's (?) beside E says E = 2 x cost, and the numbers agree") {
  auto workbench = FittedChairWorkbench();
  AppState& state = workbench->state();
  const std::string number = "([-+0-9.eE]+)";
  std::smatch cost, energy;
  INFO(state.status);
  REQUIRE(std::regex_search(state.status, cost, std::regex("cost " + number + " -> " + number)));
  REQUIRE(std::regex_search(state.status, energy, std::regex("; E " + number + " -> " + number)));
  for (int k = 1; k <= 2; ++k) {
    const double c = std::stod(cost[k].str()), e = std::stod(energy[k].str());
    CHECK(e == doctest::Approx(2.0 * c).epsilon(2e-3));  // both printed to 4 digits
  }
  state.messages.clear();  // the status bar shows the solver's report, not a message
  workbench->Frame();
  REQUIRE(state.item_rects.count("status_energy_help") == 1);
  const Rect help = state.item_rects.at("status_energy_help");
  CHECK(help.y > 760.0f);  // in the status bar at the bottom
  CHECK(state.item_tooltips.count("status_energy_help") == 0);  // not hovered: no tooltip
  RunActions(workbench.get(), "[{\"action\": \"hover\", \"x\": " +
                                  std::to_string(help.x + 0.5f * help.w) + ", \"y\": " +
                                  std::to_string(help.y + 0.5f * help.h) + "}]");
  state.messages.clear();
  workbench->Frame();
  REQUIRE(state.item_tooltips.count("status_energy_help") == 1);
  CHECK(state.item_tooltips.at("status_energy_help").find("E = 2 x cost") != std::string::npos);
}

}  // namespace
}  // namespace viewaware::app
