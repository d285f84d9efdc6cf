// N as the paper counts it (§4.1, §4.6; core/candidates.h): hand poses evaluated in step IV, and
// what each method hands to step VI — the reference all of its collision-free hands, the proposed
// method those that pass step V. Also where the palm key point sits on the KG-2.
#include <gtest/gtest.h>

#include <set>

#include "synthetic.h"
#include "vgrasp/core/detector.h"
#include "vgrasp/core/visibility_filter.h"

using namespace vgrasp;
using synthetic::Box;

namespace {

// Five boxes on the table, seen by the rig's first camera.
std::vector<Frame> five_boxes() {
  const std::vector<Box> boxes = {{{-0.02, -0.02, 0.0}, {0.02, 0.02, 0.06}},
                                  {{0.06, 0.05, 0.0}, {0.10, 0.09, 0.04}},
                                  {{-0.10, 0.04, 0.0}, {-0.06, 0.10, 0.08}},
                                  {{0.05, -0.10, 0.0}, {0.09, -0.06, 0.05}},
                                  {{-0.10, -0.10, 0.0}, {-0.05, -0.05, 0.03}}};
  return {synthetic::render(synthetic::rig_camera(0), boxes, true, 480, 360, 380.0)};
}

// Records what step VI was given; calls everything good.
class RecordingScorer final : public GraspScorer {
 public:
  std::string name() const override { return "recording"; }
  std::vector<float> score(const std::vector<GraspCandidate>& c, const PerceptionResult&,
                           ScorerStats* st) const override {
    given = c.size();
    if (st) st->scored = static_cast<int>(c.size());
    return std::vector<float>(c.size(), 1.f);
  }
  mutable size_t given = 0;
};

// An arm that reaches nothing: detection ends at step VII, after step VI has run.
class NoArm final : public Kinematics {
 public:
  Eigen::Isometry3d forward(const JointVector&) const override {
    return Eigen::Isometry3d::Identity();
  }
  Jacobian jacobian(const JointVector&) const override { return Jacobian::Zero(); }
  std::optional<JointVector> inverse(const Eigen::Isometry3d&, const JointVector&) const override {
    return std::nullopt;
  }
  JointVector lower() const override { return JointVector::Constant(-10); }
  JointVector upper() const override { return JointVector::Constant(10); }
};

}  // namespace

TEST(Counting, TwoThousandCandidatesAreTwoThousandPosesFromTwoHundredFiftySamples) {
  const std::vector<Frame> frames = five_boxes();
  PerceptionParams pp;
  ASSERT_EQ(pp.candidates.num_candidates, 2000);  // paper §4.1
  ASSERT_EQ(pp.candidates.num_orientations, 8);
  Rng rng(3);
  const PerceptionResult res = perceive(frames, pp, rng);
  const CandidateStats& st = res.report.candidate_stats;
  EXPECT_EQ(st.frames_estimated, 250);
  EXPECT_EQ(st.hands_evaluated, 2000);
  EXPECT_EQ(res.report.poses, 2000);
  EXPECT_GE(st.samples, 250);  // samples without a usable frame are drawn again
  // Every collision-free hand is kept, each from one of the 250 samples and 8 orientations.
  EXPECT_EQ(st.collision_free, static_cast<int>(res.candidates.size()));
  EXPECT_EQ(res.report.candidates, static_cast<int>(res.candidates.size()));
  ASSERT_GT(res.candidates.size(), 50u);
  EXPECT_LT(res.candidates.size(), 2000u);
  std::set<std::pair<int, int>> poses;
  for (const auto& c : res.candidates) {
    EXPECT_GE(c.sample_index, 0);
    EXPECT_LT(c.sample_index, 250);
    EXPECT_GE(c.orientation, 0);
    EXPECT_LT(c.orientation, 8);
    EXPECT_TRUE(poses.insert({c.sample_index, c.orientation}).second) << "one hand per pose";
  }
  // The share of §4.6 is over N.
  EXPECT_DOUBLE_EQ(res.report.survive_share(), res.report.survivors / 2000.0);
}

