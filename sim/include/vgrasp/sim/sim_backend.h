// The simulated Backend: observes a World through its virtual D435s (EGL depth + the noise model)
// and executes grasps with the simulated Mico2 + KG-2 (grasp_execution.h).
#pragma once

#include <memory>

#include "vgrasp/core/gripper.h"

#include "vgrasp/bench/backend.h"
#include "vgrasp/sim/depth_camera.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/sim/world.h"

namespace vgrasp::sim {

class SimBackend : public bench::Backend {
 public:
  // `world` must outlive the backend. Noise follows world.config().noise unless overridden.
  SimBackend(World& world, const EglContext& egl);
  std::string name() const override { return "sim"; }
  std::vector<std::string> cameras() const override;
  bench::Observation observe() override;
  // Needs a world with the arm (not a free-hand world); built on first use.
  const Kinematics& kinematics() const override;
  JointVector joints() const override;
  bench::AttemptResult execute(const SelectedGrasp& grasp) override;
  // The last execution in full (target, held object, slip, ...), for the trial log.
  const ExecutionResult& last_execution() const { return last_; }
  void set_execution(const ExecutionParams& p) { exec_ = p; }
  // Before each execution, label the grasp with the free hand in a copy of the world and with
  // GPD's geometric test on the ground truth (costs ~0.5 s per attempt; for failure analysis).
  void set_diagnose(bool on) { diagnose_ = on; }

  void set_noise(const world_model::NoiseParams& p) { noise_ = p; }
  World& world() { return *world_; }
  DepthRenderer& renderer() { return renderer_; }

 private:
  World* world_;
  DepthRenderer renderer_;
  world_model::NoiseParams noise_;
  uint64_t frames_taken_ = 0;  // a new noise draw per observation, reproducible from the seed
  uint64_t attempts_ = 0;      // a new planner seed per execution
  mutable std::unique_ptr<Kinematics> kin_;
  GripperGeometry gripper_;
  ExecutionParams exec_;
  ExecutionResult last_;
  bool diagnose_ = false;
};

}  // namespace vgrasp::sim
