#include "viewaware/labelme.h"

#include <doctest/doctest.h>

#include <limits>
#include <nlohmann/json.hpp>

#include "test_util.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"

namespace viewaware {
namespace {

using testing::InputErrorMessage;

const char* const kDocument = R"({
  "version": "5.2.1",
  "flags": {"reviewed": true},
  "shapes": [
    {"label": "seat", "points": [[10, 10], [50, 10], [50, 30], [10, 30]], "group_id": null,
     "description": "from the tool", "shape_type": "polygon", "flags": {}, "mask": null},
    {"label": "front_leg", "points": [[12, 30], [16, 30], [16, 60], [12, 60]], "group_id": 2,
     "shape_type": "polygon", "flags": {}},
    {"label": "origin", "points": [[30, 60]], "group_id": null, "shape_type": "point",
     "flags": {}}
  ],
  "imagePath": "chair.png",
  "imageData": null,
  "imageHeight": 80,
  "imageWidth": 64,
  "annotator": "someone else's tool"
})";

TEST_CASE("LabelMe parses shapes, instances and image fields") {
  const LabelMeDocument doc = ParseLabelMe(kDocument, "chair.json");
  REQUIRE(doc.shapes.size() == 3);
  CHECK(doc.shapes[0].label == "seat");
  CHECK_FALSE(doc.shapes[0].group_id.has_value());
  CHECK(doc.shapes[1].group_id.value() == 2);
  CHECK(doc.shapes[2].shape_type == "point");
  CHECK(doc.shapes[1].points[2].x() == doctest::Approx(16));
  CHECK(doc.image_path == "chair.png");
  CHECK(doc.image_width == 64);
  CHECK(doc.image_height == 80);
}

TEST_CASE("LabelMe round trip keeps unknown fields and their order") {
  const LabelMeDocument doc = ParseLabelMe(kDocument, "chair.json");
  const std::string written = LabelMeToJson(doc);
  const nlohmann::ordered_json again = nlohmann::ordered_json::parse(written);
  CHECK(again["annotator"] == "someone else's tool");
  CHECK(again["flags"]["reviewed"] == true);
  CHECK(again["version"] == "5.2.1");
  CHECK(again["shapes"][0]["description"] == "from the tool");
  CHECK(again["shapes"][0].contains("mask"));
  CHECK(again["shapes"][1]["group_id"] == 2);
  CHECK(again["imageData"].is_null());
  // LabelMe's own key order comes first.
  CHECK(again.begin().key() == "version");
  // A second round trip is byte-identical.
  CHECK(LabelMeToJson(ParseLabelMe(written, "again.json")) == written);
  // And equal as JSON to the input.
  CHECK(nlohmann::json::parse(written) == nlohmann::json::parse(kDocument));
}

TEST_CASE("LabelMe errors name the file, the field and the reason") {
  CHECK(InputErrorMessage([] { ParseLabelMe("{\"shapes\": [", "bad.json"); })
            .rfind("bad.json: malformed JSON: parse error", 0) == 0);
  CHECK(InputErrorMessage([] { ParseLabelMe(R"({"imagePath": "a.png"})", "a.json"); }) ==
        "a.json: shapes: missing: a LabelMe annotation lists its polygons, points and lines there");
  CHECK(InputErrorMessage([] { ParseLabelMe(R"({"shapes": {}})", "a.json"); }) ==
        "a.json: shapes: expected an array, got object");
  CHECK(InputErrorMessage([] { ParseLabelMe("[1, 2]", "a.json"); }) ==
        "a.json: expected a JSON object with a 'shapes' array at the top level, got array");
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"imagePath": "a.png", "shapes": [{"label": "seat",
            "points": [[1, 2], [3]], "shape_type": "polygon"}]})",
                       "a.json");
        }) == "a.json: shapes[0].points[1]: expected [x, y], got [3]");
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"shapes": []})", "a.json");
        }) == "a.json: imagePath: no image: neither imagePath nor imageData is set");
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"imagePath": "a.png", "shapes": [{"points": []}]})", "a.json");
        }) == "a.json: shapes[0].label: missing or not a string");
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"imagePath": "a.png", "imageWidth": -3, "shapes": []})", "a.json");
        }) == "a.json: imageWidth: expected a positive integer, got -3");
}

