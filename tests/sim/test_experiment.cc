// The clearing experiment end to end in simulation: the same seeds and config give the
// same trial log byte for byte; bad input (unknown detector or background, weights that do not
// sum to 1, a drop box out of reach, a bad model) fails before any trial runs.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../test_support.h"
#include "vgrasp/base/error.h"
#include "vgrasp/bench/experiment.h"
#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/sim/sim_round.h"
#include "vgrasp/sim/world.h"

using namespace vgrasp;
namespace fs = std::filesystem;

namespace {
const std::string kRoot = VGRASP_SOURCE_DIR;
using test::read_text;
}  // namespace

TEST(Experiment, SameSeedsAndConfigGiveTheSameTrialLogByteForByte) {
  bench::DetectorSetup ds;
  ds.model_path = kRoot + "/models/classifier/lenet_15ch.onnx";
  ds.params.perception.candidates.num_candidates = 800;  // small, to keep the test short
  sim::SimRoundOptions so;
  so.scenes_dir = kRoot + "/scenes";
  bench::ExperimentParams p;
  p.rounds = 1;
  p.trials = 2;
  p.first_seed = 5;  // a development seed
  p.progress = false;
  const std::vector<bench::StageSpec> stages = {{"tabletop", 1, DetectorKind::VCloud}};
  std::string logs[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path out = vgrasp::test::temp_dir() / ("vgrasp_experiment_det" + std::to_string(run));
    fs::remove_all(out);
    EXPECT_EQ(bench::run_experiment(
                  stages, p, bench::classifier_detectors(ds),
                  [so] { return std::make_unique<sim::SimRoundSource>(so); }, out.string()),
              1);
    logs[run] = read_text(out / "trials.jsonl");
    const auto sum =
        bench::summarise((out / "trials.jsonl").string(), (out / "timings.jsonl").string());
    ASSERT_EQ(sum.size(), 1u);
    EXPECT_EQ(sum[0].rounds, 1);
    EXPECT_EQ(sum[0].placed, 10);
    EXPECT_GE(sum[0].trials, 1);
    EXPECT_GT(sum[0].completeness, 0.3);
    EXPECT_LE(sum[0].completeness, 1.0);
    EXPECT_GT(sum[0].seconds_detection, 0.0);
  }
  ASSERT_FALSE(logs[0].empty());
  EXPECT_EQ(logs[0], logs[1]);
}

// The first round of the committed Table 2 (results/table2, `tools/table2.sh`: --full --clearance
// --palm-sight, evaluation seed 1000, steps, 1 camera, vcloud), run again: every record as
// committed. The classifier's float scores (and eq. 2's values made from them) may differ in the
// 7th digit between CPUs (measured: docs/records/rooms/measurements.md); everything else is
// compared exactly.
TEST(Experiment, TheCommittedTable2RoundIsReproduced) {
  bench::DetectorSetup ds;
  ds.model_path = kRoot + "/models/classifier/lenet_17ch.onnx";
  ds.params.perception.candidates.approach_sweep = ds.params.motion.pregrasp;  // --clearance
  ds.params.perception.candidates.reject_background_closing = true;
  ds.params.perception.visibility.palm_line_of_sight = true;  // --palm-sight
  sim::SimRoundOptions so;
  so.scenes_dir = kRoot + "/scenes";
  bench::ExperimentParams p;
  p.rounds = 1;
  p.first_seed = 1000;
  p.clearance = true;
  p.progress = false;
  const bench::StageSpec stage{"steps", 1, DetectorKind::VCloud};
  const fs::path out = vgrasp::test::temp_dir() / "vgrasp_experiment_table2_r0";
  fs::remove_all(out);
  bench::run_experiment(
      {stage}, p, bench::classifier_detectors(ds),
      [so] { return std::make_unique<sim::SimRoundSource>(so); }, out.string());
  std::vector<nlohmann::json> committed, now;
  {
    std::ifstream f(kRoot + "/results/table2/trials.jsonl");
    std::string line;
    while (std::getline(f, line)) {
      const auto j = nlohmann::json::parse(line);
      if (j.at("stage").at("background") == "steps" && j.at("stage").at("cameras") == 1 &&
          j.at("stage").at("detector") == "vcloud" && j.at("round") == 0)
        committed.push_back(j);
    }
    std::ifstream g(out / "trials.jsonl");
    while (std::getline(g, line)) now.push_back(nlohmann::json::parse(line));
  }
  ASSERT_GE(committed.size(), 2u);  // the round record and at least one detection
  ASSERT_EQ(now.size(), committed.size());
  for (size_t i = 0; i < now.size(); ++i) {
    nlohmann::json a = committed[i], b = now[i];
    if (a.contains("grasp") && b.contains("grasp")) {
      for (const char* k : {"score", "value"}) {
        const double x = a["grasp"][k].get<double>(), y = b["grasp"][k].get<double>();
        EXPECT_NEAR(x, y, 1e-5 * std::max(1.0, std::abs(x))) << "record " << i << " grasp." << k;
        a["grasp"].erase(k);
        b["grasp"].erase(k);
      }
    }
    EXPECT_EQ(a.dump(), b.dump()) << "record " << i;
  }
}

TEST(Experiment, BadInputFailsBeforeAnyTrialWithOneClearError) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([] { detector_from_name("vcloud2"); }).find("vcloud2"), std::string::npos);
  EXPECT_NE(message([] { sim::scene_file(kRoot + "/scenes", "mountains"); }).find("mountains"),
            std::string::npos);
  EXPECT_NE(message([] {
              CostWeights{0.4, 0.4, 0.4, 0.4}.validate();
            }).find("sum to 1"),
            std::string::npos);
  EXPECT_NE(message([] {
              CostWeights{0.5, 0.6, 0.0, -0.1}.validate();
            }).find("arm_config"),
            std::string::npos);
  EXPECT_NE(message([] { bench::protocol_from_name("fast"); }).find("fast"), std::string::npos);
  bench::DetectorSetup ds;
  ds.model_path = "/nonexistent/model.onnx";
  EXPECT_NE(message([&] { bench::classifier_detectors(ds); }).find("/nonexistent/model.onnx"),
            std::string::npos);
  // A drop box 1.5 m behind the robot's base: out of the Mico2's reach.
  world_model::SceneConfig cfg = world_model::load_scene(kRoot + "/scenes/tabletop.yaml");
  const world_model::ObjectPool pool = world_model::load_pool(cfg.pool_file);
  sim::WorldOptions wo;
  wo.num_objects = 0;
  wo.settle = false;
  {
    sim::World w(cfg, pool, 1, wo);
    EXPECT_TRUE(world_model::drop_pose_reachable(w, GripperGeometry{}, sim::ExecutionParams{}));
  }
  cfg.box.center = Eigen::Vector3d(2.0, 0.0, 0.0);
  sim::World far(cfg, pool, 1, wo);
  EXPECT_FALSE(world_model::drop_pose_reachable(far, GripperGeometry{}, sim::ExecutionParams{}));
}
