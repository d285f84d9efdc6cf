// The arm as the detector sees it (docs/design.md §2: core/ never includes MuJoCo): forward and
// inverse kinematics of the hand frame (gripper.h: x approach, y closing, origin at the palm), the
// Jacobian, and the two arm terms of the paper's cost function (§3.3, eq. 2) — manipulability in
// the approach direction (Yoshikawa [20]) and the similarity of the grasp configuration to the
// current one. sim/ implements it on the MuJoCo model; the hardware backend can reuse that model.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace vgrasp {

using JointVector = Eigen::Matrix<double, 6, 1>;  // rad, joints 1..6 of the Mico2
using Jacobian = Eigen::Matrix<double, 6, 6>;     // rows: linear (m/rad), angular (rad/rad)

// A necessary condition for a hand pose to have IK, tested before the multi-start IK (which runs
// all its starts on a pose it cannot reach): the last hinge's anchor is fixed in the hand frame,
// the second hinge's anchor moves on a circle about the first hinge's axis, and the anchors in
// between are rigid links, so the wrist anchor lies within the links' summed lengths of that
// circle in every configuration (the triangle inequality). It never rejects a reachable pose;
// it rejects those whose wrist the arm's links cannot stretch to.
struct ReachBound {
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
  double circle_radius = 0, circle_height = 0;  // second anchor: distance from the axis, height
  Eigen::Vector3d wrist_in_hand = Eigen::Vector3d::Zero();  // last anchor, in the hand frame
  double max_distance = 0;  // m: summed anchor-to-anchor lengths, plus the IK's tolerance
  // false only when no configuration puts the hand at T_world_hand.
  bool may_reach(const Eigen::Isometry3d& T_world_hand) const;
};

class Kinematics {
 public:
  virtual ~Kinematics() = default;
  // T_world_hand of the hand frame for joint angles q.
  virtual Eigen::Isometry3d forward(const JointVector& q) const = 0;
  // Geometric Jacobian of the hand frame's origin, in world coordinates.
  virtual Jacobian jacobian(const JointVector& q) const = 0;
  // A solution within the joint limits that puts the hand frame at T_world_hand, the one closest
  // to `current` among those found from several starts; nullopt when the pose is unreachable.
  virtual std::optional<JointVector> inverse(const Eigen::Isometry3d& T_world_hand,
                                             const JointVector& current) const = 0;
  // Joint limits (rad); +-infinity for continuous joints.
  virtual JointVector lower() const = 0;
  virtual JointVector upper() const = 0;
  // true when forward, jacobian and inverse may run on several threads at once (step VII then
  // tests candidates on the pipeline's threads).
  virtual bool concurrent() const { return false; }
  // The arm's reach bound, or nullptr when there is none (then every pose goes to inverse()).
  virtual const ReachBound* reach_bound() const { return nullptr; }
};

// The two-finger hand is symmetric under a half turn about its approach axis, so a grasp can be
// reached in either of two hand orientations. The IK solution of the nearer one (to `current`),
// and the hand pose it realises; nullopt when neither is reachable. An orientation the reach
// bound rejects is not handed to inverse() (it has no solution).
struct GraspIk {
  JointVector q;
  Eigen::Isometry3d T_world_hand;
};
std::optional<GraspIk> solve_grasp_ik(const Kinematics& k, const Eigen::Isometry3d& T_world_hand,
                                      const JointVector& current);

// IK along the straight Cartesian line from T_start to T_start shifted by `shift` (world), in
// `steps` equal steps, each solved from the previous solution (starting at q_start); nullopt when
// a step has no solution or jumps by more than `max_jump` rad (another IK branch: the hand would
// leave the line). The approach and the lift of a grasp are such lines. When the reach bound
// rejects a step's pose, no IK runs.
std::optional<std::vector<JointVector>> line_ik(const Kinematics& k,
                                                const Eigen::Isometry3d& T_start,
                                                const Eigen::Vector3d& shift, JointVector q_start,
                                                int steps = 8, double max_jump = 0.5);

// Yoshikawa's velocity manipulability along unit direction u (world): the hand speed along u per
// unit joint speed, 1 / sqrt(u^T (J_v J_v^T)^-1 u), J_v the linear rows. 0 at a singularity.
double directional_manipulability(const Jacobian& J, const Eigen::Vector3d& u);

// Paper §3.3: S_arm_config = 1 - sum_m |u_m - x_m| / pi, u the grasp configuration, x the current
// one, angle differences wrapped to [-pi, pi]. Not clamped: the paper calls its range [0, 1] but a
// 6-joint sum can exceed pi; min-max normalisation over the candidates makes the scale moot.
double arm_config_similarity(const JointVector& u, const JointVector& x);

// Joint-space distance with wrapped angle differences (rad, sum of absolute values).
double joint_distance(const JointVector& a, const JointVector& b);

}  // namespace vgrasp
