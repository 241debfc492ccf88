#include "viewaware/category.h"

#include <doctest/doctest.h>

#include "test_util.h"

namespace viewaware {
namespace {

using testing::InputErrorMessage;

TEST_CASE("the five built-in categories load with the type counts of Table 2") {
  CHECK(BuiltinCategoryNames() ==
        std::vector<std::string>{"chair", "cup", "lamp", "robot", "toy_plane"});
  const std::vector<std::pair<std::string, size_t>> expected = {
      {"chair", 6}, {"cup", 3}, {"lamp", 4}, {"robot", 5}, {"toy_plane", 4}};
  for (const auto& [name, types] : expected) {
    const CategorySpec spec = LoadCategorySpec(name);
    CHECK(spec.name == name);
    CHECK(spec.types.size() == types);
    CHECK(spec.FindType(spec.base_type) != nullptr);
  }
  CHECK(LoadCategorySpec("toy plane").name == "toy_plane");
  CHECK(LoadCategorySpec("Toy-Plane").name == "toy_plane");
}

TEST_CASE("the chair spec puts the seat on the legs and mirrors the legs") {
  const CategorySpec chair = LoadCategorySpec("chair");
  CHECK(chair.base_type == "seat");
  bool seat_on_front_leg = false, legs_mirror = false;
  for (const PairwiseConstraint& c : chair.pairwise) {
    seat_on_front_leg |= c.constraint == ConstraintType::kOn && c.a == "seat" && c.b == "front_leg";
    legs_mirror |= c.constraint == ConstraintType::kSymmetry && c.a == "front_leg" &&
                   c.b == "front_leg" && c.plane == Plane::kYZ;
  }
  CHECK(seat_on_front_leg);
  CHECK(legs_mirror);
  CHECK(chair.FindType("front_leg")->thin);
  CHECK_FALSE(chair.FindType("seat")->thin);
  // A round seat or a pedestal is a cylinder; the legs, thin, stay boxes.
  CHECK(chair.FindType("seat")->round == std::vector<ProxyShape>{ProxyShape::kCylinderZ});
  CHECK(chair.FindType("front_leg")->round.empty());
}

TEST_CASE("a spec survives a JSON round trip") {
  for (const std::string& name : BuiltinCategoryNames()) {
    const CategorySpec spec = LoadCategorySpec(name);
    const std::string text = CategorySpecToJson(spec);
    CHECK(CategorySpecToJson(ParseCategorySpec(text, "again")) == text);
  }
}

TEST_CASE("specs naming unknown types or constraints are rejected with a message") {
  const std::string head = R"({"category": "stool", "base": "seat",
      "types": [{"name": "seat"}, {"name": "leg", "thin": true}], )";
  CHECK(InputErrorMessage([&] {
          ParseCategorySpec(head + R"("unary": [{"constraint": "Floating", "type": "seat"}]})",
                            "stool.json");
        }) == "stool.json: unary[0].constraint: unknown constraint 'Floating' (valid: "
              "GlobReflection, OnGround, Symmetry, On, Side)");
  CHECK(InputErrorMessage([&] {
          ParseCategorySpec(head + R"("pairwise": [{"constraint": "On", "a": "seat",
              "b": "wheel"}]})", "stool.json");
        }) == "stool.json: pairwise[0].b: unknown type 'wheel'");
  CHECK(InputErrorMessage([&] {
          ParseCategorySpec(head + R"("unary": [{"constraint": "On", "type": "seat"}]})",
                            "stool.json");
        }) == "stool.json: unary[0].constraint: 'On' is a pairwise constraint, listed under "
              "'unary'");
  CHECK(InputErrorMessage([&] {
          ParseCategorySpec(head + R"("pairwise": [{"constraint": "Symmetry", "a": "leg",
              "b": "leg", "plane": "ab"}]})", "stool.json");
        }) == "stool.json: pairwise[0].plane: unknown plane 'ab' (valid: yz, xz, xy)");
  CHECK(InputErrorMessage([] {
          ParseCategorySpec(R"({"category": "x", "base": "top", "types": [{"name": "seat"}]})",
                            "x.json");
        }) == "x.json: base: unknown type 'top'");
  CHECK(InputErrorMessage([] {
          ParseCategorySpec(R"({"category": "x", "base": "seat",
              "types": [{"name": "seat"}, {"name": "seat"}]})", "x.json");
        }) == "x.json: types[1].name: duplicate type 'seat'");
  CHECK(InputErrorMessage([] {
          ParseCategorySpec(R"({"category": "x", "base": "seat",
              "types": [{"name": "seat", "round": ["cylinder_z", "cone"]}]})", "x.json");
        }) == "x.json: types[0].round: \"cone\" is not a round solid (cylinder_x, cylinder_y, "
              "cylinder_z, ellipsoid)");
  CHECK(InputErrorMessage([] {
          ParseCategorySpec(R"({"category": "x", "base": "seat",
              "types": [{"name": "seat", "round": ["box"]}]})", "x.json");
        }) == "x.json: types[0].round: \"box\" is not a round solid (cylinder_x, cylinder_y, "
              "cylinder_z, ellipsoid)");
  CHECK(InputErrorMessage([] {
          ParseCategorySpec(R"({"category": "x", "base": "seat",
              "types": [{"name": "seat", "round": "ellipsoid"}]})", "x.json");
        }) == "x.json: types[0].round: expected an array of cylinder_x, cylinder_y, cylinder_z, "
              "ellipsoid");
  CHECK(InputErrorMessage([] { LoadCategorySpec("sofa"); }) ==
        "sofa: category: neither a built-in category (chair, cup, lamp, robot, toy_plane) nor "
        "a spec file");
}

}  // namespace
}  // namespace viewaware
