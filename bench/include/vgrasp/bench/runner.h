// Running an experiment (DESIGN.md §5): every (stage, round) not yet in OUT/rounds, in this
// process or in worker processes, each round written atomically as soon as it is done (the resume
// points), then merged in stage and round order into OUT/trials.jsonl (deterministic: same seeds
// and config -> the same bytes) and OUT/timings.jsonl (wall times, which vary, so they live apart).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/bench/protocol.h"
#include "vgrasp/core/detector.h"

namespace vgrasp::bench {

// The detectors of one process: made once per worker after it starts (a loaded classifier).
class DetectorSource {
 public:
  virtual ~DetectorSource() = default;
  virtual const GraspDetector& detector(const StageSpec& stage) = 0;
};
using DetectorSourceFactory = std::function<std::unique_ptr<DetectorSource>()>;

// The real detectors (detector.h) sharing one ONNX classifier.
struct DetectorSetup {
  DetectorParams params;
  std::string model_path;  // ONNX classifier (classifier.h)
};
DetectorSourceFactory classifier_detectors(const DetectorSetup& setup);

// Runs every (stage, round) not already in OUT/rounds, then writes OUT/trials.jsonl and
// OUT/timings.jsonl. Returns the number of rounds run now (0: everything was in the log).
int run_experiment(const std::vector<StageSpec>& stages, const ExperimentParams& p,
                   const DetectorSourceFactory& detectors, const RoundSourceFactory& source,
                   const std::string& out_dir);

}  // namespace vgrasp::bench
