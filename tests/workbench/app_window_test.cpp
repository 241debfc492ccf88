// The workbench in a real GLFW window under Xvfb: a scripted session for a fixed number of
// frames, its framebuffer read back (--screenshot) and the X screen grabbed from outside
// (ImageMagick's import -window root). Each test has an Xvfb screen of its own
// (testing::InXvfb); DISPLAY is set only inside it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app_test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"
#include "viewaware/viz/capture.h"

namespace viewaware::app {
namespace {

TEST_CASE("a scripted session renders the panels in a real window under Xvfb") {
  if (!testing::HavePrograms("Xvfb import")) {
    MESSAGE("Xvfb or ImageMagick import missing: skipped");
    return;
  }
  testing::EnsureTestDemo();
  const std::string dir = testing::FreshDir("app_window");
  WriteFileAtomically(dir + "/session.json", R"({"actions": [
      {"action": "open", "path": ")" + testing::AppDemoDir() + R"("},
      {"action": "select", "image": 0}, {"action": "stage", "name": "proxy_fit"},
      {"action": "iteration", "value": "last"},
      {"action": "capture", "name": "ready.png"}]})");
  // The root window is grabbed once the script has run (its last action writes ready.png),
  // not after a fixed sleep: on a loaded machine the session may take longer to get there.
  const std::string command =
      "cd '" + dir + "' && " +
      testing::InXvfb("1280x800",
                      "sh -c '\"" WORKBENCH_BIN "\" --backend glfw --size 1280x800 --no-autosave "
                      "--script session.json --out . --frames 400 --screenshot framebuffer.png "
                      "> workbench.log 2>&1 & pid=$!; "
                      "i=0; while [ ! -f ready.png ] && [ $i -lt 1200 ]; do sleep 0.1; "
                      "i=$((i+1)); done; sleep 0.5; import -window root root.png; wait $pid'");
  REQUIRE(std::system(command.c_str()) == 0);

  const Image framebuffer = ReadImage(dir + "/framebuffer.png", true);
  CHECK(framebuffer.width == 1280);
  CHECK(framebuffer.height == 800);
  const Image root = ReadImage(dir + "/root.png");
  CHECK(root.width == 1280);
  // The image, 3D, energy and inspector panels hold drawn content, in both grabs.
  const int regions[4][4] = {{260, 80, 770, 420}, {805, 45, 1270, 350},
                             {260, 480, 770, 760}, {805, 420, 1270, 760}};
  for (const auto& r : regions) {
    INFO("region " << r[0] << "," << r[1] << " - " << r[2] << "," << r[3]);
    CHECK(testing::RegionStddev(framebuffer, r[0], r[1], r[2], r[3]) > 8.0);
    CHECK(testing::RegionStddev(root, r[0], r[1], r[2], r[3]) > 8.0);
  }
  // And the framebuffer matches the window golden within a loose tolerance.
  viz::SnapshotOptions options;
  options.golden_dir = testing::SourcePath("captures/workbench");
  options.output_dir = dir;
  options.renderer = "llvmpipe (GLX, Xvfb)";
  options.compare.channel_threshold = 24;
  options.compare.max_fraction = 0.02;
  const viz::CompareResult result = viz::CheckSnapshot("window_ui", framebuffer, options);
  INFO(result.message);
  CHECK(result.passed);
}

}  // namespace
}  // namespace viewaware::app

