// The annotate stage: the editor's tools on a LabelMe document (annotate_editor.h), the
// checks of a growing annotation (annotate_check.h), and whole sessions in a headless
// workbench: a photo opened, annotated by script actions as the mouse would, undone, saved,
// autosaved and restored.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/annotate_check.h"
#include "app/annotate_editor.h"
#include "app/annotation_document.h"
#include "app/commands.h"
#include "app/stage_annotate.h"
#include "app/undo.h"
#include "app_test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"

namespace viewaware::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPick = 5.0;

std::vector<Eigen::Vector2d> PointsOf(const LabelMeDocument& document, const std::string& label) {
  const int s = FindShape(document, label);
  return s < 0 ? std::vector<Eigen::Vector2d>() : document.shapes[s].points;
}

EditResult Click(AnnotateEditor* editor, LabelMeDocument* document, const Eigen::Vector2d& at) {
  EditResult pressed = Press(editor, document, at, kPick);
  EditResult released = Release(editor, document, at);
  return pressed.committed ? pressed : released;
}

TEST_CASE("the polygon tool: clicks add vertices, Enter, a double click or the first vertex closes it") {
  LabelMeDocument document;
  AnnotateEditor editor;
  SetTool(&editor, AnnotateTool::kPolygon);
  editor.label = "seat";
  editor.instance = 1;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(10, 10), Eigen::Vector2d(50, 10)}) {
    CHECK_FALSE(Click(&editor, &document, p).committed);
  }
  CHECK(Key(&editor, &document, EditKey::kEnter).message == "a polygon needs 3 vertices or more");
  Click(&editor, &document, {50, 40});
  Click(&editor, &document, {50.1, 40});  // a second click on the same spot adds nothing
  CHECK(editor.pending.size() == 3);
  const EditResult closed = Key(&editor, &document, EditKey::kEnter);
  REQUIRE(closed.committed);
  CHECK(closed.before.empty());
  REQUIRE(document.shapes.size() == 1);
  CHECK(document.shapes[0].label == "seat");
  CHECK(document.shapes[0].group_id == 1);
  CHECK(document.shapes[0].shape_type == "polygon");
  CHECK(document.shapes[0].points == std::vector<Eigen::Vector2d>{{10, 10}, {50, 10}, {50, 40}});
  CHECK(editor.selected_shape == 0);
  CHECK(editor.instance == 2);  // the next free one

  // A click on the first vertex closes; so does a double click.
  editor.label = "front_leg";
  editor.instance = 1;
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(100, 100), Eigen::Vector2d(140, 100), Eigen::Vector2d(140, 150)}) {
    Click(&editor, &document, p);
  }
  CHECK(Click(&editor, &document, {101, 101}).committed);  // within the pick radius of the first
  CHECK(document.shapes.back().points.size() == 3);
  CHECK(document.shapes.back().group_id == 1);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(200, 100), Eigen::Vector2d(240, 100), Eigen::Vector2d(240, 150)}) {
    Click(&editor, &document, p);
  }
  CHECK(DoubleClick(&editor, &document, kPick).committed);
  CHECK(document.shapes.back().group_id == 2);
  // Escape cancels, Backspace drops the last vertex.
  Click(&editor, &document, {300, 300});
  Click(&editor, &document, {320, 300});
  Key(&editor, &document, EditKey::kBackspace);
  CHECK(editor.pending.size() == 1);
  Key(&editor, &document, EditKey::kEscape);
  CHECK(editor.pending.empty());
  CHECK(document.shapes.size() == 3);
  // An occluder has no group id; no label at all is refused.
  editor.label = kOccluderLabel;
  CHECK(AddPolygon(&editor, &document, {{0, 0}, {5, 0}, {5, 5}}).committed);
  CHECK_FALSE(document.shapes.back().group_id);
  editor.label.clear();
  CHECK(AddPolygon(&editor, &document, {{0, 0}, {5, 0}, {5, 5}}).message == "choose the polygon's label first");
}

// A 40 x 30 seat at (10, 10), the select tool chosen.
void SelectOneSeat(AnnotateEditor* editor, LabelMeDocument* document) {
  editor->label = "seat";
  AddPolygon(editor, document, {{10, 10}, {50, 10}, {50, 40}, {10, 40}});
  SetTool(editor, AnnotateTool::kSelect);
}

