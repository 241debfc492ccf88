// CutBackgroundHoles (compose_matte.cpp): the backdrop seen through a component leaves its
// masks on a smooth background (flat, or a lighting gradient), and nothing else does.
#include <doctest/doctest.h>

#include <cstdint>

#include "compose/compose_internal.h"
#include "viewaware/scene.h"

namespace viewaware {
namespace {

constexpr std::uint8_t kBackdrop[3] = {215, 216, 228};  // the demo's chair backdrop

void Fill(Image* image, int x0, int y0, int x1, int y1, std::uint8_t r, std::uint8_t g,
          std::uint8_t b) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = image->at(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
    }
  }
}

Component BoxComponent(int width, int height, int x0, int y0, int x1, int y1) {
  Component c;
  c.type = "back";
  c.mask = Image(width, height, 1, 0);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) *c.mask.at(x, y) = 255;
  }
  c.visible_mask = c.mask;
  c.pixel_count = c.visible_pixel_count = (x1 - x0) * (y1 - y0);
  return c;
}

enum class Background { kFlat, kGradient, kCluttered };

// The backdrop at row y: flat, or darkening by 30 levels from top to bottom (a studio
// backdrop's lighting, as half the demo's renders have it).
int BackdropAt(Background background, int channel, int y) {
  const int shade = background == Background::kGradient ? 30 * y / 99 : 0;
  return kBackdrop[channel] - shade;
}

// A ladder back: a brown frame [20, 80) x [20, 80) round a 40 x 40 window on the backdrop,
// plus a backdrop-coloured notch [20, 30) x [72, 78) open to the frame's outline.
ImageObject LadderBack(Background background = Background::kFlat) {
  ImageObject object;
  object.image = Image(100, 100, 3, 0);
  auto backdrop = [&](int x0, int y0, int x1, int y1, int offset_r, int offset_g) {
    for (int y = y0; y < y1; ++y) {
      Fill(&object.image, x0, y, x1, y + 1, BackdropAt(background, 0, y) + offset_r,
           BackdropAt(background, 1, y) + offset_g, BackdropAt(background, 2, y));
    }
  };
  backdrop(0, 0, 100, 100, 0, 0);
  if (background == Background::kCluttered) {  // a photo's background: stripes of other colours
    for (int x = 0; x < 100; x += 4) Fill(&object.image, x, 0, x + 2, 100, 90, 140, 60);
  }
  Fill(&object.image, 20, 20, 80, 80, 120, 70, 40);
  backdrop(30, 30, 70, 70, 3, -2);
  backdrop(20, 72, 30, 78, 0, 0);
  object.components.push_back(BoxComponent(100, 100, 20, 20, 80, 80));
  return object;
}

TEST_CASE("the backdrop seen through a component is cut from its masks, a gap open to its outline is not") {
  ImageObject object = LadderBack();
  CHECK(internal::CutBackgroundHoles(SceneOptions(), &object) == 40 * 40);
  const Component& back = object.components[0];
  CHECK(*back.mask.at(50, 50) == 0);          // the window
  CHECK(*back.visible_mask.at(50, 50) == 0);
  CHECK(*back.mask.at(25, 25) == 255);        // the frame
  CHECK(*back.mask.at(25, 75) == 255);        // the notch reaches the outline: kept
  CHECK(back.pixel_count == 60 * 60 - 40 * 40);
  CHECK(back.visible_pixel_count == back.pixel_count);
}

TEST_CASE("occluded pixels next to a hole are inpainted again, from the component, not the backdrop") {
  ImageObject object = LadderBack();
  Component& back = object.components[0];
  // An arm in front of the left post, [22, 30) x [40, 50), up to the window's edge.
  Fill(&object.image, 22, 40, 30, 50, 200, 30, 30);
  for (int y = 40; y < 50; ++y) {
    for (int x = 22; x < 30; ++x) *back.visible_mask.at(x, y) = 0;
  }
  back.visible_pixel_count -= 8 * 10;
  back.texture = ComponentTexture(object.image, back, SceneOptions());
  const std::uint8_t* before = back.texture.at(29, 45);
  CHECK(before[2] > 160);  // inpainted from the window's backdrop beside it (blue 228)
  REQUIRE(internal::CutBackgroundHoles(SceneOptions(), &object) == 40 * 40);
  const std::uint8_t* after = back.texture.at(29, 45);
  CAPTURE(int(after[0]));
  CAPTURE(int(after[2]));
  CHECK(after[2] < 80);  // the frame's brown (120, 70, 40)
  CHECK(after[0] > 90);
}

TEST_CASE("the backdrop is cut through a window on a lighting gradient, which a flat colour misses") {
  ImageObject object = LadderBack(Background::kGradient);
  // The window spans rows 30-69: 12 levels darker at the bottom than at the top, and the
  // backdrop outside spans 30, so no one colour is within 4 levels of 90 % of it.
  CHECK(internal::CutBackgroundHoles(SceneOptions(), &object) == 40 * 40);
  const Component& back = object.components[0];
  CHECK(*back.mask.at(50, 31) == 0);
  CHECK(*back.mask.at(50, 68) == 0);
  CHECK(*back.mask.at(25, 75) == 255);  // the notch reaches the outline: kept
  CHECK(back.pixel_count == 60 * 60 - 40 * 40);
}

TEST_CASE("on a cluttered background no mask is cut") {
  ImageObject object = LadderBack(Background::kCluttered);
  CHECK(internal::CutBackgroundHoles(SceneOptions(), &object) == 0);
  CHECK(*object.components[0].mask.at(50, 50) == 255);
  CHECK(object.components[0].pixel_count == 60 * 60);
}

TEST_CASE("an enclosed region of another colour, or one smaller than 20 pixels, stays") {
  ImageObject object = LadderBack();
  // The window shows a red seat instead, with a 4 x 4 patch of backdrop in it.
  Fill(&object.image, 30, 30, 70, 70, 200, 30, 30);
  Fill(&object.image, 48, 48, 52, 52, kBackdrop[0], kBackdrop[1], kBackdrop[2]);
  CHECK(internal::CutBackgroundHoles(SceneOptions(), &object) == 0);
  CHECK(*object.components[0].mask.at(50, 50) == 255);
}

}  // namespace
}  // namespace viewaware