namespace viewaware::app {
namespace {

// The user's session, a shell script run inside Xvfb: once the solves have finished, 5 s of
// CPU with nothing touched (cpu.txt: CPU seconds before and after, from /proc/PID/stat); then
// a value typed into the focal prior (Ctrl held, a click, 1e9, Enter), 2.5e-2 typed into k1 (a
// click, the text, Enter), Down for the next image and Ctrl+Q to quit.
constexpr const char* kIdleSession = R"sh(
start "$1"
settle; sleep 1; t0=$(cpu $pid); sleep 5; t1=$(cpu $pid); echo "$t0 $t1" > cpu.txt
xdotool mousemove 60 566; settle; xdotool keydown ctrl; settle; xdotool click 1; settle
xdotool keyup ctrl; settle
xdotool type --delay 100 1e9; settle; xdotool key Return; settle; import -window root typed.png
xdotool mousemove 28 654; settle; xdotool click 1; settle
xdotool type --delay 100 2.5e-2; settle; xdotool key Return; settle
xdotool key Down; settle
quit
)sh";

// Runs the shell script `session` (its $1: the workbench; $2: the demo folder) in `dir` on
// an Xvfb screen of its own (InXvfb: xdotool never types into another test's window), with
// session.json beside it: the demo folder opened, its first image selected, then ready.png
// written. True when the script exited with status 0.
// What every session script starts with. start WORKBENCH: the workbench ($pid) on
// session.json, until it has written ready.png. cpu PID: its CPU seconds. settle: until the
// workbench ($pid) has drawn the last input: an idle window uses no CPU, so a quiet
// half-second means it has caught up (at most 60 s); a slow machine (the sanitizer build, a
// loaded CI host) would otherwise merge inputs sent after fixed sleeps into one frame, or
// miss them. quit: Ctrl+Q once settled, and if the workbench is still there 10 s later,
// File > Quit with the mouse (quit.txt says which); the script's status is then the
// workbench's (killed: not 0). After the shrink test's resize, about one Ctrl+Q in four is
// lost under load while the mouse still works (not understood yet: the window has the
// focus and the pointer); the fallback keeps that from failing tests about other things.
constexpr const char* kSessionPrelude = R"sh(
start() {
  "$1" --backend glfw --size 1280x800 --no-autosave --script session.json --out . --state-out state.json \
      > workbench.log 2>&1 &
  pid=$!
  i=0; while [ ! -f ready.png ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i+1)); done
}
cpu() { awk -v t="$(getconf CLK_TCK)" '{print ($14 + $15) / t}' /proc/$1/stat; }
settle() {
  sleep 0.3; a=$(cpu $pid); n=0
  while [ $n -lt 120 ]; do
    sleep 0.5; b=$(cpu $pid); n=$((n + 1))
    awk -v a="$a" -v b="$b" 'BEGIN { exit !(b - a < 0.02) }' && return 0; a=$b
  done
}
quit() {
  # Ctrl held across frames, as a hand holds it (xdotool's "key ctrl+q" sends all four
  # events within a few ms: a slow frame then gets them in one batch, and Ctrl+Q is lost).
  settle; xdotool keydown ctrl; settle; xdotool key q; settle; xdotool keyup ctrl
  echo ctrl+q > quit.txt
  i=0; while kill -0 $pid 2> /dev/null && [ $i -lt 100 ]; do sleep 0.1; i=$((i+1)); done
  if kill -0 $pid 2> /dev/null; then
    echo "menu (Ctrl+Q lost)" > quit.txt
    xdotool mousemove 25 9; settle; xdotool click 1; settle
    xdotool mousemove 40 144; settle; xdotool click 1
    i=0; while kill -0 $pid 2> /dev/null && [ $i -lt 200 ]; do sleep 0.1; i=$((i+1)); done
  fi
  kill $pid 2> /dev/null
  wait $pid
}
)sh";

bool RunWindowSession(const std::string& dir, const std::string& session) {
  testing::EnsureTestDemo();
  WriteFileAtomically(dir + "/session.json", R"({"actions": [
      {"action": "open", "path": ")" + testing::AppDemoDir() + R"("},
      {"action": "select", "image": 0}, {"action": "capture", "name": "ready.png"}]})");
  WriteFileAtomically(dir + "/session.sh", std::string(kSessionPrelude) + session);
  const std::string command =
      "cd '" + dir + "' && " +
      testing::InXvfb("1280x800",
                      "sh session.sh '" WORKBENCH_BIN "' '" + testing::AppDemoDir() + "'");
  return std::system(command.c_str()) == 0;
}