TEST_CASE("the select tool: drag a vertex, insert one on an edge, move a polygon, delete, a bare click edits nothing") {
  LabelMeDocument document;
  AnnotateEditor editor;
  SelectOneSeat(&editor, &document);
  const std::vector<LabelMeShape> original = document.shapes;

  // Press on a vertex 2 px off it and release without moving: selected, nothing changed.
  CHECK_FALSE(Press(&editor, &document, {52, 11}, kPick).changed);
  CHECK_FALSE(Release(&editor, &document, {52, 11}).committed);
  CHECK(editor.selected_shape == 0);
  CHECK(editor.selected_vertex == 1);
  CHECK(SameShapes(document.shapes, original));

  // Drag it by (+5, +3): the vertex moves by the drag, not to the cursor.
  Press(&editor, &document, {52, 11}, kPick);
  MoveTo(&editor, &document, {55, 12});
  const EditResult moved = Release(&editor, &document, {57, 14});
  CHECK(moved.committed);
  CHECK(SameShapes(moved.before, original));
  CHECK(document.shapes[0].points[1] == Eigen::Vector2d(55, 13));

  // A press on the selected polygon's edge inserts a vertex there.
  const EditResult inserted = [&] {
    Press(&editor, &document, {30, 40.5}, kPick);
    return Release(&editor, &document, {30, 40.5});
  }();
  CHECK(inserted.committed);
  REQUIRE(document.shapes[0].points.size() == 5);
  CHECK(document.shapes[0].points[3] == Eigen::Vector2d(30, 40.5));
  CHECK(editor.selected_vertex == 3);

  // Delete removes the selected vertex; with 3 left, the shape goes.
  CHECK(Key(&editor, &document, EditKey::kDelete).committed);
  CHECK(document.shapes[0].points.size() == 4);
  // A drag inside the polygon moves it whole.
  Press(&editor, &document, {30, 25}, kPick);
  MoveTo(&editor, &document, {35, 25});
  CHECK(Release(&editor, &document, {40, 30}).committed);
  CHECK(document.shapes[0].points[0] == Eigen::Vector2d(20, 15));  // by the whole drag, (+10, +5)
  editor.selected_vertex = -1;
  CHECK(Key(&editor, &document, EditKey::kDelete).message == "deleted seat#1");
  CHECK(document.shapes.empty());
  // Escape during a drag puts the shape back.
  AddPolygon(&editor, &document, {{10, 10}, {50, 10}, {50, 40}});
  const std::vector<LabelMeShape> before_drag = document.shapes;
  Press(&editor, &document, {10, 10}, kPick);
  MoveTo(&editor, &document, {90, 90});
  Key(&editor, &document, EditKey::kEscape);
  CHECK(SameShapes(document.shapes, before_drag));
}

TEST_CASE("interrupted gestures: a tool change or Delete during a drag, Escape after an insert, a triangle's vertex") {
  LabelMeDocument document;
  AnnotateEditor editor;
  SelectOneSeat(&editor, &document);
  const std::vector<LabelMeShape> original = document.shapes;
  // A tool chosen mid-drag puts the vertex back and ends the gesture.
  Press(&editor, &document, {50, 10}, kPick);
  MoveTo(&editor, &document, {80, 80});
  CHECK_FALSE(SameShapes(document.shapes, original));  // the drag is live
  SetTool(&editor, AnnotateTool::kPolygon, &document);
  CHECK(SameShapes(document.shapes, original));
  CHECK(editor.drag == AnnotateEditor::Drag::kNone);
  CHECK_FALSE(Release(&editor, &document, {80, 80}).committed);  // a stray release: nothing
  // Delete (the panel's button) during a drag does nothing; Enter neither.
  SetTool(&editor, AnnotateTool::kSelect);
  editor.selected_shape = 0;
  Press(&editor, &document, {30, 25}, kPick);
  MoveTo(&editor, &document, {35, 25});
  CHECK_FALSE(DeleteSelected(&editor, &document).committed);
  CHECK_FALSE(Key(&editor, &document, EditKey::kEnter).changed);
  REQUIRE(document.shapes.size() == 1);
  CHECK(Release(&editor, &document, {35, 25}).committed);  // the move itself still lands
  CHECK(document.shapes[0].points[0] == Eigen::Vector2d(15, 10));
  // Escape while dragging a just-inserted vertex removes it and leaves no vertex selected.
  const std::vector<LabelMeShape> before_insert = document.shapes;
  Press(&editor, &document, {35, 40.5}, kPick);  // on the bottom edge
  CHECK(editor.selected_vertex == 3);
  MoveTo(&editor, &document, {35, 60});
  Key(&editor, &document, EditKey::kEscape);
  CHECK(SameShapes(document.shapes, before_insert));
  CHECK(editor.selected_vertex == -1);
  CHECK(editor.selected_shape == 0);
  // A triangle keeps its vertices: Delete on one says how to delete the whole.
  LabelMeDocument triangle;
  editor.label = "back";
  editor.instance = 1;
  AddPolygon(&editor, &triangle, {{0, 0}, {40, 0}, {0, 40}});
  Press(&editor, &triangle, {40, 0}, kPick);
  Release(&editor, &triangle, {40, 0});
  REQUIRE(editor.selected_vertex == 1);
  const EditResult refused = DeleteSelected(&editor, &triangle);
  CHECK_FALSE(refused.committed);
  CHECK(refused.message == "a polygon keeps 3 vertices: click inside back#1 (no vertex) to delete it whole");
  CHECK(triangle.shapes[0].points.size() == 3);
  // A double click with nothing placed is nothing; on the last vertex it drops the repeat.
  SetTool(&editor, AnnotateTool::kPolygon);
  CHECK_FALSE(DoubleClick(&editor, &triangle, kPick).changed);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(100, 100), Eigen::Vector2d(140, 100), Eigen::Vector2d(140, 140)}) {
    Click(&editor, &triangle, p);
  }
  Click(&editor, &triangle, {140.5, 140});  // the double click's first press
  CHECK(DoubleClick(&editor, &triangle, kPick).committed);
  CHECK(triangle.shapes.back().points.size() == 3);
}

