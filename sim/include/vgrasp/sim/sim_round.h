// The simulated rounds of a clearing experiment (bench/experiment.h): per round, a World of the
// stage's background and seed, its cameras, and the SimBackend that observes and executes; the
// objects still in the field and eq. 3's completeness come from simulation ground truth.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "vgrasp/bench/experiment.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/world_model/scene_config.h"

namespace vgrasp::sim {

struct SimRoundOptions {
  std::string scenes_dir;  // where <background>.yaml lives
  // Backgrounds given as scene files (experiment --scene): name -> file, looked up first.
  std::map<std::string, std::string> scene_files;
  bool noise = true;                 // false: ideal depth
  double completeness_height = 0.1;  // m, top of the field volume of eq. 3
  ExecutionParams execution;
  bool diagnose = false;  // SimBackend::set_diagnose: ground-truth labels of every executed grasp
};

class SimRoundSource final : public bench::RoundSource {
 public:
  explicit SimRoundSource(const SimRoundOptions& o);
  ~SimRoundSource() override;
  std::unique_ptr<bench::Round> make(const bench::StageSpec& stage, uint64_t seed) override;

 private:
  SimRoundOptions o_;
  std::unique_ptr<EglContext> egl_;
};

// The scene file for a background name; throws naming the name and the folder if there is none.
std::string scene_file(const std::string& scenes_dir, const std::string& background);

}  // namespace vgrasp::sim
