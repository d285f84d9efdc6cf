#include "vgrasp/sim/sim_backend.h"

#include <mujoco/mujoco.h>

#include "vgrasp/sim/arm_kinematics.h"

namespace vgrasp::sim {

SimBackend::SimBackend(World& world, const EglContext& egl)
    : world_(&world), renderer_(world, egl), noise_(world.config().noise) {}

std::vector<std::string> SimBackend::cameras() const {
  std::vector<std::string> n;
  for (const auto& c : world_->config().cameras) n.push_back(c.name);
  return n;
}

bench::Observation SimBackend::observe() {
  bench::Observation obs;
  obs.stamp = world_->data()->time;
  const auto& cams = world_->config().cameras;
  for (size_t i = 0; i < cams.size(); ++i) {
    Frame f = renderer_.render(cams[i], true);
    apply_depth_noise(f, noise_, world_->seed(), 1000 + 64 * frames_taken_ + i);
    obs.frames.push_back(std::move(f));
  }
  ++frames_taken_;
  return obs;
}

const Kinematics& SimBackend::kinematics() const {
  if (!kin_) kin_ = std::make_unique<ArmKinematics>(*world_, gripper_);
  return *kin_;
}

JointVector SimBackend::joints() const { return arm_joints(*world_); }

bench::AttemptResult SimBackend::execute(const SelectedGrasp& grasp) {
  last_ = execute_grasp(*world_, grasp.candidate.T_world_hand, gripper_,
                        world_->seed() * 1000 + attempts_++, exec_);
  bench::AttemptResult r;
  r.outcome = outcome_name(last_.outcome);
  r.success = last_.outcome == ExecutionOutcome::Success;
  r.planning_failure = last_.outcome == ExecutionOutcome::PlanningFailure;
  r.detail = last_.detail;
  r.execution_seconds = last_.sim_time;
  return r;
}

}  // namespace vgrasp::sim
