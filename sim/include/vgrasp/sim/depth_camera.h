// Virtual D435 depth cameras: renders a World's cameras off-screen (EGL) into Frames — depth in
// metres with NaN invalid, intrinsics, T_world_cam, and the ground-truth object-id image — plus an
// RGB picture for people. mj_ray gives the same depth on the CPU (the tests' oracle).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/core/frame.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/scene_config.h"

namespace vgrasp::sim {

class EglContext;

struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // row 0 at the top
};

// Intrinsics of a MuJoCo camera of vertical FOV `fovy` rendered at width x height (square pixels,
// principal point at the image centre).
Intrinsics camera_intrinsics(double fovy, int width, int height);

class DepthRenderer {
 public:
  // Makes a rendering context for `world`'s model (needs a current EGL context, kept alive by the
  // caller for the renderer's lifetime).
  DepthRenderer(const World& world, const EglContext& egl);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // The ideal depth of camera `cam` (noise-free, NaN where nothing was hit), with object ids if
  // `with_ids`.
  Frame render(const world_model::CameraSpec& cam, bool with_ids = true);
  RgbImage render_rgb(const std::string& camera, int width, int height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Depth by casting one ray per pixel with mj_ray on the CPU (same camera model as render()).
// Sets object_id from the hit geoms. `threads` splits rows between threads.
Frame raycast_depth(const World& world, const world_model::CameraSpec& cam, int threads = 1);

}  // namespace vgrasp::sim
