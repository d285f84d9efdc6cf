// The Mico2's kinematics on the MuJoCo model of a SceneModel: forward kinematics, the
// hand frame's Jacobian, and a numerical IK (damped least squares from several starts, joint limits
// respected, the solution closest to the current configuration). Implements core's Kinematics
// interface so the detectors never see MuJoCo.
#pragma once

#include <memory>

#include "vgrasp/core/gripper.h"
#include "vgrasp/core/kinematics.h"
#include "vgrasp/world_model/scene_model.h"

namespace vgrasp::world_model {

struct IkParams {
  double position_tolerance = 0.0005;  // m
  double angle_tolerance = 0.005;      // rad (0.29°)
  int max_iterations = 60;             // per start
  int starts = 8;                      // the current configuration, then fixed pseudo-random ones
  double damping = 0.02;               // lambda of damped least squares
  // true: forward kinematics and Jacobian through mj_kinematics / mj_jac on the whole world (the
  // plain path, kept to check the arm-chain one against); false: the arm's chain alone.
  bool model_kinematics = false;
  // true: poses the reach bound (core/kinematics.h) rejects get no IK; false: every pose runs
  // all its starts (the plain path).
  bool reach_bound = true;
};

// Uses the scene model (which must outlive it) with its own mjData: it never moves the world.
// Thread-safe unless IkParams::model_kinematics (then one instance per thread).
class ArmKinematics final : public Kinematics {
 public:
  ArmKinematics(const SceneModel& world, const GripperGeometry& g, const IkParams& p = {});
  ~ArmKinematics() override;
  Eigen::Isometry3d forward(const JointVector& q) const override;
  Jacobian jacobian(const JointVector& q) const override;
  std::optional<JointVector> inverse(const Eigen::Isometry3d& T_world_hand,
                                     const JointVector& current) const override;
  JointVector lower() const override;
  JointVector upper() const override;
  // The arm-chain path keeps no state between calls; the plain path writes its mjData.
  bool concurrent() const override;
  const ReachBound* reach_bound() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The arm's joint angles in a scene model's current state, and their qpos / dof / actuator
// addresses.
JointVector arm_joints(const SceneModel& world);
// Puts the arm at q (positions only, velocities zeroed) and updates the kinematics; for a world
// that mirrors a real arm (the hardware backend plans in one).
void set_arm_joints(SceneModel& world, const JointVector& q);
// T_hand_ee: the MJCF site `end_effector` (= kinova-ros's end_effector frame, the frame of its
// tool poses, docs/sources.md §1.4) in the hand frame; fixed, read off the model.
Eigen::Isometry3d end_effector_in_hand(const SceneModel& world, const GripperGeometry& g);
struct ArmAddresses {
  int qpos[6], dof[6], actuator[6], gripper_actuator, link6_body;
};
ArmAddresses arm_addresses(const SceneModel& world);

}  // namespace vgrasp::world_model
