// The table of detectors compiled into vgrasp beyond the three built-in (user_detectors.cc).
#pragma once

#include <map>
#include <string>

#include "vgrasp/bench/runner.h"

namespace vgrasp::cli {

std::map<std::string, bench::DetectorFactory> user_detectors();

}  // namespace vgrasp::cli
