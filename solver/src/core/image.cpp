#include "viewaware/image.h"
#include "viewaware/image_threads.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <jpeglib.h>
#include <opencv2/core/utility.hpp>
#include <png.h>
#include <zlib.h>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"

// PNG through libpng's simplified API and JPEG through libjpeg(-turbo), directly: OpenCV's
// imgcodecs would decode the same pixels (it calls the same libraries with the same
// defaults), but it pulls in GDAL, GDCM, OpenEXR, Poppler and ~140 other shared libraries
// whose loading alone took most of every command's start-up.

namespace viewaware {

namespace {

bool IsPng(const std::string& bytes) {
  return bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
}

bool IsJpeg(const std::string& bytes) {
  return bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
         static_cast<unsigned char>(bytes[1]) == 0xD8 && static_cast<unsigned char>(bytes[2]) == 0xFF;
}

// RGB, or RGBA when the file has alpha (grey becomes RGB, grey + alpha RGBA).
bool DecodePng(const std::string& bytes, Image* out) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) return false;
  const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  png.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  *out = Image(static_cast<int>(png.width), static_cast<int>(png.height), alpha ? 4 : 3);
  if (!png_image_finish_read(&png, nullptr, out->pixels.data(), 0, nullptr)) {
    png_image_free(&png);
    return false;
  }
  return true;
}

struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};

void JpegFail(j_common_ptr info) { std::longjmp(reinterpret_cast<JpegError*>(info->err)->jump, 1); }

// A JPEG's header read (asking for RGB), then `then(&info)`; false on any libjpeg error (the
// error manager jumps back here) or when `then` says so.
template <typename Then>
bool ReadJpeg(const std::string& bytes, Then&& then) {
  jpeg_decompress_struct info;
  JpegError error;
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = JpegFail;
  if (setjmp(error.jump)) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_RGB;
  const bool ok = then(&info);
  jpeg_destroy_decompress(&info);
  return ok;
}

// RGB (libjpeg's defaults: integer slow IDCT, fancy upsampling, as OpenCV decodes).
bool DecodeJpeg(const std::string& bytes, Image* out) {
  return ReadJpeg(bytes, [out](jpeg_decompress_struct* info) {
    jpeg_start_decompress(info);
    if (info->output_components != 3) return false;
    Image image(static_cast<int>(info->output_width), static_cast<int>(info->output_height), 3);
    while (info->output_scanline < info->output_height) {
      JSAMPROW row = image.at(0, static_cast<int>(info->output_scanline));
      jpeg_read_scanlines(info, &row, 1);
    }
    jpeg_finish_decompress(info);
    *out = std::move(image);
    return true;
  });
}

// Its size only (RGB output from one or three components, as DecodeJpeg accepts).
bool JpegHeader(const std::string& bytes, Image* out) {
  return ReadJpeg(bytes, [out](jpeg_decompress_struct* info) {
    jpeg_calc_output_dimensions(info);
    out->width = static_cast<int>(info->output_width);
    out->height = static_cast<int>(info->output_height);
    return info->out_color_components == 3 &&
           (info->num_components == 1 || info->num_components == 3) && out->width > 0 &&
           out->height > 0;
  });
}

std::uint32_t BigEndian32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) |
         std::uint32_t(p[3]);
}

// A PNG's size from its IHDR, after walking every chunk: each one whole and its CRC right, IHDR
// first, at least one IDAT, and IEND last (what libpng's decoder would fail on, short of a
// zlib stream that is corrupt under a correct CRC).
bool PngHeader(const std::string& bytes, Image* out) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  size_t at = 8;
  bool seen_idat = false;
  for (int chunk = 0;; ++chunk) {
    if (bytes.size() - at < 12) return false;
    const std::uint32_t length = BigEndian32(data + at);
    if (length > 0x7fffffffu || bytes.size() - at - 12 < length) return false;
    const unsigned char* type = data + at + 4;
    const std::uint32_t crc = BigEndian32(data + at + 8 + length);
    if (crc32(crc32(0L, Z_NULL, 0), type, length + 4) != crc) return false;
    if (chunk == 0) {
      if (std::memcmp(type, "IHDR", 4) != 0 || length != 13) return false;
      out->width = static_cast<int>(BigEndian32(type + 4));
      out->height = static_cast<int>(BigEndian32(type + 8));
      if (out->width <= 0 || out->height <= 0) return false;
    }
    seen_idat = seen_idat || std::memcmp(type, "IDAT", 4) == 0;
    at += 12 + length;
    if (std::memcmp(type, "IEND", 4) == 0) return seen_idat;
  }
}

}  // namespace

Image DecodeImageHeader(const std::string& bytes, const std::string& origin) {
  if (bytes.empty()) throw InputError(origin, "", "empty image data");
  Image image;
  const bool read = (IsPng(bytes) && PngHeader(bytes, &image)) ||
                    (IsJpeg(bytes) && JpegHeader(bytes, &image));
  if (!read) throw InputError(origin, "", "not a readable image (PNG or JPEG)");
  image.channels = 3;
  return image;
}

Image ReadImageHeader(const std::string& path) {
  return DecodeImageHeader(ReadFileToString(path), path);
}

Image DecodeImage(const std::string& bytes, const std::string& origin) {
  if (bytes.empty()) throw InputError(origin, "", "empty image data");
  Image image;
  const bool decoded = (IsPng(bytes) && DecodePng(bytes, &image)) ||
                       (IsJpeg(bytes) && DecodeJpeg(bytes, &image));
  if (!decoded || image.empty()) throw InputError(origin, "", "not a readable image (PNG or JPEG)");
  return image;
}

Image ReadImage(const std::string& path, bool keep_alpha) {
  Image image = DecodeImage(ReadFileToString(path), path);
  if (image.channels == 4 && !keep_alpha) {
    Image rgb(image.width, image.height, 3);
    for (size_t i = 0, n = static_cast<size_t>(image.width) * image.height; i < n; ++i) {
      std::memcpy(&rgb.pixels[3 * i], &image.pixels[4 * i], 3);
    }
    image = std::move(rgb);
  }
  return image;
}

std::string EncodePng(const Image& image) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = image.channels == 4   ? PNG_FORMAT_RGBA
               : image.channels == 3 ? PNG_FORMAT_RGB
                                     : PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png, size, 0, image.pixels.data(), 0, nullptr)) return {};
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.pixels.data(), 0, nullptr)) {
    return {};
  }
  bytes.resize(size);
  return bytes;
}

void WritePng(const std::string& path, const Image& image) {
  WriteFileAtomically(path, EncodePng(image));
}

void SetImageThreads(int threads) { cv::setNumThreads(threads); }

}  // namespace viewaware
