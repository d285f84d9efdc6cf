// Grasp execution with the simulated Mico2 + KG-2 (issue 5, DESIGN.md §1 Backend::execute): plan
// (IK of pre-grasp, approach, lift and drop poses; joint-space paths, OMPL where a straight path
// collides), then move under the arm's own actuators through the physics — park -> pre-grasp ->
// approach -> close -> lift -> carry over the box -> open -> park. Nothing is written to joint
// positions and the object is held by contacts and friction alone. The outcome is judged from
// simulation ground truth.
#pragma once

#include <string>
#include <vector>

#include "vgrasp/core/gripper.h"
#include "vgrasp/core/kinematics.h"
#include "vgrasp/sim/arm_motion.h"
#include "vgrasp/sim/hand_frame.h"
#include "vgrasp/sim/world.h"

namespace vgrasp::sim {

enum class ExecutionOutcome {
  Success,               // the grasped object ended in the box
  PlanningFailure,       // no IK or no collision-free path: the arm did not move
  CollidedOnApproach,    // the arm or hand hit the background, the box or another object
  TouchedBeforeClosing,  // the target was pushed before the fingers closed
  ClosedOnNothing,       // no object between both fingers after closing
  DroppedWhileCarrying,  // held after closing, but not in the box at the end
};
const char* outcome_name(ExecutionOutcome o);  // "success", "planning failure", ...

struct ExecutionParams {
  double pregrasp = 0.06;        // m back along the approach (the thesis's pre-grasp; VGN 5 cm)
  double joint_speed = 0.7;      // rad/s, fastest joint in transit (Mico2: ~0.8 rad/s, facts §1)
  double approach_speed = 0.05;  // m/s along the approach and the lift
  double close_time = 0.8;       // s
  double close_ctrl = 1.45;      // rad, the gripper command when closed (range 0..1.51)
  double open_ctrl = kPreshapeCtrl;  // rad, the pre-shape for the approach (hand_frame.h)
  double lift = 0.10;                // m straight up after closing
  double drop_height = 0.08;         // m of the palm above the box rim (fingertips 2 cm above it)
  double open_time = 0.6;            // s with the fingers opening over the box
  double settle_time = 0.4;          // s after release before judging
  // true: once the fingers have opened, the arm holds still until the released object rests
  // (speed below rest_speed for rest_time, at most max_rest_wait), the outcome is judged, and the
  // arm is put back at the park pose without simulating the way home (its path was planned
  // collision-free; nothing on the field moves meanwhile). false: the return is simulated
  // (the plain path; issue 12 measures both). Likewise after backing out of a failed grasp.
  bool kinematic_return = true;
  double rest_speed = 0.01;       // m/s (and rad/s / 10) of the released object counted as at rest
  double rest_time = 0.1;         // s
  double max_rest_wait = 2.0;     // s
  double push_tolerance = 0.005;  // m the target may move before closing (pads grazing it)
  double penetration = 0.001;     // m of robot/world overlap that counts as a collision
  PlannerParams planner;
};

struct ExecutionResult {
  ExecutionOutcome outcome = ExecutionOutcome::PlanningFailure;
  std::string detail;         // e.g. "no IK for the pre-grasp pose"
  int target = 0;             // 1-based id of the object nearest the grasp centre (0: none)
  int held = 0;               // object between both fingers after closing (0: none)
  bool used_planner = false;  // some transit needed OMPL
  double sim_time = 0.0;      // s simulated
  double slip = 0.0;          // m the held object moved relative to the hand from close to release
};

// Everything an execution needs, solved before the arm moves: the grasp IK (either half turn),
// the approach and lift lines, the release pose over the box and the three joint-space transits.
// The simulated and the real arm execute the same plan.
struct GraspPlan {
  std::string failure;  // non-empty: what could not be planned (a planning failure)
  Eigen::Isometry3d T_grasp = Eigen::Isometry3d::Identity();  // hand pose realised by q_grasp
  JointVector q_start = JointVector::Zero(), q_grasp = JointVector::Zero(),
              q_drop = JointVector::Zero();
  std::vector<JointVector> approach;  // pre-grasp ... grasp, along the approach line
  std::vector<JointVector> lift;      // grasp ... lifted, straight up
  JointPath to_pre, to_box, to_park;  // start -> pre-grasp, lifted -> box, box -> start
};
// Plans the grasp at T_world_hand from q_start against the world's current state (objects where
// they are; contacts with object `target` (1-based, 0 = none) ignored on the way to the box).
GraspPlan plan_grasp(const World& world, const Kinematics& kin,
                     const Eigen::Isometry3d& T_world_hand, const JointVector& q_start, int target,
                     uint64_t seed, const ExecutionParams& p = {});

// Executes the grasp whose hand frame is T_world_hand (gripper.h) with arm configuration q_grasp
// (from Kinematics::inverse). Leaves the world after the attempt with the arm back at the park
// pose. Deterministic per world state and `seed`.
ExecutionResult execute_grasp(World& world, const Eigen::Isometry3d& T_world_hand,
                              const GripperGeometry& g, uint64_t seed,
                              const ExecutionParams& p = {});

// Whether the arm, from its current configuration, has an IK solution for the release pose over
// the drop box (checked before an experiment starts).
bool drop_pose_reachable(const World& world, const GripperGeometry& g, const ExecutionParams& p);

// True when the object rests inside the drop box's inner volume.
bool object_in_box(const World& world, const PlacedObject& o);

}  // namespace vgrasp::sim