TEST_CASE("the frame tool: five clicks, snapped onto the vanishing points and the +z line, the origin drags its axes") {
  LabelMeDocument document;
  AnnotateEditor editor;
  SetTool(&editor, AnnotateTool::kFrame);
  editor.vanishing = {Eigen::Vector3d(1000, 300, 1),  // finite
                      Eigen::Vector3d(-1, 0.2, 0)};   // at infinity
  CHECK(FrameStepName(0).rfind("the origin", 0) == 0);
  Click(&editor, &document, {300, 300});
  // +x snaps onto the line from the origin to (1000, 300), the nearest in angle (5.7 deg): y
  // stays 300. 11 degrees off, it stays where it was clicked.
  CHECK(FramePlacement(editor, {400, 310}) == Eigen::Vector2d(400, 300));
  CHECK(FramePlacement(editor, {400, 320}) == Eigen::Vector2d(400, 320));
  Click(&editor, &document, {400, 310});
  Click(&editor, &document, {250, 312});  // onto the direction (-1, 0.2), 2.2 deg off
  Click(&editor, &document, {301, 200});  // z: no vanishing point near its direction, as clicked
  // up slides onto the +z line (from the origin through (301, 200)).
  const Eigen::Vector2d up = FramePlacement(editor, {310, 250});
  CHECK(std::abs((up - Eigen::Vector2d(300, 300)).x() * -100 - (up - Eigen::Vector2d(300, 300)).y() * 1) < 1e-9);
  const EditResult placed = Click(&editor, &document, {310, 250});
  REQUIRE(placed.committed);
  CHECK(editor.pending.empty());
  CHECK(PointsOf(document, "origin") == std::vector<Eigen::Vector2d>{{300, 300}});
  CHECK(PointsOf(document, "axis_x") == std::vector<Eigen::Vector2d>{{300, 300}, {400, 300}});
  const std::vector<Eigen::Vector2d> y = PointsOf(document, "axis_y");
  REQUIRE(y.size() == 2);
  const Eigen::Vector2d y_dir = (y[1] - y[0]).normalized();
  CHECK(std::abs(y_dir.x() * 0.2 + y_dir.y()) < 1e-9);  // parallel to (-1, 0.2)
  CHECK(PointsOf(document, "axis_z") == std::vector<Eigen::Vector2d>{{300, 300}, {301, 200}});
  // The origin, dragged in the select tool, takes the axes' starts with it.
  SetTool(&editor, AnnotateTool::kSelect);
  Press(&editor, &document, {300, 300}, kPick);
  MoveTo(&editor, &document, {305, 300});
  CHECK(Release(&editor, &document, {310, 304}).committed);
  CHECK(PointsOf(document, "origin")[0] == Eigen::Vector2d(310, 304));
  for (const char* axis : {"axis_x", "axis_y", "axis_z"}) CHECK(PointsOf(document, axis)[0] == Eigen::Vector2d(310, 304));
  // Flipping an axis mirrors its end through the origin.
  CHECK(FlipAxis(&document, 0).committed);
  CHECK(PointsOf(document, "axis_x")[1] == Eigen::Vector2d(220, 308));  // 2 (310, 304) - (400, 300)
}

TEST_CASE("the line and circle tools, and an offered line taken by one click") {
  LabelMeDocument document;
  AnnotateEditor editor;
  SetTool(&editor, AnnotateTool::kLine);
  editor.axis = 1;
  Click(&editor, &document, {10, 10});
  CHECK(Click(&editor, &document, {100, 30}).committed);
  REQUIRE(document.shapes.size() == 1);
  CHECK(document.shapes[0].label == "parallel_y");
  CHECK(document.shapes[0].shape_type == "line");
  editor.offered = {{{{0, 200}, {300, 220}}, 0}, {{{0, 400}, {300, 380}}, -1}};
  // An x line offered while the tool draws y: the click starts a y line of the user's own.
  CHECK_FALSE(Click(&editor, &document, {150, 212}).committed);
  CHECK(editor.pending.size() == 1);
  Key(&editor, &document, EditKey::kEscape);
  editor.axis = 0;
  CHECK(Click(&editor, &document, {150, 212}).committed);  // on it, tool on x: taken whole
  CHECK(document.shapes[1].label == "parallel_x");
  CHECK(document.shapes[1].points == std::vector<Eigen::Vector2d>{{0, 200}, {300, 220}});
  editor.axis = 1;  // a line no vanishing point claimed: taken for the tool's axis
  CHECK(Click(&editor, &document, {150, 390}).committed);
  CHECK(document.shapes[2].label == "parallel_y");

  SetTool(&editor, AnnotateTool::kCircle);
  editor.axis = 2;
  for (int i = 0; i < 4; ++i) Click(&editor, &document, {100.0 + 20 * i, 100.0 + 5 * i * i});
  CHECK(Key(&editor, &document, EditKey::kEnter).message == "a circle arc needs 5 points or more");
  Click(&editor, &document, {200, 200});
  CHECK(DoubleClick(&editor, &document, kPick).committed);
  CHECK(document.shapes.back().label == "circle_z");
  CHECK(document.shapes.back().shape_type == "linestrip");
  CHECK(document.shapes.back().points.size() == 5);
}

TEST_CASE("relabel and paint order: to the front, to the back") {
  LabelMeDocument document;
  AnnotateEditor editor;
  editor.label = "back";
  AddPolygon(&editor, &document, {{0, 0}, {5, 0}, {5, 5}});
  editor.label = "seat";
  AddPolygon(&editor, &document, {{0, 0}, {9, 0}, {9, 9}});
  editor.selected_shape = 0;
  CHECK(Reorder(&editor, &document, true).message == "brought back#1 to the front");
  CHECK(document.shapes.back().label == "back");
  CHECK(editor.selected_shape == 1);
  CHECK(Relabel(&editor, &document, "arm", 2).committed);
  CHECK(document.shapes[1].label == "arm");
  CHECK(document.shapes[1].group_id == 2);
  CHECK(Relabel(&editor, &document, kOccluderLabel, 1).committed);
  CHECK_FALSE(document.shapes[1].group_id);
  CHECK(Reorder(&editor, &document, false).committed);
  CHECK(document.shapes.front().label == kOccluderLabel);
}