// A one-polygon document whose seat's second point is `point` (JSON text).
std::string SeatWithPoint(const std::string& point) {
  return R"({"imagePath": "a.png", "imageWidth": 64, "imageHeight": 48, "shapes": [
    {"label": "seat", "points": [[1, 2], )" + point + R"(, [30, 40]], "shape_type": "polygon"}]})";
}

TEST_CASE("LabelMe rejects non-finite and absurd coordinates at load, naming shape and point") {
  // 1e999 overflows a double: the JSON reader refuses it, and the message names the point.
  CHECK(InputErrorMessage([] { ParseLabelMe(SeatWithPoint("[1e999, 5]"), "a.json"); }) ==
        "a.json: shapes[0].points[1]: 'seat': a coordinate is not a finite number (number "
        "overflow parsing '1e999')");
  CHECK(InputErrorMessage([] { ParseLabelMe(SeatWithPoint("[5, -1e400]"), "a.json"); }) ==
        "a.json: shapes[0].points[1]: 'seat': a coordinate is not a finite number (number "
        "overflow parsing '-1e400')");
  // The label after the points: the point is still named.
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"imagePath": "a.png", "shapes": [{"shape_type": "polygon"},
                         {"points": [[1, 2], [3, 4], [1e999, 0]], "label": "seat"}]})",
                       "a.json");
        }) == "a.json: shapes[1].points[2]: a coordinate is not a finite number (number "
              "overflow parsing '1e999')");
  // Elsewhere it is malformed JSON, as before.
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"imagePath": "a.png", "imageWidth": 1e999, "shapes": []})", "a.json");
        }) == "a.json: malformed JSON: number overflow parsing '1e999'");
  // A document built in memory is checked alike.
  LabelMeDocument built = ParseLabelMe(SeatWithPoint("[1, 5]"), "a.json");
  built.shapes[0].points[2].y() = std::numeric_limits<double>::quiet_NaN();
  CHECK(InputErrorMessage([&] { CheckCoordinates(built, 64, 48); }) ==
        "a.json: shapes[0].points[2]: 'seat': a coordinate is not a finite number");
  // Beyond 100 image widths (100 * max(64, 48) = 6400 px).
  CHECK(InputErrorMessage([] { ParseLabelMe(SeatWithPoint("[1e308, 5]"), "a.json"); }) ==
        "a.json: shapes[0].points[1]: 'seat': (1e+308, 5) lies beyond 100 image widths of the "
        "64x48 image");
  CHECK(InputErrorMessage([] { ParseLabelMe(SeatWithPoint("[3, -6401]"), "a.json"); }) ==
        "a.json: shapes[0].points[1]: 'seat': (3, -6401) lies beyond 100 image widths of the "
        "64x48 image");
  // Within: far outside the image but plausible (a part cut off by the frame).
  CHECK(ParseLabelMe(SeatWithPoint("[-6400, 6400]"), "a.json").shapes[0].points[1].x() == -6400);
  // Without imageWidth / imageHeight the limit comes from the image, when it is loaded.
  LabelMeDocument unsized = ParseLabelMe(
      R"({"imagePath": "a.png", "shapes": [{"label": "seat", "points": [[1, 2], [1e9, 5]]}]})",
      "a.json");
  CHECK(InputErrorMessage([&] { CheckCoordinates(unsized, 640, 480); }) ==
        "a.json: shapes[0].points[1]: 'seat': (1e+09, 5) lies beyond 100 image widths of the "
        "640x480 image");
}

TEST_CASE("a binary file is named as such, its bytes escaped, on one line") {
  const std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  CHECK(InputErrorMessage([&] { ParseLabelMe(png, "chair.png"); }) ==
        "chair.png: not a LabelMe JSON file: binary data at byte 0 (the file starts with "
        "'\\x89PNG  \\x1a ')");
  // UTF-8 text (a label in another script) is text, kept as it is.
  CHECK(InputErrorMessage([] {
          ParseLabelMe(R"({"imagePath": "a.png", "shapes": [{"label": "siège", "points": 3}]})",
                       "a.json");
        }) == "a.json: shapes[0].points: missing or not an array");
  CHECK(FormatInputError("a.json", "shapes[0].label", "'si\xc3\xa8ge\x01\xff'") ==
        "a.json: shapes[0].label: 'si\xc3\xa8ge\\x01\\xff'");
}

