// The fast paths choose the same grasp as the plain ones. Plain = the paper's order
// (step VI on every survivor, then step VII) with the network on OpenCV's dnn and forward
// kinematics through mj_kinematics on the whole world, every pose through the multi-start IK;
// fast = the defaults (feasibility before the classifier, the network on oneDNN, the reach bound
// before the IK, the arm chain alone, step VII on two threads, the map's fast insertion). Same
// frames, same seed, the shipped classifier, one round per background and camera count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "vgrasp/core/classifier.h"
#include "vgrasp/core/detector.h"
#include "vgrasp/core/grasp_scorer.h"
#include "vgrasp/core/perception.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/sim/observed_round.h"
#include "vgrasp/sim/sim_backend.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/arm_kinematics.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

TEST(FastPaths, ChooseTheSameGraspAsThePaperOrderWithMujocoKinematics) {
  const std::string root = VGRASP_SOURCE_DIR;
  const std::string model = root + "/models/classifier/lenet_17ch.onnx";
  const GraspClassifier fast_clf(model, 17, 60, 2),
      plain_clf(model, 17, 60, 2, ClassifierRuntime::OpenCv);
  ASSERT_EQ(fast_clf.runtime(), ClassifierRuntime::OneDnn) << fast_clf.why_not_onednn();
  ASSERT_EQ(plain_clf.runtime(), ClassifierRuntime::OpenCv);
  DetectorParams fast_p, plain_p;
  plain_p.reachability_first = false;
  const ClassifierScorer scorer(fast_clf, fast_p.perception.gripper),
      plain_scorer(plain_clf, fast_p.perception.gripper);
  IkParams model_ik;
  model_ik.model_kinematics = true;
  model_ik.reach_bound = false;
  EglContext egl;
  int compared = 0, chosen = 0;
  for (const char* scene : {"steps", "pillars", "tabletop"})
    for (int cams : {1, 2}) {
      const uint64_t seed = 310 + static_cast<uint64_t>(cams);
      ObservedRound round(root + "/scenes/" + scene + ".yaml", cams, seed, egl);
      SimBackend& be = round.backend;
      const auto& obs = round.obs;
      const ArmKinematics plain_kin(round.world, fast_p.perception.gripper, model_ik);
      ASSERT_TRUE(be.kinematics().concurrent());
      ASSERT_NE(be.kinematics().reach_bound(), nullptr);
      ASSERT_FALSE(plain_kin.concurrent());
      ASSERT_EQ(plain_kin.reach_bound(), nullptr);
      for (DetectorKind kind : {DetectorKind::VCloud, DetectorKind::GpdHeuristic}) {
        const Detector fast(kind, fast_p, scorer), plain(kind, plain_p, plain_scorer);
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
        // The ranking value carries the score: equal to the runtimes' rounding (below).
        EXPECT_NEAR(x.value, y.value, 1e-5) << where;
      }
    }
  EXPECT_EQ(compared, 12);
  EXPECT_GE(chosen, 8);  // most rounds give a grasp; the comparison must not be vacuous
}

// Step VI on oneDNN scores as on OpenCV's dnn to float rounding: the shipped model on every step V
// survivor of six rounds (three backgrounds, one and two cameras), the largest difference stated
// and bounded by 1e-5 (scores in [-1, 1]; measured 1.8e-7 on 400 images, bench/BENCHMARKS.md), and
// no score changes sign unless it is within that of 0.
TEST(FastPaths, StepSixOnOneDnnScoresAsOnOpenCvToFloatRounding) {
  const std::string root = VGRASP_SOURCE_DIR;
  const std::string model = root + "/models/classifier/lenet_17ch.onnx";
  const GraspClassifier fast_clf(model, 17, 60, 2),
      plain_clf(model, 17, 60, 2, ClassifierRuntime::OpenCv);
  ASSERT_EQ(fast_clf.runtime(), ClassifierRuntime::OneDnn) << fast_clf.why_not_onednn();
  const DetectorParams dp;
  const ClassifierScorer fast(fast_clf, dp.perception.gripper),
      plain(plain_clf, dp.perception.gripper);
  EglContext egl;
  size_t scored = 0;
  float worst = 0;
  for (const char* scene : {"steps", "pillars", "tabletop"})
    for (int cams : {1, 2}) {
      const uint64_t seed = 320 + static_cast<uint64_t>(cams);
      ObservedRound round(root + "/scenes/" + scene + ".yaml", cams, seed, egl);
      PerceptionParams pp = dp.perception;
      pp.apply_visibility_filters = true;
      Rng rng(seed, 5);
      const PerceptionResult res = perceive(round.obs.frames, pp, rng);
      const std::vector<float> a = fast.score(res.survivors, res),
                               b = plain.score(res.survivors, res);
      ASSERT_EQ(a.size(), b.size());
      // A score is the candidate's alone: the same, bit for bit, when the candidates come in the
      // reverse order (other chunks, other threads, other padding).
      const std::vector<GraspCandidate> reversed(res.survivors.rbegin(), res.survivors.rend());
      const std::vector<float> r = fast.score(reversed, res);
      for (size_t i = 0; i < a.size(); ++i)
        EXPECT_EQ(a[i], r[a.size() - 1 - i]) << scene << " " << cams << " " << i;
      for (size_t i = 0; i < a.size(); ++i) {
        worst = std::max(worst, std::abs(a[i] - b[i]));
        if (std::abs(b[i]) > 1e-5f)
          EXPECT_EQ(a[i] > 0, b[i] > 0) << scene << " " << cams << " " << i;
      }
      scored += a.size();
    }
  std::printf("%zu survivors scored on both runtimes: largest score difference %.3g\n", scored,
              static_cast<double>(worst));
  EXPECT_GE(scored, 300u);
  EXPECT_LE(worst, 1e-5f);
}

