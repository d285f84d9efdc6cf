// Detectors of your own, compiled into vgrasp and chosen by name (README "Your own detector"):
// add a GraspDetector (core/detector.h) and one line here; `vgrasp experiment --detectors NAME`
// then runs it like the built-in ones. Names start with "ext-" (bench/trial_log.h).
#include "user_detectors.h"

#include "../../examples/topdown_detector.h"

namespace vgrasp::cli {

std::map<std::string, bench::DetectorFactory> user_detectors() {
  return {
      {"ext-cpp-topdown",
       [](const DetectorParams& p, const GraspScorer& /*shipped classifier*/) {
         return std::make_unique<examples::TopDownDetector>(p);
       }},
  };
}

}  // namespace vgrasp::cli
