// Collision checking and joint-space paths for the Mico2 (issue 5; DESIGN.md §4 "Planning"):
// a straight joint-space path when it is collision-free, checked in MuJoCo against the world as it
// is; otherwise OMPL's RRT-Connect, as the thesis's hierarchical planner falls back to a sampling
// planner (seed 001 §3.2.3), then shortened. No path -> nullopt (a planning failure).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "vgrasp/core/kinematics.h"
#include "vgrasp/sim/world.h"

namespace vgrasp::sim {

// Checks arm configurations against a copy of a World's state (objects where they are now).
// Not thread-safe: one per thread.
class ArmCollisionChecker {
 public:
  explicit ArmCollisionChecker(const World& world);
  ~ArmCollisionChecker();
  void sync(const World& world);  // copies the world's current state (after objects moved)
  // True when any robot geom (arm, hand, fingers) touches a non-robot geom at q. Contacts with
  // object `ignore_object` (1-based; 0 = none) are allowed: the target may touch the open fingers
  // at the grasp pose. `margin` (m) counts near misses as collisions.
  bool in_collision(const JointVector& q, int ignore_object = 0, double margin = 0.0) const;
  // The same along the straight joint-space segment a -> b, sampled every `step` rad.
  bool segment_in_collision(const JointVector& a, const JointVector& b, int ignore_object = 0,
                            double step = 0.02) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct PlannerParams {
  double check_step = 0.02;   // rad between collision checks along a segment
  int max_iterations = 4000;  // RRT-Connect iterations before giving up (not wall time:
                              // a time limit would make the trial log machine-dependent)
  int shortcut_passes = 2;    // greedy shortcutting of the sampled path
};

struct JointPath {
  std::vector<JointVector> waypoints;  // from start to goal, inclusive
  bool planned = false;                // true: came from the sampling planner (not straight)
};

// A collision-free path from `from` to `to` within [lower, upper]; nullopt when none is found.
// Deterministic per `seed`.
std::optional<JointPath> plan_joint_path(const ArmCollisionChecker& checker,
                                         const JointVector& from, const JointVector& to,
                                         const JointVector& lower, const JointVector& upper,
                                         uint64_t seed, const PlannerParams& p = {});

}  // namespace vgrasp::sim