// The kinematic return and transit (ExecutionParams::kinematic_return, kinematic_transit): the
// attempt ends with the same outcome, the same held object, and the objects left on the field
// where the simulated way leaves them (to 1 mm but for creep of resting objects): neither the way
// home nor the way out to the pre-grasp pose moves anything. Nine detected grasps in full scenes
// (those the planner accepts), executed from the same world state with the fast path and with
// each of the two simulated (the other fast). An attempt whose approach presses into something
// is compared by outcome only for the transit: the kinematic sweep hands over to the simulated
// arm at the first press, and a pile struck at a slightly different moment settles differently.
TEST(FastPaths, KinematicReturnKeepsOutcomesAndTheFieldAsTheSimulatedReturn) {
  const std::string root = VGRASP_SOURCE_DIR;
  const GraspClassifier clf(root + "/models/classifier/lenet_15ch.onnx", 15, 60, 2);
  const DetectorParams dp;
  const ClassifierScorer scorer(clf, dp.perception.gripper);
  const Detector det(DetectorKind::VCloud, dp, scorer);
  EglContext egl;
  int executed = 0, held = 0, beyond_1mm = 0, compared_objects = 0;
  for (const char* scene : {"steps", "pillars", "tabletop"})
    for (uint64_t seed : {330, 331, 332}) {
      SceneConfig cfg = load_scene(root + "/scenes/" + scene + ".yaml");
      use_cameras(cfg, 1);
      const ObjectPool pool = load_pool(cfg.pool_file);
      SelectedGrasp best;
      {
        World w(cfg, pool, seed);
        SimBackend be(w, egl);
        Rng rng(seed, 5);
        const Detection d = det.detect(be.observe().frames, be.kinematics(), be.joints(), rng);
        if (!d.best) continue;
        best = *d.best;
      }
      for (int variant = 0; variant < 2; ++variant) {
        World a(cfg, pool, seed), b(cfg, pool, seed);
        ExecutionParams fast, plain;
        (variant == 0 ? plain.kinematic_return : plain.kinematic_transit) = false;
        const GripperGeometry g;
        std::vector<Eigen::Vector3d> start;
        for (const auto& o : a.objects()) start.push_back(a.object_pose(o).translation());
        const ExecutionResult x = execute_grasp(a, best.candidate.T_world_hand, g, 7, fast);
        const ExecutionResult y = execute_grasp(b, best.candidate.T_world_hand, g, 7, plain);
        const std::string where = std::string(scene) + " seed " + std::to_string(seed) +
                                  (variant == 0 ? " (return)" : " (transit)");
        EXPECT_EQ(x.outcome == bench::Outcome::PlanningFailure,
                  y.outcome == bench::Outcome::PlanningFailure)
            << where;
        if (x.outcome == bench::Outcome::PlanningFailure) continue;  // the arm never moved
        ++executed;
        held += x.held != 0;
        EXPECT_EQ(outcome_name(x.outcome), std::string(outcome_name(y.outcome))) << where;
        EXPECT_EQ(x.held, y.held) << where;
        EXPECT_LE(x.sim_time, y.sim_time + 1e-9) << where;
        if (variant == 1 && x.outcome == bench::Outcome::CollidedOnApproach) continue;
        for (size_t i = 0; i < a.objects().size(); ++i) {
          const PlacedObject &oa = a.objects()[i], &ob = b.objects()[i];
          if (static_cast<int>(i) + 1 == x.held) continue;  // dropped: where it lands may differ
          // Knocked off its support during the attempt (moved > 5 cm in the fast run): where a
          // falling object lands is as chaotic as where a dropped one does.
          if ((a.object_pose(oa).translation() - start[i]).norm() > 0.05) continue;
          const double moved =
              (a.object_pose(oa).translation() - b.object_pose(ob).translation()).norm();
          EXPECT_LT(moved, 0.005) << where << " object " << oa.name;
          beyond_1mm += moved > 0.001;
          ++compared_objects;
        }
        const JointVector qa = arm_joints(a), qb = arm_joints(b);
        EXPECT_LT((qa - qb).cwiseAbs().maxCoeff(), 0.02) << where;  // both at the park pose
      }
    }
  EXPECT_GE(executed, 10);
  EXPECT_GE(held, 6);
  // Measured: with 2 ms implicit steps one object of ~70 (a lying cylinder) crept 2.4 mm during
  // the 3-4 s the simulated return adds; with 4 ms Euler steps 6 of 137 compared objects moved
  // 1-5 mm between the two runs (resting objects creeping while the simulated way adds seconds).
  std::printf("%d of %d compared objects differ by 1-5 mm\n", beyond_1mm, compared_objects);
  EXPECT_LE(beyond_1mm, compared_objects / 10);
}
