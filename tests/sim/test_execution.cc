// Grasp execution with the simulated arm (issue 5): a hand-placed grasp across a box's two opposite
// faces lifts it, carries it and drops it in the box; a grasp on empty air fails as "closed on
// nothing"; an unreachable grasp is a planning failure and the arm does not move.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/arm_kinematics.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

namespace {

World box_world(const Eigen::Vector3d& at) {
  SceneConfig cfg = load_scene(std::string(VGRASP_SOURCE_DIR) + "/scenes/tabletop.yaml");
  const ObjectPool pool = load_pool(cfg.pool_file);
  WorldOptions o;
  o.object_names = {"box_medium"};  // 60 x 40 x 40 mm
  o.settle = false;
  World w(cfg, pool, 3, o);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = at + Eigen::Vector3d(0, 0, 0.020);
  w.set_object_pose(w.objects()[0], T);
  return w;
}

// Straight down, closing along world y (across the 40 mm faces), fingertips `tip_z` above the
// table.
Eigen::Isometry3d top_grasp(const Eigen::Vector3d& xy, double tip_z, const GripperGeometry& g) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  T.linear().col(2) = T.linear().col(0).cross(T.linear().col(1));
  T.translation() = Eigen::Vector3d(xy.x(), xy.y(), tip_z + g.depth);
  return T;
}

}  // namespace

TEST(GraspExecution, AGraspAcrossABoxsOppositeFacesEndsWithTheBoxInTheBin) {
  const Eigen::Vector3d at(0.06, 0.0, 0.0);
  World w = box_world(at);
  const GripperGeometry g;
  const auto t0 = std::chrono::steady_clock::now();
  const ExecutionResult r = execute_grasp(w, top_grasp(at, 0.015, g), g, 1);
  std::printf("outcome %s (%s), %.1f s simulated in %.2f s, slip %.1f mm\n",
              outcome_name(r.outcome), r.detail.c_str(), r.sim_time,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              1000 * r.slip);
  EXPECT_EQ(r.outcome, bench::Outcome::Success) << outcome_name(r.outcome) << " " << r.detail;
  EXPECT_EQ(r.target, 1);
  EXPECT_EQ(r.held, 1);
  EXPECT_TRUE(object_in_box(w, w.objects()[0]));
  EXPECT_LT(r.slip, 0.01);
  // Back at the park pose (the rig's candle), within the servos' tracking error.
  const JointVector q = arm_joints(w);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(q[j], w.config().park_qpos[j], 0.02) << j;
}

TEST(GraspExecution, AGraspOnEmptyAirClosesOnNothing) {
  World w = box_world(Eigen::Vector3d(0.06, 0.08, 0.0));
  const GripperGeometry g;
  const ExecutionResult r =
      execute_grasp(w, top_grasp(Eigen::Vector3d(0.06, -0.06, 0), 0.015, g), g, 1);
  EXPECT_EQ(r.outcome, bench::Outcome::ClosedOnNothing)
      << outcome_name(r.outcome) << " " << r.detail;
  EXPECT_EQ(r.held, 0);
  EXPECT_FALSE(object_in_box(w, w.objects()[0]));
}

TEST(GraspExecution, AnUnreachableGraspIsAPlanningFailureAndTheArmDoesNotMove) {
  World w = box_world(Eigen::Vector3d(0.06, 0.0, 0.0));
  const GripperGeometry g;
  const JointVector before = arm_joints(w);
  const ExecutionResult r =
      execute_grasp(w, top_grasp(Eigen::Vector3d(-0.6, 0.0, 0), 0.015, g), g, 1);
  EXPECT_EQ(r.outcome, bench::Outcome::PlanningFailure);
  EXPECT_EQ(r.sim_time, 0.0);
  EXPECT_EQ(arm_joints(w), before);
}
