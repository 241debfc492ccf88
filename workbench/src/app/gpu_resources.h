// GL-side resources of the workbench: the image texture, dataset thumbnails and the 3D
// renderer. Created, used and destroyed with the workbench's render context current.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "viewaware/viz/image_view.h"
#include "viewaware/viz/scene3d.h"

namespace viewaware::app {

struct GpuResources {
  viz::ImageTexture image;
  std::uint64_t image_id = 0;  // AppState::object_id of the uploaded image
  std::map<std::string, std::unique_ptr<viz::ImageTexture>> thumbnails;  // by annotation path
  std::map<std::string, std::string> thumbnail_errors;
  viz::Scene3dRenderer scene;
  // A stage's own textures (conjoin: the composite, the source images), by its key, with the
  // version of the pixels uploaded.
  struct KeyedTexture {
    viz::ImageTexture texture;
    std::uint64_t version = 0;
  };
  std::map<std::string, std::unique_ptr<KeyedTexture>> stage_textures;
};

}  // namespace viewaware::app
