// The process's one ROS node (roscpp allows a single init per process): started on first use with
// a background spinner, so subscriptions and action clients are served while the experiment runs.
#pragma once

#include <string>

namespace vgrasp::hardware {

// Starts the node (anonymous name "<name>_<pid>") if it is not running; throws BackendFault when
// no ROS master answers at ROS_MASTER_URI within `timeout` seconds.
void ensure_ros_node(const std::string& name, double timeout = 5.0);
// ROS time now, seconds.
double ros_now();

}  // namespace vgrasp::hardware
