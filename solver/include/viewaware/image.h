// A plain 8-bit image (the image object's pixels X_i and masks of §3.1): the solver's public
// headers use this instead of cv::Mat.
//
// Pixel (x, y) is pixels[(y * width + x) * channels + c]; rows top to bottom, channels in
// R, G, B(, A) order (never OpenCV's BGR). Masks are 1-channel, 0 or 255.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace viewaware {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1 (grey / mask), 3 (RGB) or 4 (RGBA)
  std::vector<std::uint8_t> pixels;

  Image() = default;
  Image(int w, int h, int c, std::uint8_t fill = 0)
      : width(w), height(h), channels(c), pixels(static_cast<size_t>(w) * h * c, fill) {}

  bool empty() const { return pixels.empty(); }
  std::uint8_t* at(int x, int y) {
    return &pixels[(static_cast<size_t>(y) * width + x) * channels];
  }
  const std::uint8_t* at(int x, int y) const {
    return &pixels[(static_cast<size_t>(y) * width + x) * channels];
  }
};

// Reads PNG / JPEG / anything OpenCV decodes, as RGB (3 channels), or RGBA when
// `keep_alpha` and the file has alpha. Throws InputError(path, "", reason).
Image ReadImage(const std::string& path, bool keep_alpha = false);

// Decodes an encoded image held in memory (e.g. LabelMe's base64 imageData).
// `origin` names the data in error messages (e.g. "chair_01.json: imageData").
Image DecodeImage(const std::string& bytes, const std::string& origin);

// The size of an encoded image without decoding its pixels: an Image with width, height and
// channels (3, as DecodeImage would give without alpha) but no pixels. A PNG's chunks are all
// checked (CRCs, an IHDR first, an IDAT, the IEND), so a truncated or corrupted file is
// rejected as DecodeImage rejects it; a JPEG's header is read (libjpeg reads a truncated
// JPEG's pixels with a warning, not an error, so DecodeImage accepts those too).
// Throws InputError(origin, "", reason) as DecodeImage does.
Image DecodeImageHeader(const std::string& bytes, const std::string& origin);
Image ReadImageHeader(const std::string& path);

// Encodes as PNG (deterministic for the same pixels and libpng).
std::string EncodePng(const Image& image);

// EncodePng + WriteFileAtomically.
void WritePng(const std::string& path, const Image& image);

}  // namespace viewaware