// Thirty Ctrl+A pressed in one batch replay one a frame (ImGuiFrame::ReplayKeyPresses); Q,
// pressed alone 0.1 s later (a few frames into the replay) and held, must not be read with
// their Ctrl: it was Ctrl+Q, and the workbench quit (the random-input test's self-quit).
constexpr const char* kReplaySession = R"sh(
start "$1"
xdotool mousemove 640 790; settle
xdotool keydown ctrl key a a a a a a a a a a a a a a a a a a a a a a a a a a a a a a keyup ctrl \
    sleep 0.1 keydown q sleep 0.5 keyup q
settle
if kill -0 $pid 2> /dev/null; then echo 1 > alive.txt; else echo 0 > alive.txt; fi
quit
)sh";

TEST_CASE("a key pressed while earlier presses replay keeps its own modifiers: Q is not Ctrl+Q") {
  if (!testing::HavePrograms("Xvfb xdotool import")) {
    MESSAGE("Xvfb, xdotool or ImageMagick import missing: skipped");
    return;
  }
  const std::string dir = testing::FreshDir("app_window_replay");
  REQUIRE(RunWindowSession(dir, kReplaySession));
  INFO(ReadFileToString(dir + "/workbench.log"));
  CHECK(ReadFileToString(dir + "/alive.txt") == "1\n");  // not quit by Q
  CHECK(ReadFileToString(dir + "/quit.txt") == "ctrl+q\n");  // a real Ctrl+Q still quits
}

TEST_CASE("an idle window uses no CPU, and the keyboard and typed values work as a user expects") {
  if (!testing::HavePrograms("Xvfb xdotool import")) {
    MESSAGE("Xvfb, xdotool or ImageMagick import missing: skipped");
    return;
  }
  const std::string dir = testing::FreshDir("app_window_idle");
  REQUIRE(RunWindowSession(dir, kIdleSession));  // the workbench quit on Ctrl+Q, with status 0
  CHECK(ReadFileToString(dir + "/quit.txt") == "ctrl+q\n");  // not the menu fallback

  double t0 = 0.0, t1 = 0.0;
  {
    std::ifstream cpu(dir + "/cpu.txt");
    REQUIRE(static_cast<bool>(cpu >> t0 >> t1));
  }
  const double cores = (t1 - t0) / 5.0;
  MESSAGE("idle window: " << cores << " cores (CPU seconds per second, 5 s, demo chair open)");
  std::printf("idle window CPU: %.4f cores\n", cores);
  CHECK(cores <= 0.05);

  const nlohmann::json report = nlohmann::json::parse(ReadFileToString(dir + "/state.json"));
  INFO(report.dump(2));
  CHECK(report["errors"].empty());
  // 1e9 typed into the focal prior clamps to its upper limit, and solves once, on Enter.
  CHECK(report["focal_prior"].get<double>() == doctest::Approx(10000.0));
  // k1 typed in scientific notation is read as typed (the field once dropped the 'e': 2.5-2).
  CHECK(report["distortion"][0].get<double>() == doctest::Approx(0.025));
  // Calibrations: opening the folder (its first image), `select`, the committed focal prior
  // (once, not once per typed character: that would be 6), the committed k1 (once), the next
  // image (Down).
  CHECK(report["solves_started"]["calibration"].get<int>() == 5);
  CHECK(report["selected_entry"].get<int>() == 1);
  CHECK(report["undo"].get<int>() == 0);  // a new image starts a new history
  CHECK(report["title"].get<std::string>().find("chair_02.json - ViewAware Workbench") == 0);
}

}  // namespace
}  // namespace viewaware::app

