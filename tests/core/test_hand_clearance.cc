// The clearance tests of step IV (core/hand_clearance.h), against the hand's dimensions in
// core/gripper.h worked by hand: palm face at x = depth - palm_to_tip = -0.028 m, wrist cylinder of
// radius 0.038 m from there back 0.10 m (to x = -0.128), palm slab 0.03 m, finger slabs |y| in
// [0.0425, 0.0545], |z| <= 0.009, closing region x in [0, 0.06], |y| < 0.0425, |z| <= 0.009.
#include <gtest/gtest.h>

#include "vgrasp/core/background.h"
#include "vgrasp/core/hand_clearance.h"

using namespace vgrasp;

namespace {

const Workspace kBox{{-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}};

// The clearance of a hand at T_world_hand with the given points (hand frame) in the cloud.
HandClearance clearance_of(const std::vector<Eigen::Vector3d>& in_hand, double approach,
                           const Eigen::Isometry3d& T_world_hand = Eigen::Isometry3d::Identity(),
                           const BackgroundModel* bg = nullptr) {
  std::vector<Eigen::Vector3f> world;
  for (const auto& p : in_hand) world.push_back((T_world_hand * p).cast<float>());
  const PointGrid grid(world, kBox, 0.01);
  GraspCandidate c;
  c.T_world_hand = T_world_hand;
  return hand_clearance(grid, c, GripperGeometry{}, 0.03, approach, bg);
}

Eigen::Isometry3d looking_down(const Eigen::Vector3d& origin) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, 0, -1);  // approach straight down
  T.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  T.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  T.translation() = origin;
  return T;
}

}  // namespace

TEST(HandClearance, WhatTheHandSweepsOnTheWayInBlocksItAndWhatLiesBeyondDoesNot) {
  const Eigen::Vector3d object(0.03, 0.0, 0.0);  // between the fingers
  EXPECT_FALSE(clearance_of({object}, 0.06).approach_blocked);
  EXPECT_EQ(clearance_of({object}, 0.06).closing, 1);
  // On the axis 0.15 m back: behind the wrist at the grasp (-0.128), inside it at the pre-grasp
  // pose 6 cm back (-0.188).
  EXPECT_FALSE(clearance_of({object, {-0.15, 0, 0}}, 0.0).approach_blocked);
  EXPECT_TRUE(clearance_of({object, {-0.15, 0, 0}}, 0.06).approach_blocked);
  EXPECT_FALSE(clearance_of({object, {-0.20, 0, 0}}, 0.06).approach_blocked);
  // 3 cm off the closing plane: above the fingers (height 18 mm) but inside the wrist.
  EXPECT_FALSE(clearance_of({object, {0.03, 0.0, 0.03}}, 0.06).approach_blocked);
  EXPECT_TRUE(clearance_of({object, {-0.05, 0.0, 0.03}}, 0.0).approach_blocked);
  // 4.5 cm sideways in the closing plane: outside the wrist, in a finger's path while the hand
  // travels its last 6 cm (x >= -0.09), not at the grasp pose (palm slab ends at -0.03).
  EXPECT_FALSE(clearance_of({object, {-0.05, 0.045, 0.0}}, 0.0).approach_blocked);
  EXPECT_TRUE(clearance_of({object, {-0.05, 0.045, 0.0}}, 0.06).approach_blocked);
  EXPECT_FALSE(clearance_of({object, {-0.05, 0.06, 0.0}}, 0.06).approach_blocked);
  // Between the fingers' planes but above them (|z| > 9 mm): neither closing point nor obstacle.
  EXPECT_FALSE(clearance_of({object, {0.03, 0.0, 0.011}}, 0.06).approach_blocked);
  EXPECT_EQ(clearance_of({object, {0.03, 0.0, 0.011}}, 0.06).closing, 1);
  // In a finger's slab at the grasp pose.
  EXPECT_TRUE(clearance_of({object, {0.03, 0.05, 0.0}}, 0.0).approach_blocked);
}

TEST(HandClearance, TheTestsDoNotDependOnWhereTheHandIs) {
  const std::vector<Eigen::Vector3d> pts = {{0.03, -0.02, 0.0}, {0.03, 0.02, 0.0}, {-0.15, 0, 0}};
  const Eigen::Isometry3d T = looking_down({0.1, -0.05, 0.2});
  const HandClearance a = clearance_of(pts, 0.06), b = clearance_of(pts, 0.06, T);
  EXPECT_TRUE(a.approach_blocked);
  EXPECT_EQ(a.approach_blocked, b.approach_blocked);
  EXPECT_EQ(a.closing, b.closing);
  EXPECT_NEAR(a.closing_gap, b.closing_gap, 1e-6);
}

TEST(HandClearance, TheClosingGapIsTheWidestEmptyStretchBetweenTheFingers) {
  const HandClearance h =
      clearance_of({{0.03, -0.02, 0.0}, {0.01, -0.015, 0.005}, {0.05, 0.02, -0.005}}, 0.06);
  EXPECT_EQ(h.closing, 3);
  EXPECT_NEAR(h.closing_gap, 0.035, 1e-6);
  EXPECT_NEAR(clearance_of({{0.03, 0.0, 0.0}}, 0.06).closing_gap, 0.0, 1e-12);
}

TEST(HandClearance, ClosingPointsOnTheEmptyFieldAreCounted) {
  // The empty field: a plane z = 0.02 seen by a camera 1 m above (as in test_background.cc).
  Frame f;
  f.camera = "down";
  f.K = {400, 300, 500.0, 500.0, 199.5, 149.5};
  f.T_world_cam.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  f.T_world_cam.translation() = Eigen::Vector3d(0, 0, 1.0);
  f.depth.assign(400 * 300, 0.98f);
  const BackgroundModel bg({f}, Workspace{});
  // Hand looking down with its origin 5 cm above the field: hand x = 0.05 is the field's surface.
  const Eigen::Isometry3d T = looking_down({0.0, 0.0, 0.07});
  const HandClearance h = clearance_of({{0.05, 0.0, 0.0}, {0.02, 0.01, 0.0}}, 0.06, T, &bg);
  EXPECT_EQ(h.closing, 2);
  EXPECT_EQ(h.closing_on_background, 1);  // the point 3 cm above the field is not on it
  EXPECT_EQ(clearance_of({{0.05, 0.0, 0.0}}, 0.06, T, nullptr).closing_on_background, 0);
}