TEST_CASE("base64 round trip and rejection of foreign characters") {
  for (const std::string& text : std::vector<std::string>{"", "a", "ab", "abc", "abcd",
                                                         std::string("\0\xff\x10", 3)}) {
    CHECK(Base64Decode(Base64Encode(text), "t") == text);
  }
  CHECK(Base64Encode("Man") == "TWFu");
  CHECK(Base64Encode("Ma") == "TWE=");
  CHECK(InputErrorMessage([] { Base64Decode("TW!u", "x.json: imageData"); }) ==
        "x.json: imageData: not base64: character 2 is '!'");
}

TEST_CASE("the image comes from imageData when present, else from imagePath") {
  const std::string dir = testing::FreshDir("labelme_image");
  Image red(4, 3, 3, 0);
  for (int y = 0; y < 3; ++y) red.at(1, y)[0] = 200;
  WritePng(dir + "/red.png", red);

  LabelMeDocument doc;
  doc.path = dir + "/doc.json";
  doc.image_path = "red.png";
  const Image from_path = LoadLabelMeImage(doc);
  CHECK(from_path.width == 4);
  CHECK(from_path.at(1, 2)[0] == 200);

  LabelMeDocument embedded = doc;
  embedded.image_path = "missing.png";
  embedded.image_data = Base64Encode(EncodePng(red));
  CHECK(LoadLabelMeImage(embedded).pixels == from_path.pixels);

  LabelMeDocument missing = doc;
  missing.image_path = "nowhere.png";
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(missing); }) ==
        doc.path + ": imagePath: image 'nowhere.png': no such file");

  LabelMeDocument wrong_size = doc;
  wrong_size.image_width = 5;
  wrong_size.image_height = 3;
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(wrong_size); }) ==
        doc.path + ": imageWidth: the annotation says 5x3 but the image is 4x3");

  WriteFileAtomically(dir + "/garbage.png", "not an image at all");
  LabelMeDocument garbage = doc;
  garbage.image_path = "garbage.png";
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(garbage); }) ==
        doc.path + ": imagePath: image 'garbage.png': not a readable image (PNG or JPEG)");
}

TEST_CASE("only the size is read when the pixels are not needed, checked alike") {
  const std::string dir = testing::FreshDir("labelme_image_size");
  const Image image(7, 5, 3, 90);
  const std::string png = EncodePng(image);
  WriteFileAtomically(dir + "/seven.png", png);
  LabelMeDocument doc;
  doc.path = dir + "/doc.json";
  doc.image_path = "seven.png";
  const Image size = LoadLabelMeImage(doc, /*pixels=*/false);
  CHECK(size.width == 7);
  CHECK(size.height == 5);
  CHECK(size.channels == 3);
  CHECK(size.pixels.empty());
  LabelMeDocument embedded = doc;
  embedded.image_path = "missing.png";
  embedded.image_data = Base64Encode(png);
  CHECK(LoadLabelMeImage(embedded, false).width == 7);

  LabelMeDocument wrong_size = doc;
  wrong_size.image_width = 8;
  wrong_size.image_height = 5;
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(wrong_size, false); }) ==
        doc.path + ": imageWidth: the annotation says 8x5 but the image is 7x5");

  // A truncated file, and one byte changed inside its pixel data (the IDAT's CRC no longer
  // matches): rejected as the full decode rejects them.
  const std::string unreadable =
      doc.path + ": imagePath: image 'bad.png': not a readable image (PNG or JPEG)";
  LabelMeDocument bad = doc;
  bad.image_path = "bad.png";
  WriteFileAtomically(dir + "/bad.png", png.substr(0, png.size() - 20));
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(bad, false); }) == unreadable);
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(bad); }) == unreadable);
  std::string flipped = png;
  const size_t idat = flipped.find("IDAT");
  REQUIRE(idat != std::string::npos);
  flipped[idat + 6] ^= 0x5a;
  WriteFileAtomically(dir + "/bad.png", flipped);
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(bad, false); }) == unreadable);
  CHECK(InputErrorMessage([&] { LoadLabelMeImage(bad); }) == unreadable);
}

}  // namespace
}  // namespace viewaware