namespace viewaware::app {
namespace {

// A window asked to shrink to 300 x 200: the size hint the window manager reads
// (WM_NORMAL_HINTS) and the window's size after the request (xwininfo); Xvfb runs no window
// manager, so only the workbench itself can keep the window at its minimum.
constexpr const char* kShrinkSession = R"sh(
start "$1"
wid=$(xdotool search --sync --onlyvisible --name 'ViewAware Workbench' | head -1)
xprop -id "$wid" WM_NORMAL_HINTS > hints.txt
xdotool windowsize "$wid" 300 200; sleep 1; settle; sleep 1
xwininfo -id "$wid" > geometry.txt
import -window root small.png
# No window manager: the keys go to the window under the pointer (Xvfb starts it at the
# screen's centre, the corner of the shrunk window).
xdotool mousemove 100 100; settle
quit
)sh";

// "Width: 640" of xwininfo's output (-1 when absent).
int XwininfoField(const std::string& text, const std::string& field) {
  const size_t at = text.find(field + ": ");
  return at == std::string::npos ? -1 : std::atoi(text.c_str() + at + field.size() + 2);
}

TEST_CASE("a real window asked to shrink below 640 x 400 stays at 640 x 400") {
  if (!testing::HavePrograms("Xvfb xdotool xprop xwininfo import")) {
    MESSAGE("Xvfb, xdotool, xprop, xwininfo or ImageMagick import missing: skipped");
    return;
  }
  const std::string dir = testing::FreshDir("app_window_minimum");
  REQUIRE(RunWindowSession(dir, kShrinkSession));

  const std::string hints = ReadFileToString(dir + "/hints.txt");
  INFO(hints);
  CHECK(hints.find("program specified minimum size: 640 by 400") != std::string::npos);
  const std::string geometry = ReadFileToString(dir + "/geometry.txt");
  INFO(geometry);
  CHECK(XwininfoField(geometry, "Width") == kMinimumWidth);
  CHECK(XwininfoField(geometry, "Height") == kMinimumHeight);
  const nlohmann::json report = nlohmann::json::parse(ReadFileToString(dir + "/state.json"));
  CHECK(report["framebuffer"] == nlohmann::json::array({kMinimumWidth, kMinimumHeight}));
  CHECK(report["errors"].empty());
  // The grab's top-left 640 x 400 holds the drawn UI (the rest of the screen is Xvfb's black).
  const Image root = ReadImage(dir + "/small.png");
  CHECK(testing::RegionStddev(root, 0, 0, kMinimumWidth, kMinimumHeight) > 8.0);
  CHECK(testing::RegionStddev(root, kMinimumWidth + 10, 0, 1280, 800) < 1.0);
}

// The guided tour in a window: its first step shows the calibration table (its cells were
// once one character wide in a window, never headless); quit with Ctrl+Q after a while.
constexpr const char* kTourSession = R"sh(
"$1" --backend glfw --size 1280x800 --no-autosave --tour --demo-dir "$2" --state-out state.json \
    > workbench.log 2>&1 &
pid=$!
xdotool search --sync --onlyvisible --name 'ViewAware Workbench' > /dev/null
sleep 5; settle; sleep 1; import -window root tour.png
# The pointer onto the status bar: a few frames more. An idle window must already show what
# they show (an ImGui table lays itself out over two frames: a window that stops drawing at
# once shows the first, its columns one character wide).
xdotool mousemove 640 790; settle; sleep 1; import -window root tour_redrawn.png
quit
)sh";

TEST_CASE("the tour in a real window idles on a settled frame: its calibration table readable") {
  if (!testing::HavePrograms("Xvfb xdotool import")) {
    MESSAGE("Xvfb, xdotool or ImageMagick import missing: skipped");
    return;
  }
  const std::string dir = testing::FreshDir("app_window_tour");
  REQUIRE(RunWindowSession(dir, kTourSession));
  const nlohmann::json report = nlohmann::json::parse(ReadFileToString(dir + "/state.json"));
  INFO(report.dump(2));
  CHECK(report["errors"].empty());
  CHECK(report["tour_step"] == 0);
  CHECK(report["table_cells"] == 16);  // solution and cursor: a label and seven equations each
  CHECK(report["clipped_cells"] == 0);
  const Image idle = ReadImage(dir + "/tour.png"), redrawn = ReadImage(dir + "/tour_redrawn.png");
  // The inspector (the calibration tab: its text, table and focal valley).
  Image idle_inspector(480, 380, 3), redrawn_inspector(480, 380, 3);
  for (int y = 0; y < 380; ++y) {
    std::copy(idle.at(798, 410 + y), idle.at(798, 410 + y) + 480 * 3, idle_inspector.at(0, y));
    std::copy(redrawn.at(798, 410 + y), redrawn.at(798, 410 + y) + 480 * 3,
              redrawn_inspector.at(0, y));
  }
  CHECK(testing::SimilarImages(redrawn_inspector, idle_inspector, 0.002));
}

