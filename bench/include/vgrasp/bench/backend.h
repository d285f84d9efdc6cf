// The Backend interface (DESIGN.md §1): the one door through which an experiment sees the world
// and, later, acts on it. The simulated world (sim/) and the real robot (hardware/) both implement
// it; the bench cannot tell them apart except by name().
#pragma once

#include <string>
#include <vector>

#include "vgrasp/core/frame.h"

namespace vgrasp::bench {

struct Observation {
  std::vector<Frame> frames;  // one per active camera, in rig order
  double stamp = 0.0;         // seconds
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Names of the cameras observe() will deliver, in order.
  virtual std::vector<std::string> cameras() const = 0;
  // Takes one depth frame from every active camera. Throws vgrasp::Error if a camera fails.
  virtual Observation observe() = 0;
};

}  // namespace vgrasp::bench