// ---- Checks.

LabelMeDocument DemoAnnotation(const std::string& stem) {
  return ReadLabelMe(testing::AppDemoDir() + "/chair/" + stem + ".json");
}

TEST_CASE("the checks of a growing annotation: the frame missing, left-handed, a crossing polygon, each at its shape") {
  testing::EnsureTestDemo();
  LabelMeDocument document = DemoAnnotation("chair_01");
  const Image image = LoadLabelMeImage(document);
  const CategorySpec spec = LoadCategorySpec("chair");
  const AnnotationCheck good = CheckAnnotation(document, image, &spec, CalibrationOptions());
  CHECK(good.object);
  for (const AnnotationProblem& p : good.problems) CHECK(p.severity != AnnotationProblem::Severity::kError);

  // Without a category.
  const AnnotationCheck no_category = CheckAnnotation(document, image, nullptr, CalibrationOptions());
  CHECK_FALSE(no_category.object);
  REQUIRE_FALSE(no_category.problems.empty());
  CHECK(no_category.problems[0].message.rfind("no category", 0) == 0);

  // The frame mirrored: an error at axis_x saying which axis to flip, no object.
  LabelMeDocument mirrored = document;
  const int x = FindShape(mirrored, "axis_x");
  mirrored.shapes[x].points[1] = 2.0 * mirrored.shapes[x].points[0] - mirrored.shapes[x].points[1];
  const AnnotationCheck left = CheckAnnotation(mirrored, image, &spec, CalibrationOptions());
  CHECK_FALSE(left.object);
  REQUIRE_FALSE(left.problems.empty());
  CHECK(left.problems[0].severity == AnnotationProblem::Severity::kError);
  CHECK(left.problems[0].shape == x);
  CHECK(left.problems[0].message.rfind("axis_x: the coordinate frame is left-handed", 0) == 0);
  CHECK(left.problems[0].message.find("flip axis_x") != std::string::npos);
  REQUIRE(left.problems[0].at);
  CHECK(*left.problems[0].at == mirrored.shapes[x].points[1]);

  // No frame at all: a hint, and the polygons still checked (a crossing one, a warning there).
  LabelMeDocument frameless;
  frameless.path = document.path;
  for (const LabelMeShape& shape : document.shapes) {
    if (IsPolygonShape(shape)) frameless.shapes.push_back(shape);
  }
  frameless.shapes[4].points = {{100, 100}, {200, 200}, {200, 100}, {100, 200}};  // a bow tie
  const AnnotationCheck unframed = CheckAnnotation(frameless, image, &spec, CalibrationOptions());
  CHECK_FALSE(unframed.object);
  bool hint = false, crossing = false;
  for (const AnnotationProblem& p : unframed.problems) {
    hint = hint || (p.severity == AnnotationProblem::Severity::kHint && p.message.rfind("no coordinate frame yet", 0) == 0);
    if (p.message.find("crosses itself") != std::string::npos) {
      crossing = true;
      CHECK(p.shape == 4);
      CHECK(p.at->isApprox(Eigen::Vector2d(150, 150)));
    }
  }
  CHECK(hint);
  CHECK(crossing);
}

TEST_CASE("ShapeOfField reads the fields errors name") {
  LabelMeDocument document;
  for (const char* label : {"seat", "parallel_y", "axis_x", "parallel_y"}) {
    LabelMeShape shape;
    shape.label = label;
    shape.points = {{1, 2}, {3, 4}};
    document.shapes.push_back(shape);
  }
  CHECK(ShapeOfField(document, "shapes[0].points") == 0);
  CHECK(ShapeOfField(document, "shapes[9]") == -1);
  CHECK(ShapeOfField(document, "axis_x") == 2);
  CHECK(ShapeOfField(document, "parallel_y[1]") == 3);
  CHECK(ShapeOfField(document, "parallel_y[0]") == 1);
  CHECK(ShapeOfField(document, "up") == -1);
  CHECK(ShapeOfField(document, "") == -1);
}

// ---- Sessions.

// chair_01's photo alone in a fresh folder (no annotation, no category.json).
std::string PhotoFolder(const std::string& name) {
  testing::EnsureTestDemo();
  const std::string dir = testing::FreshDir(name + "_" + std::to_string(::getpid()));
  fs::copy_file(testing::AppDemoDir() + "/chair/chair_01.png", dir + "/chair_01.png");
  return dir;
}

