// Labels from simulated outcomes: a free KG-2 closed around a box's two opposite faces lifts it;
// closed on empty air it fails. The object is held by contacts alone.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "one_box.h"
#include "vgrasp/sim/physics_label.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;
using vgrasp::test_scenes::OneBox;

TEST(PhysicsLabel, AHandAroundTwoOppositeFacesLiftsTheBox) {
  OneBox s("box_medium");  // 6 x 4 x 4 cm, 30 g
  const GraspCandidate c = s.top_down(0.02, 0.015);
  const PhysicsLabel l = physics_label(*s.world, c, s.g);
  EXPECT_TRUE(l.success) << l.outcome << ", rise " << l.object_rise;
  EXPECT_EQ(l.object, 1);
  EXPECT_GT(l.object_rise, 0.08);  // it followed the 10 cm lift
  // Held by contacts alone: the model has no equality constraint touching the object.
  const mjModel* m = s.world->model();
  for (int e = 0; e < m->neq; ++e) {
    EXPECT_NE(m->eq_obj1id[e], s.world->objects()[0].body);
    EXPECT_NE(m->eq_obj2id[e], s.world->objects()[0].body);
  }
}

TEST(PhysicsLabel, ClosingOnEmptyAirFailsAndStateRestores) {
  OneBox s("box_medium");
  const WorldState before = s.world->snapshot();
  GraspCandidate air = s.top_down(0.02, 0.015);
  air.T_world_hand.translation().x() += 0.12;  // beside the box
  // 12 cm from the box's centre the grasp aims at no object (the execution's 8 cm rule): the
  // target-only label stops there; counted as the arm counts (any held object, the default),
  // the fingers close on nothing.
  PhysicsLabelParams target_only;
  target_only.aimed_only = true;
  const PhysicsLabel l = physics_label(*s.world, air, s.g, target_only);
  EXPECT_FALSE(l.success);
  EXPECT_EQ(l.outcome, "no target");
  s.world->restore(before);
  const PhysicsLabel l4 = physics_label(*s.world, air, s.g);
  EXPECT_FALSE(l4.success);
  EXPECT_EQ(l4.outcome, "closed on nothing");
  s.world->restore(before);
  // Fingertips 1 cm above the box top: nothing between the fingers either.
  const PhysicsLabel high = physics_label(*s.world, s.top_down(0.02, -0.01), s.g);
  EXPECT_FALSE(high.success) << high.outcome;
  s.world->restore(before);
  const PhysicsLabel again = physics_label(*s.world, s.top_down(0.02, 0.015), s.g);
  EXPECT_TRUE(again.success) << again.outcome;
}

TEST(PhysicsLabel, TheFreeHandHasTheArmsFingersExactly) {
  char err[1000] = "";
  const std::string dir = std::string(VGRASP_SOURCE_DIR) + "/models/";
  mjModel* arm = mj_loadXML((dir + "mico2_kg2/mico2_kg2.xml").c_str(), nullptr, err, sizeof err);
  mjModel* hand = mj_loadXML((dir + "kg2_hand/kg2_hand.xml").c_str(), nullptr, err, sizeof err);
  ASSERT_TRUE(arm && hand) << err;
  for (const char* gname :
       {"finger_1_prox", "finger_1_pad", "finger_1_pad_1", "finger_1_pad_2", "finger_1_pad_3",
        "finger_1_pad_4", "finger_2_prox", "finger_2_pad", "finger_2_pad_1", "finger_2_pad_2",
        "finger_2_pad_3", "finger_2_pad_4", "palm_col"}) {
    const int a = mj_name2id(arm, mjOBJ_GEOM, gname), h = mj_name2id(hand, mjOBJ_GEOM, gname);
    ASSERT_GE(a, 0);
    ASSERT_GE(h, 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(arm->geom_size[3 * a + k], hand->geom_size[3 * h + k]) << gname;
      EXPECT_DOUBLE_EQ(arm->geom_pos[3 * a + k], hand->geom_pos[3 * h + k]) << gname;
      EXPECT_DOUBLE_EQ(arm->geom_friction[3 * a + k], hand->geom_friction[3 * h + k]) << gname;
    }
  }
  for (const char* bname : {"finger_1", "finger_2", "finger_tip_1", "finger_tip_2"}) {
    const int a = mj_name2id(arm, mjOBJ_BODY, bname), h = mj_name2id(hand, mjOBJ_BODY, bname);
    for (int k = 0; k < 4; ++k)
      EXPECT_DOUBLE_EQ(arm->body_quat[4 * a + k], hand->body_quat[4 * h + k]) << bname;
    for (int k = 0; k < 3; ++k)
      EXPECT_DOUBLE_EQ(arm->body_pos[3 * a + k], hand->body_pos[3 * h + k]) << bname;
  }
  const int ga = mj_name2id(arm, mjOBJ_ACTUATOR, "gripper"),
            gh = mj_name2id(hand, mjOBJ_ACTUATOR, "gripper");
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(arm->actuator_gainprm[mjNGAIN * ga + k],
                     hand->actuator_gainprm[mjNGAIN * gh + k]);
    EXPECT_DOUBLE_EQ(arm->actuator_biasprm[mjNBIAS * ga + k],
                     hand->actuator_biasprm[mjNBIAS * gh + k]);
  }
  for (int k = 0; k < 2; ++k)
    EXPECT_DOUBLE_EQ(arm->actuator_forcerange[2 * ga + k], hand->actuator_forcerange[2 * gh + k]);
  mj_deleteModel(arm);
  mj_deleteModel(hand);
}

