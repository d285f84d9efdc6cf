// `vgrasp training-data`: rounds of all backgrounds with 1 and 2 cameras -> grasp images and
// labels (HDF5) for the classifier (sim/training_data.h).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "vgrasp/core/error.h"
#include "vgrasp/sim/run_config.h"
#include "vgrasp/sim/training_data.h"

namespace fs = std::filesystem;

namespace vgrasp::cli {
namespace {

// Training seeds start at 100000: disjoint from development (< 1000) and evaluation seeds.
constexpr uint64_t kFirstTrainingSeed = 100000;

int run(const Options& o) {
  sim::TrainingDataParams p;
  for (const char* name : {"steps", "pillars", "tabletop"})
    p.scene_files.push_back(scene_path(name));
  p.first_seed = o.seed("--seed", kFirstTrainingSeed).value_or(kFirstTrainingSeed);
  p.rounds = static_cast<int>(o.integer("--rounds", 1, 100000).value_or(5));
  p.candidates_per_round = static_cast<int>(o.integer("--per-round", 1, 100000).value_or(40));
  if (const auto f = o.text("--config")) {
    const sim::RunConfig rc = sim::load_run_config(*f);
    p.candidates = rc.detector.perception.candidates.num_candidates;
    p.physics_params.motion = rc.motion;
    p.geometric_params.motion = rc.motion;
  }
  if (const auto n = o.integer("--candidates", 8, 1000000)) p.candidates = static_cast<int>(*n);
  p.physics = !o.flag("--geometric-only");
  p.jobs = static_cast<int>(o.integer("--jobs", 1, 64).value_or(1));
  p.skip_background = o.flag("--skip-background");
  if (o.flag("--clearance")) {
    p.clearance.approach_sweep = p.physics_params.motion.pregrasp;
    p.clearance.reject_background_closing = true;
  }
  p.image.dilate = o.flag("--dilate");
  const double carry = o.number("--carry-time", 0.0, 10.0).value_or(1.5);
  p.physics_params.carry = carry > 0;
  p.physics_params.carry_time = carry;
  if (o.flag("--label-v4")) {
    p.physics_params.open_ctrl = 0.0;
    p.physics_params.sweep_poses = 0;
    p.physics_params.push_tolerance = 0;
    p.physics_params.carry = false;
    p.physics_params.aimed_only = false;
    p.geometric_params.sweep_poses = 0;
  }
  const std::string out = o.text("--out").value_or("out/training.h5");
  fs::create_directories(fs::path(out).parent_path().empty() ? fs::path(".")
                                                             : fs::path(out).parent_path());
  const auto t0 = std::chrono::steady_clock::now();
  const sim::TrainingDataStats st = sim::generate_training_data(p, out);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "wrote %s: %d rounds, %d examples; physics labels %d positive (%.1f %%), geometric %d "
      "positive (%.1f %%); %.0f s\n",
      out.c_str(), st.rounds, st.examples, st.physics_positive,
      100.0 * st.physics_positive / std::max(1, st.examples), st.geometric_positive,
      100.0 * st.geometric_positive / std::max(1, st.examples), s);
  return 0;
}

}  // namespace

const Command& training_data_command() {
  static const Command c = {
      "training-data",
      "grasp images and labels from simulation for the classifier (HDF5)",
      {{"--rounds", "K", "rounds, cycling steps, pillars, tabletop x 1, 2 cameras (default 5)"},
       {"--per-round", "M", "examples drawn per round (default 40)"},
       {"--out", "FILE.h5", "output file (default out/training.h5)"},
       {"--seed", "S", "first round seed, >= 100000 (training seeds; default 100000)"},
       {"--candidates", "N", "N of step IV, hand poses (default 2000)"},
       {"--geometric-only", nullptr, "GPD's geometric label only (no physics trial; fast)"},
       {"--skip-background", nullptr, "no samples on the empty field's surface"},
       {"--dilate", nullptr, "GPD-style image fill"},
       {"--clearance", nullptr,
        "step IV's approach and closing-region tests, as the experiment's --clearance"},
       {"--label-v4", nullptr,
        "the issue-4 physics label: no approach sweep, no carry, any held object"},
       {"--carry-time", "S",
        "s of the physics label's carry to the box; 0: lift only (default 1.5)"},
       {"--jobs", "J", "worker processes over rounds; the same file for any J (default 1)"},
       config_option()},
      "",
      run};
  return c;
}

}  // namespace vgrasp::cli
