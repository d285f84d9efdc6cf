// Grasp labels from simulated outcomes (issue 4): the free-floating KG-2 (World built with
// WorldOptions::free_hand) is placed at a pre-grasp pose back along the approach, moved in, closed
// by its own finger actuator and lifted. Success if the object the fingers closed on rose with the
// hand and is still touching both fingers. The object is held by contacts and friction alone;
// only the hand's base follows its mocap target.
#pragma once

#include <string>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/sim/hand_frame.h"
#include "vgrasp/sim/world.h"

namespace vgrasp::sim {

struct PhysicsLabelParams {
  double pregrasp = 0.06;      // m back along the approach (VGN: 5 cm)
  double approach_time = 0.4;  // s to move in
  double close_time = 0.6;     // s to close
  double close_ctrl = 1.45;    // rad, the gripper command when closed (range 0..1.51)
  double lift = 0.10;          // m (VGN lifts 10 cm)
  double lift_time = 0.8;      // s
  double hold_time = 0.4;      // s held still at the top
  double min_rise = 0.05;      // m the object must rise with the hand
};

struct PhysicsLabel {
  bool success = false;
  int object = 0;  // 1-based id of the object touched by both fingers at the end (0: none)
  double object_rise = 0.0;  // m that object rose
  std::string outcome;       // "lifted", "closed on nothing", "dropped", "collided on approach"
};

// Runs one labelling trial in `world` (which must be built with free_hand) and leaves it moved;
// snapshot() / restore() around calls to label several candidates in one scene.
PhysicsLabel physics_label(World& world, const GraspCandidate& c, const GripperGeometry& g,
                           const PhysicsLabelParams& p = {});

}  // namespace vgrasp::sim