// The optional approach sweep follows the arm's approach line. A cube floats where the finger
// passes on the way in (5 cm behind the palm plane, beside the palm on the finger's line) but clear
// of the hand at the grasp pose (checked here with MuJoCo's own contacts): the grasp is negative,
// and only because of the approach.
TEST(PhysicsLabel, AnApproachThroughAnObjectIsNegativeAlthoughTheGraspPoseIsFree) {
  OneBox s("box_medium");
  WorldOptions opt;
  opt.object_names = {"box_medium", "cube_3cm"};
  opt.free_hand = true;
  s.world = std::make_unique<World>(s.cfg, s.pool, 11, opt);
  const GraspCandidate c = s.top_down(0.02, 0.015);
  const double finger_y = s.g.max_aperture / 2 + s.g.finger_width / 2;
  Eigen::Isometry3d T_blocker = Eigen::Isometry3d::Identity();
  T_blocker.linear() = c.T_world_hand.linear();
  T_blocker.translation() = c.T_world_hand * Eigen::Vector3d(-0.05, finger_y + 0.012, 0.0);
  s.world->set_object_pose(s.world->objects()[1], T_blocker);
  const WorldState start = s.world->snapshot();

  // Premise, from MuJoCo directly: the open hand at the grasp pose touches nothing but the target,
  // and 4 cm back along the approach it overlaps the cube.
  const mjModel* m = s.world->model();
  mjData* d = s.world->data();
  auto hand_hits_cube = [&](double back) {
    Eigen::Isometry3d T = hand_base_pose(c.T_world_hand, s.g);
    T.translation() -= back * c.T_world_hand.linear().col(0);
    set_free_hand_pose(*s.world, T);
    mj_fwdPosition(m, d);
    for (int i = 0; i < d->ncon; ++i) {
      const int o1 = s.world->object_of_geom(d->contact[i].geom1),
                o2 = s.world->object_of_geom(d->contact[i].geom2);
      if ((o1 == 2 || o2 == 2) && d->contact[i].dist < -0.001) return true;
    }
    return false;
  };
  ASSERT_FALSE(hand_hits_cube(0.0));
  ASSERT_TRUE(hand_hits_cube(0.04));
  s.world->restore(start);

  PhysicsLabelParams swept;  // the approach sweep is an option (off: the arm's outcome)
  swept.sweep_poses = 9;
  const PhysicsLabel l = physics_label(*s.world, c, s.g, swept);
  EXPECT_FALSE(l.success);
  EXPECT_EQ(l.outcome, "collided on approach") << l.detail;
  EXPECT_EQ(l.target, 1);
  // The same grasp without the cube is good.
  OneBox alone("box_medium");
  const PhysicsLabel ok = physics_label(*alone.world, alone.top_down(0.02, 0.015), alone.g, swept);
  EXPECT_TRUE(ok.success) << ok.outcome;
}