TEST(Counting, ReferenceClassifiesAllCollisionFreeHandsProposedOnlyStepVSurvivors) {
  const std::vector<Frame> frames = five_boxes();
  const RecordingScorer scorer;
  const NoArm arm;
  DetectorParams dp;
  dp.reachability_first = false;  // the paper's order: step VI sees every step-V survivor
  for (DetectorKind kind : {DetectorKind::Gpd, DetectorKind::VCloud}) {
    const Detector det(kind, dp, scorer);
    Rng rng(3);
    const Detection d = det.detect(frames, arm, JointVector::Zero(), rng);
    EXPECT_EQ(d.stages.poses, 2000);
    EXPECT_EQ(d.stages.scorer, "recording");
    // The same seed gives the same step IV for both methods.
    Rng again(3);
    PerceptionParams pp = dp.perception;
    pp.apply_visibility_filters = kind == DetectorKind::VCloud;
    const PerceptionResult res = perceive(frames, pp, again);
    EXPECT_EQ(d.stages.candidates, static_cast<int>(res.candidates.size()));
    if (kind == DetectorKind::Gpd) {
      EXPECT_EQ(scorer.given, res.candidates.size());
      EXPECT_EQ(d.stages.after_filters, d.stages.candidates);
    } else {
      EXPECT_EQ(scorer.given, res.survivors.size());
      EXPECT_LT(scorer.given, res.candidates.size());  // step V removes some
      const FilterReport& f = res.report.filters;
      EXPECT_EQ(d.stages.after_keypoints,
                f.input - f.removed_palm_not_visible - f.removed_palm_too_close - f.removed_finger);
    }
    EXPECT_EQ(d.stages.scored, static_cast<int>(scorer.given));
    EXPECT_EQ(d.stages.classified_good, static_cast<int>(scorer.given));
    EXPECT_EQ(d.stages.reachable, 0);
    EXPECT_EQ(d.stages.lost_at, "reachability");
  }
}

TEST(KeyPoints, PalmKeyPointSitsOnTheKg2PalmEightPointEightCentimetresBehindTheTips) {
  GripperGeometry g;
  GraspCandidate c;
  c.T_world_hand.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  c.T_world_hand.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).matrix();
  const KeyPoints k = key_points(c, g);
  // Hand x (approach) is world +y here; the fingertips are at hand x = depth = 6 cm, and the
  // KG-2's palm (its proximal finger axes) 2 x 44 mm behind them: hand x = -2.8 cm.
  const Eigen::Vector3d tips = c.T_world_hand * Eigen::Vector3d(g.depth, 0, 0);
  EXPECT_NEAR((tips - k.palm).norm(), 0.088, 1e-12);
  EXPECT_TRUE(k.palm.isApprox(Eigen::Vector3d(0.1, 0.2 - 0.028, 0.3), 1e-12));
  // Finger key points stay at mid-length of the fingers (paper §3.1).
  EXPECT_TRUE(k.finger1.isApprox(c.T_world_hand * Eigen::Vector3d(0.03, -0.0485, 0), 1e-12));
}

namespace {

// Records the hand poses step VI was given; a costly scorer (like the physics oracle) that calls
// the first one good.
class CostlyRecordingScorer final : public GraspScorer {
 public:
  std::string name() const override { return "costly-recording"; }
  int max_positives() const override { return 1; }
  std::vector<float> score(const std::vector<GraspCandidate>& c, const PerceptionResult&,
                           ScorerStats* st) const override {
    given.clear();
    for (const auto& x : c) given.push_back(x.T_world_hand);
    if (st) st->scored = static_cast<int>(c.size());
    std::vector<float> out(c.size(), -1.f);
    if (!out.empty()) out[0] = 1.f;
    return out;
  }
  mutable std::vector<Eigen::Isometry3d> given;
};

// An arm that reaches every pose; its first joint is the world z of the hand's closing axis, so
// the IK (solve_grasp_ik) prefers whichever of a hand and its 180-degree turn about the approach
// points that axis up (the current configuration has q0 = 1).
class TurningArm final : public Kinematics {
 public:
  Eigen::Isometry3d forward(const JointVector&) const override {
    return Eigen::Isometry3d::Identity();
  }
  Jacobian jacobian(const JointVector&) const override { return Jacobian::Identity(); }
  std::optional<JointVector> inverse(const Eigen::Isometry3d& T,
                                     const JointVector&) const override {
    JointVector q = JointVector::Zero();
    q[0] = T.linear()(2, 1);
    return q;
  }
  JointVector lower() const override { return JointVector::Constant(-10); }
  JointVector upper() const override { return JointVector::Constant(10); }
};

}  // namespace

// The physics oracle labels in step VII's order after the reach test; the arm executes the IK's
// hand, which may be the candidate turned 180 degrees about its approach. The KG-2 is not exactly
// symmetric under that turn, so the scorer must be given the hand the arm will execute.
TEST(CostlyScorer, IsGivenTheHandTheArmWillExecute) {
  const std::vector<Frame> frames = five_boxes();
  const CostlyRecordingScorer scorer;
  const TurningArm arm;
  JointVector current = JointVector::Zero();
  current[0] = 1.0;
  const Detector det(DetectorKind::VCloud, DetectorParams{}, scorer);
  Rng rng(3);
  const Detection d = det.detect(frames, arm, current, rng);
  ASSERT_TRUE(d.best.has_value());
  ASSERT_FALSE(scorer.given.empty());
  int turned = 0;
  for (const auto& T : scorer.given) {
    EXPECT_GE(T.linear()(2, 1), -1e-9) << "a hand the IK would have turned";
    turned += T.linear()(2, 1) > 1e-6;
  }
  EXPECT_GT(turned, 0);
  // The chosen grasp is the one scored good, as the scorer saw it.
  EXPECT_TRUE(d.best->candidate.T_world_hand.isApprox(scorer.given[0], 1e-12));
}
