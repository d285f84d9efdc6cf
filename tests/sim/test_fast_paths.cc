// Issue 12: the fast paths choose the same grasp as the plain ones. Plain = the paper's order
// (step VI on every survivor, then step VII) with forward kinematics through mj_kinematics on the
// whole world; fast = the defaults (feasibility before the classifier, the arm chain alone, step
// VII on two threads, the map's fast insertion). Same frames, same seed, the shipped classifier,
// one round per background and camera count.
#include <gtest/gtest.h>

#include "vgrasp/core/classifier.h"
#include "vgrasp/core/detector.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/sim/sim_backend.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/arm_kinematics.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

TEST(FastPaths, ChooseTheSameGraspAsThePaperOrderWithMujocoKinematics) {
  const std::string root = VGRASP_SOURCE_DIR;
  const GraspClassifier clf(root + "/models/classifier/lenet_15ch.onnx", 15, 60, 2);
  DetectorParams fast_p, plain_p;
  plain_p.reachability_first = false;
  const ClassifierScorer scorer(clf, fast_p.perception.gripper);
  IkParams model_ik;
  model_ik.model_kinematics = true;
  EglContext egl;
  int compared = 0, chosen = 0;
  for (const char* scene : {"steps", "pillars", "tabletop"})
    for (int cams : {1, 2}) {
      SceneConfig cfg = load_scene(root + "/scenes/" + scene + ".yaml");
      use_cameras(cfg, cams);
      const ObjectPool pool = load_pool(cfg.pool_file);
      const uint64_t seed = 310 + static_cast<uint64_t>(cams);
      World world(cfg, pool, seed);
      SimBackend be(world, egl);
      const auto obs = be.observe();
      const ArmKinematics plain_kin(world, fast_p.perception.gripper, model_ik);
      ASSERT_TRUE(be.kinematics().concurrent());
      ASSERT_FALSE(plain_kin.concurrent());
      for (DetectorKind kind : {DetectorKind::VCloud, DetectorKind::GpdHeuristic}) {
        const Detector fast(kind, fast_p, scorer), plain(kind, plain_p, scorer);
        Rng r1(seed, 5), r2(seed, 5);
        const Detection a = fast.detect(obs.frames, be.kinematics(), be.joints(), r1);
        const Detection b = plain.detect(obs.frames, plain_kin, be.joints(), r2);
        const std::string where =
            std::string(scene) + " " + std::to_string(cams) + " cams " + detector_name(kind);
        ++compared;
        // The same step V, and fewer images classified on the fast path.
        EXPECT_EQ(a.stages.after_filters, b.stages.after_filters) << where;
        EXPECT_LE(a.stages.scored, b.stages.scored) << where;
        EXPECT_EQ(b.stages.scored, b.stages.after_filters) << where;
        // The same set ranked: positive and reachable.
        EXPECT_EQ(a.stages.reachable, b.stages.reachable) << where;
        ASSERT_EQ(a.best.has_value(), b.best.has_value()) << where;
        if (!a.best) continue;
        ++chosen;
        const SelectedGrasp &x = *a.best, &y = *b.best;
        EXPECT_EQ(x.candidate.sample_index, y.candidate.sample_index) << where;
        EXPECT_EQ(x.candidate.orientation, y.candidate.orientation) << where;
        EXPECT_LT((x.candidate.T_world_hand.matrix() - y.candidate.T_world_hand.matrix()).norm(),
                  1e-9)
            << where;
        EXPECT_LT((x.q - y.q).norm(), 1e-6) << where;
        EXPECT_NEAR(x.value, y.value, 1e-9) << where;
      }
    }
  EXPECT_EQ(compared, 12);
  EXPECT_GE(chosen, 8);  // most rounds give a grasp; the comparison must not be vacuous
}

// The kinematic return (ExecutionParams::kinematic_return): the attempt ends with the same outcome,
// the same held object, and the objects left on the field where the simulated return leaves them
// (to 1 mm but for creep of a rocking cylinder): the way home moves nothing. Nine detected grasps
// in full scenes (those the planner accepts), executed from the same world state both ways.
TEST(FastPaths, KinematicReturnKeepsOutcomesAndTheFieldAsTheSimulatedReturn) {
  const std::string root = VGRASP_SOURCE_DIR;
  const GraspClassifier clf(root + "/models/classifier/lenet_15ch.onnx", 15, 60, 2);
  const DetectorParams dp;
  const ClassifierScorer scorer(clf, dp.perception.gripper);
  const Detector det(DetectorKind::VCloud, dp, scorer);
  EglContext egl;
  int executed = 0, held = 0, beyond_1mm = 0;
  for (const char* scene : {"steps", "pillars", "tabletop"})
    for (uint64_t seed : {330, 331, 332}) {
      SceneConfig cfg = load_scene(root + "/scenes/" + scene + ".yaml");
      use_cameras(cfg, 1);
      const ObjectPool pool = load_pool(cfg.pool_file);
      World a(cfg, pool, seed), b(cfg, pool, seed);
      SimBackend be(a, egl);
      Rng rng(seed, 5);
      const Detection d = det.detect(be.observe().frames, be.kinematics(), be.joints(), rng);
      if (!d.best) continue;
      ExecutionParams fast, plain;
      plain.kinematic_return = false;
      const GripperGeometry g;
      const ExecutionResult x = execute_grasp(a, d.best->candidate.T_world_hand, g, 7, fast);
      const ExecutionResult y = execute_grasp(b, d.best->candidate.T_world_hand, g, 7, plain);
      const std::string where = std::string(scene) + " seed " + std::to_string(seed);
      EXPECT_EQ(x.outcome == bench::Outcome::PlanningFailure,
                y.outcome == bench::Outcome::PlanningFailure)
          << where;
      if (x.outcome == bench::Outcome::PlanningFailure) continue;  // the arm never moved
      ++executed;
      held += x.held != 0;
      EXPECT_EQ(outcome_name(x.outcome), std::string(outcome_name(y.outcome))) << where;
      EXPECT_EQ(x.held, y.held) << where;
      EXPECT_LT(x.sim_time, y.sim_time) << where;
      for (size_t i = 0; i < a.objects().size(); ++i) {
        const PlacedObject &oa = a.objects()[i], &ob = b.objects()[i];
        if (static_cast<int>(i) + 1 == x.held) continue;  // dropped: where it lands may differ
        const double moved =
            (a.object_pose(oa).translation() - b.object_pose(ob).translation()).norm();
        EXPECT_LT(moved, 0.005) << where << " object " << oa.name;
        beyond_1mm += moved > 0.001;
      }
      const JointVector qa = arm_joints(a), qb = arm_joints(b);
      EXPECT_LT((qa - qb).cwiseAbs().maxCoeff(), 0.02) << where;  // both at the park pose
    }
  EXPECT_GE(executed, 5);
  EXPECT_GE(held, 3);
  // Measured when written: one object of ~70 (a lying cylinder, which MuJoCo's single-point
  // cylinder contacts let rock) crept 2.4 mm during the 3-4 s the simulated return adds.
  EXPECT_LE(beyond_1mm, 2);
}
