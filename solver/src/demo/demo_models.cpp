#include "demo/demo_models.h"

#include <cassert>
#include <cmath>
#include <utility>

namespace viewaware::internal {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

const Vector3d kX = Vector3d::UnitX();
const Vector3d kY = Vector3d::UnitY();
const Vector3d kZ = Vector3d::UnitZ();

double Degrees(double degrees) { return degrees * M_PI / 180.0; }

// ---------------------------------------------------------------------------------------------
// Materials

Vector3d ColorFromHsv(double hue, double saturation, double value) {
  const double h = 6.0 * (hue - std::floor(hue));
  const double c = value * saturation;
  const double x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
  Vector3d rgb;
  if (h < 1) rgb = {c, x, 0};
  else if (h < 2) rgb = {x, c, 0};
  else if (h < 3) rgb = {0, c, x};
  else if (h < 4) rgb = {0, x, c};
  else if (h < 5) rgb = {x, 0, c};
  else rgb = {c, 0, x};
  return rgb + Vector3d::Constant(value - c);
}

enum class Palette { kWood, kPainted, kCeramic, kMetal, kFabric, kToy };

DemoMaterial SampleMaterial(Palette palette, DemoRandom* random) {
  DemoMaterial material;
  const double hue = random->Uniform01();
  switch (palette) {
    case Palette::kWood:
      material.color = ColorFromHsv(random->Uniform(0.05, 0.10), random->Uniform(0.45, 0.7),
                                    random->Uniform(0.45, 0.8));
      material.second_color = 0.72 * material.color;
      material.pattern = DemoPattern::kWood;
      material.pattern_period = random->Uniform(0.012, 0.03);
      break;
    case Palette::kPainted:
      material.color = ColorFromHsv(hue, random->Uniform(0.35, 0.8), random->Uniform(0.5, 0.9));
      material.second_color = 0.85 * material.color;
      material.pattern = random->Bernoulli(0.5) ? DemoPattern::kSpeckle : DemoPattern::kPlain;
      material.pattern_period = random->Uniform(0.01, 0.02);
      break;
    case Palette::kCeramic: {
      material.color = random->Bernoulli(0.3)
                           ? ColorFromHsv(hue, random->Uniform(0.0, 0.1), random->Uniform(0.85, 0.95))
                           : ColorFromHsv(hue, random->Uniform(0.4, 0.85), random->Uniform(0.55, 0.9));
      material.second_color = ColorFromHsv(hue + 0.5, random->Uniform(0.3, 0.7), 0.9);
      const double pick = random->Uniform01();
      material.pattern = pick < 0.45 ? DemoPattern::kPlain
                         : pick < 0.8 ? DemoPattern::kStripes : DemoPattern::kChecker;
      material.pattern_period = random->Uniform(0.08, 0.16);
      break;
    }
    case Palette::kMetal:
      material.color = ColorFromHsv(hue, random->Uniform(0.0, 0.15), random->Uniform(0.35, 0.75));
      material.second_color = 0.9 * material.color;
      material.pattern = DemoPattern::kPlain;
      break;
    case Palette::kFabric:
      material.color = ColorFromHsv(hue, random->Uniform(0.1, 0.5), random->Uniform(0.75, 0.95));
      material.second_color = 0.9 * material.color;
      material.pattern = random->Bernoulli(0.7) ? DemoPattern::kSpeckle : DemoPattern::kStripes;
      material.pattern_period = random->Uniform(0.01, 0.05);
      break;
    case Palette::kToy:
      material.color = ColorFromHsv(hue, random->Uniform(0.6, 0.95), random->Uniform(0.6, 0.95));
      material.second_color = ColorFromHsv(hue + 0.5, 0.8, 0.95);
      material.pattern = random->Bernoulli(0.75) ? DemoPattern::kPlain
                         : random->Bernoulli(0.5) ? DemoPattern::kStripes
                                                  : DemoPattern::kChecker;
      material.pattern_period = random->Uniform(0.06, 0.12);
      break;
  }
  return material;
}

DemoMaterial WithGrain(DemoMaterial material, const Vector3d& axis) {
  material.pattern_axis = axis;
  return material;
}

DemoPart MakePart(std::string component, int instance, std::string style) {
  DemoPart part;
  part.component = std::move(component);
  part.instance = instance;
  part.style = std::move(style);
  return part;
}

// Appends `part` and its mirror image (instance 1 at -x, instance 2 at +x).
void AddMirroredPair(const DemoPart& part_at_negative_x, std::vector<DemoPart>* parts) {
  parts->push_back(part_at_negative_x);
  parts->push_back(MirroredInX(part_at_negative_x, 2));
}

// A sphere of radius rho standing on z = z0 (its lowest point), centred over (x, y).
DemoPrimitive MakeSphereOn(const Vector3d& lowest_point, double rho,
                           const DemoMaterial& material) {
  LatheFrame frame;
  frame.origin = lowest_point;
  std::vector<LatheRing> rings;
  const int steps = 10;
  for (int i = 0; i <= steps; ++i) {
    const double angle = M_PI * i / steps;
    rings.push_back({rho * (1.0 - std::cos(angle)), i == steps ? 0.0 : rho * std::sin(angle),
                     {0, 0}});
  }
  return MakeLathe(frame, rings, 24, false, material);
}

// A lathe along z through (x, y) with a radius profile r(z) sampled at the given fractions.
DemoPrimitive MakeTurnedProfile(const Vector2d& center_xy, double z0, double z1,
                                const std::vector<std::pair<double, double>>& fraction_radius,
                                const DemoMaterial& material) {
  LatheFrame frame;
  frame.origin = Vector3d(center_xy.x(), center_xy.y(), 0.0);
  std::vector<LatheRing> rings;
  for (const auto& [fraction, radius] : fraction_radius) {
    const double z = fraction >= 1.0 ? z1 : z0 + fraction * (z1 - z0);
    rings.push_back({z, radius, {0, 0}});
  }
  return MakeLathe(frame, rings, 24, true, material);
}

// A vertical fin-like outline: the convex polygon (a, b) points in the plane of axes a, b.
std::vector<Vector2d> Shifted(std::vector<Vector2d> outline, const Vector2d& offset) {
  for (Vector2d& p : outline) p += offset;
  return outline;
}

// ---------------------------------------------------------------------------------------------
// Families: an object's structure style R (DemoObject::family). Each family has its own
// distribution of part styles and optional components; a part's size depends on its style
// alone (as C_l on S_l in the network of §4.1), so the family shows through the styles. The
// family is read off the image's family stratum (no random number: the stream that follows
// is the same whatever the family), optional components off what is left of it and the
// second stratum; each style is one uniform variate (the same use of the stream as the
// UniformInt or Bernoulli it replaced).
//
// Generator version 4 (for the structure search of §4.1 to find the families from 15-42
// images; the ARI checks of `viewaware train --json`): a family fixes the style of most of
// its types (dining chairs: box seats and turned legs; office chairs: rounded seats, backs
// and arms; ...), and varies one or two (a dining chair's back slatted or ladder, an office
// chair's base star or pedestal, a rover's arms, a travel mug's lid), instead of 70/20/10
// mixtures; each style's sizes lie in a narrow range, away from the other styles' (the
// ranges of version 3 touched, and with the fitting noise one style ran into the next).
// With the mixtures, the best possible classifier of the family from the parts was wrong
// too often for an ARI of 0.8, and BIC kept one style where the sizes had none to separate.
//
// Generator version 6: every two families of a category differ in at least two types (a
// style, or whether the type is there), and in the categories of 30 images or fewer no family
// has less than 30 % (the chairs keep 64 / 18 / 18 %: 42 images, 7-8 in a small family).
// In the network of §4.1 R is what couples the types: two families that differ in one
// type's style alone (version 5's mugs and teacups, by the body) are, to the model, one
// family with two body styles, and S_body explains them with fewer parameters than a second
// R value would, so no amount of data recovers them. And a family of 20 % is 3-6 images at
// Table 2's sizes, too few to pay BIC for its own R value (floor lamps and rovers were merged
// into another family in most seeds).

// A name and its probability; the weights of one list sum to 1.
struct Weighted {
  const char* name;
  double weight;
};

// The index of the entry of `options` that u in [0, 1) falls in (cumulative weights).
int WeightedIndex(const std::vector<Weighted>& options, double u, double* within = nullptr) {
  double low = 0.0;
  for (size_t i = 0; i + 1 < options.size(); ++i) {
    if (u < low + options[i].weight) {
      if (within) *within = (u - low) / options[i].weight;
      return static_cast<int>(i);
    }
    low += options[i].weight;
  }
  if (within) *within = std::min(1.0, std::max(0.0, (u - low) / options.back().weight));
  return static_cast<int>(options.size()) - 1;
}

std::string DrawStyle(const std::vector<Weighted>& options, DemoRandom* random) {
  return options[WeightedIndex(options, random->Uniform01())].name;
}

// The family of one image and the rest of its family stratum, rescaled into [0, 1) within the
// family's share (still stratified over the family's images).
struct FamilyDraw {
  int index = 0;
  std::string name;
  double within = 0.0;
};

FamilyDraw DrawFamily(const std::vector<Weighted>& families, double stratum) {
  FamilyDraw draw;
  draw.index = WeightedIndex(families, stratum, &draw.within);
  draw.name = families[draw.index].name;
  return draw;
}

// ---------------------------------------------------------------------------------------------
// Chair: seat faces -y, back at +y.

// The chair families: dining chairs (a box seat, turned legs, a slatted or ladder back, a
// carver's arms in one of four), office chairs (a star or pedestal base, a rounded seat and
// tall rounded back, mostly arms) and bar stools (tall tapered legs, a small round seat, no
// back, no arms).
struct ChairFamily {
  std::vector<Weighted> seat, back, legs, base, arm;
};

const std::vector<Weighted>& ChairFamilies() {
  // Legs 82 % (dining chairs and stools), as the 80 % of Table 2's chairs.
  static const std::vector<Weighted> kFamilies = {{"dining", 0.64}, {"office", 0.18},
                                                  {"stool", 0.18}};
  return kFamilies;
}

const ChairFamily& ChairFamilyStyles(int family) {
  static const ChairFamily kDining = {{{"box", 1.0}},
                                      {{"slatted", 0.5}, {"ladder", 0.5}},
                                      {{"turned", 1.0}},
                                      {{"pedestal", 1.0}},
                                      {{"box", 1.0}}};
  static const ChairFamily kOffice = {{{"rounded", 1.0}},
                                      {{"rounded", 1.0}},
                                      {{"straight", 1.0}},
                                      {{"star", 0.5}, {"pedestal", 0.5}},
                                      {{"rounded", 1.0}}};
  static const ChairFamily kStool = {{{"round", 1.0}},
                                     {{"solid", 1.0}},
                                     {{"tapered", 1.0}},
                                     {{"pedestal", 1.0}},
                                     {{"box", 1.0}}};
  const ChairFamily* families[] = {&kDining, &kOffice, &kStool};
  return *families[family];
}

struct ChairFrame {
  double leg_height, seat_width, seat_depth, seat_thickness;
  std::string seat_style;
  const ChairFamily* family = nullptr;
  double seat_top() const { return leg_height + seat_thickness; }
};

DemoPart ChairSeat(const ChairFrame& chair, const DemoMaterial& material) {
  DemoPart seat = MakePart("seat", 1, chair.seat_style);
  const double hx = 0.5 * chair.seat_width, hy = 0.5 * chair.seat_depth;
  if (chair.seat_style == "box") {
    seat.primitives.push_back(MakeBox({-hx, -hy, chair.leg_height}, {hx, hy, chair.seat_top()},
                                      WithGrain(material, kY)));
  } else if (chair.seat_style == "rounded") {
    seat.primitives.push_back(MakeExtrusion(RoundedRectangle(hx, hy, 0.35 * std::min(hx, hy)),
                                            kX, kY, kZ, chair.leg_height, chair.seat_top(),
                                            WithGrain(material, kY)));
  } else {  // round: an elliptic disc
    LatheFrame frame;
    frame.scale_u = hx;
    frame.scale_v = hy;
    seat.primitives.push_back(MakeLathe(
        frame, {{chair.leg_height, 1.0, {0, 0}}, {chair.seat_top(), 1.0, {0, 0}}}, 40, true,
        WithGrain(material, kY)));
  }
  return seat;
}

// One leg standing on the ground at (x, y), its top at `height`.
DemoPrimitive ChairLeg(const std::string& style, const Vector2d& xy, double height,
                       double thickness, const std::vector<std::pair<double, double>>& profile,
                       const DemoMaterial& material) {
  const double h = 0.5 * thickness;
  if (style == "straight") {
    return MakeBox({xy.x() - h, xy.y() - h, 0.0}, {xy.x() + h, xy.y() + h, height},
                   WithGrain(material, kZ));
  }
  if (style == "tapered") {
    return MakeVerticalFrustum(xy, 0.0, height, 0.55 * h, h, WithGrain(material, kZ));
  }
  return MakeTurnedProfile(xy, 0.0, height, profile, WithGrain(material, kZ));
}

std::vector<std::pair<double, double>> TurnedLegProfile(double half_thickness,
                                                        DemoRandom* random) {
  const double bulge = random->Uniform(1.0, 1.25), neck = random->Uniform(0.55, 0.7);
  const double h = half_thickness;
  return {{0.0, 0.6 * h},  {0.04, 0.7 * h}, {0.12, neck * h},     {0.3, 0.8 * h},
          {0.45, bulge * h}, {0.55, 0.8 * h}, {0.7, neck * h},      {0.8, 0.85 * h},
          {0.86, bulge * h}, {0.9, h},        {1.0, h}};
}

void AddChairLegs(const ChairFrame& chair, const DemoMaterial& material, DemoRandom* random,
                  std::vector<DemoPart>* parts) {
  const std::string style = DrawStyle(chair.family->legs, random);
  // Turned legs are the thickest, straight ones the thinnest.
  const double thickness = style == "turned"    ? random->Uniform(0.058, 0.066)
                           : style == "tapered" ? random->Uniform(0.044, 0.05)
                                                : random->Uniform(0.03, 0.036);
  const auto profile = TurnedLegProfile(0.5 * thickness, random);
  const double hx = 0.5 * chair.seat_width, hy = 0.5 * chair.seat_depth;
  Vector2d leg_xy;
  if (chair.seat_style == "round") {
    leg_xy = {0.6 * hx, 0.6 * hy};
  } else {
    const double inset = random->Uniform(0.005, 0.03) + 0.5 * thickness;
    leg_xy = {hx - inset, hy - inset};
  }
  for (const std::string type : {"front_leg", "back_leg"}) {
    const double y = type == "front_leg" ? -leg_xy.y() : leg_xy.y();
    DemoPart leg = MakePart(type, 1, style);
    leg.primitives.push_back(
        ChairLeg(style, {-leg_xy.x(), y}, chair.leg_height, thickness, profile, material));
    AddMirroredPair(leg, parts);
  }
}

DemoPart ChairBase(const ChairFrame& chair, const DemoMaterial& material, DemoRandom* random) {
  const bool star = DrawStyle(chair.family->base, random) == "star";
  DemoPart base = MakePart("base", 1, star ? "star" : "pedestal");
  // A star spreads wider than a pedestal's foot.
  const double foot_radius = star ? random->Uniform(0.27, 0.3) : random->Uniform(0.16, 0.18);
  const double column_radius = random->Uniform(0.022, 0.035);
  const double plate_radius = random->Uniform(0.06, 0.1);
  if (star) {
    const double w = random->Uniform(0.018, 0.028), h = random->Uniform(0.035, 0.05);
    base.primitives.push_back(MakeBox({-foot_radius, -w, 0.0}, {foot_radius, w, h}, material));
    base.primitives.push_back(MakeBox({-w, -foot_radius, 0.0}, {w, foot_radius, h}, material));
  } else {
    const double h = random->Uniform(0.02, 0.04);
    base.primitives.push_back(
        MakeVerticalFrustum({0, 0}, 0.0, h, foot_radius, 0.9 * foot_radius, material));
  }
  base.primitives.push_back(
      MakeVerticalFrustum({0, 0}, 0.0, chair.leg_height, column_radius, column_radius, material));
  base.primitives.push_back(MakeVerticalFrustum({0, 0}, chair.leg_height - 0.025,
                                                chair.leg_height, 0.6 * plate_radius,
                                                plate_radius, material));
  return base;
}

// The back's outline in the xz plane with rounded top corners.
std::vector<Vector2d> TopRoundedOutline(double half_width, double z0, double z1,
                                        double corner_radius) {
  std::vector<Vector2d> outline = {{-half_width, z0}, {half_width, z0}};
  const int steps = 6;
  for (int i = 0; i <= steps; ++i) {  // right corner, from the side to the top
    const double q = 0.5 * M_PI * i / steps;
    outline.push_back({half_width - corner_radius + corner_radius * std::cos(q),
                       z1 - corner_radius + corner_radius * std::sin(q)});
  }
  for (int i = steps; i >= 0; --i) {  // left corner, mirrored exactly
    const Vector2d& right = outline[2 + i];
    outline.push_back({-right.x(), right.y()});
  }
  return outline;
}

DemoPart ChairBack(const ChairFrame& chair, const DemoMaterial& material, DemoRandom* random) {
  const std::string style = DrawStyle(chair.family->back, random);
  DemoPart back = MakePart("back", 1, style);
  const bool round_seat = chair.seat_style == "round";
  const double hw = 0.5 * chair.seat_width * (round_seat ? 0.68 : random->Uniform(0.85, 1.0));
  const double hy = 0.5 * chair.seat_depth;
  const double y1 = round_seat ? 0.68 * hy : hy - random->Uniform(0.0, 0.015);
  const double y0 = y1 - random->Uniform(0.025, 0.045);
  // Heights by style: a low solid panel, a slatted back, a tall ladder, an office back.
  const double height = style == "solid"     ? random->Uniform(0.26, 0.3)
                        : style == "slatted" ? random->Uniform(0.36, 0.4)
                        : style == "ladder"  ? random->Uniform(0.48, 0.52)
                                             : random->Uniform(0.62, 0.67);
  const double z0 = chair.seat_top(), z1 = z0 + height;
  const DemoMaterial grain = WithGrain(material, kZ);
  if (style == "solid") {
    back.primitives.push_back(MakeBox({-hw, y0, z0}, {hw, y1, z1}, grain));
  } else if (style == "rounded") {
    back.primitives.push_back(MakeExtrusion(TopRoundedOutline(hw, z0, z1, 0.4 * hw), kX, kZ,
                                            kY, y0, y1, grain));
  } else {
    const double post = random->Uniform(0.03, 0.045);
    back.primitives.push_back(MakeBox({-hw, y0, z0}, {-hw + post, y1, z1}, grain));
    back.primitives.push_back(MakeBox({hw - post, y0, z0}, {hw, y1, z1}, grain));
    const double rail = random->Uniform(0.05, 0.09);
    back.primitives.push_back(MakeBox({-hw, y0, z1 - rail}, {hw, y1, z1}, WithGrain(material, kX)));
    const double inner_y0 = y0 + 0.3 * (y1 - y0), inner_y1 = y1 - 0.3 * (y1 - y0);
    if (style == "slatted") {
      const int slats = random->UniformInt(3, 5);
      const double gap = (2.0 * (hw - post)) / (2 * slats + 1);
      for (int i = 0; i < slats; ++i) {
        const double x0 = -(hw - post) + gap * (2 * i + 1);
        back.primitives.push_back(
            MakeBox({x0, inner_y0, z0}, {x0 + gap, inner_y1, z1 - rail}, grain));
      }
    } else {
      for (double fraction : {0.3, 0.6}) {
        const double z = z0 + fraction * (z1 - rail - z0);
        back.primitives.push_back(MakeBox({-hw + post, inner_y0, z},
                                          {hw - post, inner_y1, z + 0.7 * rail},
                                          WithGrain(material, kX)));
      }
    }
  }
  return back;
}

DemoPart ChairArm(const ChairFrame& chair, double back_front_y, const DemoMaterial& material,
                  DemoRandom* random) {
  const bool rounded = DrawStyle(chair.family->arm, random) == "rounded";
  DemoPart arm = MakePart("arm", 1, rounded ? "rounded" : "box");
  const double width = rounded ? random->Uniform(0.03, 0.035) : random->Uniform(0.05, 0.06);
  const double x0 = -0.5 * chair.seat_width, x1 = x0 + width;
  const double y0 = -0.5 * chair.seat_depth + random->Uniform(0.015, 0.05);
  const double y1 = back_front_y;
  const double z0 = chair.seat_top(), z1 = z0 + random->Uniform(0.18, 0.26);
  const double rest = random->Uniform(0.025, 0.04);
  if (rounded) {
    arm.primitives.push_back(MakeVerticalFrustum({0.5 * (x0 + x1), y0 + 0.5 * width}, z0,
                                                 z1 - rest, 0.3 * width, 0.4 * width, material));
    arm.primitives.push_back(MakeExtrusion(
        Shifted(RoundedRectangle(0.5 * width, 0.5 * (y1 - y0), 0.45 * width),
                {0.5 * (x0 + x1), 0.5 * (y0 + y1)}),
        kX, kY, kZ, z1 - rest, z1, WithGrain(material, kY)));
  } else {
    arm.primitives.push_back(
        MakeBox({x0 + 0.15 * width, y0, z0}, {x1 - 0.15 * width, y0 + 0.7 * width, z1 - rest},
                WithGrain(material, kZ)));
    arm.primitives.push_back(MakeBox({x0, y0, z1 - rest}, {x1, y1, z1}, WithGrain(material, kY)));
  }
  return arm;
}

DemoObject BuildChair(const DemoStrata& strata, DemoRandom* random) {
  // 5.8 components per image (Table 2: 243 / 42): dining chairs (6, a carver's arms in one
  // of four), office chairs (3, arms in four of five) and stools (5).
  const FamilyDraw family = DrawFamily(ChairFamilies(), strata.family);
  ChairFrame chair;
  chair.family = &ChairFamilyStyles(family.index);
  const bool has_legs = family.name != "office";
  const bool has_back = family.name != "stool";
  const bool has_arms = family.name == "dining"   ? strata.second < 0.25
                        : family.name == "office" ? strata.second < 0.8
                                                  : false;
  chair.seat_style = DrawStyle(chair.family->seat, random);
  if (has_arms && chair.seat_style == "round") chair.seat_style = "rounded";  // arms need a side
  // A stool is a bar stool: taller legs.
  chair.leg_height = family.name == "stool" ? random->Uniform(0.62, 0.68) : random->Uniform(0.41, 0.45);
  // Widths by style: a small round seat, a box one, a wide rounded (upholstered) one.
  chair.seat_width = chair.seat_style == "round" ? random->Uniform(0.33, 0.36)
                     : chair.seat_style == "box" ? random->Uniform(0.43, 0.46)
                                                 : random->Uniform(0.54, 0.57);
  chair.seat_depth = random->Uniform(0.85, 0.95) * chair.seat_width;
  chair.seat_thickness = random->Uniform(0.04, 0.08);

  const bool wooden = random->Bernoulli(0.6);
  const DemoMaterial frame_material =
      SampleMaterial(wooden ? Palette::kWood : Palette::kPainted, random);
  const DemoMaterial seat_material =
      random->Bernoulli(0.4) ? SampleMaterial(Palette::kFabric, random) : frame_material;
  DemoObject chair_object;
  chair_object.category = "chair";
  chair_object.family = family.name;
  std::vector<DemoPart>& parts = chair_object.parts;
  parts.push_back(ChairSeat(chair, seat_material));
  const bool back_like_seat = random->Bernoulli(0.3);
  if (has_back) {
    parts.push_back(ChairBack(chair, back_like_seat ? seat_material : frame_material, random));
  }
  if (has_legs) {
    AddChairLegs(chair, frame_material, random, &parts);
  } else {
    parts.push_back(ChairBase(chair, SampleMaterial(Palette::kMetal, random), random));
  }
  if (has_arms) {  // only with a back (no stool has arms)
    const double back_front_y = parts[1].Bounds().min_corner().y();
    AddMirroredPair(ChairArm(chair, back_front_y, frame_material, random), &parts);
  }
  return chair_object;
}

// ---------------------------------------------------------------------------------------------
// Cup: body on the ground, handle at +y.

// The cup families: teacups (conical, a round handle, no lid), tumblers (barrel, no handle)
// and travel mugs (cylindrical, a square handle, a flat or domed lid). Version 5 also had
// mugs (cylindrical, a round handle), which differed from teacups by the body alone.
struct CupFamily {
  std::vector<Weighted> body, handle, lid;
};

const std::vector<Weighted>& CupFamilies() {
  // Handles 70 %, lids 30 %: 2 components per cup, as Table 2's 44 / 22.
  static const std::vector<Weighted> kFamilies = {{"teacup", 0.4}, {"tumbler", 0.3},
                                                  {"travel_mug", 0.3}};
  return kFamilies;
}

const CupFamily& CupFamilyStyles(int family) {
  static const CupFamily kTeacup = {{{"conical", 1.0}},
                                    {{"torus", 1.0}},
                                    {{"flat", 1.0}}};
  static const CupFamily kTumbler = {{{"barrel", 1.0}},
                                     {{"torus", 1.0}},
                                     {{"flat", 1.0}}};
  static const CupFamily kTravel = {{{"cylindrical", 1.0}},
                                    {{"square", 1.0}},
                                    {{"flat", 0.5}, {"dome", 0.5}}};
  const CupFamily* families[] = {&kTeacup, &kTumbler, &kTravel};
  return *families[family];
}

struct CupBody {
  double height;
  std::vector<LatheRing> outer;  // ascending z
  double max_radius;
  double top_radius;
};

// The height (a fraction of the body's) from which a conical body's wall is straight; a
// conical body's handle spans 0.64-0.68 of the height +- its half span and tube, above it.
constexpr double kConicalStraightFrom = 0.34;

CupBody CupBodyProfile(const std::string& style, DemoRandom* random) {
  // Proportions by style: a short wide conical (tea) cup, a cylindrical mug, a tall narrow
  // barrel.
  CupBody body;
  body.height = style == "conical"       ? random->Uniform(0.52, 0.57)
                : style == "cylindrical" ? random->Uniform(0.82, 0.88)
                                         : random->Uniform(1.1, 1.17);
  const double top = style == "conical"       ? random->Uniform(0.42, 0.45)
                     : style == "cylindrical" ? random->Uniform(0.33, 0.35)
                                              : random->Uniform(0.25, 0.27);
  body.top_radius = top;
  const int steps = 8;
  // Conical below the handle, straight where it attaches (kConicalStraightFrom, a ring of its
  // own so that the wall is straight from there): a handle on a flaring wall touches it at one
  // height only, and at generator version 5 the lower end stood 0.05 off the wall, its polygon
  // apart from the body's (no contact, no slot).
  std::vector<double> fractions;
  for (int i = 0; i <= steps; ++i) fractions.push_back(static_cast<double>(i) / steps);
  if (style == "conical") {
    fractions.insert(std::upper_bound(fractions.begin(), fractions.end(), kConicalStraightFrom),
                     kConicalStraightFrom);
  }
  for (double s : fractions) {
    double radius = top;
    if (style == "conical") radius = top * (0.8 + 0.2 * std::min(1.0, s / kConicalStraightFrom));
    if (style == "barrel") radius = top * (1.0 + 0.12 * (1.0 - (2 * s - 1) * (2 * s - 1)));
    body.outer.push_back({s == 1.0 ? body.height : s * body.height, radius, {0, 0}});
  }
  body.max_radius = 0.0;
  for (const LatheRing& ring : body.outer) body.max_radius = std::max(body.max_radius, ring.radius);
  return body;
}

DemoPart CupBodyPart(const std::string& style, const CupBody& body, bool lidded,
                     const DemoMaterial& material, DemoRandom* random) {
  DemoPart part = MakePart("body", 1, style);
  const LatheFrame frame;
  const std::vector<LatheRing>& outer = body.outer;
  part.primitives.push_back(MakeLathe(frame, outer, 40, /*cap_ends=*/lidded, material));
  if (lidded) return part;  // the top cap closes it
  // Open: a bottom, the rim, the inner wall and what is inside.
  part.primitives.push_back(
      MakeLathe(frame, {{0.0, 0.0, {0, 0}}, outer.front()}, 40, false, material));
  const double wall = random->Uniform(0.02, 0.035);
  const double inner_top = body.top_radius - wall;
  const bool filled = random->Bernoulli(0.5);
  const double floor_z = body.height * (filled ? random->Uniform(0.6, 0.85) : 0.08);
  DemoMaterial inner = material;
  inner.color *= 0.8;
  inner.pattern = DemoPattern::kPlain;
  part.primitives.push_back(MakeLathe(
      frame, {{body.height, body.top_radius, {0, 0}}, {body.height, inner_top, {0, 0}}}, 40,
      false, material));
  const double inner_floor = inner_top * (outer[1].radius / body.top_radius);
  part.primitives.push_back(MakeLathe(
      frame, {{body.height, inner_top, {0, 0}}, {floor_z, inner_floor, {0, 0}}}, 40, false,
      inner));
  DemoMaterial floor = inner;
  if (filled) {
    floor.color = ColorFromHsv(random->Uniform(0.05, 0.1), random->Uniform(0.5, 0.9),
                               random->Uniform(0.15, 0.4));
  }
  part.primitives.push_back(
      MakeLathe(frame, {{floor_z, inner_floor, {0, 0}}, {floor_z, 0.0, {0, 0}}}, 40, false, floor));
  return part;
}

DemoPart CupHandle(const CupBody& body, const std::string& body_style, const CupFamily& family,
                   const DemoMaterial& material, DemoRandom* random) {
  const bool square = DrawStyle(family.handle, random) == "square";
  DemoPart handle = MakePart("handle", 1, square ? "square" : "torus");
  const double y0 = body.max_radius;  // Side: touches the body's +y face
  const double h = body.height;
  const double center_z = body_style == "conical" ? random->Uniform(0.64, 0.68) * h
                                                  : random->Uniform(0.45, 0.58) * h;
  // Sizes by style alone (not the body's): a small round loop, a tall square grip. A teacup
  // (the shortest body) has round handles only.
  const double half_span = square ? random->Uniform(0.19, 0.2) : random->Uniform(0.11, 0.12);
  const double tube = square ? random->Uniform(0.04, 0.045) : random->Uniform(0.025, 0.03);
  if (square) {
    const double reach = random->Uniform(0.16, 0.17);
    const double z_top = center_z + half_span, z_bottom = center_z - half_span;
    handle.primitives.push_back(
        MakeBox({-tube, y0, z_top - 2 * tube}, {tube, y0 + reach, z_top}, material));
    handle.primitives.push_back(
        MakeBox({-tube, y0, z_bottom}, {tube, y0 + reach, z_bottom + 2 * tube}, material));
    handle.primitives.push_back(MakeBox({-tube, y0 + reach - 2 * tube, z_bottom},
                                        {tube, y0 + reach, z_top}, material));
  } else {
    handle.primitives.push_back(MakeTorusArc({0.0, y0, center_z}, kY, kZ, half_span, tube,
                                             -0.5 * M_PI, 0.5 * M_PI, material));
  }
  return handle;
}

DemoPart CupLid(const CupBody& body, const CupFamily& family, const DemoMaterial& material,
                DemoRandom* random) {
  const bool dome = DrawStyle(family.lid, random) == "dome";
  DemoPart lid = MakePart("lid", 1, dome ? "dome" : "flat");
  const double z0 = body.height, r = body.top_radius * random->Uniform(1.0, 1.05);
  LatheFrame frame;
  std::vector<LatheRing> rings = {{z0, r, {0, 0}}, {z0 + 0.025, r, {0, 0}}};
  if (dome) {
    const double rise = random->Uniform(0.06, 0.12);
    for (int i = 1; i <= 6; ++i) {
      const double q = 0.5 * M_PI * i / 6;
      rings.push_back({z0 + 0.025 + rise * std::sin(q), r * std::cos(q) * 0.97, {0, 0}});
    }
    rings.back().radius = 0.0;
  }
  lid.primitives.push_back(MakeLathe(frame, rings, 40, true, material));
  const double knob_base = lid.Bounds().max_corner().z() - 0.005;
  lid.primitives.push_back(MakeVerticalFrustum({0, 0}, knob_base, knob_base + 0.04, 0.03, 0.045,
                                               material));
  return lid;
}

DemoObject BuildCup(const DemoStrata& strata, DemoRandom* random) {
  // 2 components per image (Table 2: 44 / 22): a handle in 7 of 10, a lid in 3.
  const FamilyDraw draw = DrawFamily(CupFamilies(), strata.family);
  const CupFamily& family = CupFamilyStyles(draw.index);
  const std::string style = DrawStyle(family.body, random);
  const bool has_handle = draw.name != "tumbler";
  const bool has_lid = draw.name == "travel_mug";
  const CupBody body = CupBodyProfile(style, random);
  const DemoMaterial material = SampleMaterial(Palette::kCeramic, random);
  DemoMaterial handle_material = material;
  if (random->Bernoulli(0.3)) handle_material = SampleMaterial(Palette::kCeramic, random);
  handle_material.pattern = DemoPattern::kPlain;
  DemoObject cup;
  cup.category = "cup";
  cup.family = draw.name;
  cup.parts.push_back(CupBodyPart(style, body, has_lid, material, random));
  if (has_handle) cup.parts.push_back(CupHandle(body, style, family, handle_material, random));
  if (has_lid) {
    cup.parts.push_back(CupLid(body, family, SampleMaterial(Palette::kCeramic, random), random));
  }
  return cup;
}

// ---------------------------------------------------------------------------------------------
// Lamp: base, pole, shade, finial stacked along z.

// The lamp families: classic table lamps (a dome base, a turned pole, a drum shade, a finial
// in one of four), modern ones (a box base, a straight pole, a conical shade) and floor lamps
// (a wide disc base, a long tapered pole, a dome shade).
struct LampFamily {
  std::vector<Weighted> base, pole, shade;
};

const std::vector<Weighted>& LampFamilies() {
  static const std::vector<Weighted> kFamilies = {{"classic", 0.36}, {"modern", 0.32},
                                                  {"floor", 0.32}};
  return kFamilies;
}

const LampFamily& LampFamilyStyles(int family) {
  static const LampFamily kClassic = {{{"dome", 1.0}},
                                      {{"turned", 1.0}},
                                      {{"drum", 1.0}}};
  static const LampFamily kModern = {{{"box", 1.0}},
                                     {{"straight", 1.0}},
                                     {{"conical", 1.0}}};
  static const LampFamily kFloor = {{{"disc", 1.0}},
                                    {{"tapered", 1.0}},
                                    {{"dome", 1.0}}};
  const LampFamily* families[] = {&kClassic, &kModern, &kFloor};
  return *families[family];
}

DemoPart LampBase(const LampFamily& family, const DemoMaterial& material, DemoRandom* random) {
  const std::string style = DrawStyle(family.base, random);
  DemoPart base = MakePart("base", 1, style);
  // A wide disc (a floor lamp's), a dome, a box.
  const double radius = style == "disc"   ? random->Uniform(0.25, 0.28)
                        : style == "dome" ? random->Uniform(0.15, 0.17)
                                          : random->Uniform(0.19, 0.21);
  if (style == "disc") {
    const double h = random->Uniform(0.04, 0.05);
    base.primitives.push_back(MakeVerticalFrustum({0, 0}, 0.0, h, radius, 0.85 * radius,
                                                  material));
  } else if (style == "dome") {
    const double h = random->Uniform(0.11, 0.14);
    std::vector<LatheRing> rings;
    for (int i = 0; i <= 8; ++i) {
      const double s = 0.95 * i / 8;
      rings.push_back({i == 8 ? h : h * i / 8, radius * std::sqrt(1.0 - s * s), {0, 0}});
    }
    base.primitives.push_back(MakeLathe(LatheFrame(), rings, 40, true, material));
  } else {
    const double h = random->Uniform(0.07, 0.08), half = 0.85 * radius;
    base.primitives.push_back(MakeBox({-half, -half, 0.0}, {half, half, h}, material));
  }
  return base;
}

DemoPart LampPole(const std::string& style, double z0, double z1, const DemoMaterial& material,
                  DemoRandom* random) {
  DemoPart pole = MakePart("pole", 1, style);
  const double r = random->Uniform(0.012, 0.022);
  if (style == "straight") {
    pole.primitives.push_back(MakeVerticalFrustum({0, 0}, z0, z1, r, r, material));
  } else if (style == "tapered") {
    pole.primitives.push_back(MakeVerticalFrustum({0, 0}, z0, z1, 1.8 * r, 0.8 * r, material));
  } else {
    const double bulge = random->Uniform(2.2, 3.2);
    pole.primitives.push_back(MakeTurnedProfile(
        {0, 0}, z0, z1,
        {{0.0, 1.6 * r}, {0.06, 1.2 * r}, {0.2, r}, {0.32, bulge * r}, {0.44, r},
         {0.7, r}, {0.78, 0.6 * bulge * r}, {0.86, r}, {1.0, r}},
        material));
  }
  return pole;
}

DemoPart LampShade(const LampFamily& family, double z0, const DemoMaterial& material,
                   DemoRandom* random) {
  const std::string style = DrawStyle(family.shade, random);
  DemoPart shade = MakePart("shade", 1, style);
  // Proportions by style: a tall narrow drum, a low wide cone, a dome between.
  const double h = style == "drum"      ? random->Uniform(0.32, 0.36)
                   : style == "conical" ? random->Uniform(0.24, 0.27)
                                        : random->Uniform(0.2, 0.22);
  const double r_bottom = style == "drum"      ? random->Uniform(0.2, 0.22)
                          : style == "conical" ? random->Uniform(0.28, 0.3)
                                               : random->Uniform(0.24, 0.26);
  DemoMaterial fabric = material;
  fabric.pattern_axis = kZ;
  if (style == "conical") {
    shade.primitives.push_back(MakeVerticalFrustum({0, 0}, z0, z0 + h, r_bottom,
                                                   r_bottom * random->Uniform(0.45, 0.7),
                                                   fabric));
  } else if (style == "drum") {
    const double r = 0.85 * r_bottom;
    shade.primitives.push_back(MakeVerticalFrustum({0, 0}, z0, z0 + h, r, r, fabric));
  } else {
    std::vector<LatheRing> rings;
    for (int i = 0; i <= 8; ++i) {
      const double q = 0.5 * M_PI * i / 8;
      rings.push_back({i == 8 ? z0 + h : z0 + h * std::sin(q),
                       r_bottom * (0.18 + 0.82 * std::cos(q)), {0, 0}});
    }
    shade.primitives.push_back(MakeLathe(LatheFrame(), rings, 40, true, fabric));
  }
  return shade;
}

DemoObject BuildLamp(const DemoStrata& strata, DemoRandom* random) {
  // 3 components per image (Table 2: 90 / 30): base, pole and shade; a finial rarely (a
  // quarter of the classic lamps).
  const FamilyDraw draw = DrawFamily(LampFamilies(), strata.family);
  const LampFamily& family = LampFamilyStyles(draw.index);
  const bool has_finial = draw.name == "classic" && draw.within < 0.25;
  const DemoMaterial stand = SampleMaterial(random->Bernoulli(0.5) ? Palette::kMetal
                                                                   : Palette::kCeramic, random);
  DemoObject lamp;
  lamp.category = "lamp";
  lamp.family = draw.name;
  lamp.parts.push_back(LampBase(family, stand, random));
  const double pole_bottom = lamp.parts[0].Bounds().max_corner().z();
  // Lengths by style: a short turned pole, a straight one, a long tapered (floor) one.
  const std::string pole_style = DrawStyle(family.pole, random);
  const double pole_top = pole_bottom + (pole_style == "turned"     ? random->Uniform(0.44, 0.5)
                                         : pole_style == "straight" ? random->Uniform(0.66, 0.72)
                                                                    : random->Uniform(1.12, 1.22));
  lamp.parts.push_back(LampPole(pole_style, pole_bottom, pole_top,
                                random->Bernoulli(0.6) ? stand
                                                       : SampleMaterial(Palette::kMetal, random),
                                random));
  lamp.parts.push_back(
      LampShade(family, pole_top, SampleMaterial(Palette::kFabric, random), random));
  if (has_finial) {
    const double shade_top = lamp.parts[2].Bounds().max_corner().z();
    DemoPart finial = MakePart("finial", 1, "ball");
    finial.primitives.push_back(
        MakeSphereOn({0, 0, shade_top}, random->Uniform(0.025, 0.04), stand));
    lamp.parts.push_back(finial);
  }
  return lamp;
}

// ---------------------------------------------------------------------------------------------
// Robot: head on torso on legs or a wheeled base; arms beside the torso.

// The robot families: walkers (box head with an antenna, box torso, block arms and legs),
// androids (round heads, tapered torsos, tube arms, cylinder legs) and rovers (a dome head,
// a barrel torso, a wheeled base, tube or block arms in nine of ten).
struct RobotFamily {
  std::vector<Weighted> head, torso, arm, leg;
};

const std::vector<Weighted>& RobotFamilies() {
  // 5.6 components per robot (Table 2: 130 / 23 = 5.65).
  static const std::vector<Weighted> kFamilies = {{"walker", 0.35}, {"android", 0.35},
                                                  {"rover", 0.3}};
  return kFamilies;
}

const RobotFamily& RobotFamilyStyles(int family) {
  static const RobotFamily kWalker = {{{"box", 1.0}},
                                      {{"box", 1.0}},
                                      {{"block", 1.0}},
                                      {{"block", 1.0}}};
  static const RobotFamily kAndroid = {{{"round", 1.0}},
                                       {{"tapered", 1.0}},
                                       {{"tube", 1.0}},
                                       {{"cylinder", 1.0}}};
  static const RobotFamily kRover = {{{"dome", 1.0}},
                                     {{"barrel", 1.0}},
                                     {{"tube", 0.5}, {"block", 0.5}},
                                     {{"block", 1.0}}};
  const RobotFamily* families[] = {&kWalker, &kAndroid, &kRover};
  return *families[family];
}

struct RobotFrame {
  const RobotFamily* family = nullptr;
  std::string torso_style;
  double hip_z, torso_width, torso_depth, torso_height;
  double torso_top() const { return hip_z + torso_height; }
};

DemoPart RobotTorso(const RobotFrame& robot, const DemoMaterial& material,
                    const DemoMaterial& detail, DemoRandom* random) {
  const std::string& style = robot.torso_style;
  DemoPart torso = MakePart("torso", 1, style);
  const double hx = 0.5 * robot.torso_width, hy = 0.5 * robot.torso_depth;
  const double z0 = robot.hip_z, z1 = robot.torso_top();
  if (style == "box") {
    torso.primitives.push_back(MakeBox({-hx, -hy, z0}, {hx, hy, z1}, material));
    const double panel = 0.5 * hx;
    torso.primitives.push_back(MakeBox({-panel, -hy - 0.012, z0 + 0.45 * (z1 - z0)},
                                       {panel, -hy, z0 + 0.8 * (z1 - z0)}, detail));
  } else if (style == "barrel") {
    LatheFrame frame;
    frame.scale_u = hx;
    frame.scale_v = hy;
    torso.primitives.push_back(
        MakeLathe(frame, {{z0, 1.0, {0, 0}}, {z1, 1.0, {0, 0}}}, 40, true, material));
  } else {
    const double bottom = hx * random->Uniform(0.65, 0.8);
    torso.primitives.push_back(MakeExtrusion({{-bottom, z0}, {bottom, z0}, {hx, z1}, {-hx, z1}},
                                             kX, kZ, kY, -hy, hy, material));
  }
  return torso;
}

DemoPart RobotHead(const RobotFrame& robot, const DemoMaterial& material,
                   const DemoMaterial& detail, DemoRandom* random) {
  const std::string style = DrawStyle(robot.family->head, random);
  DemoPart head = MakePart("head", 1, style);
  const double z0 = robot.torso_top();
  const double neck = random->Uniform(0.02, 0.05);
  // Proportions by style: a wide low box, a tall round head, a dome between.
  const double hw = style == "box" ? random->Uniform(0.13, 0.14)
                    : style == "dome" ? random->Uniform(0.115, 0.125)
                                      : random->Uniform(0.09, 0.1);
  const double hh = style == "box" ? random->Uniform(0.14, 0.15)
                    : style == "dome" ? random->Uniform(0.16, 0.17)
                                      : random->Uniform(0.19, 0.2);
  head.primitives.push_back(MakeVerticalFrustum({0, 0}, z0, z0 + neck + 0.01, 0.045, 0.04,
                                                detail));
  const double face_z0 = z0 + neck;
  double front_y;
  if (style == "box") {
    head.primitives.push_back(
        MakeBox({-hw, -0.9 * hw, face_z0}, {hw, 0.9 * hw, face_z0 + hh}, material));
    front_y = -0.9 * hw;
  } else if (style == "dome") {
    head.primitives.push_back(
        MakeVerticalFrustum({0, 0}, face_z0, face_z0 + 0.6 * hh, hw, hw, material));
    std::vector<LatheRing> cap;
    for (int i = 0; i <= 6; ++i) {
      const double q = 0.5 * M_PI * i / 6;
      cap.push_back({face_z0 + 0.6 * hh + 0.4 * hh * std::sin(q), i == 6 ? 0.0 : hw * std::cos(q),
                     {0, 0}});
    }
    head.primitives.push_back(MakeLathe(LatheFrame(), cap, 32, true, material));
    front_y = -std::sqrt(1.0 - 0.45 * 0.45) * hw;  // the surface at the eyes' x
  } else {
    const double rho = 0.5 * hh + 0.02;
    head.primitives.push_back(MakeSphereOn({0, 0, face_z0}, rho, material));
    front_y = -std::sqrt(rho * rho - 0.2 * hw * hw) + 0.005;
  }
  // Eyes: a mirrored pair of small blocks on the face (part of the head).
  const double eye = 0.22 * hw, eye_z = face_z0 + 0.55 * hh;
  DemoPrimitive left_eye = MakeBox({-0.45 * hw - eye, front_y - 0.015, eye_z - 0.5 * eye},
                                   {-0.45 * hw + eye, front_y + 0.02, eye_z + 0.5 * eye}, detail);
  head.primitives.push_back(MirroredInX(left_eye));
  head.primitives.push_back(std::move(left_eye));
  // An antenna on every box head and on no other, so that a head's size depends on its style
  // alone. (The coin that decided it before is still tossed: the stream that follows is the
  // same.)
  (void)random->Bernoulli(0.5);
  if (style == "box") {
    const double top = head.Bounds().max_corner().z();
    head.primitives.push_back(MakeVerticalFrustum({0, 0}, top - 0.01, top + 0.08, 0.007, 0.007,
                                                  detail));
    head.primitives.push_back(MakeSphereOn({0, 0, top + 0.075}, 0.018, detail));
  }
  return head;
}

DemoPart RobotArm(const RobotFrame& robot, const DemoMaterial& material,
                  const DemoMaterial& detail, DemoRandom* random) {
  const bool tube = DrawStyle(robot.family->arm, random) == "tube";
  DemoPart arm = MakePart("arm", 1, tube ? "tube" : "block");
  const double x1 = -0.5 * robot.torso_width;  // Side: touches the torso's -x face
  const double width = tube ? random->Uniform(0.055, 0.062) : random->Uniform(0.084, 0.09);
  const double top = robot.torso_top() - random->Uniform(0.0, 0.04);
  const double bottom = std::max(0.1, top - random->Uniform(0.3, 0.42));
  if (tube) {
    const double rho = 0.5 * width;
    const double cx = x1 - rho;
    arm.primitives.push_back(MakeSphereOn({cx, 0.0, top - 2 * rho}, rho, detail));
    arm.primitives.push_back(
        MakeVerticalFrustum({cx, 0.0}, bottom + rho, top - rho, 0.6 * rho, 0.6 * rho, material));
    arm.primitives.push_back(MakeSphereOn({cx, 0.0, bottom}, 0.8 * rho, detail));
  } else {
    const double x0 = x1 - width;
    arm.primitives.push_back(MakeBox({x0, -0.6 * width, top - 0.9 * width},
                                     {x1, 0.6 * width, top}, detail));
    arm.primitives.push_back(MakeBox({x0 + 0.15 * width, -0.4 * width, bottom + 0.25 * width},
                                     {x1 - 0.15 * width, 0.4 * width, top - 0.9 * width},
                                     material));
    arm.primitives.push_back(MakeBox({x0, -0.55 * width, bottom},
                                     {x1 - 0.1 * width, 0.55 * width, bottom + 0.25 * width},
                                     detail));
  }
  return arm;
}

DemoPart RobotLeg(const RobotFrame& robot, const DemoMaterial& material,
                  const DemoMaterial& detail, DemoRandom* random) {
  const bool cylinder = DrawStyle(robot.family->leg, random) == "cylinder";
  DemoPart leg = MakePart("leg", 1, cylinder ? "cylinder" : "block");
  const double x = -robot.torso_width * random->Uniform(0.22, 0.3);
  const double width = cylinder ? random->Uniform(0.066, 0.072) : random->Uniform(0.094, 0.1);
  const double foot = random->Uniform(0.03, 0.05);
  leg.primitives.push_back(MakeBox({x - 0.6 * width, -0.5 * width - random->Uniform(0.03, 0.06), 0.0},
                                   {x + 0.6 * width, 0.55 * width, foot}, detail));
  if (cylinder) {
    leg.primitives.push_back(
        MakeVerticalFrustum({x, 0.0}, foot, robot.hip_z, 0.4 * width, 0.5 * width, material));
  } else {
    leg.primitives.push_back(MakeBox({x - 0.5 * width, -0.5 * width, foot},
                                     {x + 0.5 * width, 0.5 * width, robot.hip_z}, material));
  }
  return leg;
}

DemoPart RobotBase(const RobotFrame& robot, const DemoMaterial& material,
                   const DemoMaterial& detail, DemoRandom* random) {
  DemoPart base = MakePart("base", 1, "wheeled");
  const double hx = 0.5 * robot.torso_width * random->Uniform(0.8, 1.0);
  const double hy = 0.5 * robot.torso_depth * random->Uniform(1.1, 1.4);
  const double wheel_radius = random->Uniform(0.05, 0.08);
  const double wheel_width = random->Uniform(0.03, 0.05);
  base.primitives.push_back(
      MakeBox({-hx, -hy, 0.6 * wheel_radius}, {hx, hy, robot.hip_z}, material));
  for (double y : {-0.6 * hy, 0.6 * hy}) {
    LatheFrame frame;
    frame.origin = Vector3d(hx, y, wheel_radius);
    frame.axis = kX;
    frame.u = kY;
    frame.v = kZ;
    DemoPrimitive wheel = MakeLathe(
        frame, {{0.0, wheel_radius, {0, 0}}, {wheel_width, wheel_radius, {0, 0}}}, 32, true,
        detail);
    base.primitives.push_back(MirroredInX(wheel));
    base.primitives.push_back(std::move(wheel));
  }
  return base;
}

DemoObject BuildRobot(const DemoStrata& strata, DemoRandom* random) {
  // 5.6 components per image (Table 2: 130 / 23): walkers and androids 6, rovers 5 or 3.
  const FamilyDraw draw = DrawFamily(RobotFamilies(), strata.family);
  const bool has_legs = draw.name != "rover";
  const bool has_arms = draw.name != "rover" || strata.second < 0.9;
  RobotFrame robot;
  robot.family = &RobotFamilyStyles(draw.index);
  robot.hip_z = has_legs ? random->Uniform(0.28, 0.4) : random->Uniform(0.18, 0.26);
  // Proportions by torso style: a wide box, a narrow tapered chest, a barrel between.
  robot.torso_style = DrawStyle(robot.family->torso, random);
  const bool box = robot.torso_style == "box", tapered = robot.torso_style == "tapered";
  robot.torso_width = box ? random->Uniform(0.41, 0.44)
                      : tapered ? random->Uniform(0.29, 0.31) : random->Uniform(0.35, 0.37);
  robot.torso_depth = random->Uniform(0.2, 0.28);
  robot.torso_height = box ? random->Uniform(0.46, 0.5)
                       : tapered ? random->Uniform(0.34, 0.37) : random->Uniform(0.4, 0.43);
  const DemoMaterial body = SampleMaterial(random->Bernoulli(0.5) ? Palette::kToy
                                                                  : Palette::kMetal, random);
  const DemoMaterial detail = SampleMaterial(Palette::kToy, random);
  DemoObject object;
  object.category = "robot";
  object.family = draw.name;
  object.parts.push_back(RobotHead(robot, body, detail, random));
  object.parts.push_back(RobotTorso(robot, body, detail, random));
  if (has_arms) AddMirroredPair(RobotArm(robot, body, detail, random), &object.parts);
  if (has_legs) {
    AddMirroredPair(RobotLeg(robot, body, detail, random), &object.parts);
  } else {
    object.parts.push_back(RobotBase(robot, body, detail, random));
  }
  return object;
}

// ---------------------------------------------------------------------------------------------
// Toy plane: fuselage along y, nose at -y, resting on the ground.

// The toy plane families: propeller planes (a round fuselage, straight wings, a fin), jets
// (round, swept wings, a T-tail, no propeller) and cargo planes (a boxy fuselage, tapered
// wings, a T-tail). Version 5's jets had a fin: they differed from the propeller planes in
// two types only (the wing, the propeller); now in three.
struct PlaneFamily {
  std::vector<Weighted> fuselage, wing, tail;
};

const std::vector<Weighted>& PlaneFamilies() {
  static const std::vector<Weighted> kFamilies = {{"propeller", 0.33}, {"jet", 0.34},
                                                  {"cargo", 0.33}};
  return kFamilies;
}

const PlaneFamily& PlaneFamilyStyles(int family) {
  static const PlaneFamily kPropeller = {{{"round", 1.0}},
                                         {{"straight", 1.0}},
                                         {{"fin", 1.0}}};
  static const PlaneFamily kJet = {{{"round", 1.0}},
                                   {{"swept", 1.0}},
                                   {{"t_tail", 1.0}}};
  static const PlaneFamily kCargo = {{{"boxy", 1.0}},
                                     {{"tapered", 1.0}},
                                     {{"t_tail", 1.0}}};
  const PlaneFamily* families[] = {&kPropeller, &kJet, &kCargo};
  return *families[family];
}

struct PlaneFrame {
  const PlaneFamily* family = nullptr;
  double length, half_width, center_z, top_z;
  double nose_y() const { return -0.5 * length; }
  double tail_y() const { return 0.5 * length; }
};

DemoPart PlaneFuselage(PlaneFrame* plane, const DemoMaterial& material, DemoRandom* random) {
  const bool boxy = DrawStyle(plane->family->fuselage, random) == "boxy";
  DemoPart fuselage = MakePart("fuselage", 1, boxy ? "boxy" : "round");
  const double length = plane->length;
  if (boxy) {
    const double height = random->Uniform(0.22, 0.24);
    plane->half_width = random->Uniform(0.11, 0.12);
    plane->center_z = 0.5 * height;
    plane->top_z = height;
    const double yn = plane->nose_y(), yt = plane->tail_y();
    fuselage.primitives.push_back(MakeExtrusion(
        {{yn, 0.15 * height}, {yn + 0.06 * length, 0.0}, {yn + 0.6 * length, 0.0},
         {yt, 0.6 * height}, {yt, height}, {yn, height}},
        kY, kZ, kX, -plane->half_width, plane->half_width, material));
    return fuselage;
  }
  const double r = random->Uniform(0.085, 0.095);
  plane->half_width = r;
  plane->center_z = r;
  plane->top_z = 2.0 * r;
  LatheFrame frame;
  frame.origin = Vector3d(0.0, plane->nose_y(), r);
  frame.axis = kY;
  frame.u = kX;
  frame.v = kZ;
  std::vector<LatheRing> rings = {{0.0, 0.55 * r, {0, 0}},   {0.03 * length, 0.8 * r, {0, 0}},
                                  {0.08 * length, 0.95 * r, {0, 0}}, {0.14 * length, r, {0, 0}},
                                  {0.55 * length, r, {0, 0}}};
  for (const auto& [t, fraction] : {std::pair{0.7, 0.8}, {0.85, 0.55}, {1.0, 0.35}}) {
    // The tail cone rises: its top line stays level with the top of the fuselage.
    rings.push_back({t * length, fraction * r, {0.0, r - fraction * r}});
  }
  fuselage.primitives.push_back(MakeLathe(frame, rings, 32, true, material));
  return fuselage;
}

// The wing at +x (instance 2); the caller mirrors it to make instance 1.
DemoPart PlaneWing(const PlaneFrame& plane, const DemoMaterial& material, DemoRandom* random) {
  const std::string style = DrawStyle(plane.family->wing, random);
  DemoPart wing = MakePart("wing", 1, style);
  const double length = plane.length;
  // Proportions by style: long straight wings, shorter tapered ones, short swept ones.
  const double root_chord = (style == "straight" ? random->Uniform(0.2, 0.22)
                                                 : random->Uniform(0.25, 0.27)) * length;
  const double root_y = random->Uniform(-0.2, -0.12) * length;
  const double span = (style == "straight"  ? random->Uniform(0.45, 0.48)
                       : style == "tapered" ? random->Uniform(0.38, 0.41)
                                            : random->Uniform(0.31, 0.34)) * length;
  const double thickness = random->Uniform(0.02, 0.032);
  double tip_chord = root_chord, sweep = 0.0;
  if (style == "tapered") {
    tip_chord = random->Uniform(0.5, 0.7) * root_chord;
    sweep = 0.25 * (root_chord - tip_chord);
  } else if (style == "swept") {
    tip_chord = random->Uniform(0.45, 0.6) * root_chord;
    sweep = random->Uniform(0.5, 0.8) * span;
  }
  const double x0 = plane.half_width, x1 = x0 + span;
  const double tip_front = root_y - 0.5 * root_chord + sweep;
  wing.primitives.push_back(MakeExtrusion(
      {{x0, root_y - 0.5 * root_chord}, {x0, root_y + 0.5 * root_chord},
       {x1, tip_front + tip_chord}, {x1, tip_front}},
      kX, kY, kZ, plane.center_z - 0.5 * thickness, plane.center_z + 0.5 * thickness, material));
  return wing;
}

DemoPart PlaneTail(const PlaneFrame& plane, const DemoMaterial& material, DemoRandom* random) {
  const bool t_tail = DrawStyle(plane.family->tail, random) == "t_tail";
  DemoPart tail = MakePart("tail", 1, t_tail ? "t_tail" : "fin");
  const double chord = random->Uniform(0.15, 0.22) * plane.length;
  const double height = random->Uniform(0.16, 0.26);
  const double half_thickness = random->Uniform(0.008, 0.014);
  const double yt = plane.tail_y(), z0 = plane.top_z, z1 = z0 + height;
  tail.primitives.push_back(MakeExtrusion(
      {{yt - chord, z0}, {yt, z0}, {yt, z1}, {yt - 0.4 * chord, z1}}, kY, kZ, kX,
      -half_thickness, half_thickness, material));
  if (t_tail) {
    const double half_span = random->Uniform(0.12, 0.2), c = 0.4 * chord;
    tail.primitives.push_back(MakeExtrusion(
        {{-half_span, yt - 0.6 * c}, {-half_span, yt}, {half_span, yt}, {half_span, yt - 0.6 * c},
         {0.0, yt - c}},
        kX, kY, kZ, z1 - 0.02, z1, material));
  }
  return tail;
}

DemoPart PlanePropeller(const PlaneFrame& plane, const DemoMaterial& material,
                        DemoRandom* random) {
  DemoPart propeller = MakePart("propeller", 1, "two_blade");
  const double yn = plane.nose_y(), zc = plane.center_z;
  const double hub = 0.5 * std::min(plane.half_width, plane.center_z);
  const double spinner = random->Uniform(0.06, 0.1);
  LatheFrame frame;
  frame.origin = Vector3d(0.0, yn, zc);
  frame.axis = -kY;
  frame.u = kX;
  frame.v = kZ;
  propeller.primitives.push_back(MakeLathe(
      frame, {{0.0, hub, {0, 0}}, {0.35 * spinner, 0.9 * hub, {0, 0}},
              {0.7 * spinner, 0.55 * hub, {0, 0}}, {spinner, 0.0, {0, 0}}},
      24, true, material));
  const double blade = random->Uniform(1.4, 1.9) * zc, width = random->Uniform(0.035, 0.055);
  const double max_tilt = std::min(Degrees(25.0), std::asin(0.8 * zc / blade));
  const double tilt = random->Uniform(-max_tilt, max_tilt);
  const Vector3d along(std::cos(tilt), 0.0, std::sin(tilt));
  const Vector3d across(-std::sin(tilt), 0.0, std::cos(tilt));
  std::vector<Vector2d> outline = {{0.1 * blade, -0.3 * width}, {0.6 * blade, -0.5 * width},
                                   {0.95 * blade, -0.3 * width}, {blade, 0.0},
                                   {0.95 * blade, 0.3 * width}, {0.6 * blade, 0.5 * width},
                                   {0.1 * blade, 0.3 * width}};
  const double y0 = yn - 0.55 * spinner, y1 = yn - 0.35 * spinner;
  DemoMaterial blade_material = material;
  blade_material.color *= 0.85;
  propeller.primitives.push_back(MakeExtrusion(outline, along, across, kY, y0, y1,
                                               blade_material, {0.0, 0.0, zc}));
  for (Vector2d& p : outline) p = -p;  // the opposite blade: exactly point-symmetric
  propeller.primitives.push_back(MakeExtrusion(outline, along, across, kY, y0, y1,
                                               blade_material, {0.0, 0.0, zc}));
  return propeller;
}

DemoObject BuildToyPlane(const DemoStrata& strata, DemoRandom* random) {
  // 4.2 components per image (Table 2: 63 / 15): a propeller in one of five.
  const FamilyDraw draw = DrawFamily(PlaneFamilies(), strata.family);
  const bool has_propeller = draw.name == "propeller";
  PlaneFrame plane;
  plane.family = &PlaneFamilyStyles(draw.index);
  plane.length = random->Uniform(1.35, 1.45);
  const DemoMaterial body = SampleMaterial(Palette::kToy, random);
  const DemoMaterial wings = random->Bernoulli(0.5) ? body : SampleMaterial(Palette::kToy, random);
  DemoObject object;
  object.category = "toy_plane";
  object.family = draw.name;
  object.parts.push_back(PlaneFuselage(&plane, body, random));
  const DemoPart wing_at_positive_x = PlaneWing(plane, wings, random);
  object.parts.push_back(MirroredInX(wing_at_positive_x, 1));
  object.parts.push_back(wing_at_positive_x);
  object.parts.back().instance = 2;
  object.parts.push_back(PlaneTail(plane, wings, random));
  if (has_propeller) {
    object.parts.push_back(PlanePropeller(plane, SampleMaterial(Palette::kMetal, random), random));
  }
  return object;
}

}  // namespace

