// Grasp labels from simulated outcomes (issues 4, 13): the free-floating KG-2 (World built with
// WorldOptions::free_hand) does what the arm does in an attempt (sim/grasp_execution.h), so the
// label means what the bench scores:
//   1. the target is the object nearest the grasp centre (the execution's rule, grasp_target());
//   2. the hand swept along the approach line, pre-grasp -> grasp with open fingers, must press
//      into nothing but the target (checked kinematically, as plan_grasp and the arm's collision
//      watch do) — a grasp whose final pose is free but whose approach passes through an object
//      is negative;
//   3. moved in through the physics, the target must not be pushed before closing;
//   4. closed by the finger actuator, lifted, then carried and turned like the transport phase
//      (to the release pose over the drop box, approach straight down) and held;
//   5. success only if the target — not some other object — is still between both fingers at the
//      end and rose with the hand.
// The object is held by contacts and friction alone; only the hand's base follows its mocap target.
#pragma once

#include <array>
#include <string>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/grasp_motion.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/hand_frame.h"

namespace vgrasp::sim {

struct PhysicsLabelParams {
  GraspMotion motion;          // the pre-grasp and lift lines, as the arm follows them
  double approach_time = 0.4;  // s to move in
  double close_time = 0.6;     // s to close
  double close_ctrl = 1.45;    // rad, the gripper command when closed (range 0..1.51)
  double open_ctrl =
      world_model::kPreshapeCtrl;  // rad, the pre-shape before the approach (hand_frame.h);
                                   // 0: fully open (the issue-4 label)
  double lift_time = 0.8;          // s
  double hold_time = 0.4;          // s held still at the top, and again after the carry
  double min_rise = 0.05;          // m the object must rise with the hand
  // The approach sweep (step 2): poses along the line, and the overlap counted as a collision
  // (ExecutionParams::penetration). sweep_poses = 0 switches the check off (the issue-4 label).
  int sweep_poses = 9;
  double penetration = 0.001;     // m
  double push_tolerance = 0.005;  // m the target may move before closing (as the execution); 0: off
  // The carry (step 4): to the release pose over the drop box in carry_time, with a smooth
  // (cubic) profile like the arm's joint-space transit. carry = false: lift only (issue 4).
  bool carry = true;
  double carry_time = 1.5;        // s; the arm's lift->box transit takes ~1-3 s at 0.7 rad/s
  double carry_clearance = 0.05;  // m above the higher of the lifted and the release pose
  double drop_height = 0.08;      // m of the palm above the box rim (ExecutionParams::drop_height)
  bool aimed_only = true;         // success only for the target (false: any held object, issue 4)
};

struct PhysicsLabel {
  bool success = false;
  int target = 0;  // 1-based id of the object nearest the grasp centre (0: none within 8 cm)
  int object = 0;  // 1-based id of the object touched by both fingers at the end (0: none)
  double object_rise = 0.0;  // m that object rose
  std::string outcome;       // "lifted" (success: lifted, and carried when the label carries), "no
                        // target", "collided on approach", "touched before closing", "closed on
                        // nothing", "closed on another object", "dropped", "dropped while carried"
  std::string detail;  // e.g. the geom pressed into on the approach
};

// Runs one labelling trial in `world` (which must be built with free_hand) and leaves it moved;
// snapshot() / restore() around calls to label several candidates in one scene.
PhysicsLabel physics_label(World& world, const GraspCandidate& c, const GripperGeometry& g,
                           const PhysicsLabelParams& p = {});

// The object an attempt at T_world_hand aims at: the one whose centre is nearest the centre of
// the closing region, within 8 cm; 0 when none is. Shared with grasp execution.
int grasp_target(const World& world, const Eigen::Isometry3d& T_world_hand,
                 const GripperGeometry& g);

// Puts the free KG-2's base (World built with free_hand) at T_world_base, at rest; positions
// only (call mj_forward or mj_fwdPosition after it).
void set_free_hand_pose(World& world, const Eigen::Isometry3d& T_world_base);

}  // namespace vgrasp::sim
