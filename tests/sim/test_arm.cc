// Arm kinematics on the MuJoCo model: IK reproduces reachable grasp poses, refuses
// unreachable ones, the Jacobian matches finite differences of the forward kinematics, and the
// cost-function terms follow their definitions (paper §3.3).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "vgrasp/base/random.h"
#include "vgrasp/core/kinematics.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/arm_kinematics.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

namespace {

World empty_world() {
  SceneConfig cfg = load_scene(std::string(VGRASP_SOURCE_DIR) + "/scenes/tabletop.yaml");
  const ObjectPool pool = load_pool(cfg.pool_file);
  WorldOptions o;
  o.num_objects = 0;
  o.settle = false;
  return World(cfg, pool, 5, o);
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a * b.transpose()).angle();
}

// A top-down-ish grasp over the half of the field nearer the robot: approach within 40° of straight
// down, any roll. (From 0.5 m away the Mico2 cannot reach straight down on the far half: link_6
// sits 0.14 m above the palm, beyond the arm's 0.49 m of links from the shoulder.)
Eigen::Isometry3d grasp_pose(Rng& r) {
  const double tilt = 0.7 * r.uniform(), az = 2 * M_PI * r.uniform(), roll = 2 * M_PI * r.uniform();
  const Eigen::Vector3d x(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az),
                          -std::cos(tilt));
  const Eigen::Vector3d any =
      std::abs(x.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y0 = x.cross(any).normalized();
  const Eigen::Vector3d y = Eigen::AngleAxisd(roll, x) * y0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = x.cross(y);
  T.translation() = Eigen::Vector3d(0.0 + 0.12 * r.uniform(), -0.12 + 0.24 * r.uniform(),
                                    0.02 + 0.1 * r.uniform()) -
                    0.05 * x;
  return T;
}

}  // namespace

TEST(ArmKinematics, IkReproducesGraspPosesOverTheFieldWithin1mmAnd1Degree) {
  World w = empty_world();
  const ArmKinematics k(w, GripperGeometry{});
  const JointVector park = arm_joints(w);
  Rng r(7, 1);
  int solved = 0;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Isometry3d T = grasp_pose(r);
    const auto q = k.inverse(T, park);
    if (!q) continue;
    ++solved;
    const Eigen::Isometry3d F = k.forward(*q);
    EXPECT_LT((F.translation() - T.translation()).norm(), 0.001) << i;
    EXPECT_LT(angle_between(F.linear(), T.linear()), M_PI / 180) << i;
    for (int j = 0; j < 6; ++j) {
      EXPECT_GE((*q)[j], k.lower()[j] - 1e-9);
      EXPECT_LE((*q)[j], k.upper()[j] + 1e-9);
    }
  }
  // Most of these have a solution (25 of 30 when this test was written; the rest lie at the far
  // edge).
  EXPECT_GE(solved, 24);
}

TEST(ArmKinematics, IkOfForwardKinematicsFromANearbyStartReturnsANearbySolution) {
  World w = empty_world();
  const ArmKinematics k(w, GripperGeometry{});
  Rng r(8, 1);
  for (int i = 0; i < 20; ++i) {
    JointVector q;
    q << 2 * M_PI * r.uniform(), 2.0 + 2.0 * r.uniform(), 1.2 + 3.5 * r.uniform(),
        2 * M_PI * r.uniform(), 2 * M_PI * r.uniform(), 2 * M_PI * r.uniform();
    JointVector start = q;
    for (int j = 0; j < 6; ++j) start[j] += 0.1 * (r.uniform() - 0.5);
    const Eigen::Isometry3d T = k.forward(q);
    const auto s = k.inverse(T, start);
    ASSERT_TRUE(s.has_value()) << i;
    const Eigen::Isometry3d F = k.forward(*s);
    EXPECT_LT((F.translation() - T.translation()).norm(), 0.001);
    EXPECT_LT(angle_between(F.linear(), T.linear()), M_PI / 180);
    EXPECT_LT(joint_distance(*s, q), 0.3) << "a different IK branch than the nearby one";
  }
}

TEST(ArmKinematics, APoseOutOfReachHasNoSolution) {
  World w = empty_world();
  const ArmKinematics k(w, GripperGeometry{});
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(-1.0, 0.0, 0.1);  // 1.5 m from the base; the Mico2 reaches 0.7
  EXPECT_FALSE(k.inverse(T, arm_joints(w)).has_value());
}

TEST(ArmKinematics, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  World w = empty_world();
  const ArmKinematics k(w, GripperGeometry{});
  JointVector q;
  q << 4.8, 2.9, 1.0, 4.2, 1.4, 1.3;
  const Jacobian J = k.jacobian(q);
  const double h = 1e-6;
  const Eigen::Isometry3d T0 = k.forward(q);
  for (int j = 0; j < 6; ++j) {
    JointVector qp = q;
    qp[j] += h;
    const Eigen::Isometry3d T1 = k.forward(qp);
    const Eigen::Vector3d v = (T1.translation() - T0.translation()) / h;
    const Eigen::AngleAxisd aa(T1.linear() * T0.linear().transpose());
    const Eigen::Vector3d w_ = aa.angle() * aa.axis() / h;
    EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-4) << j;
    EXPECT_LT((J.col(j).tail<3>() - w_).norm(), 1e-4) << j;
  }
}