// Annotating a photo by hand: P for the polygon tool, four clicks on the image, Enter closes
// the polygon, Ctrl+S asks where (an untitled photo: beside it, under a free name, for
// chair_01.json annotates another image), Enter saves. Then Ctrl+Shift+S onto that other
// file: the first Enter only warns, the second replaces it. Ctrl+O, Escape closes the dialog;
// Ctrl+O again, and Ctrl+Q quits with it open.
constexpr const char* kAnnotateSession = R"sh(
start "$1"
xdotool mousemove 500 250; settle; xdotool key p; settle
for at in "400 150" "600 160" "590 310" "410 300"; do
  xdotool mousemove $at; settle; xdotool mousedown 1; sleep 0.05; xdotool mouseup 1; settle
done
xdotool key Return; settle
xdotool keydown ctrl; settle; xdotool key s; settle; xdotool keyup ctrl; settle
import -window root dialog.png
xdotool key Return; settle
import -window root saved.png
xdotool keydown ctrl shift; settle; xdotool key s; settle; xdotool keyup shift ctrl; settle
xdotool keydown ctrl; settle; xdotool key a; settle; xdotool keyup ctrl; settle
xdotool type --delay 50 chair_01.json; settle; xdotool key Return; settle
cp chair_01.json warned.json; import -window root replace.png
xdotool key Return; settle
import -window root before_open.png
xdotool keydown ctrl; settle; xdotool key o; settle; xdotool keyup ctrl; settle
import -window root opened.png
xdotool key Escape; settle; import -window root closed.png
xdotool keydown ctrl; settle; xdotool key o; settle; xdotool keyup ctrl; settle
quit
)sh";

TEST_CASE("a polygon drawn with the mouse on a photo in a real window, saved with Ctrl+S") {
  if (!testing::HavePrograms("Xvfb xdotool import")) {
    MESSAGE("Xvfb, xdotool or ImageMagick import missing: skipped");
    return;
  }
  testing::EnsureTestDemo();
  const std::string dir = testing::FreshDir("app_window_annotate");
  std::filesystem::copy_file(testing::AppDemoDir() + "/chair/chair_01.png", dir + "/chair_01.png");
  LabelMeDocument other;  // another tool's annotation of another image, under the photo's name
  other.image_path = "other.png";
  other.image_width = 10;
  other.image_height = 10;
  const std::string other_text = LabelMeToJson(other);
  WriteFileAtomically(dir + "/chair_01.json", other_text);
  WriteFileAtomically(dir + "/session.json", R"({"actions": [
      {"action": "open", "path": "chair_01.png", "category": "chair"},
      {"action": "capture", "name": "ready.png"}]})");
  WriteFileAtomically(dir + "/session.sh", std::string(kSessionPrelude) + kAnnotateSession);
  const std::string command = "cd '" + dir + "' && " +
                              testing::InXvfb("1280x800", "sh session.sh '" WORKBENCH_BIN "'");
  REQUIRE(std::system(command.c_str()) == 0);
  INFO(ReadFileToString(dir + "/workbench.log"));
  const nlohmann::json report = nlohmann::json::parse(ReadFileToString(dir + "/state.json"));
  INFO(report.dump(2));
  CHECK(report["errors"].empty());
  CHECK(report["active_stage"] == "annotate");
  REQUIRE(std::filesystem::exists(dir + "/chair_01_2.json"));
  CHECK(ReadFileToString(dir + "/warned.json") == other_text);  // the first Enter only warned
  const LabelMeDocument saved = ReadLabelMe(dir + "/chair_01_2.json");
  CHECK(ReadLabelMe(dir + "/chair_01.json").shapes.size() == 1);  // the second replaced it
  REQUIRE(saved.shapes.size() == 1);
  CHECK(saved.shapes[0].label == "seat");  // the category's first type no polygon has
  CHECK(saved.shapes[0].group_id == 1);
  // Where the clicks were, in image pixels through the view the state report gives.
  const double zoom = report["image_view"]["zoom"].get<double>();
  const Eigen::Vector2d offset(report["image_view"]["offset"][0].get<double>(),
                               report["image_view"]["offset"][1].get<double>());
  const std::vector<Eigen::Vector2d> clicks = {{400, 150}, {600, 160}, {590, 310}, {410, 300}};
  REQUIRE(saved.shapes[0].points.size() == clicks.size());
  for (size_t i = 0; i < clicks.size(); ++i) {
    CHECK((saved.shapes[0].points[i] - (clicks[i] - offset) / zoom).norm() < 1e-6);
  }
  CHECK_FALSE(report["modified"].get<bool>());
  CHECK(report["title"].get<std::string>().rfind("chair_01.json - ", 0) == 0);  // no '*': saved as
  const Image before_open = ReadImage(dir + "/before_open.png");
  CHECK_FALSE(testing::SimilarImages(before_open, ReadImage(dir + "/opened.png"), 0.01));
  CHECK(testing::SimilarImages(before_open, ReadImage(dir + "/closed.png"), 0.002));  // Escape closed it
  CHECK(ReadFileToString(dir + "/quit.txt") == "ctrl+q\n");  // Ctrl+Q worked over the dialog
}

