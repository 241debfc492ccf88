// The image plane: an image as a GL texture, and the ImageView transform between image
// pixels (camera.h's convention: origin at the top-left corner of pixel (0, 0), y down) and
// screen pixels (ImGui's: origin at the top-left of the display, y down). Every overlay maps
// through the same ImageView, so overlays stay registered with the image under zoom and pan.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "viewaware/image.h"

namespace viewaware::viz {

// screen = offset + zoom * image.
struct ImageView {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // screen position of image (0, 0)
  double zoom = 1.0;                                 // screen pixels per image pixel, > 0

  Eigen::Vector2d ScreenFromImage(const Eigen::Vector2d& pixel_in_image) const {
    return offset + zoom * pixel_in_image;
  }
  Eigen::Vector2d ImageFromScreen(const Eigen::Vector2d& pixel_on_screen) const {
    return (pixel_on_screen - offset) / zoom;
  }

  // The view that fits a `width` x `height` image inside the screen rectangle
  // [rect_min, rect_min + rect_size], centred, aspect kept.
  static ImageView Fit(int width, int height, const Eigen::Vector2d& rect_min,
                       const Eigen::Vector2d& rect_size);
  // Multiplies the zoom by `factor`, keeping the image point under `pivot_on_screen` fixed.
  void ZoomAt(const Eigen::Vector2d& pivot_on_screen, double factor);
  void Pan(const Eigen::Vector2d& delta_on_screen) { offset += delta_on_screen; }
};

// UI state of an interactive image panel (owned by the caller).
// Until the user zooms or pans, the image is fitted to the panel every frame (so it follows
// a resized window); after that their view is kept until the fit-view action (FitView()).
struct ImageViewState {
  ImageView view;
  bool zoomed = false;  // the user zoomed or panned since the last fit

  // The view of this frame: fitted to the rectangle unless zoomed.
  void Follow(int width, int height, const Eigen::Vector2d& rect_min,
              const Eigen::Vector2d& rect_size) {
    if (!zoomed) view = ImageView::Fit(width, height, rect_min, rect_size);
  }
  void ZoomAt(const Eigen::Vector2d& pivot_on_screen, double factor) {
    view.ZoomAt(pivot_on_screen, factor);
    zoomed = true;
  }
  void Pan(const Eigen::Vector2d& delta_on_screen) {
    view.Pan(delta_on_screen);
    zoomed = true;
  }
  void FitView() { zoomed = false; }
};

// An RGB or RGBA Image uploaded as a texture of the current render context. Create, use
// and destroy it with that context current.
class ImageTexture {
 public:
  ImageTexture();
  ~ImageTexture();
  ImageTexture(const ImageTexture&) = delete;
  ImageTexture& operator=(const ImageTexture&) = delete;

  void Upload(const Image& image);  // 1, 3 or 4 channels; nearest filtering when zoomed in
  void* imgui_id() const;           // for ImDrawList::AddImage / ImGui::Image
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace viewaware::viz