// The arm-chain kinematics (the fast path) against mj_kinematics / mj_jac on the whole
// world (the plain path): the same poses and Jacobians to rounding, the same IK solutions.
TEST(ArmKinematics, ChainKinematicsAgreesWithMujocoOnTheWholeWorld) {
  World w = empty_world();
  IkParams plain_p;
  plain_p.model_kinematics = true;
  const ArmKinematics fast(w, GripperGeometry{}), plain(w, GripperGeometry{}, plain_p);
  Rng r(9, 1);
  for (int i = 0; i < 50; ++i) {
    JointVector q;
    for (int j = 0; j < 6; ++j) q[j] = -M_PI + 2 * M_PI * r.uniform();
    const Eigen::Isometry3d A = fast.forward(q), B = plain.forward(q);
    EXPECT_LT((A.translation() - B.translation()).norm(), 1e-12) << i;
    EXPECT_LT((A.linear() - B.linear()).norm(), 1e-12) << i;
    EXPECT_LT((fast.jacobian(q) - plain.jacobian(q)).norm(), 1e-12) << i;
  }
  const JointVector park = arm_joints(w);
  int solved = 0;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Isometry3d T = grasp_pose(r);
    const auto a = fast.inverse(T, park), b = plain.inverse(T, park);
    ASSERT_EQ(a.has_value(), b.has_value()) << i;
    if (!a) continue;
    ++solved;
    EXPECT_LT((*a - *b).norm(), 1e-9) << i;
  }
  EXPECT_GE(solved, 20);
}

TEST(CostTerms, DirectionalManipulabilityAndArmConfigFollowTheirDefinitions) {
  // J_v = diag(1, 2, 3) (padded): hand speed along x per unit joint speed is 1, along z it is 3.
  Jacobian J = Jacobian::Zero();
  J(0, 0) = 1;
  J(1, 1) = 2;
  J(2, 2) = 3;
  EXPECT_NEAR(directional_manipulability(J, Eigen::Vector3d::UnitX()), 1.0, 1e-12);
  EXPECT_NEAR(directional_manipulability(J, Eigen::Vector3d::UnitZ()), 3.0, 1e-12);
  // Along (1,1,0)/sqrt2: 1/sqrt(0.5/1 + 0.5/4) = 1.2649
  EXPECT_NEAR(directional_manipulability(J, Eigen::Vector3d(1, 1, 0)), 1 / std::sqrt(0.625), 1e-12);
  J(2, 2) = 0;  // singular along z
  EXPECT_EQ(directional_manipulability(J, Eigen::Vector3d::UnitZ()), 0.0);
  JointVector u = JointVector::Zero(), x = JointVector::Zero();
  EXPECT_DOUBLE_EQ(arm_config_similarity(u, x), 1.0);
  x[0] = 0.5;
  x[3] = -0.25;
  EXPECT_DOUBLE_EQ(arm_config_similarity(u, x), 1.0 - 0.75 / M_PI);
  x[0] = 2 * M_PI - 0.1;  // wraps: 0.1 away, not 6.18
  EXPECT_NEAR(arm_config_similarity(u, x), 1.0 - 0.35 / M_PI, 1e-12);
}

// The reach bound (core/kinematics.h) is a necessary condition: no configuration within the
// joint limits puts the hand where it says no; and over a box larger than the arm's reach, every
// pose the full IK solves passes it, while it turns away a share of those the IK cannot solve
// (else it would save nothing).
TEST(ArmKinematics, TheReachBoundNeverRejectsAPoseTheIkReaches) {
  World w = empty_world();
  const ArmKinematics fast(w, GripperGeometry{});
  IkParams full_p;
  full_p.reach_bound = false;
  const ArmKinematics full(w, GripperGeometry{}, full_p);
  ASSERT_NE(fast.reach_bound(), nullptr);
  ASSERT_EQ(full.reach_bound(), nullptr);
  const ReachBound& b = *fast.reach_bound();
  // Every configuration: 20,000 drawn within the limits (continuous joints over a full turn).
  Rng r(21, 1);
  double closest = 1e9;  // the smallest margin seen: the bound should be nearly attained
  for (int i = 0; i < 20000; ++i) {
    JointVector q;
    for (int j = 0; j < 6; ++j) {
      const double lo = std::isfinite(fast.lower()[j]) ? fast.lower()[j] : -M_PI;
      const double hi = std::isfinite(fast.upper()[j]) ? fast.upper()[j] : M_PI;
      q[j] = lo + (hi - lo) * r.uniform();
    }
    const Eigen::Isometry3d T = fast.forward(q);
    ASSERT_TRUE(b.may_reach(T)) << "configuration " << i << " is reachable by construction";
    const Eigen::Vector3d v = T * b.wrist_in_hand - b.axis_point;
    const double h = v.dot(b.axis), rho = (v - h * b.axis).norm();
    closest =
        std::min(closest, b.max_distance - std::hypot(rho - b.circle_radius, h - b.circle_height));
  }
  EXPECT_LT(closest, 0.03) << "the arm never comes within 3 cm of its bound: the bound is loose";
  // Random poses in a box 1.4 m wide and 0.8 m high about the base, any orientation.
  int solved = 0, rejected = 0, unsolved = 0;
  const JointVector park = arm_joints(w);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(r.normal(), r.normal(), r.normal(), r.normal())
                     .normalized()
                     .toRotationMatrix();
    T.translation() = b.axis_point + Eigen::Vector3d(1.4 * (r.uniform() - 0.5),
                                                     1.4 * (r.uniform() - 0.5), 0.8 * r.uniform());
    const bool pass = b.may_reach(T);
    if (full.inverse(T, park)) {
      ++solved;
      EXPECT_TRUE(pass) << "pose " << i << " has IK but the bound rejects it";
    } else {
      ++unsolved;
      rejected += !pass;
    }
  }
  std::printf("reach bound: %d poses with IK (all passed), %d without: %d of them rejected\n",
              solved, unsolved, rejected);
  EXPECT_GE(solved, 100);
  EXPECT_GE(rejected, unsolved / 4);
}