// The actions that draw `source`'s polygons, frame and lines as clicks, in its order.
// `solve`: calibrate and fit after each edit (off: the file has no camera or cuboids).
json SessionActions(const LabelMeDocument& source, bool solve = false) {
  json actions = json::array();
  const auto points = [](const std::vector<Eigen::Vector2d>& ps) {
    json out = json::array();
    for (const Eigen::Vector2d& p : ps) out.push_back({p.x(), p.y()});
    return out;
  };
  actions.push_back({{"action", "annotate"}, {"solve", solve}});
  std::vector<Eigen::Vector2d> frame(5);
  for (const LabelMeShape& shape : source.shapes) {
    if (IsPolygonShape(shape)) {
      actions.push_back({{"action", "annotate"}, {"tool", "polygon"}, {"label", shape.label},
                         {"instance", shape.group_id.value_or(1)}, {"pick", 0.001},
                         {"clicks", points(shape.points)}, {"key", "enter"}});
    } else if (shape.label.rfind("parallel_", 0) == 0) {
      actions.push_back({{"action", "annotate"}, {"tool", "line"}, {"axis", shape.label.substr(9)},
                         {"pick", 0.001}, {"clicks", points(shape.points)}});
    } else if (shape.label == "origin") {
      frame[0] = shape.points[0];
    } else if (shape.label == "up") {
      frame[4] = shape.points[0];
    } else if (shape.label.rfind("axis_", 0) == 0) {
      frame[1 + shape.label[5] - 'x'] = shape.points[1];
    }
  }
  if (FindShape(source, "origin") >= 0) {
    actions.push_back({{"action", "annotate"}, {"tool", "frame"}, {"snap", false}, {"clicks", points(frame)}});
  }
  return actions;
}

bool SameGeometry(const LabelMeShape& a, const LabelMeShape& b) {
  return a.label == b.label && a.shape_type == b.shape_type && a.group_id == b.group_id && a.points == b.points;
}

TEST_CASE("a scripted annotation session reproduces the reference file exactly, and the demo's shapes") {
  const std::string dir = PhotoFolder("annotate_session");
  const LabelMeDocument source = DemoAnnotation("chair_01");
  json actions = json::array({{{"action", "open"}, {"path", dir + "/chair_01.png"}, {"category", "chair"}}});
  for (const json& action : SessionActions(source)) actions.push_back(action);
  actions.push_back({{"action", "save"}, {"path", dir + "/chair_01.json"}});
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  AppState& state = workbench->state();
  state.autosave = true;  // the folder is the test's own
  EnqueueScript(ParseScript(json{{"actions", actions}}.dump(), "session.json", dir), &state);
  std::string why;
  REQUIRE(workbench->RunQueuedActions(dir, &why) >= 0);
  CHECK(state.errors.empty());
  CHECK(state.active_stage == kAnnotateStage);
  REQUIRE(fs::exists(dir + "/chair_01.json"));
  const std::string written = ReadFileToString(dir + "/chair_01.json");
  // The committed reference, byte for byte.
  CHECK(written == ReadFileToString(testing::SourcePath("tests/data/annotate/chair_01_session.json")));
  // And every shape of the demo's own annotation (another writer), in its order but for the
  // frame, which the frame tool writes as origin, axis_x, axis_y, axis_z, up.
  const LabelMeDocument saved = ReadLabelMe(dir + "/chair_01.json");
  CHECK(saved.image_path == "chair_01.png");
  REQUIRE(saved.shapes.size() == source.shapes.size());
  for (const LabelMeShape& shape : source.shapes) {
    const bool found = std::any_of(saved.shapes.begin(), saved.shapes.end(),
                                   [&](const LabelMeShape& s) { return SameGeometry(s, shape); });
    INFO(shape.label);
    CHECK(found);
  }
  CHECK(ReadFileToString(dir + "/category.json") == "{\"category\":\"chair\"}\n");
  CHECK_FALSE(fs::exists(dir + "/chair_01.json.autosave"));  // saved: no autosave left
  CHECK_FALSE(state.annotation->modified());
  // The saved file fits as the demo's does.
  const std::string fit = std::string(VIEWAWARE_CLI) + " fit '" + dir + "/chair_01.json' > /dev/null 2>&1";
  CHECK(std::system(fit.c_str()) == 0);
}

// A headless workbench with chair_01's photo open in the annotate stage (category chair).
std::unique_ptr<Workbench> PhotoSession(const std::string& dir) {
  auto workbench = testing::HeadlessWorkbench();
  REQUIRE(workbench);
  workbench->state().autosave = true;  // the folder is the test's own
  workbench->state().category = "chair";
  REQUIRE(OpenPath(&workbench->state(), dir + "/chair_01.png"));
  FinishStages(&workbench->state());
  return workbench;
}

void RunActions(Workbench* workbench, const json& actions, const std::string& dir) {
  EnqueueScript(ParseScript(json{{"actions", actions}}.dump(), "test.json", dir), &workbench->state());
  std::string why;
  REQUIRE(workbench->RunQueuedActions(dir, &why) >= 0);
}

std::vector<LabelMeShape> Shapes(const Workbench& workbench) {
  return workbench.state().annotation->labelme.shapes;
}