const std::vector<std::string>& DemoCategoryNames() {
  static const std::vector<std::string> kNames = {"chair", "cup", "lamp", "robot", "toy_plane"};
  return kNames;
}

DemoStrata StrataOfImage(std::uint64_t dataset_seed, const std::string& category,
                         int image_index) {
  // Phases from the seed; steps: the golden ratio and sqrt(2) (fractional parts).
  DemoRandom phases(DemoImageSeed(dataset_seed, category, 0, /*stream=*/0x5354524154ull));
  const double first_phase = phases.Uniform01(), second_phase = phases.Uniform01();
  auto fraction = [](double value) { return value - std::floor(value); };
  DemoStrata strata;
  strata.first = fraction(first_phase + image_index * 0.6180339887498949);
  strata.second = fraction(second_phase + image_index * 0.4142135623730950);
  strata.family = fraction(0.01 + (image_index - 1) * 0.6180339887498949);
  return strata;
}

DemoObject BuildDemoObject(const std::string& category, const DemoStrata& strata,
                           DemoRandom* random) {
  if (category == "chair") return BuildChair(strata, random);
  if (category == "cup") return BuildCup(strata, random);
  if (category == "lamp") return BuildLamp(strata, random);
  if (category == "robot") return BuildRobot(strata, random);
  assert(category == "toy_plane" && "BuildDemoObject: unknown category; check the options first");
  return BuildToyPlane(strata, random);
}

}  // namespace viewaware::internal
