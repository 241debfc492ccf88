#include "viewaware/viz/image_view.h"

#include <algorithm>
#include <cassert>
#include <cstdint>

#include "gl.h"

namespace viewaware::viz {

ImageView ImageView::Fit(int width, int height, const Eigen::Vector2d& rect_min,
                         const Eigen::Vector2d& rect_size) {
  ImageView view;
  if (width <= 0 || height <= 0) return view;
  view.zoom = std::min(rect_size.x() / width, rect_size.y() / height);
  if (!(view.zoom > 0.0)) view.zoom = 1.0;
  const Eigen::Vector2d shown(view.zoom * width, view.zoom * height);
  view.offset = rect_min + 0.5 * (rect_size - shown);
  return view;
}

void ImageView::ZoomAt(const Eigen::Vector2d& pivot_on_screen, double factor) {
  assert(factor > 0.0 && "ImageView::ZoomAt needs a positive factor");
  const Eigen::Vector2d pivot_in_image = ImageFromScreen(pivot_on_screen);
  zoom *= factor;
  offset = pivot_on_screen - zoom * pivot_in_image;
}

struct ImageTexture::Impl {
  GLuint texture = 0;
};

ImageTexture::ImageTexture() : impl_(std::make_unique<Impl>()) {}

ImageTexture::~ImageTexture() {
  if (impl_->texture != 0) glDeleteTextures(1, &impl_->texture);
}

void ImageTexture::Upload(const Image& image) {
  assert((image.channels == 1 || image.channels == 3 || image.channels == 4) &&
         "ImageTexture::Upload takes 1, 3 or 4 channels");
  if (impl_->texture == 0) glGenTextures(1, &impl_->texture);
  // Expand to RGBA so the texture's swizzle needs no special cases.
  std::vector<std::uint8_t> rgba(static_cast<size_t>(image.width) * image.height * 4, 255);
  for (size_t i = 0; i < static_cast<size_t>(image.width) * image.height; ++i) {
    const std::uint8_t* p = image.pixels.data() + i * image.channels;
    for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = image.channels == 1 ? p[0] : p[c];
    if (image.channels == 4) rgba[i * 4 + 3] = p[3];
  }
  GLint previous = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
  glBindTexture(GL_TEXTURE_2D, impl_->texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA,
               GL_UNSIGNED_BYTE, rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous));
  width_ = image.width;
  height_ = image.height;
}

void* ImageTexture::imgui_id() const {
  return reinterpret_cast<void*>(static_cast<std::uintptr_t>(impl_->texture));
}

}  // namespace viewaware::viz