// Issue 30 item 3: a second window session finds the first one's recent files, its hidden
// panel and its window size (settings.h; XDG_CONFIG_HOME is the test's folder, InXvfb).
constexpr const char* kSettingsSession = R"sh(
run() {
  rm -f ready.png
  "$@" --script session.json --out . --state-out state.json > workbench.log 2>&1 &
  pid=$!
  i=0; while [ ! -f ready.png ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i+1)); done
  quit
}
run "$1" --backend glfw --size 1000x700 --no-autosave
cp state.json first.json
printf '{"actions": [{"action": "capture", "name": "ready.png"}]}' > session.json
run "$1" --backend glfw --no-autosave
)sh";

TEST_CASE("a window session keeps its recent files, panels and size for the next one") {
  if (!testing::HavePrograms("Xvfb xdotool import")) {
    MESSAGE("Xvfb, xdotool or ImageMagick import missing: skipped");
    return;
  }
  testing::EnsureTestDemo();
  const std::string dir = testing::FreshDir("app_window_settings");
  const std::string chair = testing::AppDemoDir() + "/chair/chair_01.json";
  WriteFileAtomically(dir + "/session.json", R"({"actions": [
      {"action": "open", "path": ")" + chair + R"("},
      {"action": "hide", "panels": ["energy"]},
      {"action": "capture", "name": "ready.png"}]})");
  // The prelude's quit() without its start(): each run starts its own workbench.
  WriteFileAtomically(dir + "/session.sh", std::string(kSessionPrelude) + kSettingsSession);
  const std::string command = "cd '" + dir + "' && " + testing::InXvfb("1280x800", "sh session.sh '" WORKBENCH_BIN "'");
  REQUIRE(std::system(command.c_str()) == 0);
  INFO(ReadFileToString(dir + "/workbench.log"));
  const nlohmann::json settings = nlohmann::json::parse(ReadFileToString(dir + "/config/viewaware/workbench.json"));
  INFO(settings.dump(2));
  CHECK(settings["window"] == nlohmann::json::array({1000, 700}));
  CHECK(settings["panels"]["energy"] == false);
  const nlohmann::json second = nlohmann::json::parse(ReadFileToString(dir + "/state.json"));
  INFO(second.dump(2));
  CHECK(second["framebuffer"] == nlohmann::json::array({1000, 700}));  // no --size: the last size
  REQUIRE(second["recent_files"].size() == 1);
  CHECK(second["recent_files"][0] == std::filesystem::absolute(chair).lexically_normal().string());
  CHECK(second["annotation"] == "");  // nothing opened: only remembered
  CHECK(second["panels_shown"]["energy"] == false);
  CHECK(second["panels_shown"]["image"] == true);
  CHECK(ReadFileToString(dir + "/quit.txt") == "ctrl+q\n");
}

}  // namespace
}  // namespace viewaware::app