TEST_CASE("every kind of annotation edit is undone and redone, and the object follows") {
  const std::string dir = PhotoFolder("annotate_undo");
  auto workbench = PhotoSession(dir);
  AppState& state = workbench->state();
  CHECK(state.active_stage == kAnnotateStage);
  CHECK(state.shown("annotation"));
  CHECK_FALSE(state.object);  // no frame yet
  RunActions(workbench.get(), SessionActions(DemoAnnotation("chair_01"), true), dir);
  FinishStages(&state);
  REQUIRE(state.object);  // complete now: built, calibrated, fitted
  CHECK(state.camera);
  CHECK(state.object->components.size() == 6);
  const int seat = FindShape(state.annotation->labelme, "seat");
  const Eigen::Vector2d corner = state.annotation->labelme.shapes[seat].points[0];
  const Eigen::Vector2d next = state.annotation->labelme.shapes[seat].points[1];
  const Eigen::Vector2d mid = 0.5 * (corner + next);
  Eigen::Vector2d inside = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : state.annotation->labelme.shapes[seat].points) inside += p;
  inside /= static_cast<double>(state.annotation->labelme.shapes[seat].points.size());
  const auto point = [](const Eigen::Vector2d& p) { return json{p.x(), p.y()}; };
  const std::vector<std::pair<std::string, json>> edits = {
      {"a polygon", {{"action", "annotate"}, {"tool", "polygon"}, {"label", "arm"},
                     {"clicks", {{10, 10}, {60, 10}, {60, 50}}}, {"key", "enter"}}},
      {"a vertex dragged", {{"action", "annotate"}, {"tool", "select"}, {"select", seat},
                            {"drag", {{"from", point(corner)}, {"to", point(corner + Eigen::Vector2d(4, 2))}}}}},
      {"a vertex inserted", {{"action", "annotate"}, {"tool", "select"}, {"select", seat}, {"pick", 1.0},
                             {"click", point(mid)}}},
      {"a polygon moved", {{"action", "annotate"}, {"tool", "select"}, {"select", nullptr},
                           {"drag", {{"from", point(inside)}, {"to", point(inside + Eigen::Vector2d(6, 3))}}}}},
      {"a vertex deleted", {{"action", "annotate"}, {"tool", "select"}, {"select", seat},
                            {"click", point(corner)}, {"key", "delete"}}},
      {"a shape deleted", {{"action", "annotate"}, {"tool", "select"}, {"select", 0}, {"key", "delete"}}},
      {"the frame placed again", {{"action", "annotate"}, {"tool", "frame"}, {"snap", false},
                                  {"clicks", {{300, 400}, {380, 420}, {240, 420}, {300, 300}, {300, 350}}}}},
      {"axis_x flipped", {{"action", "annotate"}, {"flip_axis", "x"}}},
      {"a parallel line", {{"action", "annotate"}, {"tool", "line"}, {"axis", "z"}, {"clicks", {{5, 5}, {5, 90}}}}},
      {"a circle arc", {{"action", "annotate"}, {"tool", "circle"}, {"axis", "z"},
                        {"clicks", {{100, 100}, {120, 95}, {140, 93}, {160, 95}, {180, 100}}}, {"key", "enter"}}},
      {"a relabel", {{"action", "annotate"}, {"select", seat}, {"relabel", {{"label", "base"}}}}},
      {"a reorder", {{"action", "annotate"}, {"select", 0}, {"reorder", "front"}}},
      {"detected lines added", {{"action", "annotate"}, {"detect_lines", true}, {"add_detected", "z"}}},
      {"an occluder", {{"action", "annotate"}, {"tool", "polygon"}, {"label", kOccluderLabel},
                       {"clicks", {{200, 200}, {260, 200}, {260, 260}}}, {"double_click", true}}},
  };
  for (const auto& [name, action] : edits) {
    INFO(name);
    const std::vector<LabelMeShape> before = Shapes(*workbench);
    const size_t undo_depth = state.history.undo.size();
    RunActions(workbench.get(), json::array({action}), dir);
    const std::vector<LabelMeShape> after = Shapes(*workbench);
    REQUIRE_FALSE(SameShapes(before, after));
    CHECK(state.history.undo.size() == undo_depth + 1);
    RunCommand(&state, *FindCommand("undo"));
    FinishStages(&state);
    CHECK(SameShapes(Shapes(*workbench), before));
    RunCommand(&state, *FindCommand("redo"));
    FinishStages(&state);
    CHECK(SameShapes(Shapes(*workbench), after));
    RunCommand(&state, *FindCommand("undo"));  // on to the next edit from the same start
    FinishStages(&state);
  }
  // The object was rebuilt from the restored shapes: the seat as drawn.
  REQUIRE(state.object);
  CHECK(state.object->components[state.object->FindComponent("seat#1")].silhouette ==
        state.annotation->labelme.shapes[seat].points);
  // A frame handle dragged in the calibration stage writes the annotation's up point, and
  // its undo takes it back.
  const Eigen::Vector2d up = PointsOf(state.annotation->labelme, "up")[0];
  RunActions(workbench.get(), json::array({{{"action", "handle"}, {"name", "up"}, {"to", point(up + Eigen::Vector2d(0, -5))}}}), dir);
  CHECK(PointsOf(state.annotation->labelme, "up")[0] == up + Eigen::Vector2d(0, -5));
  RunCommand(&state, *FindCommand("undo"));
  FinishStages(&state);
  CHECK(PointsOf(state.annotation->labelme, "up")[0] == up);
  CHECK(state.object->frame.up == up);
}

// The fraction of pixels two polygons share (IoU of their masks).
double MaskIoU(const Polygon2d& a, const Polygon2d& b, int width, int height) {
  const Image ma = PolygonMask(a, width, height), mb = PolygonMask(b, width, height);
  int both = 0, either = 0;
  for (size_t i = 0; i < ma.pixels.size(); ++i) {
    both += ma.pixels[i] && mb.pixels[i];
    either += ma.pixels[i] || mb.pixels[i];
  }
  return either == 0 ? 0.0 : static_cast<double>(both) / either;
}