// The label carries the object to the box like the transport phase. Carried in 3 s (the
// arm's pace) the box stays between the fingers; jerked there in 0.03 s (the cubic legs'
// peak accelerations, ~6 d / T^2, are thousands of m/s^2: far beyond what friction at the pads
// can hold) it slips out, and the label is negative although the lift alone succeeds.
TEST(PhysicsLabel, ACarriedObjectThatSlipsOutIsNegative) {
  OneBox s("box_medium");
  const WorldState start = s.world->snapshot();
  const GraspCandidate c = s.top_down(0.02, 0.015);
  PhysicsLabelParams lift_only;
  lift_only.carry = false;
  const PhysicsLabel lifted = physics_label(*s.world, c, s.g, lift_only);
  ASSERT_TRUE(lifted.success) << lifted.outcome;
  s.world->restore(start);
  const PhysicsLabel carried = physics_label(*s.world, c, s.g);
  EXPECT_TRUE(carried.success) << carried.outcome;
  s.world->restore(start);
  s.world->restore(start);
  PhysicsLabelParams jerk;
  jerk.carry_time = 0.03;
  const PhysicsLabel thrown = physics_label(*s.world, c, s.g, jerk);
  EXPECT_FALSE(thrown.success);
  EXPECT_EQ(thrown.outcome, "dropped while carried");
  // Independently of the label's contact test: the box is no longer in the hand (its centre far
  // from the grasp centre of the hand's final pose).
  const mjData* d = s.world->data();
  const int hand = mj_name2id(s.world->model(), mjOBJ_BODY, "kg2_hand");
  Eigen::Isometry3d T_base = Eigen::Isometry3d::Identity();
  T_base.translation() =
      Eigen::Vector3d(d->xpos[3 * hand], d->xpos[3 * hand + 1], d->xpos[3 * hand + 2]);
  T_base.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * hand);
  const Eigen::Vector3d centre =
      T_base * T_link6_hand(s.g) * Eigen::Vector3d(0.5 * s.g.depth, 0, 0);
  EXPECT_GT((s.world->object_pose(s.world->objects()[0]).translation() - centre).norm(), 0.05);
}

// The fast label (reachable_only) takes an object out of the physics only when no part of the
// open hand can come near it on the way in and up, and nothing it keeps rests on it. With every
// object in reach it is the full label's trial exactly; with a bystander 30 cm away it simulates
// the target alone and still lifts it; a bystander leaning against the target stays in.
TEST(PhysicsLabel, TheFastLabelTakesOutOnlyWhatTheHandCannotReach) {
  OneBox s("box_medium");
  WorldOptions opt;
  opt.object_names = {"box_medium", "cube_3cm"};
  opt.free_hand = true;
  const GraspCandidate c = s.top_down(0.02, 0.015);
  const Eigen::Isometry3d T_box = s.world->object_pose(s.world->objects()[0]);
  const double table_z = T_box.translation().z() - 0.02;  // the box is 4 cm tall on the table
  PhysicsLabelParams fast;
  fast.reachable_only = true;
  // Each label in a world of its own, built alike (MuJoCo's solver warm start is not part of a
  // snapshot), with the cube resting on the table at `at`.
  auto label = [&](const Eigen::Vector3d& at, const PhysicsLabelParams& p) {
    World w(s.cfg, s.pool, 11, opt);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(at.x(), at.y(), table_z + 0.015);
    w.set_object_pose(w.objects()[1], T);
    return physics_label(w, c, s.g, p);
  };

  // 30 cm away along the table, farther than the hand (about 15 cm long) reaches.
  const Eigen::Vector3d far = T_box.translation() + Eigen::Vector3d(0.30, 0.0, 0.0);
  const PhysicsLabel full_far = label(far, {}), fast_far = label(far, fast);
  EXPECT_EQ(full_far.objects_simulated, 2);
  EXPECT_EQ(fast_far.objects_simulated, 1);
  EXPECT_TRUE(full_far.success) << full_far.outcome;
  EXPECT_TRUE(fast_far.success) << fast_far.outcome;
  EXPECT_NEAR(fast_far.object_rise, full_far.object_rise, 0.002);

  // Against the box's end face, 1 mm off it: near the fingers, kept, and the trial is then the
  // full one bit for bit.
  const Eigen::Vector3d along = T_box.linear().col(0);  // the box's 6 cm axis
  ASSERT_LT(std::fabs(along.z()), 0.1);                 // lying on a 6 x 4 face
  const Eigen::Vector3d near =
      T_box.translation() +
      (0.03 + 0.015 + 0.001) * Eigen::Vector3d(along.x(), along.y(), 0).normalized();
  const PhysicsLabel full_near = label(near, {}), fast_near = label(near, fast);
  EXPECT_EQ(fast_near.objects_simulated, 2);
  EXPECT_EQ(fast_near.success, full_near.success);
  EXPECT_EQ(fast_near.outcome, full_near.outcome);
  EXPECT_EQ(fast_near.object_rise, full_near.object_rise);
}
