// Labels from simulated outcomes: a free KG-2 closed around a box's two opposite faces lifts it;
// closed on empty air it fails. The object is held by contacts alone.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "one_box.h"
#include "vgrasp/sim/physics_label.h"

using namespace vgrasp;
using namespace vgrasp::sim;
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
  const PhysicsLabel l = physics_label(*s.world, air, s.g);
  EXPECT_FALSE(l.success);
  EXPECT_EQ(l.outcome, "closed on nothing");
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
       {"finger_1_prox", "finger_1_pad", "finger_2_prox", "finger_2_pad", "palm_col"}) {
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
  mj_deleteModel(arm);
  mj_deleteModel(hand);
}