// As a user would: the back drawn first (GrabCut leaves what it claims out), then a box over the
// seat. (Not the legs: the demo's polygons are amodal, and their hidden tops would claim
// pixels of the seat that a person drawing what shows would leave to it.)
TEST_CASE("GrabCut in the annotate stage: a box dragged over the seat becomes its polygon, undone and redone") {
  const std::string dir = PhotoFolder("annotate_grabcut");
  auto workbench = PhotoSession(dir);
  AppState& state = workbench->state();
  const LabelMeDocument truth = DemoAnnotation("chair_01");
  LabelMeDocument others = truth;
  others.shapes.erase(std::remove_if(others.shapes.begin(), others.shapes.end(),
                                     [](const LabelMeShape& s) { return s.label != "back"; }),
                      others.shapes.end());
  RunActions(workbench.get(), SessionActions(others), dir);
  const std::vector<LabelMeShape> before = Shapes(*workbench);
  REQUIRE(before.size() == 1);
  const Polygon2d seat = truth.shapes[FindShape(truth, "seat")].points;
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : seat) box.extend(p);
  const Eigen::Vector2d from = box.min() - Eigen::Vector2d(4, 4), to = box.max() + Eigen::Vector2d(4, 4);
  RunActions(workbench.get(), json::array({{{"action", "annotate"}, {"tool", "grabcut"}, {"label", "seat"},
                                            {"drag", {{"from", {from.x(), from.y()}}, {"to", {to.x(), to.y()}}}}}}), dir);
  std::vector<LabelMeShape> after = Shapes(*workbench);
  REQUIRE(after.size() == 2);
  const LabelMeShape outline = after.back();
  CHECK(outline.label == "seat");
  CHECK(outline.group_id == 1);
  CHECK(outline.points.size() <= 24);  // the vertex budget
  // Against what shows of the seat: its polygon (amodal: the generator's) minus the parts
  // painted over it.
  const ImageObject object = BuildImageObject(truth, LoadLabelMeImage(truth), LoadCategorySpec("chair"),
                                              SceneOptions(), nullptr);
  const Image& visible = object.components[object.FindComponent("seat#1")].visible_mask;
  const Image drawn = PolygonMask(outline.points, 640, 480);
  int both = 0, either = 0;
  for (size_t i = 0; i < visible.pixels.size(); ++i) {
    both += visible.pixels[i] && drawn.pixels[i];
    either += visible.pixels[i] || drawn.pixels[i];
  }
  const double iou = static_cast<double>(both) / std::max(1, either);
  MESSAGE("GrabCut seat IoU with the seat's visible pixels: " << iou << " (with its whole polygon "
          << MaskIoU(outline.points, seat, 640, 480) << ")");
  CHECK(iou > 0.85);  // 0.861: the tops of the legs below it are in the box (assist_report: parts median 0.93)
  // A Ctrl stroke over the legs' tops below the seat (surely not the seat) outlines it again,
  // in place: the same shape, other points; undone, the first outline is back.
  const Eigen::Vector2d low(box.center().x(), box.max().y() - 2.0);
  RunActions(workbench.get(), json::array({{{"action", "annotate"}, {"modifier", "ctrl"},
                                            {"drag", {{"from", {box.min().x() + 4, low.y()}}, {"to", {box.max().x() - 4, low.y()}}}}}}), dir);
  const std::vector<LabelMeShape> stroked = Shapes(*workbench);
  REQUIRE(stroked.size() == 2);
  CHECK(stroked[1].label == "seat");
  CHECK(stroked[1].points != outline.points);
  REQUIRE(AnnotateState(state).grabcut);
  CHECK(AnnotateState(state).grabcut->strokes.size() == 1);
  RunCommand(&state, *FindCommand("undo"));
  CHECK(SameShapes(Shapes(*workbench), after));
  RunCommand(&state, *FindCommand("undo"));
  CHECK(SameShapes(Shapes(*workbench), before));
  RunCommand(&state, *FindCommand("redo"));
  CHECK(SameShapes(Shapes(*workbench), after));
}

TEST_CASE("a left-handed frame is refused at axis_x, the view shows it, and Flip fixes it") {
  const std::string dir = PhotoFolder("annotate_left");
  auto workbench = PhotoSession(dir);
  AppState& state = workbench->state();
  LabelMeDocument source = DemoAnnotation("chair_01");
  const int x = FindShape(source, "axis_x");
  source.shapes[x].points[1] = 2.0 * source.shapes[x].points[0] - source.shapes[x].points[1];
  RunActions(workbench.get(), SessionActions(source), dir);
  FinishStages(&state);
  CHECK_FALSE(state.object);
  CHECK_FALSE(state.camera);
  const std::vector<AnnotationProblem> problems = AnnotationProblems(state);
  REQUIRE_FALSE(problems.empty());
  CHECK(problems[0].message.find("left-handed") != std::string::npos);
  CHECK(problems[0].shape == FindShape(state.annotation->labelme, "axis_x"));
  RunActions(workbench.get(), json::array({{{"action", "annotate"}, {"solve", true}, {"flip_axis", "x"}}}), dir);
  FinishStages(&state);
  REQUIRE(state.object);
  CHECK(state.camera);
  for (const AnnotationProblem& p : AnnotationProblems(state)) CHECK(p.severity != AnnotationProblem::Severity::kError);
  // Undo of the flip checks the frame again: the problem is back, the fit gone.
  RunCommand(&state, *FindCommand("undo"));
  FinishStages(&state);
  const std::vector<AnnotationProblem> again = AnnotationProblems(state);
  REQUIRE_FALSE(again.empty());
  CHECK(again[0].message.find("left-handed") != std::string::npos);
  CHECK_FALSE(state.object);
}

