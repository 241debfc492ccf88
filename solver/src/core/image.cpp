#include "viewaware/image.h"

#include "core/cv_bridge.h"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware {

namespace {

Image FromDecoded(const cv::Mat& decoded, bool keep_alpha) {
  cv::Mat rgb;
  if (decoded.channels() == 4 && keep_alpha) {
    cv::cvtColor(decoded, rgb, cv::COLOR_BGRA2RGBA);
  } else if (decoded.channels() == 4) {
    cv::cvtColor(decoded, rgb, cv::COLOR_BGRA2RGB);
  } else if (decoded.channels() == 1) {
    cv::cvtColor(decoded, rgb, cv::COLOR_GRAY2RGB);
  } else {
    cv::cvtColor(decoded, rgb, cv::COLOR_BGR2RGB);
  }
  return internal::ImageFromMat(rgb);
}

}  // namespace

Image DecodeImage(const std::string& bytes, const std::string& origin) {
  if (bytes.empty()) throw InputError(origin, "", "empty image data");
  cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data()));
  cv::Mat decoded;
  try {
    decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    decoded.release();
  }
  if (decoded.empty()) throw InputError(origin, "", "not a readable image (PNG, JPEG, ...)");
  if (decoded.depth() != CV_8U) {
    cv::Mat converted;
    decoded.convertTo(converted, CV_8U, decoded.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    decoded = converted;
  }
  return FromDecoded(decoded, /*keep_alpha=*/true);
}

Image ReadImage(const std::string& path, bool keep_alpha) {
  const std::string bytes = ReadFileToString(path);
  Image image = DecodeImage(bytes, path);
  if (image.channels == 4 && !keep_alpha) {
    cv::Mat rgb;
    cv::cvtColor(internal::MatView(image), rgb, cv::COLOR_RGBA2RGB);
    image = internal::ImageFromMat(rgb);
  }
  return image;
}

std::string EncodePng(const Image& image) {
  cv::Mat view = internal::MatView(image);
  cv::Mat bgr;
  if (image.channels == 3) {
    cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  } else if (image.channels == 4) {
    cv::cvtColor(view, bgr, cv::COLOR_RGBA2BGRA);
  } else {
    bgr = view;
  }
  std::vector<unsigned char> bytes;
  cv::imencode(".png", bgr, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6});
  return std::string(bytes.begin(), bytes.end());
}

void WritePng(const std::string& path, const Image& image) {
  WriteFileAtomically(path, EncodePng(image));
}

}  // namespace viewaware
