// The simulated Backend: observes a World through its virtual D435s (EGL depth + the noise model).
// Grasp execution joins it with the arm issue.
#pragma once

#include <memory>

#include "vgrasp/bench/backend.h"
#include "vgrasp/sim/depth_camera.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/world.h"

namespace vgrasp::sim {

class SimBackend : public bench::Backend {
 public:
  // `world` must outlive the backend. Noise follows world.config().noise unless overridden.
  SimBackend(World& world, const EglContext& egl);
  std::string name() const override { return "sim"; }
  std::vector<std::string> cameras() const override;
  bench::Observation observe() override;

  void set_noise(const NoiseParams& p) { noise_ = p; }
  World& world() { return *world_; }
  DepthRenderer& renderer() { return renderer_; }

 private:
  World* world_;
  DepthRenderer renderer_;
  NoiseParams noise_;
  uint64_t frames_taken_ = 0;  // a new noise draw per observation, reproducible from the seed
};

}  // namespace vgrasp::sim