TEST_CASE("the autosave follows undo and save, an offer goes with its file, and undo clears the selection") {
  const std::string dir = PhotoFolder("annotate_follow");
  fs::copy_file(dir + "/chair_01.png", dir + "/other.png");
  auto workbench = PhotoSession(dir);
  AppState& state = workbench->state();
  const std::string autosave = dir + "/chair_01.json.autosave";
  RunActions(workbench.get(), json::array({{{"action", "annotate"}, {"tool", "polygon"}, {"label", "seat"},
                                            {"clicks", {{200, 200}, {300, 200}, {300, 260}}}, {"key", "enter"}}}), dir);
  CHECK(fs::exists(autosave));
  CHECK(AnnotateState(state).editor.selected_shape == 0);  // the new polygon
  RunCommand(&state, *FindCommand("undo"));  // back to the file as opened (nothing): no autosave
  CHECK_FALSE(fs::exists(autosave));
  CHECK(AnnotateState(state).editor.selected_shape == -1);  // no dangling selection
  RunCommand(&state, *FindCommand("redo"));
  CHECK(fs::exists(autosave));
  RunActions(workbench.get(), json::array({{{"action", "save"}, {"path", dir + "/chair_01.json"}}}), dir);
  CHECK_FALSE(fs::exists(autosave));
  // An autosave newer than the file is offered with it, and the offer goes when another
  // file is opened (its Restore would have written these shapes into that one).
  LabelMeDocument changed = ReadLabelMe(dir + "/chair_01.json");
  changed.shapes[0].points[0] = {190, 190};
  WriteFileAtomically(autosave, LabelMeToJson(changed));
  REQUIRE(OpenPath(&state, dir + "/chair_01.json"));
  REQUIRE(AnnotateState(state).offered_autosave);
  REQUIRE(OpenPath(&state, dir + "/other.png"));
  CHECK_FALSE(AnnotateState(state).offered_autosave);
  CHECK(state.annotation->labelme.shapes.empty());
  CHECK(fs::exists(autosave));  // not discarded: offered again with its own file
  REQUIRE(OpenPath(&state, dir + "/chair_01.json"));
  CHECK(AnnotateState(state).offered_autosave);
}

// The autosave outlives a killed process: a headless session adds a polygon (and goes on
// rendering), is killed with SIGKILL once its autosave exists (an observable event, not a
// sleep); the next session is offered the autosave and restores it.
TEST_CASE("the autosave of a killed session is offered back and restored") {
  const std::string dir = PhotoFolder("annotate_autosave");
  WriteFileAtomically(dir + "/edit.json", json{{"actions", {
      {{"action", "open"}, {"path", "chair_01.png"}, {"category", "chair"}},
      {{"action", "annotate"}, {"tool", "polygon"}, {"label", "seat"},
       {"clicks", {{200, 200}, {300, 200}, {300, 260}, {200, 260}}}, {"key", "enter"}},
      {{"action", "frames"}, {"count", 10000}}}}}.dump());
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    ::execl(WORKBENCH_BIN, WORKBENCH_BIN, "--headless", "--script", (dir + "/edit.json").c_str(), "--out",
            dir.c_str(), nullptr);
    std::_Exit(127);
  }
  const std::string autosave = dir + "/chair_01.json.autosave";
  int status = 0;
  bool exited = false;
  while (!fs::exists(autosave) && !(exited = ::waitpid(pid, &status, WNOHANG) == pid)) ::usleep(20000);
  REQUIRE_FALSE(exited);
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status));
  REQUIRE(fs::exists(autosave));
  CHECK_FALSE(fs::exists(dir + "/chair_01.json"));  // never saved

  auto workbench = PhotoSession(dir);
  AppState& state = workbench->state();
  REQUIRE(AnnotateState(state).offered_autosave);
  CHECK(state.annotation->labelme.shapes.empty());
  RunActions(workbench.get(), json::array({{{"action", "autosave"}, {"restore", true}},
                                           {{"action", "save"}, {"path", "chair_01.json"}}}), dir);
  const LabelMeDocument saved = ReadLabelMe(dir + "/chair_01.json");
  REQUIRE(saved.shapes.size() == 1);
  CHECK(saved.shapes[0].label == "seat");
  CHECK(saved.shapes[0].points == std::vector<Eigen::Vector2d>{{200, 200}, {300, 200}, {300, 260}, {200, 260}});
  CHECK_FALSE(fs::exists(autosave));  // saved: gone
  // Offered, then discarded: the file stays as saved, the autosave goes.
  LabelMeDocument changed = saved;
  changed.shapes[0].points[0] = {199, 199};
  WriteFileAtomically(autosave, LabelMeToJson(changed));
  auto unoffered = testing::HeadlessWorkbench();  // --no-autosave: not offered
  unoffered->state().category = "chair";
  REQUIRE(OpenPath(&unoffered->state(), dir + "/chair_01.json"));
  CHECK_FALSE(AnnotateState(unoffered->state()).offered_autosave);
  auto second = testing::HeadlessWorkbench();
  second->state().autosave = true;
  second->state().category = "chair";
  REQUIRE(OpenPath(&second->state(), dir + "/chair_01.json"));
  REQUIRE(AnnotateState(second->state()).offered_autosave);
  RunActions(second.get(), json::array({{{"action", "autosave"}, {"restore", false}}}), dir);
  CHECK_FALSE(fs::exists(autosave));
  CHECK(second->state().annotation->labelme.shapes[0].points[0] == Eigen::Vector2d(200, 200));
}

}  // namespace
}  // namespace viewaware::app
